rotorftc_module(NAME sim SOURCES simulation.cpp stepper.cpp
  DEPS rotorftc::model rotorftc::environment rotorftc::sensors)
