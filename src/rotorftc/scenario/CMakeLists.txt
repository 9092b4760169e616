rotorftc_module(NAME scenario SOURCES scenario.cpp keys.cpp metrics.cpp runner.cpp reference.cpp
  controllers.cpp run_dir.cpp model_error.cpp flight.cpp stages.cpp csv_log.cpp command_table.cpp
  DEPS rotorftc::io rotorftc::sim rotorftc::control rotorftc::estimation)
