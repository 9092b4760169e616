rotorftc_module(NAME sim SOURCES simulation.cpp
  DEPS rotorftc::model rotorftc::environment rotorftc::sensors)
