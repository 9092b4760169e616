# Unit tests of the control blocks; the closed-loop tests fly through the simulator and the real
# metrics in tests/scenario/closed_loop_test.cpp.
rotorftc_test(NAME control_filter_test SOURCES second_order_filter_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_indi_test SOURCES indi_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_mrac_test SOURCES mrac_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_attitude_test SOURCES attitude_controller_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_position_test SOURCES position_pid_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_allocation_test SOURCES allocation_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_trajectory_test SOURCES trajectory_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_cascade_test SOURCES cascade_controller_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_ndi_test SOURCES ndi_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_pid_test SOURCES pid_controller_test.cpp DEPS rotorftc::control)
rotorftc_test(NAME control_event_queue_test SOURCES event_queue_test.cpp DEPS rotorftc::control)
