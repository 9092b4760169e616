rotorftc_module(NAME sim SOURCES simulation.cpp stepper.cpp actuator.cpp
  DEPS rotorftc::model rotorftc::environment)
