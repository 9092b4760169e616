rotorftc_test(NAME replay_cli_test SOURCES replay_cli_test.cpp DEPS rotorftc::io LABELS cli)
add_dependencies(replay_cli_test rotorftc)
rotorftc_test(NAME paper_cli_test SOURCES paper_cli_test.cpp DEPS rotorftc::io nlohmann_json::nlohmann_json LABELS cli)
add_dependencies(paper_cli_test rotorftc)
