# Unit tests of the control blocks and closed-loop tests with the harness.
rotorftc_test(NAME control_filter_test SOURCES second_order_filter_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_indi_test SOURCES indi_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_mrac_test SOURCES mrac_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_attitude_test SOURCES attitude_controller_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_position_test SOURCES position_pid_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_allocation_test SOURCES allocation_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_trajectory_test SOURCES trajectory_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_cascade_test SOURCES cascade_controller_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_closed_loop_test SOURCES closed_loop_test.cpp DEPS rotorftc::control)

# Tuning tool behind the tables of docs/controller.md (not a test).
add_executable(control_sweep control_sweep.cpp)
target_link_libraries(control_sweep PRIVATE rotorftc::control rotorftc_options)
