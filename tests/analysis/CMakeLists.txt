rotorftc_test(NAME analysis_test SOURCES acai_test.cpp DEPS rotorftc::analysis LABELS unit)
