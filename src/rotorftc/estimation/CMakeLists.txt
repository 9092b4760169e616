rotorftc_module(NAME estimation SOURCES truth.cpp ekf.cpp complementary.cpp
  DEPS rotorftc::sensors rotorftc::model)
