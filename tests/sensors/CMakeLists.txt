rotorftc_test(NAME imu_test SOURCES imu_test.cpp DEPS rotorftc::sensors LABELS sensors)
