# Unit tests of the control blocks and closed-loop tests with the harness.
rotorftc_test(NAME control_filter_test SOURCES second_order_filter_test.cpp DEPS rotorftc::control)

# Tuning tool behind the tables of docs/controller.md (not a test).
add_executable(control_sweep control_sweep.cpp)
target_link_libraries(control_sweep PRIVATE rotorftc::control rotorftc_options)
