rotorftc_module(NAME environment SOURCES wind.cpp DEPS rotorftc::param)
