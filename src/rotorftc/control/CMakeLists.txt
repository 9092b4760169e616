rotorftc_module(NAME control
  SOURCES second_order_filter.cpp indi.cpp mrac.cpp attitude_controller.cpp position_pid.cpp
          allocation.cpp cascade_controller.cpp trajectory.cpp
  DEPS rotorftc::model)
