rotorftc_test(NAME yaml_util_test SOURCES yaml_util_test.cpp DEPS rotorftc::io LABELS unit)
rotorftc_test(NAME output_dir_test SOURCES output_dir_test.cpp DEPS rotorftc::io LABELS unit)
