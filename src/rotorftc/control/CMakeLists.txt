rotorftc_module(NAME control
  SOURCES second_order_filter.cpp indi.cpp mrac.cpp attitude_controller.cpp position_pid.cpp
          allocation.cpp outer_loops.cpp cascade_controller.cpp trajectory.cpp ndi_controller.cpp pid_controller.cpp
          ftc/wls_allocator.cpp ftc/fault_monitor.cpp ftc/spin_equilibrium.cpp
          ftc/latency_predictor.cpp ftc/ftc_indi_controller.cpp
  DEPS rotorftc::model rotorftc::analysis)
