#pragma once
// Wind at the vehicle: a constant mean wind plus Dryden turbulence (MIL-F-8785C, with the
// conventions and defaults of Simulink's Dryden block; docs/environment.md).
#include <cstdint>

#include "rotorftc/math/random.hpp"
#include "rotorftc/math/types.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::environment {

struct DrydenParams {
  bool enabled = false;
  double w20_mps = 15.0;               // wind speed at 20 ft (6.1 m): low-altitude intensity
  double prob_exceedance = 1e-2;       // row of the high-altitude intensity table
  double scale_length_high_m = 533.4;  // L above 2000 ft (1750 ft)
  double min_airspeed_mps = 1.0;       // floor on V in the shaping filters (V -> 0)
  double sample_rate_hz = 100.0;       // turbulence update rate (held between updates)
  double ground_altitude_m = 0.0;      // height of the NED origin above ground (m)

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = DrydenParams;
    v.boolean("enabled", &P::enabled, "Dryden turbulence on");
    v.number("w20_mps", &P::w20_mps, "m/s", Range::closed(0, 100),
             "wind speed at 20 ft (low-altitude intensity, sigma_w = 0.1 W20)");
    v.number("prob_exceedance", &P::prob_exceedance, "", Range::open(0, 1),
             "high-altitude intensity table row: one of 2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6");
    v.number("scale_length_high_m", &P::scale_length_high_m, "m", Range::open(0, 1e5),
             "scale length above 2000 ft");
    v.number("min_airspeed_mps", &P::min_airspeed_mps, "m/s", Range::open_closed(0, 100),
             "floor on the airspeed V in the shaping filters");
    v.number("sample_rate_hz", &P::sample_rate_hz, "Hz", Range::open_closed(0, 1e6),
             "turbulence update rate (held in between)");
    v.number("ground_altitude_m", &P::ground_altitude_m, "m", Range::closed(-1e4, 1e5),
             "height of the NED origin above ground");
  }
  /// Field ranges plus a prob_exceedance that is a row of the table.
  void validate() const;
};

/// How the mean wind is given: as a constant vector (wind.mean_mps), or by the logarithmic
/// profile of MIL-F-8785C / MIL-HDBK-1797 from the Dryden block's W20 (docs/environment.md).
enum class MeanWindProfile { kConstant, kLog };

/// The logarithmic profile: a horizontal mean wind of W20 ln(h / z0) / ln(20 ft / z0) at height h
/// above ground, blowing towards `direction_rad`.
struct LogProfileParams {
  double direction_rad = 0.0;                // heading the air moves towards (0: north)
  double roughness_length_m = 0.04572;  // z0 = 0.15 ft: MIL-F-8785C, Category C phases

  template <class V>
  static void fields(V& v) {
    using param::Range;
    v.number("direction_rad", &LogProfileParams::direction_rad, "rad",
             Range::closed(-10, 10),
             "heading the mean wind blows towards (0: north, pi/2: east)");
    v.number("roughness_length_m", &LogProfileParams::roughness_length_m, "m",
             Range::open(0, 6.096),
             "surface roughness length z0; 0.0457 m (0.15 ft) for terminal flight phases "
             "(MIL-F-8785C Category C), 0.61 m (2 ft) otherwise");
  }
};

/// Mean-wind speed of the logarithmic profile at height_m above ground (m/s): 0 at and below
/// z0, W20 at 20 ft, held above 1000 ft (the low-altitude region the profile belongs to).
double log_profile_speed(double w20_mps, double height_m, double roughness_length_m);

struct WindParams {
  Vec3 mean_W_mps = Vec3::Zero();  // constant mean wind, NED (m/s): the air's velocity
  MeanWindProfile profile = MeanWindProfile::kConstant;
  LogProfileParams log_profile;
  DrydenParams dryden;

  template <class V>
  static void fields(V& v) {
    v.vec3("mean_mps", &WindParams::mean_W_mps, "m/s", param::Range::closed(-100, 100),
           "constant mean wind, NED (the air's velocity); |mean| <= 100 m/s; "
           "[0, 0, 0] with profile log");
    v.enumeration("profile", &WindParams::profile,
                  {{"constant", MeanWindProfile::kConstant}, {"log", MeanWindProfile::kLog}},
                  "mean wind: constant (mean_mps), or log, the MIL-F-8785C logarithmic profile "
                  "of dryden.w20_mps at the vehicle's height");
    v.section("log_profile", &WindParams::log_profile);
    v.section("dryden", &WindParams::dryden);
  }
  void validate() const;
};

/// Intensities and scale lengths at a height above ground (docs/environment.md).
struct DrydenScales {
  double sigma_u_mps, sigma_v_mps, sigma_w_mps;
  double L_u_m, L_v_m, L_w_m;
};
/// Clamps the height at 10 ft; blends linearly between 1000 ft and 2000 ft. height_m above
/// ground (m); SI out. Never throws (an unsupported prob_exceedance falls back to the 1e-2 row;
/// validate() rejects it).
DrydenScales dryden_scales(const DrydenParams& p, double height_m);

/// Exact one-step transition of the normalised second-order Dryden filter (v and w) over
/// h = dt V / L: z+ = Phi z + w, w ~ N(0, Q), z = (z1, z2) with unit stationary variances and
/// correlation 1/sqrt(2) (docs/environment.md). Phi = [[decay, 0], [coupling, decay]].
struct DrydenPairStep {
  double decay;     // e^-h
  double coupling;  // sqrt(2) h e^-h
  double q11, q12, q22;
};
DrydenPairStep dryden_pair_step(double h);

class WindModel {
 public:
  /// seed seeds the turbulence's own Rng as given: callers derive it, e.g.
  /// derive_seed(master, Stream::kTurbulence). Five normal() per update (docs/environment.md).
  /// Throws std::invalid_argument if params.validate() does.
  WindModel(const WindParams& params, std::uint64_t seed);

  /// Restart the turbulence from its initial state with a new seed.
  void reset(std::uint64_t seed);

  /// Advance by dt_s with the vehicle at p_W_m moving at v_W_mps; returns the air velocity at
  /// the vehicle in NED (mean wind + turbulence). Allocates nothing, never throws.
  Vec3 step(double dt_s, const Vec3& p_W_m, const Vec3& v_W_mps);

  /// Turbulence part of the last step's wind, NED (m/s).
  const Vec3& turbulence_W_mps() const { return turbulence_W_; }
  /// Mean part of the last step's wind, NED (m/s).
  const Vec3& mean_W_mps() const { return mean_W_; }
  const WindParams& params() const { return params_; }

 private:
  void initialise(const Vec3& p_W_m);
  void update(double step_s, const Vec3& p_W_m, const Vec3& v_W_mps);
  void refresh_scales(double height_m);
  void advance_pair(double* z, double h);
  void compose_output();
  void refresh_mean(const Vec3& p_W_m);

  WindParams params_;
  Vec3 mean_W_ = Vec3::Zero();         // mean wind at the vehicle (NED, m/s)
  double mean_height_m_ = 0.0;         // height the log profile's mean was computed at
  bool mean_valid_ = false;
  math::Rng rng_;
  Vec3 turbulence_W_ = Vec3::Zero();
  Vec3 e_u_W_ = Vec3::UnitX();  // turbulence axes in NED: u along the mean wind, horizontal
  Vec3 e_v_W_ = Vec3::UnitY();  // v = e_w x e_u (east of u), w down
  DrydenScales scales_{};
  double scales_height_m_ = 0.0;  // height the cached scales belong to
  bool scales_valid_ = false;
  double inv_L_u_ = 0.0, inv_L_v_ = 0.0, inv_L_w_ = 0.0;  // 1/m
  double update_threshold_s_ = 0.0;
  double state_u_ = 0.0;  // normalised filter states (unit stationary variance)
  double state_v_[2] = {0.0, 0.0};
  double state_w_[2] = {0.0, 0.0};
  double time_since_update_s_ = 0.0;
  bool initialised_ = false;
};

}  // namespace rotorftc::environment
