rotorftc_test(NAME replay_cli_test SOURCES replay_cli_test.cpp DEPS rotorftc::io LABELS cli)
add_dependencies(replay_cli_test rotorftc)
