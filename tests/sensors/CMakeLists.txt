rotorftc_test(NAME imu_test SOURCES imu_test.cpp DEPS rotorftc::sensors LABELS sensors)
rotorftc_test(NAME imu_sensor_test SOURCES imu_sensor_test.cpp DEPS rotorftc::sensors LABELS sensors)
rotorftc_test(NAME sensor_statistics_test SOURCES sensor_statistics_test.cpp DEPS rotorftc::sensors LABELS sensors)
