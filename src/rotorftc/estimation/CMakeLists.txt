rotorftc_module(NAME estimation SOURCES truth.cpp DEPS rotorftc::sensors rotorftc::model)
