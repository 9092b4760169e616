rotorftc_module(NAME scenario SOURCES scenario.cpp keys.cpp metrics.cpp runner.cpp reference.cpp
  DEPS rotorftc::io rotorftc::control)
