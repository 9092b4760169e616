rotorftc_test(NAME module_graph_test SOURCES module_graph_test.cpp LABELS unit)
