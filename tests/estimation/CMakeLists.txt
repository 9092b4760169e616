rotorftc_test(NAME ekf_test SOURCES ekf_test.cpp DEPS rotorftc::estimation LABELS unit)
rotorftc_test(NAME estimator_flight_test SOURCES estimator_flight_test.cpp DEPS rotorftc::scenario LABELS integration)
