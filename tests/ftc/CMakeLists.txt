# The fault-tolerant controller ftc_indi (src/rotorftc/control/ftc): unit tests of its blocks and
# closed-loop flights through the real engine (ftc_flight.hpp).
rotorftc_test(NAME ftc_unit_test SOURCES ftc_unit_test.cpp DEPS rotorftc::control rotorftc::sim LABELS unit)
rotorftc_test(NAME ftc_flight_test SOURCES ftc_flight_test.cpp DEPS rotorftc::control rotorftc::sim)

# Experiment driver behind the tables of docs/ftc.md (not a test).
add_executable(ftc_experiment ftc_experiment.cpp)
target_link_libraries(ftc_experiment PRIVATE rotorftc::control rotorftc::sim rotorftc_options)
