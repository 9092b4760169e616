#include "rotorftc/scenario/run_dir.hpp"

#include <charconv>
#include <filesystem>

#include "rotorftc/text/format.hpp"
#include "rotorftc/scenario/csv_log.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/model/multirotor.hpp"
#include "rotorftc/scenario/controllers.hpp"
#include "rotorftc/io/vehicle_file.hpp"

namespace rotorftc::scenario {

std::string events_csv(const std::vector<control::ControllerEvent>& events) {
  std::string out = "t_s,kind,detail\n";
  for (const auto& e : events) {
    std::string detail = e.detail;
    for (char& c : detail)
      if (c == ',' || c == '\n') c = ';';
    out += text::shortest_text(e.t_s) + "," + e.kind + "," + detail + "\n";
  }
  return out;
}

RunOutput fly_into_dir(const Scenario& s, const std::string& dir, bool log) {
  const std::filesystem::path d(dir);
  text::write_text_file_atomic((d / "scenario.yaml").string(), to_yaml(s));
  text::write_text_file_atomic(
      (d / "vehicle.yaml").string(),
      io::vehicle_yaml(s.vehicle, "as flown by scenario '" + s.name + "' (see scenario.yaml)"));
  RunOptions ro;
  if (log && s.log_rate_hz > 0) ro.log_path = (d / "log.csv").string();
  RunOutput out = run_scenario(s, ro);
  if (!out.events.empty())
    text::write_text_file_atomic((d / "events.csv").string(), events_csv(out.events));
  const model::Airframe airframe(true_vehicle(s));
  text::write_text_file_atomic((d / "metrics.json").string(),
                               metrics_json(out.metrics, s.name, airframe));
  return out;
}

void check_run_log_size(const Scenario& s, bool allow, double runs) {
  if (!(s.log_rate_hz > 0)) return;
  const model::MultirotorPlant plant(true_vehicle(s));
  // The plant's columns and the controller's telemetry (at most a few dozen).
  const std::size_t columns = plant_columns(plant.n_rotors()).size() +
                              make_controller(s, s.vehicle)->telemetry_names().size();
  io::check_log_size(
      runs * io::estimated_log_bytes(s.duration_s, s.log_rate_hz, columns, s.dt_s), allow,
      "scenario '" + s.name + "' (duration_s = " + text::shortest_text(s.duration_s) +
          " s, log.rate_hz = " + text::shortest_text(s.log_rate_hz) + " Hz" +
          (runs > 1 ? ", " + text::shortest_text(runs) + " logs" : std::string()) + ")");
}

}  // namespace rotorftc::scenario
