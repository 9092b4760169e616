# The fault-tolerant controller ftc_indi (src/rotorftc/control/ftc): unit tests of its blocks and
# closed-loop flights through the real path (load_scenario + run_scenario, metrics.json fields).
rotorftc_test(NAME ftc_unit_test SOURCES ftc_unit_test.cpp DEPS rotorftc::control rotorftc::model LABELS unit)
rotorftc_test(NAME ftc_flight_test SOURCES ftc_flight_test.cpp DEPS rotorftc::scenario LABELS integration)
rotorftc_test(NAME ftc_flight_slow_test SOURCES ftc_flight_slow_test.cpp DEPS rotorftc::scenario LABELS slow)
rotorftc_test(NAME ftc_acai_decision_test SOURCES ftc_acai_decision_test.cpp DEPS rotorftc::scenario nlohmann_json::nlohmann_json LABELS integration)
add_dependencies(ftc_acai_decision_test rotorftc)
rotorftc_test(NAME ftc_latency_test SOURCES latency_predictor_test.cpp DEPS rotorftc::control rotorftc::model LABELS unit)
