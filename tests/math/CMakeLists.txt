rotorftc_test(NAME math_test SOURCES finite_test.cpp DEPS rotorftc::math LABELS unit)
