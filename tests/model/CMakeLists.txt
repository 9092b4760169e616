rotorftc_test(NAME model_test SOURCES plant_test.cpp airframe_test.cpp axis_test.cpp fault_test.cpp DEPS rotorftc::model rotorftc::io LABELS unit)
