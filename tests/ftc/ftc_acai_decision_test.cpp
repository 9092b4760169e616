// ftc_indi gives up yaw by the computation of `rotorftc controllability` (the available control
// authority index of Du, Quan, Cai, JGCD 2015, analysis::acai) applied to its own estimate of the
// rotors' effectiveness. Here the estimate is set to a known fault (declare_fault, estimator
// frozen) on the controller the registry builds from each vehicle file, and the controller's ACAI
// and its decision are compared with the CLI's JSON output for the same vehicle and fault, and
// with the published conclusions:
//   - PPNNPN hexarotor: losing rotor 1, 2, 3 or 4 leaves it controllable with yaw, 5 or 6 does
//     not (Du et al.; McKay, Niemiec, Gandhi); PNPNPN: no single loss does (Du et al.);
//   - the "+" S500: 40 % keeps yaw; from 50 % on yaw is given up: at 50 % the rotors can still
//     balance every moment at hover (15.78 N against 15.70 N of weight, ACAI 0.0017 > 0), but the
//     yaw authority left about hover is below the yaw moment the flight needs (the margin).
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../app/cli_helpers.hpp"
#include "flight_probe.hpp"

namespace rotorftc::ftc_testing {
namespace {

using control::ftc::FtcIndiController;
using control::ftc::FtcMode;

const std::string kVehicles = std::string(ROTORFTC_SOURCE_DIR) + "/vehicles/";

struct Case {
  std::string vehicle;  // file under vehicles/
  int rotor;            // 1-based
  double loss;
  bool keeps_yaw;  // the expected decision (published conclusions, the hover balance by hand)
};

std::string label(const Case& c) {
  return c.vehicle + " rotor " + std::to_string(c.rotor) + " loses " + std::to_string(c.loss);
}

struct CliAnswer {
  double acai_with_yaw = 0.0;
  bool controllable_with_yaw = false;
};

// `rotorftc controllability VEHICLE --fault R:LOSS --json`, LOSS written to 17 digits.
CliAnswer ask_cli(const Case& c, double loss_d) {
  char loss[32];
  std::snprintf(loss, sizeof loss, "%.17g", loss_d);
  const testing::CliResult r =
      testing::run_cli("controllability " + kVehicles + c.vehicle + " --fault " +
                       std::to_string(c.rotor) + ":" + std::string(loss) + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output)["cases"].at(0);
  return {j["acai_with_yaw"].get<double>(), j["controllable_with_yaw"].get<bool>()};
}

struct Decision {
  double estimate = 0.0;  // of the faulty rotor
  double acai_with_yaw = 0.0;
  FtcMode mode = FtcMode::kNominal;
  double margin = 0.0;
};

// The controller as `controller.type: ftc_indi` builds it for the vehicle, told of the fault,
// with the estimator frozen (the static hover observation below is not the faulty plant's), then
// 60 ms of updates at hover: longer than mode_persistence_s (40 ms).
Decision decide(const Case& c) {
  const scenario::Scenario s = scenario::load_scenario(
      kScenarios + "paper/fault50.yaml",
      {"controller.type=ftc_indi", "vehicle=" + kVehicles + c.vehicle,
       "controller.ftc.fdi.estimation_time_constant_s=50", "controller.ftc.fdi.max_faults=1"});
  const auto ctrl = scenario::make_controller(s, s.vehicle);
  auto* ftc = dynamic_cast<FtcIndiController*>(ctrl.get());
  EXPECT_NE(ftc, nullptr);
  if (ftc == nullptr) return {};
  const model::Airframe a(s.vehicle);
  control::ControllerObservation o;
  o.p_W_m = Vec3(0, 0, -10);
  o.ref.p_W_m = o.p_W_m;
  o.accel_B_mps2 = Vec3(0, 0, -s.vehicle.gravity_mps2);
  o.rotor_speed_rpm = a.hover_speed_rpm(s.vehicle.mass_kg * s.vehicle.gravity_mps2);
  o.has_rotor_speed = true;
  ftc->reset(o);
  ftc->declare_fault(0.0, c.rotor - 1, 1.0 - c.loss);
  for (int k = 0; k < 30; ++k) {
    o.t_s = (k + 1) * ftc->dt_s();
    (void)ftc->update(o);
  }
  return {ftc->effectiveness_in_use()[c.rotor - 1], ftc->status().acai_with_yaw,
          ftc->status().mode, ftc->params().yaw_acai_margin};
}

double s_lost_threshold() { return control::ftc::FaultMonitorParams{}.lost_threshold; }

TEST(FtcAcaiDecision, AgreesWithTheControllabilityCommand) {
  std::vector<Case> cases;
  for (int r = 1; r <= 4; ++r)
    for (double loss : {0.4, 0.5, 0.6, 1.0}) cases.push_back({"s500.yaml", r, loss, loss < 0.45});
  for (int r = 1; r <= 6; ++r) cases.push_back({"hexa_ppnnpn.yaml", r, 1.0, r <= 4});
  for (int r = 1; r <= 6; ++r) cases.push_back({"hexa_x.yaml", r, 1.0, false});
  for (const Case& c : cases) {
    SCOPED_TRACE(label(c));
    const Decision d = decide(c);
    EXPECT_NEAR(d.estimate, 1.0 - c.loss, 0.005);  // frozen (it drifts by 1e-5 in 60 ms)
    // The command asked for the controller's own estimate; a rotor below fdi.lost_threshold
    // (0.05) the controller stops, and counts as lost.
    const double lost = s_lost_threshold();
    const CliAnswer cli = ask_cli(c, d.estimate < lost ? 1.0 : 1.0 - d.estimate);
    // The same number as the command (same B, limits and hover wrench, same function).
    EXPECT_NEAR(d.acai_with_yaw, cli.acai_with_yaw, 1e-9 * (1.0 + std::abs(cli.acai_with_yaw)));
    // The decision: yaw kept exactly when the authority exceeds the margin ...
    EXPECT_EQ(d.mode, c.keeps_yaw ? FtcMode::kFaultHoldYaw : FtcMode::kReducedAttitude);
    EXPECT_EQ(d.mode == FtcMode::kFaultHoldYaw, cli.acai_with_yaw >= d.margin);
    // ... so never where the command finds the hover not controllable with yaw.
    if (!cli.controllable_with_yaw) {
      EXPECT_EQ(d.mode, FtcMode::kReducedAttitude);
    }
  }
}

}  // namespace
}  // namespace rotorftc::ftc_testing
