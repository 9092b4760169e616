// rotorftc controllability: the available control authority index (ACAI, Du et al., JGCD 2015)
// of a vehicle at hover, with and without yaw, healthy or with rotor faults, and optionally for
// the complete loss of each rotor in turn.
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "rotorftc/analysis/controllability.hpp"
#include "rotorftc/io/vehicle_file.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/param/schema.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/text/text_file.hpp"

namespace rotorftc::app {
namespace {

struct ControllabilityOptions {
  std::string vehicle;
  std::vector<std::string> faults;  // "R:LOSS"
  bool each_rotor = false;
  bool json = false;
};

struct Fault {
  int rotor = 0;  // 1-based
  double loss = 0.0;
};

// "R:LOSS": rotor 1..n, loss in [0, 1].
Fault parse_fault(const std::string& text, int n_rotors) {
  const auto colon = text.find(':');
  auto bad = [&](const std::string& why) {
    throw text::InputError("--fault " + text + ": " + why);
  };
  if (colon == std::string::npos) bad("expected ROTOR:LOSS, e.g. 1:0.5 (rotor 1 loses half)");
  double rotor = 0.0, loss = 0.0;
  if (!text::parse_finite_double(std::string_view(text).substr(0, colon), &rotor) ||
      rotor != std::floor(rotor) || rotor < 1 || rotor > n_rotors)
    bad("expected a rotor number from 1 to " + std::to_string(n_rotors) +
        " (the vehicle's rotors)");
  if (!text::parse_finite_double(std::string_view(text).substr(colon + 1), &loss) ||
      !(loss >= 0.0 && loss <= 1.0))
    bad("expected a loss in [0, 1] after the colon (1: the rotor is lost)");
  return {static_cast<int>(rotor), loss};
}

struct Case {
  std::string label;
  RotorVector effectiveness;
  analysis::ControllabilityReport report;
};

Case analyse_case(const std::string& label, const model::VehicleParams& v, const model::Airframe& a,
                  const RotorVector& e) {
  // u = Omega^2 in [0, e_i Omega_max_i^2] (Du et al. take every rotor's lower limit as 0).
  const RotorVector u_max = e.cwiseProduct(a.speed_max_rpm().cwiseProduct(a.speed_max_rpm()));
  analysis::HoverAirframe h;
  h.mass_kg = v.mass_kg;
  h.inertia_kgm2 = v.inertia_kgm2;
  h.gravity_mps2 = v.gravity_mps2;
  return {label, e, analysis::analyse(a.B(), u_max, h)};
}

std::string yes_no(bool b) { return b ? "yes" : "no"; }

int run_controllability(const ControllabilityOptions& o) {
  const model::VehicleParams v = io::load_vehicle_file(o.vehicle);
  const model::Airframe a(v);
  const int n = a.n_rotors();
  RotorVector e = RotorVector::Ones(n);
  std::string label = o.faults.empty() ? "healthy" : "";
  for (const auto& f : o.faults) {
    const Fault x = parse_fault(f, n);
    e[x.rotor - 1] *= 1.0 - x.loss;
    label += (label.empty() ? "" : ", ") + std::string("rotor ") + std::to_string(x.rotor) +
             " loses " + param::format_number(100.0 * x.loss) + "%";
  }
  std::vector<Case> cases{analyse_case(label, v, a, e)};
  if (o.each_rotor)
    for (int i = 0; i < n; ++i) {
      RotorVector ei = e;
      ei[i] = 0.0;
      const std::string lost = "rotor " + std::to_string(i + 1) + " lost";
      cases.push_back(analyse_case(label == "healthy" ? lost : label + "; " + lost, v, a, ei));
    }

  if (o.json) {
    nlohmann::json j;
    j["vehicle"] = o.vehicle;
    j["rotors"] = n;
    j["units"] = "ACAI in the wrench space [T (N), Mx, My, Mz (N m)]";
    for (const auto& c : cases) {
      const auto& r = c.report;
      j["cases"].push_back(
          {{"case", c.label},
           {"effectiveness", std::vector<double>(c.effectiveness.begin(), c.effectiveness.end())},
           {"acai_with_yaw", r.acai_with_yaw},
           {"acai_without_yaw", r.acai_without_yaw},
           {"controllable_with_yaw", r.controllable_with_yaw},
           {"controllable_without_yaw", r.controllable_without_yaw},
           {"kalman_rank_with_yaw", r.kalman_rank_with_yaw},
           {"kalman_rank_without_yaw", r.kalman_rank_without_yaw}});
    }
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf(
        "%s: %d rotors, hover at %.3f kg; ACAI (Du et al. 2015) in [T (N), Mx, My, Mz "
        "(N m)]\n\n",
        o.vehicle.c_str(), n, v.mass_kg);
    std::printf(
        "| case | ACAI with yaw | controllable with yaw | ACAI without yaw | "
        "controllable without yaw |\n|:---|---:|:---:|---:|:---:|\n");
    for (const auto& c : cases) {
      const auto& r = c.report;
      std::printf("| %s | %.4g | %s | %.4g | %s |\n", c.label.c_str(), r.acai_with_yaw,
                  yes_no(r.controllable_with_yaw).c_str(), r.acai_without_yaw,
                  yes_no(r.controllable_without_yaw).c_str());
    }
    std::printf(
        "\ncontrollable: the Kalman rank of the linearised hover is full and ACAI > 0. Without "
        "yaw: thrust, roll and pitch only (a spinning, reduced-attitude hover).\n");
  }
  return 0;
}

}  // namespace

void add_controllability_command(CLI::App& app, Runner& run) {
  auto o = std::make_shared<ControllabilityOptions>();
  CLI::App* c = app.add_subcommand(
      "controllability",
      "Hover controllability of a vehicle: the available control authority index (Du et al.) "
      "with and without yaw, healthy or with rotor faults");
  c->add_option("vehicle", o->vehicle, "vehicle file (e.g. vehicles/hexa_ppnnpn.yaml)")->required();
  c->add_option("--fault", o->faults,
                "ROTOR:LOSS, e.g. 1:0.5 (rotor 1 loses half its effectiveness); repeatable");
  c->add_flag("--each-rotor", o->each_rotor,
              "also report the complete loss of each rotor in turn (on top of --fault)");
  c->add_flag("--json", o->json, "print JSON instead of a table");
  c->callback([o, &run]() { run = [o]() { return run_controllability(*o); }; });
}

}  // namespace rotorftc::app
