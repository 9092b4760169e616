#include "rotorftc/scenario/run_dir.hpp"

#include <charconv>
#include <filesystem>

#include "rotorftc/text/format.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/io/vehicle_file.hpp"

namespace rotorftc::scenario {

std::string events_csv(const std::vector<control::ControllerEvent>& events) {
  std::string out = "t_s,kind,detail\n";
  for (const auto& e : events) {
    std::string detail = e.detail;
    for (char& c : detail)
      if (c == ',' || c == '\n') c = ';';
    out += io::shortest_text(e.t_s) + "," + e.kind + "," + detail + "\n";
  }
  return out;
}

RunOutput fly_into_dir(const Scenario& s, const std::string& dir, bool log) {
  const std::filesystem::path d(dir);
  io::write_text_file_atomic((d / "scenario.yaml").string(), to_yaml(s));
  io::write_text_file_atomic(
      (d / "vehicle.yaml").string(),
      io::vehicle_yaml(s.vehicle, "as flown by scenario '" + s.name + "' (see scenario.yaml)"));
  RunOptions ro;
  if (log && s.log_rate_hz > 0) ro.log_path = (d / "log.csv").string();
  RunOutput out = run_scenario(s, ro);
  if (!out.events.empty())
    io::write_text_file_atomic((d / "events.csv").string(), events_csv(out.events));
  const model::Airframe airframe(true_vehicle(s));
  io::write_text_file_atomic((d / "metrics.json").string(),
                             metrics_json(out.metrics, s.name, airframe));
  return out;
}

}  // namespace rotorftc::scenario
