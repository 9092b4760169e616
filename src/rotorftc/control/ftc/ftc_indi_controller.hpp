#pragma once
// ftc_indi: a fault-tolerant INDI controller for multirotors (docs/ftc.md).
//
//   trajectory -> PositionPid -> specific force f (NED) -> reduced attitude: primary axis n_B onto
//   f/|f| -> body-rate command (p, q; r from the heading only in the yaw-holding modes) -> rate P
//   loop -> INDI with the estimated effectiveness -> WLS allocation (roll/pitch > thrust > yaw)
//   -> rotor speeds.  A FaultMonitor (bank of single-rotor residuals) detects, isolates and
//   estimates a rotor's loss; the estimate goes into the allocation, the INDI actuator moment and
//   the thrust limit of the position loop. When the available control authority index with yaw
//   (ACAI, Du et al. 2015: analysis::acai, the computation of `rotorftc controllability`) of the
//   estimated effectiveness falls below a margin, the controller gives yaw up: the vehicle spins
//   about n_B, the spinning equilibrium of the failed rotor (SpinEquilibrium) sets n_B.
#include <utility>

#include "rotorftc/control/ftc/params.hpp"
#include "rotorftc/control/controller.hpp"
#include "rotorftc/control/ftc/fault_monitor.hpp"
#include "rotorftc/control/ftc/latency_predictor.hpp"
#include "rotorftc/control/ftc/spin_equilibrium.hpp"
#include "rotorftc/control/ftc/wls_allocator.hpp"
#include "rotorftc/control/position_pid.hpp"

namespace rotorftc::control::ftc {

enum class FtcMode : int {
  kNominal = 0,          // no fault known: full attitude, yaw last in the allocation
  kFaultHoldYaw = 1,     // a fault isolated, effectiveness estimated, yaw still held (yaw last)
  kReducedAttitude = 2,  // yaw given up: thrust direction controlled, the vehicle spins
};
const char* to_string(FtcMode m);

struct FtcIndiStatus {
  FtcMode mode = FtcMode::kNominal;
  Vec3 n_B = Vec3::UnitZ();  // primary axis in use
  double spin_radps = 0.0;   // omega . n_B
  double thrust_cmd_N = 0.0;
  double thrust_limit_N = 0.0;  // vertical limit given to the position loop
  double thrust_held_N = 0.0;   // largest thrust with all moments zero (estimate)
  double thrust_free_N = 0.0;   // largest thrust with roll/pitch zero, yaw free
  // ACAI (Du et al.) of the estimated effectiveness at hover, rotors below fdi.lost_threshold
  // counted as lost: with yaw ([T, Mx, My, Mz]) decides the mode; without yaw ([T, Mx, My]).
  double acai_with_yaw = 0.0;
  double acai_without_yaw = 0.0;
  Vec3 rate_cmd_radps = Vec3::Zero();
  Vec3 moment_cmd_Nm = Vec3::Zero();
  Vec3 euler_cmd_rad = Vec3::Zero();
  Vec3 p_ref_W_m = Vec3::Zero();
  SpinEquilibrium equilibrium;  // of the failed rotor (reduced attitude)
  bool input_valid = true;
};

class FtcIndiController final : public Controller {
 public:
  /// `vehicle` is the controller's model of the vehicle (model::Airframe: effectiveness, limits,
  /// rigid body). Throws std::invalid_argument.
  FtcIndiController(const model::VehicleParams& vehicle, const FtcIndiParams& params);

  void reset(const ControllerObservation& obs) override;
  RotorVector update(const ControllerObservation& obs) override;
  double dt_s() const override { return dt_s_; }
  int n_rotors() const override { return a_.n_rotors(); }
  Vec3 attitude_cmd_rad() const override { return status_.euler_cmd_rad; }
  std::vector<std::string> telemetry_names() const override;
  void write_telemetry(double* out) const override;
  FaultDiagnosis diagnosis() const override;
  bool pop_event(ControllerEvent* event) override;

  /// Prior knowledge of a fault (tests, or a supervisor): rotor i isolated with effectiveness e.
  void declare_fault(double t_s, int i, double e) { monitor_.declare(t_s, i, e); }

  const FtcIndiStatus& status() const { return status_; }
  /// The estimate the thrust limits and ACAI were last computed from (refreshed when the
  /// monitor's estimate moves by more than 2e-3 on any rotor).
  const RotorVector& effectiveness_in_use() const { return e_used_; }
  const FaultMonitor& monitor() const { return monitor_; }
  const WlsAllocator& allocator() const { return alloc_; }
  const FtcIndiParams& params() const { return params_; }

 private:
  // What one update() hands from phase to phase.
  struct Step {
    bool reduced = false, dual = false;  // yaw given up; two rotors lost
    Vec3 w = Vec3::Zero();               // body rates the loops act on (gyro, or predicted)
    Quat q = Quat::Identity();           // attitude they act on (estimate, or predicted)
    Vec3 n_B = Vec3::UnitZ();            // primary axis
    double thrust_avail_N = 0.0;         // available along n_B
    double nz = 1.0;                     // n_B.z() (at least 0.2)
    Mat3 R = Mat3::Identity();           // attitude
    Vec3 a_ach = Vec3::Zero();           // acceleration the position loop can achieve (NED)
    Vec3 f = Vec3::Zero();               // specific force wanted (NED)
    double fn = 1.0;                     // |f|
    double thrust_cmd_N = 0.0;
    Vec3 w_cmd = Vec3::Zero();  // body-rate command
    Vec3 nu = Vec3::Zero();     // angular acceleration command
    Vec3 M = Vec3::Zero();      // moment command
  };
  bool input_finite(const ControllerObservation& obs) const;
  void update_monitor(double t_s, const Vec3& gyro, const Vec3& accel, const RotorVector& rpm);
  void update_mode(double t_s);
  void refresh_equilibrium(int failed);
  void primary_axis(const Vec3& w, Step* st);
  void position_step(const ControllerObservation& obs, Step* st);
  void rate_command(const ControllerObservation& obs, Step* st);
  void indi_moment(const ControllerObservation& obs, const RotorVector& rpm, Step* st);
  const WlsResult& allocate(const Step& st, RotorVector* cmd);
  std::pair<double, double> spin_coupling(const Vec3& w, const RotorVector& rpm) const;
  void update_coupling_assist(const Step& st, const Wrench& allocated, const Vec3& w,
                              const RotorVector& rpm);
  void refresh_availability();
  // fdi.restart_threshold above lost_threshold: the stop has a hysteresis, and a stopped rotor is
  // out of the allocation and the spinning equilibrium.
  bool stop_hysteresis() const {
    return params_.fdi.restart_threshold > params_.fdi.lost_threshold;
  }
  // The estimate below which rotor i counts as lost (and is stopped): lost_threshold, or
  // restart_threshold while it is stopped with the hysteresis on.
  double stop_threshold(int i) const {
    return stopped_[i] && stop_hysteresis() ? params_.fdi.restart_threshold
                                            : params_.fdi.lost_threshold;
  }
  void set_mode(double t_s, FtcMode m, const char* reason);

  model::Airframe a_;
  FtcIndiParams params_;
  double dt_s_;
  PositionPid position_, position_reduced_, position_dual_;
  bool dual_ = false;
  FaultMonitor monitor_;
  LatencyPredictor latency_;
  WlsAllocator alloc_, probe_;
  RotorVector last_cmd_, actuator_rpm_, e_used_, w2max_, u_acai_;
  bool stopped_[kMaxRotors] = {};  // rotor counted as lost (stop_threshold), updated each step
  double actuator_decay_;
  double e_solved_ = -1.0;
  // The collective thrust scale (monitor_.thrust_scale()) the ACAI and the equilibrium were last
  // computed for; they are refreshed when it moves by more than 0.01.
  double k_T_used_ = 1.0, k_T_solved_ = 1.0;
  double reduce_steps_ = 0.0;  // steps below the yaw margin, each weighted by the ACAI deficit
  int return_count_ = 0;
  double severe_until_s_ = -1.0;  // rate_gain_1ps until then (suspected or new fault)
  Vec3 assist_radps_ = Vec3::Zero();
  double thrust_eq_max_N_ = 0.0;
  FtcIndiStatus status_;
  EventQueue<16> events_;
};

}  // namespace rotorftc::control::ftc
