rotorftc_module(NAME param DEPS rotorftc::math)
