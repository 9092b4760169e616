rotorftc_module(NAME scenario SOURCES scenario.cpp keys.cpp metrics.cpp runner.cpp reference.cpp
  controllers.cpp run_dir.cpp model_error.cpp flight.cpp stages.cpp
  DEPS rotorftc::io rotorftc::control rotorftc::estimation)
