rotorftc_test(NAME wind_test SOURCES wind_test.cpp DEPS rotorftc::environment LABELS environment)
