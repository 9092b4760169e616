rotorftc_test(NAME scenario_test SOURCES scenario_test.cpp DEPS rotorftc::scenario LABELS unit)
rotorftc_test(NAME closed_loop_test SOURCES closed_loop_test.cpp DEPS rotorftc::scenario LABELS integration)
rotorftc_test(NAME paper_results_test SOURCES paper_results_test.cpp DEPS rotorftc::scenario LABELS slow)
rotorftc_test(NAME fault_metrics_test SOURCES fault_metrics_test.cpp DEPS rotorftc::scenario LABELS unit)
rotorftc_test(NAME baselines_test SOURCES baselines_test.cpp DEPS rotorftc::scenario LABELS integration)
rotorftc_test(NAME flight_test SOURCES flight_test.cpp DEPS rotorftc::scenario LABELS unit)
# Its own binary: it replaces the global operator new to count allocations.
rotorftc_test(NAME flight_alloc_test SOURCES flight_alloc_test.cpp DEPS rotorftc::scenario LABELS unit)
