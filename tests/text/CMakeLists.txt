rotorftc_test(NAME text_file_test SOURCES text_file_test.cpp DEPS rotorftc::text LABELS unit)
