#pragma once
// Reference trajectories for the position loop: helix (the paper's Sec. 4 scenario), hover and
// minimum-jerk waypoints. Positions NED (m), yaw (rad). Set-up may allocate; evaluate() does not.
#include <vector>

#include "rotorftc/math/types.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control {

/// One reference sample: position, velocity and acceleration (NED) and heading, all consistent
/// (v and a are the exact time derivatives of p).
struct TrajectoryPoint {
  Vec3 p_W_m = Vec3::Zero();
  Vec3 v_W_mps = Vec3::Zero();
  Vec3 a_W_mps2 = Vec3::Zero();
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// Reference at time t_s (s). Allocation-free, never throws.
  virtual TrajectoryPoint evaluate(double t_s) const = 0;
};

enum class YawMode {
  kConstant,  // yaw_rad throughout
  kTangent,   // heading along the horizontal direction of travel (helix only)
};

struct HelixParams {
  Vec3 centre_W_m{0.0, 0.0, -2.0};  // axis point at the start altitude (NED; z = -2 is 2 m up)
  double radius_m = 2.0;
  double angular_rate_radps = 0.5;  // about +z_W (down), i.e. clockwise seen from above if > 0
  double climb_rate_mps = 0.1;      // positive = up (-z in NED)
  double start_angle_rad = 0.0;     // start point = centre + radius [cos, sin, 0] of this angle
  double t_start_s = 0.0;           // hold the start point at rest before this time
  double ramp_s = 3.0;              // angular and climb rates ramp up smoothly over this time
  YawMode yaw_mode = YawMode::kConstant;
  double yaw_rad = 0.0;  // kConstant heading; kTangent adds it as an offset

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = HelixParams;
    v.vec3("centre_m", &P::centre_W_m, "m", Range::open(-1e6, 1e6),
           "helix axis point at the start altitude (NED)");
    v.number("radius_m", &P::radius_m, "m", Range::closed_open(0, 1e5), "helix radius");
    v.number("angular_rate_radps", &P::angular_rate_radps, "rad/s", Range::open(-100, 100),
             "angular rate about +z (down): positive is clockwise seen from above");
    v.number("climb_rate_mps", &P::climb_rate_mps, "m/s", Range::open(-100, 100),
             "climb rate, positive up");
    v.number("start_angle_rad", &P::start_angle_rad, "rad", Range::open(-1e3, 1e3),
             "angle of the start point on the circle");
    v.number("t_start_s", &P::t_start_s, "s", Range::closed(0, 1e6),
             "hold the start point at rest until this time");
    v.number("ramp_s", &P::ramp_s, "s", Range::closed_open(0, 1e4),
             "smooth ramp-up of the rates (quintic)");
    v.enumeration("yaw_mode", &P::yaw_mode,
                  {{"constant", YawMode::kConstant}, {"tangent", YawMode::kTangent}},
                  "heading reference");
    v.number("yaw_rad", &P::yaw_rad, "rad", Range::open(-1e3, 1e3),
             "constant heading (tangent: offset)");
  }
  /// Throws std::invalid_argument "key = value: expected ...".
  void validate() const { param::check_fields(*this); }
};

/// Helix with a smooth start: the angular and climb rates follow the quintic smoothstep
/// s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 from 0 to their cruise values over ramp_s, so the
/// reference starts at rest at the start point and its acceleration and jerk are continuous.
class HelixTrajectory final : public Trajectory {
 public:
  explicit HelixTrajectory(const HelixParams& params);
  TrajectoryPoint evaluate(double t_s) const override;
  const HelixParams& params() const { return params_; }
  /// Start point (where the reference rests before t_start_s).
  Vec3 start_point_W_m() const;

 private:
  HelixParams params_;
  double yaw_wrapped_rad_ = 0.0;
};

struct HoverParams {
  Vec3 p_W_m{0.0, 0.0, -2.0};
  double yaw_rad = 0.0;

  template <class V>
  static void fields(V& v) {
    v.vec3("position_m", &HoverParams::p_W_m, "m", param::Range::open(-1e6, 1e6),
           "hover point (NED)");
    v.number("yaw_rad", &HoverParams::yaw_rad, "rad", param::Range::open(-1e3, 1e3),
             "hover heading");
  }
  void validate() const { param::check_fields(*this); }
};

class HoverTrajectory final : public Trajectory {
 public:
  explicit HoverTrajectory(const HoverParams& params);
  TrajectoryPoint evaluate(double t_s) const override;

 private:
  TrajectoryPoint point_;
};

struct Waypoint {
  Vec3 p_W_m = Vec3::Zero();
  double yaw_rad = 0.0;

  template <class V>
  static void fields(V& v) {
    v.vec3("position_m", &Waypoint::p_W_m, "m", param::Range::open(-1e6, 1e6),
           "waypoint position (NED)");
    v.number("yaw_rad", &Waypoint::yaw_rad, "rad", param::Range::open(-1e3, 1e3),
             "heading at the waypoint");
  }
};

struct WaypointParams {
  std::vector<Waypoint> waypoints;  // at least one; the first is held until t_start_s
  double cruise_speed_mps = 1.0;    // peak speed of each rest-to-rest segment
  double yaw_rate_max_radps = 0.5;  // peak yaw rate of each segment
  double min_segment_s = 0.5;       // shortest segment duration
  double t_start_s = 0.0;

  static constexpr std::size_t kMaxWaypoints = 64;
  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = WaypointParams;
    v.number("cruise_speed_mps", &P::cruise_speed_mps, "m/s", Range::open(0, 100),
             "peak speed of each segment");
    v.number("yaw_rate_max_radps", &P::yaw_rate_max_radps, "rad/s", Range::open(0, 100),
             "peak yaw rate of each segment");
    v.number("min_segment_s", &P::min_segment_s, "s", Range::open(0, 1e4),
             "shortest segment duration");
    v.number("t_start_s", &P::t_start_s, "s", Range::closed(0, 1e6),
             "hold the first waypoint until this time");
    v.list("points", &P::waypoints, kMaxWaypoints, "m",
           "waypoints; each item takes the points[] keys");
  }
  /// Field ranges plus at least one waypoint.
  void validate() const;
};

/// Rest-to-rest minimum-jerk segments between consecutive waypoints: p = p0 + (p1 - p0) s(tau),
/// s the quintic smoothstep, duration T = max(1.875 d / v_cruise, 1.875 |dpsi| / r_max, T_min)
/// (1.875 = peak of s'), yaw interpolated along the shorter way round.
class WaypointTrajectory final : public Trajectory {
 public:
  explicit WaypointTrajectory(const WaypointParams& params);
  TrajectoryPoint evaluate(double t_s) const override;
  /// Time at which the last waypoint is reached.
  double end_time_s() const { return segment_end_s_.empty() ? t_start_s_ : segment_end_s_.back(); }

 private:
  std::vector<Waypoint> waypoints_;
  std::vector<double> segment_end_s_;  // end time of segment i (from waypoint i to i + 1)
  std::vector<double> yaw_delta_rad_;  // wrapped yaw change of segment i
  double t_start_s_ = 0.0;
};

}  // namespace rotorftc::control
