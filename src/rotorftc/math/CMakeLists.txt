rotorftc_module(NAME math DEPS Eigen3::Eigen)
