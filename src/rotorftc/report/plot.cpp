#include "rotorftc/report/plot.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <system_error>

#include "rotorftc/text/format.hpp"
#include "rotorftc/report/figure_script.hpp"
#include "rotorftc/report/gnuplot.hpp"
#include "rotorftc/report/log_table.hpp"
#include "rotorftc/report/run_info.hpp"
#include "rotorftc/report/run_labels.hpp"
#include "rotorftc/text/atomic_file.hpp"

namespace rotorftc::report {
namespace {

using detail::Curve;
using detail::DataTable;
using detail::HLine;
using detail::Panel;
using detail::PathFigure;
using detail::TimeFigure;
using detail::VLine;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr const char* kTime = "t_s";
constexpr const char* kFaultColor = "#555555";
constexpr const char* kStatusColor = "#A2142F";

bool any_finite(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// Finite min and max of a column (NaN when it has none).
std::pair<double, double> finite_range(const std::vector<double>& v) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const double x : v) {
    if (std::isfinite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  if (lo > hi) return {std::nan(""), std::nan("")};
  return {lo, hi};
}

std::string fmt_limit(double v) { return text::general_text(v, 4); }

// One figure's data table, filled from log columns by name.
class FigureData {
 public:
  FigureData(const LogTable& log, std::string figure, std::vector<std::string>* warnings)
      : log_(log), figure_(std::move(figure)), warnings_(warnings) {
    table.add(kTime, log.require(kTime));
  }
  std::string file() const { return figure_ + ".csv"; }

  /// Adds log column `log_name` times `scale` as `out_name`; false when absent or never finite.
  bool add(std::string_view log_name, const std::string& out_name, double scale = 1.0) {
    const auto* col = log_.column(log_name);
    if (col == nullptr) return false;
    std::vector<double> v(*col);
    if (scale != 1.0) {
      for (auto& x : v) x *= scale;
    }
    return add_values(out_name, std::move(v), log_name);
  }
  bool add_values(const std::string& out_name, std::vector<double> v, std::string_view source) {
    if (table.has(out_name)) return true;
    if (!any_finite(v)) {
      warnings_->push_back(figure_ + ": " + std::string(source) + " has no finite value in " +
                           log_.file().string() + ", not plotted");
      return false;
    }
    table.add(out_name, std::move(v));
    return true;
  }
  Curve curve(const std::string& column, const std::string& title, int style) const {
    return Curve{file(), kTime, column, title, style};
  }
  const std::vector<double>& values(const std::string& column) const {
    for (std::size_t c = 0; c < table.names.size(); ++c) {
      if (table.names[c] == column) return table.columns[c];
    }
    throw std::logic_error("no column " + column);
  }

  DataTable table;

 private:
  const LogTable& log_;
  std::string figure_;
  std::vector<std::string>* warnings_;
};

// A log column to plot: name in the log, name in the figure data, key title, scale, style.
struct Item {
  std::string log_name;
  std::string out_name;
  std::string title;
  double scale = 1.0;
  int style = detail::kMeasured;
};

Panel make_panel(FigureData& d, const std::string& ylabel, const std::vector<Item>& items) {
  Panel p;
  p.ylabel = ylabel;
  for (const auto& it : items) {
    if (d.add(it.log_name, it.out_name, it.scale))
      p.curves.push_back(d.curve(it.out_name, it.title, it.style));
  }
  return p;
}

// A figure ready to be written: script text plus the data files it reads.
struct Pending {
  std::string name;
  std::string script;
  std::vector<std::pair<std::string, DataTable>> data;  // file name (beside the script), table
};

struct RunContext {
  const LogTable& log;
  const RunInfo& info;
  detail::ScriptSettings settings;
  std::vector<VLine> events;
  double t0 = 0.0, t1 = 0.0;
  std::vector<std::string>* warnings;
  RunLabels labels;  // the run in words, from its scenario.yaml (so --set shows)

  bool paper() const { return settings.paper; }
  /// The default style's name of the run: the scenario name and its fault as flown (a run of
  /// fault40.yaml with --set faults.0.loss=0.45 is "fault40 (45% loss)").
  std::string screen_name() const {
    return labels.fault_short.empty() ? info.scenario
                                      : info.scenario + " (" + labels.fault_short + ")";
  }
  /// The default style's text, or the paper style's.
  std::string pick(const std::string& screen, const std::string& paper_text) const {
    return paper() ? paper_text : screen;
  }
};

std::string capitalized(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}

std::vector<VLine> events_in_span(const RunInfo& info, double t0, double t1,
                                  std::vector<std::string>* warnings) {
  std::vector<VLine> events;
  auto add = [&](double t, const std::string& label, const char* color) {
    if (t < t0 || t > t1) {
      warnings->push_back(label + " at t = " + fmt_limit(t) +
                          " s lies outside the log's time span [" + fmt_limit(t0) + ", " +
                          fmt_limit(t1) + "] s, not marked");
      return;
    }
    events.push_back(VLine{t, label, color});
  };
  if (info.fault_onset_s) add(*info.fault_onset_s, "fault", kFaultColor);
  if (info.status_time_s && !info.status.empty() && info.status != "completed") {
    add(*info.status_time_s, info.status, kStatusColor);
  }
  return events;
}

// A y range for a panel whose curves and lines are all one constant (gnuplot would warn about an
// empty range); empty otherwise, to let gnuplot autoscale.
// Finite min and max over a panel's curves and lines (lo > hi when there is nothing finite).
std::pair<double, double> panel_span(const FigureData& d, const Panel& p) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& c : p.curves) {
    const auto [a, b] = finite_range(d.values(c.y_column));
    lo = std::min(lo, a);
    hi = std::max(hi, b);
  }
  for (const auto& l : p.hlines) {
    lo = std::min(lo, l.value);
    hi = std::max(hi, l.value);
  }
  return {lo, hi};
}

// A round tic step (1, 2 or 5 times a power of ten) for about four intervals over [lo, hi]: the
// small panels of paper figures fit four or five 8 pt tic labels; 0 for an empty span.
double paper_tic_step(double lo, double hi) {
  if (!(hi > lo) || !std::isfinite(hi - lo)) return 0.0;
  const double raw = (hi - lo) / 4.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  return (norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0) * mag;
}

std::optional<std::pair<double, double>> flat_panel_range(const FigureData& d, const Panel& p) {
  const auto [lo, hi] = panel_span(d, p);
  if (!(lo <= hi) || hi - lo > 1e-12 * std::max(1.0, std::abs(hi))) return std::nullopt;
  const double half = lo != 0.0 ? 0.1 * std::abs(lo) : 1.0;
  return std::make_pair(lo - half, hi + half);
}

std::optional<Pending> finish_time_figure(const RunContext& ctx, FigureData& d,
                                          const std::string& name, const std::string& subject,
                                          std::vector<Panel> panels, const std::string& needs) {
  std::erase_if(panels, [](const Panel& p) { return p.curves.empty(); });
  if (panels.empty()) {
    ctx.warnings->push_back(name + ": skipped, " + ctx.log.file().string() + " has none of " +
                            needs);
    return std::nullopt;
  }
  for (auto& p : panels) {
    if (!p.yrange) p.yrange = flat_panel_range(d, p);
    if (ctx.paper()) {
      const auto [lo, hi] = p.yrange ? *p.yrange : panel_span(d, p);
      p.paper_ytic = paper_tic_step(lo, hi);
    }
  }
  TimeFigure fig;
  fig.name = name;
  if (ctx.paper()) {
    fig.title = capitalized(subject);
    fig.subtitle = ctx.labels.summary().empty() ? ctx.info.scenario : ctx.labels.summary();
  } else {
    fig.title = ctx.screen_name() + ": " + subject;
  }
  fig.panels = std::move(panels);
  fig.events = ctx.events;
  fig.t0_s = ctx.t0;
  fig.t1_s = ctx.t1;
  Pending p{name, detail::time_figure_script(fig, ctx.settings), {}};
  p.data.emplace_back(d.file(), std::move(d.table));
  return p;
}

std::string axis_cols(const char* a, const char* b, const char* c, const char* unit) {
  return std::string(a) + unit + ", " + b + unit + ", " + c + unit;
}

// ---- per-run figures ----------------------------------------------------------------------------

std::optional<Pending> rates_figure(const RunContext& ctx) {
  FigureData d(ctx.log, "rates", ctx.warnings);
  std::vector<Panel> panels;
  const char* axes[3] = {"p", "q", "r"};
  const char* names[3] = {"roll rate p", "pitch rate q", "yaw rate r"};
  for (int i = 0; i < 3; ++i) {
    const std::string a = axes[i];
    auto p = make_panel(
        d, std::string(names[i]) + " (deg/s)",
        {{a + "_radps", a + "_degps", ctx.pick(a, "measured"), kRadToDeg, detail::kMeasured},
         {a + "_cmd_radps", a + "_cmd_degps", ctx.pick(a + " command", "command"), kRadToDeg,
          detail::kCommand}});
    p.paper_ylabel = a + " (deg/s)";
    panels.push_back(std::move(p));
  }
  return finish_time_figure(ctx, d, "rates", "body rates", std::move(panels),
                            "p/q/r_radps, p/q/r_cmd_radps");
}

std::optional<Pending> euler_figure(const RunContext& ctx) {
  FigureData d(ctx.log, "euler", ctx.warnings);
  std::vector<Panel> panels;
  const char* axes[3] = {"phi", "theta", "psi"};
  const char* names[3] = {"roll phi", "pitch theta", "yaw psi"};
  const char* paper_names[3] = {"roll", "pitch", "yaw"};
  for (int i = 0; i < 3; ++i) {
    const std::string a = axes[i];
    auto p =
        make_panel(d, std::string(names[i]) + " (deg)",
                   {{a + "_rad", a + "_deg", ctx.pick(a, "measured"), kRadToDeg, detail::kMeasured},
                    {a + "_cmd_rad", a + "_cmd_deg", ctx.pick(a + " command", "command"), kRadToDeg,
                     detail::kCommand}});
    p.paper_ylabel = std::string(paper_names[i]) + " (deg)";
    panels.push_back(std::move(p));
  }
  return finish_time_figure(ctx, d, "euler", "Euler angles", std::move(panels),
                            "phi/theta/psi_rad, phi/theta/psi_cmd_rad");
}

std::optional<Pending> rotors_figure(const RunContext& ctx) {
  FigureData d(ctx.log, "rotors", ctx.warnings);
  std::vector<Panel> panels;
  const auto limit = ctx.info.limits.rotor_speed_max_rpm;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  // One panel per rotor of the log (omega1_rpm, omega2_rpm, ...); a log without any gets the
  // quadrotor's four, whose missing columns are reported.
  int n_rotors = 0;
  constexpr int kMaxLogRotors = 8;  // rotorftc logs at most kMaxRotors rotors
  while (n_rotors < kMaxLogRotors && ctx.log.has("omega" + std::to_string(n_rotors + 1) + "_rpm"))
    ++n_rotors;
  if (n_rotors == 0) n_rotors = 4;
  for (int i = 1; i <= n_rotors; ++i) {
    const std::string w = "omega" + std::to_string(i);
    auto p = make_panel(d, "rotor " + std::to_string(i) + " (rpm)",
                        {{w + "_rpm", w + "_rpm", "speed", 1.0, detail::kMeasured},
                         {w + "_cmd_rpm", w + "_cmd_rpm", "command", 1.0, detail::kCommand}});
    for (const auto& c : p.curves) {
      const auto [a, b] = finite_range(d.values(c.y_column));
      lo = std::min(lo, a);
      hi = std::max(hi, b);
    }
    if (limit && !p.curves.empty())
      p.hlines.push_back(HLine{*limit, "limit " + fmt_limit(*limit) + " rpm"});
    p.paper_ylabel = "rotor " + std::to_string(i) + " (rpm)";
    panels.push_back(std::move(p));
  }
  // One y range for all rotors, so the faulty rotor compares at a glance with the others.
  if (limit) {
    lo = std::min(lo, *limit);
    hi = std::max(hi, *limit);
  }
  if (lo < hi) {
    const double pad = 0.05 * (hi - lo);
    for (auto& p : panels) p.yrange = std::make_pair(lo - pad, hi + pad);
  }
  const std::string n = std::to_string(n_rotors);
  return finish_time_figure(ctx, d, "rotors", "rotor speeds", std::move(panels),
                            "omega1.." + n + "_rpm, omega1.." + n + "_cmd_rpm");
}

std::optional<Pending> moments_figure(const RunContext& ctx) {
  FigureData d(ctx.log, "moments", ctx.warnings);
  const auto& lim = ctx.info.limits;
  std::vector<Panel> panels;
  auto panel = [&](const std::string& base, const std::string& unit, const std::string& label,
                   const std::string& paper_label, std::optional<double> limit, bool symmetric) {
    auto p = make_panel(
        d, label,
        {{base + "_" + unit, base + "_" + unit, "produced", 1.0, detail::kMeasured},
         {base + "_cmd_" + unit, base + "_cmd_" + unit, "command", 1.0, detail::kCommand}});
    if (limit && !p.curves.empty()) {
      // Eq. 10: |m_xy| <= moment_xy_max, |m_z| <= moment_z_max, 0 <= T <= thrust_max.
      p.hlines.push_back(HLine{
          *limit,
          ctx.pick((symmetric ? "limit ±" : "limit ") + fmt_limit(*limit), "limit (Eq. 10)")});
      if (symmetric) p.hlines.push_back(HLine{-*limit, ""});
    }
    p.paper_ylabel = paper_label;
    panels.push_back(std::move(p));
  };
  panel("thrust", "N", "thrust (N)", "thrust (N)", lim.thrust_max_N, false);
  panel("mx", "Nm", "roll mx (N m)", "mx (N m)", lim.moment_xy_max_Nm, true);
  panel("my", "Nm", "pitch my (N m)", "my (N m)", lim.moment_xy_max_Nm, true);
  panel("mz", "Nm", "yaw mz (N m)", "mz (N m)", lim.moment_z_max_Nm, true);
  return finish_time_figure(ctx, d, "moments", "thrust and moments", std::move(panels),
                            "thrust_N, mx/my/mz_Nm and their _cmd columns");
}

std::optional<Pending> position_figure(const RunContext& ctx) {
  FigureData d(ctx.log, "position", ctx.warnings);
  std::vector<Panel> panels;
  const std::string flown = "flown";
  panels.push_back(make_panel(d, "north x (m)",
                              {{"x_m", "north_m", ctx.pick("north", flown), 1.0, detail::kMeasured},
                               {"x_ref_m", "north_ref_m", "reference", 1.0, detail::kCommand}}));
  panels.push_back(make_panel(d, "east y (m)",
                              {{"y_m", "east_m", ctx.pick("east", flown), 1.0, detail::kMeasured},
                               {"y_ref_m", "east_ref_m", "reference", 1.0, detail::kCommand}}));
  panels.push_back(
      make_panel(d, "altitude -z (m)",
                 {{"z_m", "altitude_m", ctx.pick("altitude", flown), -1.0, detail::kMeasured},
                  {"z_ref_m", "altitude_ref_m", "reference", -1.0, detail::kCommand}}));
  const char* paper_labels[3] = {"north (m)", "east (m)", "altitude (m)"};
  for (int i = 0; i < 3; ++i) panels[static_cast<std::size_t>(i)].paper_ylabel = paper_labels[i];
  return finish_time_figure(ctx, d, "position", "position", std::move(panels),
                            "x/y/z_m, x/y/z_ref_m");
}

std::optional<Pending> position_error_figure(const RunContext& ctx) {
  FigureData d(ctx.log, "position_error", ctx.warnings);
  struct Axis {
    const char* pos;
    const char* ref;
    const char* out;
    const char* title;
    double sign;  // altitude error = -(z - z_ref)
    int style;
  };
  const Axis axes[3] = {{"x_m", "x_ref_m", "e_north_m", "north", 1.0, detail::kComponent1},
                        {"y_m", "y_ref_m", "e_east_m", "east", 1.0, detail::kComponent2},
                        {"z_m", "z_ref_m", "e_altitude_m", "altitude", -1.0, detail::kComponent3}};
  Panel components;
  components.ylabel = "error p - p_ref (m)";
  components.paper_ylabel = "error (m)";
  std::vector<double> sq(ctx.log.rows(), 0.0);
  int n_axes = 0;
  for (const auto& a : axes) {
    const auto* p = ctx.log.column(a.pos);
    const auto* r = ctx.log.column(a.ref);
    if (p == nullptr || r == nullptr) continue;
    std::vector<double> e(p->size());
    for (std::size_t k = 0; k < e.size(); ++k) {
      e[k] = a.sign * ((*p)[k] - (*r)[k]);
      sq[k] += e[k] * e[k];
    }
    ++n_axes;
    if (d.add_values(a.out, std::move(e), std::string(a.pos) + " - " + a.ref)) {
      components.curves.push_back(d.curve(a.out, a.title, a.style));
    }
  }
  std::vector<Panel> panels;
  if (n_axes == 3) {
    for (auto& x : sq) x = std::sqrt(x);
    Panel norm;
    norm.ylabel = "|p - p_ref| (m)";
    norm.paper_ylabel = "|error| (m)";
    if (d.add_values("e_norm_m", std::move(sq), "|p - p_ref|")) {
      norm.curves.push_back(d.curve("e_norm_m", "|p - p_ref|", detail::kMeasured));
    }
    panels.push_back(std::move(norm));
  }
  panels.push_back(std::move(components));
  return finish_time_figure(ctx, d, "position_error", "position error", std::move(panels),
                            "the pairs x_m/x_ref_m, y_m/y_ref_m, z_m/z_ref_m");
}

// Units (docs/controller.md, Eq. 22-25): the predictor is xhat' = A_m xhat + omega_hat u_ad +
// theta_hat |x|_inf + sigma_hat in rad/s^2 with |x|_inf a rate (rad/s), so theta_hat is in
// (rad/s^2)/(rad/s) = 1/s, sigma_hat in rad/s^2, and omega_hat, the control effectiveness, is a
// pure number (1 = nominal).
std::optional<Pending> adaptive_figure(const RunContext& ctx) {
  FigureData d(ctx.log, "adaptive", ctx.warnings);
  // The log names carry the unit (theta_hat_p_1ps); logs without it are read too.
  auto three = [&](const std::string& base, const std::string& unit) {
    const char* axes[3] = {"p", "q", "r"};
    const int styles[3] = {detail::kComponent1, detail::kComponent2, detail::kComponent3};
    std::vector<Item> items;
    for (int i = 0; i < 3; ++i) {
      const std::string bare = base + "_" + axes[i];
      const std::string logged = ctx.log.has(bare + unit) ? bare + unit : bare;
      items.push_back({logged, bare, std::string(axes[i]) + " axis", 1.0, styles[i]});
    }
    return items;
  };
  std::vector<Panel> panels;
  panels.push_back(make_panel(d, "adaptive gain theta_hat (1/s)", three("theta_hat", "_1ps")));
  panels.back().paper_ylabel = "theta_hat (1/s)";
  panels.push_back(make_panel(d, "disturbance sigma_hat (rad/s^2)", three("sigma_hat", "_radps2")));
  panels.back().paper_ylabel = "sigma_hat (rad/s²)";
  panels.push_back(make_panel(d, "effectiveness estimate omega_hat (1)", three("omega_hat", "")));
  panels.back().paper_ylabel = "omega_hat (1)";
  return finish_time_figure(ctx, d, "adaptive", "adaptive estimates", std::move(panels),
                            axis_cols("theta_hat_", "sigma_hat_", "omega_hat_", "p/q/r"));
}

// Each rotor's effectiveness 1 - f_i over time (log columns fault1..faultN hold the loss f_i),
// with the controller's estimate eff_hat<i> dashed when it logs one: the one figure where ramp
// and intermittent faults show.
std::optional<Pending> effectiveness_figure(const RunContext& ctx) {
  FigureData d(ctx.log, "effectiveness", ctx.warnings);
  Panel p;
  p.ylabel = "rotor effectiveness 1 - f (1)";
  p.paper_ylabel = "effectiveness (1)";
  for (int i = 1; ctx.log.has("fault" + std::to_string(i)); ++i) {
    const std::string k = std::to_string(i);
    const int style = detail::kRun1 + (i - 1) % detail::kRunStyles;
    const auto* loss = ctx.log.column("fault" + k);
    std::vector<double> eff(loss->size());
    for (std::size_t r = 0; r < eff.size(); ++r) eff[r] = 1.0 - (*loss)[r];
    if (d.add_values("effectiveness" + k, std::move(eff), "fault" + k))
      p.curves.push_back(d.curve("effectiveness" + k, "rotor " + k, style));
  }
  const std::size_t rotors = p.curves.size();
  for (std::size_t i = 1; i <= rotors; ++i) {
    const std::string k = std::to_string(i);
    if (d.add("eff_hat" + k, "estimate" + k)) {
      p.curves.push_back(d.curve("estimate" + k,
                                 ctx.pick("rotor " + k + " estimate", "estimate " + k),
                                 p.curves[i - 1].style));
      p.curves.back().dashed = true;
    }
  }
  p.yrange = std::make_pair(-0.05, 1.05);
  std::vector<Panel> panels;
  panels.push_back(std::move(p));
  return finish_time_figure(ctx, d, "effectiveness", "rotor effectiveness", std::move(panels),
                            "fault1..N");
}

std::optional<Pending> wind_figure(const RunContext& ctx) {
  const char* cols[3] = {"wind_n_mps", "wind_e_mps", "wind_d_mps"};
  bool nonzero = false;
  for (const auto* c : cols) {
    if (const auto* v = ctx.log.column(c)) {
      nonzero = nonzero || std::any_of(v->begin(), v->end(),
                                       [](double x) { return std::isfinite(x) && x != 0.0; });
    }
  }
  if (!nonzero) return std::nullopt;  // calm air or no wind columns: nothing to show
  FigureData d(ctx.log, "wind", ctx.warnings);
  std::vector<Panel> panels;
  panels.push_back(make_panel(d, "wind velocity (m/s)",
                              {{"wind_n_mps", "wind_n_mps", "north", 1.0, detail::kComponent1},
                               {"wind_e_mps", "wind_e_mps", "east", 1.0, detail::kComponent2},
                               {"wind_d_mps", "wind_d_mps", "down", 1.0, detail::kComponent3}}));
  return finish_time_figure(ctx, d, "wind", "wind (NED)", std::move(panels), "wind_n/e/d_mps");
}

std::optional<Pending> path3d_figure(const RunContext& ctx) {
  const auto* x = ctx.log.column("x_m");
  const auto* y = ctx.log.column("y_m");
  const auto* z = ctx.log.column("z_m");
  if (x == nullptr || y == nullptr || z == nullptr) {
    ctx.warnings->push_back("path3d: skipped, " + ctx.log.file().string() +
                            " lacks one of x_m, y_m, z_m");
    return std::nullopt;
  }
  FigureData d(ctx.log, "path3d", ctx.warnings);
  PathFigure fig;
  fig.name = "path3d";
  fig.title = ctx.pick(ctx.screen_name() + ": 3D path", "3D path");
  if (ctx.paper())
    fig.subtitle = ctx.labels.summary().empty() ? ctx.info.scenario : ctx.labels.summary();
  // East on x, north on y, altitude up: a right-handed (ENU) frame, so the view from above is a
  // map (north up, east right) and turns are not mirrored.
  fig.xlabel = "east y (m)";
  fig.ylabel = "north x (m)";
  fig.zlabel = "altitude -z (m)";
  if (d.add("y_m", "east_m") && d.add("x_m", "north_m") && d.add("z_m", "altitude_m", -1.0)) {
    fig.curves.push_back(Curve{d.file(), "east_m", "north_m", "flown", detail::kMeasured});
    fig.z_columns.push_back("altitude_m");
  }
  if (ctx.log.has("x_ref_m") && ctx.log.has("y_ref_m") && ctx.log.has("z_ref_m") &&
      d.add("y_ref_m", "east_ref_m") && d.add("x_ref_m", "north_ref_m") &&
      d.add("z_ref_m", "altitude_ref_m", -1.0)) {
    fig.curves.push_back(
        Curve{d.file(), "east_ref_m", "north_ref_m", "reference", detail::kCommand});
    fig.z_columns.push_back("altitude_ref_m");
  }
  if (fig.curves.empty()) return std::nullopt;
  if (ctx.paper()) {
    const auto [e0, e1] = finite_range(d.values("east_m"));
    const auto [n0, n1] = finite_range(d.values("north_m"));
    fig.paper_xtic = paper_tic_step(e0, e1);
    fig.paper_ytic = paper_tic_step(n0, n1);
  }
  // Markers at the first row, and at the rows nearest the fault onset and a divergence/crash.
  const auto& t = ctx.log.require(kTime);
  auto marker_at = [&](double t_s, const std::string& label) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < t.size(); ++k) {
      if (std::abs(t[k] - t_s) < std::abs(t[best] - t_s)) best = k;
    }
    if (std::isfinite((*x)[best]) && std::isfinite((*y)[best]) && std::isfinite((*z)[best])) {
      fig.markers.push_back(detail::Marker{(*y)[best], (*x)[best], -(*z)[best], label});
    }
  };
  marker_at(t.front(), "start");
  for (const auto& e : ctx.events) marker_at(e.t_s, e.label);
  Pending p{fig.name, detail::path_figure_script(fig, ctx.settings), {}};
  p.data.emplace_back(d.file(), std::move(d.table));
  return p;
}

// ---- writing and rendering
// ------------------------------------------------------------------------

detail::ScriptSettings settings_for(const PlotOptions& o, const std::filesystem::path& folder) {
  detail::ScriptSettings s;
  s.width_px = o.width_px;
  s.height_px = o.height_px;
  s.png = o.png;
  s.svg = o.svg;
  s.font = o.font;
  s.folder = folder;
  // Drawn inside a staging directory that is then renamed: the scripts name the final folder.
  if (!o.staging_dir.empty()) {
    const auto rel = folder.lexically_relative(o.staging_dir);
    if (!rel.empty() && *rel.begin() != "..") s.folder = (o.final_dir / rel).lexically_normal();
  }
  s.paper = o.style == FigureStyle::kPaper;
  s.paper_single = o.paper_width != PaperWidth::kDouble;
  s.paper_double = o.paper_width != PaperWidth::kSingle;
  s.paper_font_pt = o.paper_font_pt;
  return s;
}

// Where a style's figures go: the default style into `folder`, the paper style into folder/paper.
std::filesystem::path style_folder(const std::filesystem::path& folder, const PlotOptions& o) {
  return o.style == FigureStyle::kPaper ? folder / "paper" : folder;
}

std::string trim_text(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  return s;
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  text::write_text_file_atomic(file.string(), text);  // throws text::IoError
}

// Writes each figure's data and script into folder, then renders them with gnuplot if found.
void write_and_render(const std::vector<Pending>& figures, const std::filesystem::path& folder,
                      const PlotOptions& options, PlotResult* result) {
  for (const auto& f : figures) {
    for (const auto& [file, table] : f.data)
      detail::write_data_csv(folder / file, table, options.max_points);
    const auto script = folder / (f.name + ".gp");
    write_text(script, f.script);
    result->scripts.push_back(script);
  }
  const auto command = gnuplot_command(options.gnuplot);
  const auto exe = find_executable(command);
  result->gnuplot_found = exe.has_value();
  if (!exe) {
    result->errors.push_back(std::string(kGnuplotMissingHint) + " (looked for '" + command +
                             "'; set " + kGnuplotEnvVar + " to use another); scripts are in " +
                             folder.string());
    return;
  }
  for (const auto& f : figures) {
    const auto script = folder / (f.name + ".gp");
    std::vector<std::filesystem::path> outputs;
    if (options.style == FigureStyle::kPaper) {
      for (const auto& file : detail::paper_outputs(f.name, settings_for(options, folder)))
        outputs.push_back(folder / file);
    } else {
      if (options.png) outputs.push_back(folder / (f.name + ".png"));
      if (options.svg) outputs.push_back(folder / (f.name + ".svg"));
    }
    for (const auto& out : outputs) {
      std::error_code ec;
      std::filesystem::remove(out, ec);  // a stale image must not pass for a new one
    }
    const auto run = run_gnuplot(*exe, script);
    const auto err = trim_text(run.stderr_text);
    if (!run.ok()) {
      result->errors.push_back("gnuplot failed on " + script.string() + " (exit " +
                               std::to_string(run.exit_code) + ")" +
                               (err.empty() ? "" : ": " + err));
      continue;
    }
    if (!err.empty()) result->warnings.push_back(script.string() + ": gnuplot: " + err);
    for (const auto& out : outputs) {
      std::error_code ec;
      if (std::filesystem::file_size(out, ec) > 0 && !ec) {
        result->figures.push_back(out);
      } else {
        result->errors.push_back("gnuplot ran " + script.string() + " but wrote no " +
                                 out.string());
      }
    }
  }
}

std::pair<double, double> time_span(const LogTable& log) {
  const auto [t0, t1] = finite_range(log.require(kTime));
  if (!std::isfinite(t0)) {
    throw std::runtime_error(log.file().string() +
                             " line 2: column t_s has no finite value, expected times in s");
  }
  return {t0, t1};
}

}  // namespace

FigureStyle parse_figure_style(const std::string& text) {
  if (text == "default") return FigureStyle::kDefault;
  if (text == "paper") return FigureStyle::kPaper;
  throw std::invalid_argument("--style " + text + ": expected default or paper");
}

PaperWidth parse_paper_width(const std::string& text) {
  if (text == "single") return PaperWidth::kSingle;
  if (text == "double") return PaperWidth::kDouble;
  if (text == "both") return PaperWidth::kBoth;
  throw std::invalid_argument("--width " + text + ": expected single, double or both");
}

void PlotOptions::validate() const {
  if (width_px <= 0)
    throw std::invalid_argument("PlotOptions.width_px must be > 0, got " +
                                std::to_string(width_px));
  if (height_px <= 0)
    throw std::invalid_argument("PlotOptions.height_px must be > 0, got " +
                                std::to_string(height_px));
  if (!png && !svg && style == FigureStyle::kDefault)
    throw std::invalid_argument("PlotOptions: png and svg are both false, no format to write");
  if (paper_font_pt < 8 || paper_font_pt > 14)
    throw std::invalid_argument("PlotOptions.paper_font_pt must be in [8, 14] pt, got " +
                                std::to_string(paper_font_pt));
}

PlotResult plot_run(const std::filesystem::path& run_dir, const PlotOptions& options) {
  options.validate();
  const auto log = LogTable::read_csv(run_dir / "log.csv");
  log.require(kTime);
  const auto info = read_run_info(run_dir);
  const auto folder =
      !options.output_dir.empty()
          ? std::filesystem::absolute(options.output_dir).lexically_normal()
          : style_folder(std::filesystem::absolute(run_dir / "figures").lexically_normal(), options);
  text::create_output_folder(folder);

  PlotResult result;
  auto [t0, t1] = time_span(log);
  // A flight that stops early (crashed, diverged) stops between two log rows: its status time
  // can lie up to a row after the last one. The x range then runs to it, so that it is marked.
  const auto& t = log.require(kTime);
  const double row_s = t.size() > 1 ? (t1 - t0) / static_cast<double>(t.size() - 1) : 0.0;
  if (info.status_time_s && info.status != "completed" && *info.status_time_s > t1 &&
      *info.status_time_s <= t1 + 2.0 * row_s)
    t1 = *info.status_time_s;
  RunContext ctx{log, info, settings_for(options, folder), {}, t0, t1, &result.warnings, {}};
  ctx.labels = read_run_labels(run_dir);
  ctx.events = events_in_span(info, t0, t1, &result.warnings);

  std::vector<Pending> figures;
  for (auto make :
       {rates_figure, euler_figure, rotors_figure, moments_figure, position_figure, path3d_figure,
        position_error_figure, effectiveness_figure, adaptive_figure, wind_figure}) {
    if (auto f = make(ctx)) figures.push_back(std::move(*f));
  }
  write_and_render(figures, folder, options, &result);
  return result;
}

namespace {

// ---- comparison figures ----------------------------------------------------------------------

// One run of a comparison: its key title, data file and table, metrics.
struct ComparedRun {
  std::string label;
  std::string file;
  DataTable table;
  RunInfo info;
};

// The runs' comparison data (position error norm, rotor 1, roll, yaw); [t0, t1] spans them all.
std::vector<ComparedRun> load_compared_runs(const RunList& runs, bool paper, double* t0, double* t1,
                                            std::vector<std::string>* warnings) {
  std::vector<ComparedRun> loaded;
  *t0 = std::numeric_limits<double>::infinity();
  *t1 = -*t0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& [given_label, dir] = runs[k];
    std::string label = given_label;
    if (paper) {  // "20% loss" rather than the run's id
      const auto words = read_run_labels(dir).fault_short;
      if (!words.empty()) label = words;
    }
    const auto log = LogTable::read_csv(dir / "log.csv");
    const auto [a, b] = time_span(log);
    *t0 = std::min(*t0, a);
    *t1 = std::max(*t1, b);
    ComparedRun run{label, "compare_run" + std::to_string(k + 1) + ".csv", {}, read_run_info(dir)};
    FigureData d(log, "compare (" + label + ")", warnings);
    if (log.has("x_m") && log.has("y_m") && log.has("z_m") && log.has("x_ref_m") &&
        log.has("y_ref_m") && log.has("z_ref_m")) {
      std::vector<double> e(log.rows());
      const auto &x = *log.column("x_m"), &y = *log.column("y_m"), &z = *log.column("z_m");
      const auto &xr = *log.column("x_ref_m"), &yr = *log.column("y_ref_m"),
                 &zr = *log.column("z_ref_m");
      for (std::size_t i = 0; i < e.size(); ++i) {
        e[i] = std::sqrt((x[i] - xr[i]) * (x[i] - xr[i]) + (y[i] - yr[i]) * (y[i] - yr[i]) +
                         (z[i] - zr[i]) * (z[i] - zr[i]));
      }
      d.add_values("e_norm_m", std::move(e), "|p - p_ref|");
    }
    d.add("omega1_rpm", "omega1_rpm");
    d.add("phi_rad", "phi_deg", kRadToDeg);
    d.add("psi_rad", "psi_deg", kRadToDeg);
    run.table = std::move(d.table);
    loaded.push_back(std::move(run));
  }
  return loaded;
}

// Fault onsets: one mark per distinct time, named by run when the runs disagree.
std::vector<VLine> onset_events(const std::vector<ComparedRun>& loaded, double t0, double t1) {
  std::vector<VLine> events;
  std::vector<std::pair<double, std::vector<std::string>>> onsets;
  for (const auto& r : loaded) {
    if (!r.info.fault_onset_s) continue;
    const double t = *r.info.fault_onset_s;
    auto it = std::find_if(onsets.begin(), onsets.end(),
                           [&](const auto& o) { return std::abs(o.first - t) <= 1e-9; });
    if (it == onsets.end())
      onsets.push_back({t, {r.label}});
    else
      it->second.push_back(r.label);
  }
  for (const auto& [t, labels] : onsets) {
    if (t < t0 || t > t1) continue;
    std::string label = "fault";
    if (onsets.size() > 1) {
      label += " (";
      for (std::size_t i = 0; i < labels.size(); ++i) label += (i ? ", " : "") + labels[i];
      label += ")";
    }
    events.push_back(VLine{t, label, kFaultColor});
  }
  return events;
}

// The rotor speed limit to draw: the first run's that has one (a warning when runs disagree).
std::optional<double> common_rpm_limit(const std::vector<ComparedRun>& loaded,
                                       std::vector<std::string>* warnings) {
  std::optional<double> rpm_limit;
  for (const auto& r : loaded) {
    const auto l = r.info.limits.rotor_speed_max_rpm;
    if (!l) continue;
    if (!rpm_limit)
      rpm_limit = l;
    else if (*l != *rpm_limit) {
      warnings->push_back("compare_rotor1_speed: runs have different rotor speed limits; drawing " +
                          fmt_limit(*rpm_limit) + " rpm (" + loaded.front().label +
                          "'s or the first found)");
      break;
    }
  }
  return rpm_limit;
}

struct ComparisonSpec {
  std::string name, column, subject, ylabel, paper_ylabel;
};

// The single panel of a comparison figure: one curve per run that has the column.
Panel comparison_panel(const ComparisonSpec& s, const std::vector<ComparedRun>& loaded,
                       std::optional<double> rpm_limit, bool paper,
                       std::vector<std::string>* warnings) {
  Panel p;
  p.ylabel = s.ylabel;
  p.paper_ylabel = s.paper_ylabel;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k = 0; k < loaded.size(); ++k) {
    const auto& t = loaded[k].table;
    if (!t.has(s.column)) {
      warnings->push_back(s.name + ": run '" + loaded[k].label + "' has no " + s.column +
                          ", left out");
      continue;
    }
    p.curves.push_back(Curve{loaded[k].file, kTime, s.column, loaded[k].label,
                             detail::kRun1 + static_cast<int>(k % detail::kRunStyles)});
    for (std::size_t c = 0; c < t.names.size(); ++c) {
      if (t.names[c] != s.column) continue;
      const auto [a, b] = finite_range(t.columns[c]);
      lo = std::min(lo, a);
      hi = std::max(hi, b);
    }
  }
  if (!p.curves.empty() && s.column == "omega1_rpm" && rpm_limit) {
    p.hlines.push_back(HLine{*rpm_limit, "limit " + fmt_limit(*rpm_limit) + " rpm"});
    hi = std::max(hi, *rpm_limit);
  }
  if (paper) p.paper_ytic = paper_tic_step(lo, hi);
  return p;
}

}  // namespace

PlotResult plot_comparison(const RunList& runs, const std::filesystem::path& out_dir,
                           const std::string& title_prefix, const PlotOptions& options) {
  options.validate();
  if (runs.empty()) throw std::invalid_argument("plot_comparison: no runs given");
  const auto folder = style_folder(std::filesystem::absolute(out_dir).lexically_normal(), options);
  const bool paper = options.style == FigureStyle::kPaper;
  PlotResult result;
  double t0 = 0.0, t1 = 0.0;
  auto loaded = load_compared_runs(runs, paper, &t0, &t1, &result.warnings);
  const auto events = onset_events(loaded, t0, t1);
  const auto rpm_limit = common_rpm_limit(loaded, &result.warnings);

  const auto settings = settings_for(options, folder);
  const ComparisonSpec specs[] = {
      {"compare_position_error", "e_norm_m", "position error", "position error |p - p_ref| (m)",
       "|error| (m)"},
      {"compare_rotor1_speed", "omega1_rpm", "rotor 1 speed", "rotor 1 speed (rpm)",
       "rotor 1 (rpm)"},
      {"compare_roll", "phi_deg", "roll angle", "roll phi (deg)", "roll (deg)"},
      {"compare_yaw", "psi_deg", "yaw angle", "yaw psi (deg)", "yaw (deg)"},
  };
  std::vector<Pending> figures;
  for (const auto& s : specs) {
    Panel p = comparison_panel(s, loaded, rpm_limit, paper, &result.warnings);
    if (p.curves.empty()) {
      result.warnings.push_back(s.name + ": skipped, no run has " + s.column);
      continue;
    }
    TimeFigure fig;
    fig.name = s.name;
    if (paper) {
      fig.title = capitalized(s.subject);
      fig.subtitle = title_prefix;
    } else {
      fig.title = title_prefix.empty() ? s.subject : title_prefix + ": " + s.subject;
    }
    fig.panels.push_back(std::move(p));
    fig.events = events;
    fig.t0_s = t0;
    fig.t1_s = t1;
    figures.push_back(Pending{s.name, detail::time_figure_script(fig, settings), {}});
  }
  // The per-run data go with the first figure; every comparison script reads them.
  text::create_output_folder(folder);
  if (!figures.empty()) {
    for (auto& r : loaded) figures.front().data.emplace_back(r.file, std::move(r.table));
  }
  write_and_render(figures, folder, options, &result);
  return result;
}

}  // namespace rotorftc::report
