rotorftc_test(NAME model_test SOURCES plant_test.cpp mixer_test.cpp fault_test.cpp DEPS rotorftc::model LABELS unit)
