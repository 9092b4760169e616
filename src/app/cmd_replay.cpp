// rotorftc replay: open-loop replay of recorded rotor commands through the plant.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "rotorftc/scenario/command_table.hpp"
#include "rotorftc/scenario/csv_log.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/text/text_file.hpp"
#include "rotorftc/io/vehicle_file.hpp"
#include "rotorftc/math/random.hpp"
#include "rotorftc/text/format.hpp"

namespace rotorftc::app {
namespace {

struct ReplayOptions {
  std::string commands;
  std::string vehicle = "vehicles/s500.yaml";
  std::vector<std::string> faults;
  double duration_s = NAN;
  double log_rate_hz = 100.0;
  double dt_s = 1e-3;
  std::string out;
  bool force = false;
  std::vector<double> wind{0.0, 0.0, 0.0};
  double turbulence_w20_mps = NAN;
  std::uint64_t seed = 1;
  double crash_altitude_m = -100.0;
  double max_inverted_s = 2.0;
  bool allow_large_log = false;
};

constexpr double kMaxReplayDurationS = 86400.0;  // a day of flight; batteries last minutes

/// "ROTOR:LOSS@TIME", e.g. "1:0.5@10" = rotor 1 loses 50% at t = 10 s.
model::FaultEvent parse_fault(const std::string& spec, int n_rotors) {
  const auto colon = spec.find(':');
  const auto at = spec.find('@');
  auto bad = [&](const std::string& why) -> model::FaultEvent {
    throw text::InputError("--fault '" + spec + "': " + why +
                           "; expected ROTOR:LOSS@TIME, e.g. 1:0.5@10 (rotor 1.." +
                           std::to_string(n_rotors) + ", loss 0..1, time in s)");
  };
  if (colon == std::string::npos || at == std::string::npos || at < colon) return bad("malformed");
  double loss = 0, t = 0;
  // Checked integer parsing (std::from_chars): a huge rotor number is an error, not an overflow.
  long long rotor = 0;
  const std::string_view rotor_text = text::trim(std::string_view(spec).substr(0, colon));
  if (rotor_text.empty() || rotor_text.find_first_not_of("+-0123456789") != std::string::npos)
    return bad("rotor is not an integer");
  if (!text::parse_integer(rotor_text, &rotor, 1LL, static_cast<long long>(n_rotors)))
    return bad("rotor = " + spec.substr(0, colon) + ": expected a rotor number from 1 to " +
               std::to_string(n_rotors) + " (the vehicle's rotors)");
  if (!text::parse_finite_double(spec.substr(colon + 1, at - colon - 1), &loss))
    return bad("loss is not a number");
  if (!text::parse_finite_double(spec.substr(at + 1), &t)) return bad("time is not a number");
  model::FaultEvent e;
  e.rotor = static_cast<int>(rotor) - 1;
  e.loss = loss;
  e.t_start_s = t;
  try {
    e.validate();
  } catch (const std::invalid_argument& ex) {
    return bad(ex.what());
  }
  return e;
}

/// The simulation settings of a replay, checked: every message names the option.
sim::SimConfig replay_config(const ReplayOptions& o, const scenario::CommandTable& table) {
  sim::SimConfig cfg;
  cfg.dt_s = o.dt_s;
  cfg.duration_s = std::isnan(o.duration_s) ? table.t_s.back() : o.duration_s;
  if (!(cfg.duration_s > 0))
    throw text::InputError(o.commands +
                           ": the last row is at t = " + std::to_string(table.t_s.back()) +
                           " s, so the replay would be empty; give --duration S");
  if (cfg.duration_s > kMaxReplayDurationS)
    throw text::InputError((std::isnan(o.duration_s)
                                ? o.commands + ": the last row is at t = " +
                                      text::shortest_text(table.t_s.back()) + " s"
                                : "--duration " + text::shortest_text(o.duration_s)) +
                           ": a replay runs at most " + text::shortest_text(kMaxReplayDurationS) +
                           " s (one day); give a shorter --duration");
  cfg.crash_altitude_m = o.crash_altitude_m;
  cfg.max_inverted_s = o.max_inverted_s;
  if (!(o.max_inverted_s > 0))
    throw text::InputError("--max-inverted " + text::shortest_text(o.max_inverted_s) +
                           ": expected a time > 0 s (inf: never lost_control)");
  if (std::isnan(o.crash_altitude_m))
    throw text::InputError("--crash-altitude: expected a number (m; -inf: never crashed)");
  try {
    cfg.validate();
  } catch (const std::invalid_argument& e) {
    throw text::InputError(std::string("--duration/--dt: ") + e.what());
  }
  if (cfg.num_steps() < 1)  // nothing would be flown
    throw text::InputError((std::isnan(o.duration_s)
                                ? o.commands + ": the last row is at t = " +
                                      text::shortest_text(table.t_s.back()) + " s"
                                : "--duration " + text::shortest_text(o.duration_s)) +
                           ": shorter than one physics step; expected at least --dt = " +
                           text::shortest_text(cfg.dt_s) + " s");
  if (!(o.log_rate_hz >= 0 && std::isfinite(o.log_rate_hz)))
    throw text::InputError("--log-rate-hz = " + std::to_string(o.log_rate_hz) +
                           ": expected a rate >= 0 Hz (0 = no log)");
  return cfg;
}

environment::WindParams replay_wind(const ReplayOptions& o) {
  environment::WindParams wind_params;
  wind_params.mean_W_mps = Vec3(o.wind[0], o.wind[1], o.wind[2]);
  if (!std::isnan(o.turbulence_w20_mps)) {
    wind_params.dryden.enabled = true;
    wind_params.dryden.w20_mps = o.turbulence_w20_mps;
  }
  try {
    wind_params.validate();
  } catch (const std::invalid_argument& e) {
    throw text::InputError(std::string("--wind/--turbulence: ") + e.what());
  }
  return wind_params;
}

nlohmann::json json_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

/// summary.json of a replay.
nlohmann::json replay_summary(const ReplayOptions& o, const sim::SimConfig& cfg,
                              const sim::RunResult& res, const model::FaultSchedule& faults,
                              const model::Airframe& af, long log_rows, double wall) {
  nlohmann::json j;
  j["command"] = "replay";
  j["commands_file"] = o.commands;
  j["vehicle_file"] = o.vehicle;
  j["status"] = sim::to_string(res.status);
  j["status_time_s"] = res.end_time_s;
  if (!res.message.empty()) j["status_reason"] = res.message;
  j["steps"] = res.steps;
  j["dt_s"] = cfg.dt_s;
  j["duration_s"] = cfg.duration_s;
  j["log_rows"] = log_rows;
  j["seed"] = o.seed;
  j["crash_altitude_m"] = json_or_null(cfg.crash_altitude_m);
  j["max_inverted_s"] = json_or_null(cfg.max_inverted_s);
  j["fault_onset_s"] = json_or_null(faults.first_onset_s());
  const auto& s = res.final_state;
  j["final"] = {{"position_m", {s.p_W_m.x(), s.p_W_m.y(), s.p_W_m.z()}},
                {"velocity_mps", {s.v_W_mps.x(), s.v_W_mps.y(), s.v_W_mps.z()}},
                {"rotor_speed_rpm",
                 std::vector<double>(s.rotor_speed_rpm.data(),
                                     s.rotor_speed_rpm.data() + s.rotor_speed_rpm.size())}};
  j["n_rotors"] = af.n_rotors();
  j["limits"] = {{"rotor_speed_max_rpm", af.speed_max_rpm().maxCoeff()},
                 {"thrust_max_N", af.thrust_max_N()},
                 {"moment_xy_max_Nm", std::min(af.moment_max_Nm()[0], af.moment_max_Nm()[1])},
                 {"moment_z_max_Nm", af.moment_max_Nm()[2]}};
  j["wall_time_s"] = wall;
  return j;
}

int run_replay(const ReplayOptions& o) {
  const model::VehicleParams vehicle = io::load_vehicle_file(o.vehicle);
  const scenario::CommandTable table = scenario::load_command_table(o.commands, vehicle.n_rotors());
  model::FaultSchedule faults(vehicle.n_rotors());
  for (const auto& f : o.faults) faults.add(parse_fault(f, vehicle.n_rotors()));
  const sim::SimConfig cfg = replay_config(o, table);
  const environment::WindParams wind_params = replay_wind(o);

  const model::MultirotorPlant plant(vehicle);
  io::check_log_size(
      io::estimated_log_bytes(cfg.duration_s, o.log_rate_hz,
                              scenario::plant_columns(plant.n_rotors()).size(), cfg.dt_s),
      o.allow_large_log,
      "replay of " + text::shortest_text(cfg.duration_s) + " s at --log-rate-hz " +
          text::shortest_text(o.log_rate_hz));
  // Written into a staging directory beside --out and put in place whole at the end.
  io::StagedDir staged(o.out, o.force);
  const std::filesystem::path dir(staged.path());

  environment::WindModel wind(
      wind_params,
      math::derive_seed(o.seed, static_cast<std::uint64_t>(math::Stream::kTurbulence)));
  model::PlantState initial;
  initial.rotor_speed_rpm = plant.airframe().saturate(table.rotor_cmd_rpm.front());
  scenario::TableCommandSource source(table);
  sim::Simulation sim(plant, cfg, faults, &wind);

  std::unique_ptr<scenario::CsvLog> log;
  if (o.log_rate_hz > 0)
    log = std::make_unique<scenario::CsvLog>((dir / "log.csv").string(), o.log_rate_hz, plant,
                                             nullptr, cfg.dt_s);
  const auto t0 = std::chrono::steady_clock::now();
  sim::RunResult res = sim.run(initial, source, log.get());
  if (log) log->close();
  // The rules name the scenario keys; the replay sets them by options.
  for (const auto& [key, option] :
       {std::pair<std::string, std::string>{"sim.max_inverted_s", "--max-inverted"},
        {"crash_altitude_m", "--crash-altitude"}})
    if (const auto at = res.message.find(key); at != std::string::npos)
      res.message.replace(at, key.size(), option);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const nlohmann::json j = replay_summary(o, cfg, res, faults, plant.airframe(),
                                          log ? static_cast<long>(log->rows()) : 0L, wall);
  text::write_text_file_atomic((dir / "summary.json").string(), j.dump(2) + "\n");
  staged.commit();
  std::printf("replay %s: %s at t = %.3f s (%lld steps, %.3f s wall); wrote %s\n",
              o.commands.c_str(), sim::to_string(res.status), res.end_time_s,
              static_cast<long long>(res.steps), wall, o.out.c_str());
  if (res.status != sim::Status::kCompleted)
    std::fprintf(stderr, "rotorftc: the simulation stopped early: %s\n", res.message.c_str());
  return res.status == sim::Status::kCompleted ? 0 : 1;
}

}  // namespace

void add_replay_command(CLI::App& app, Runner& run) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* c = app.add_subcommand("replay", "Open-loop replay of recorded rotor speed commands");
  c->add_option("commands", o->commands, "CSV: t_s,omega1_cmd_rpm,...,omega4_cmd_rpm")->required();
  c->add_option("--vehicle", o->vehicle, "vehicle file")->capture_default_str();
  c->add_option("--fault", o->faults, "ROTOR:LOSS@TIME, e.g. 1:0.5@10 (repeatable)");
  c->add_option("--duration", o->duration_s, "seconds (default: time of the last row)");
  c->add_option("--log-rate-hz", o->log_rate_hz, "log rows per second, 0 = no log")
      ->capture_default_str();
  c->add_option("--dt", o->dt_s, "physics step (s)")->capture_default_str();
  c->add_option("--wind", o->wind, "mean wind N,E,D (m/s)")->expected(3)->delimiter(',');
  c->add_option("--turbulence", o->turbulence_w20_mps,
                "enable Dryden turbulence with this W20 (m/s)");
  c->add_option("--seed", o->seed, "random seed")->capture_default_str();
  c->add_option("--crash-altitude", o->crash_altitude_m,
                "crashed when the altitude (-z, 0 at the start) drops below this (m)")
      ->capture_default_str();
  c->add_option("--max-inverted", o->max_inverted_s,
                "lost_control once upside down this long in total, or at the end (s)")
      ->capture_default_str();
  c->add_option("--out", o->out, "output directory")->required();
  c->add_flag("--force", o->force,
              "replace what rotorftc wrote in an existing, non-empty output directory");
  c->add_flag("--allow-large-log", o->allow_large_log,
              "write a log.csv larger than 2 GB (refused otherwise, before the replay)");
  c->callback([o, &run]() { run = [o]() { return run_replay(*o); }; });
}

}  // namespace rotorftc::app
