#pragma once
// One scenario flown into a run directory: scenario.yaml (every key, the vehicle by value),
// vehicle.yaml (the vehicle file it flew), log.csv (when logging), events.csv (the controller's
// events, when there are any) and metrics.json. `rotorftc run` and campaigns' kept logs both
// write their directories here.
#include <string>

#include "rotorftc/scenario/runner.hpp"

namespace rotorftc::scenario {

/// The directory must exist. `log`: write log.csv (when the scenario's log.rate_hz > 0).
RunOutput fly_into_dir(const Scenario& s, const std::string& dir, bool log = true);

/// Refuses (text::InputError, exit 2) a run whose log would exceed io::kMaxLogBytes unless
/// `allow` (--allow-large-log). `runs`: how many such logs are written.
void check_run_log_size(const Scenario& s, bool allow, double runs = 1.0);

/// events.csv text: header t_s,kind,detail, one row per event.
std::string events_csv(const std::vector<control::ControllerEvent>& events);

}  // namespace rotorftc::scenario
