#pragma once
// Public API of rotorftc::control in one include: the cascade controller of Sec. 3 and its blocks.
#include "rotorftc/control/allocation.hpp"
#include "rotorftc/control/attitude_controller.hpp"
#include "rotorftc/control/cascade_controller.hpp"
#include "rotorftc/control/indi.hpp"
#include "rotorftc/control/mrac.hpp"
#include "rotorftc/control/position_pid.hpp"
#include "rotorftc/control/projection.hpp"
#include "rotorftc/control/second_order_filter.hpp"
#include "rotorftc/control/trajectory.hpp"
