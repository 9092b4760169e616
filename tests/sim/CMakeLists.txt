rotorftc_test(NAME sim_test SOURCES integrator_test.cpp simulation_test.cpp stepper_test.cpp actuator_test.cpp DEPS rotorftc::sim LABELS unit)
# Its own binary: it replaces the global operator new to count allocations.
rotorftc_test(NAME sim_alloc_test SOURCES alloc_test.cpp DEPS rotorftc::scenario LABELS unit)
