#include "rotorftc/text/csv.hpp"
#include "rotorftc/campaign/summary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "rotorftc/text/format.hpp"
#include "rotorftc/campaign/campaign_dir.hpp"
#include "rotorftc/campaign/executor.hpp"
#include "rotorftc/campaign/runs_table.hpp"
#include "rotorftc/campaign/sampler.hpp"
#include "rotorftc/campaign/xy_plot.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/text/text_file.hpp"
#include "rotorftc/report/summary.hpp"
#include "rotorftc/scenario/metrics.hpp"
#include "rotorftc/viewer/viewer.hpp"

namespace rotorftc::campaign {
namespace {

using report::md_code;
using report::md_fence;
using report::md_text;

namespace fs = std::filesystem;

constexpr std::size_t kMaxExactLosses = 101;  // more distinct losses: bins of kLossBin
constexpr double kLossBin = 0.05;
constexpr std::size_t kMaxExactOnsets = 20;  // more distinct onsets: kOnsetBins equal bins
constexpr int kOnsetBins = 10;

// Severity classes of a run, worst first.
enum Class { kError = 0, kLost = 1, kNotRecovered = 2, kSuccess = 3 };

struct Columns {
  std::size_t status, time, loss, rotor, turbulence, onset, rmse, rmse_fault, recovered, message,
      seed, index;
  std::size_t first_key, n_keys;
  std::size_t controller = kNone;  // a controller.type column (a grid or sample key), if any
  std::vector<std::string> keys;
  std::vector<std::string> header;
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  explicit Columns(const std::vector<std::string>& h, const std::string& file) : header(h) {
    auto at = [&](const char* name) {
      const auto it = std::find(h.begin(), h.end(), name);
      if (it == h.end())
        throw text::InputError(text::located(file, 1, std::string("no column '") + name + "'"));
      return static_cast<std::size_t>(it - h.begin());
    };
    index = at("index");
    seed = at("seed");
    rotor = at("fault_rotor");
    loss = at("fault_loss");
    turbulence = at("turbulence");
    status = at("status");
    time = at("status_time_s");
    onset = at("fault_onset_s");
    rmse = at("position_rmse_m");
    rmse_fault = at("position_rmse_after_fault_m");
    recovered = at("recovered");
    message = at("message");
    first_key = seed + 1;
    n_keys = rotor - first_key;
    if (const auto it = std::find(h.begin(), h.end(), "controller.type"); it != h.end())
      controller = static_cast<std::size_t>(it - h.begin());
    keys.assign(h.begin() + static_cast<std::ptrdiff_t>(first_key),
                h.begin() + static_cast<std::ptrdiff_t>(rotor));
  }
};

double num(const std::string& s) {
  double v = 0.0;
  return text::parse_finite_double(s, &v) ? v : std::nan("");
}

struct Row {
  std::vector<std::string> f;
  const Columns& c;
  const std::string& get(std::size_t i) const { return f[i]; }
  Class cls() const {
    const std::string& s = f[c.status];
    if (s == "error") return kError;
    if (s != "completed") return kLost;
    return f[c.recovered] == "true" ? kSuccess : kNotRecovered;
  }
  double loss() const {
    const double v = num(f[c.loss]);
    return std::isfinite(v) ? v : 0.0;
  }
  std::string rotor() const { return f[c.rotor].empty() ? "none" : f[c.rotor]; }
  /// calm or turbulent, and the controller when the campaign varies it (one curve each).
  std::string condition() const {
    std::string cond = f[c.turbulence] == "true" ? "turbulent" : "calm";
    if (c.controller != Columns::kNone) cond += " " + f[c.controller];
    return cond;
  }
  double onset() const { return num(f[c.onset]); }
  double rmse() const {
    const double a = num(f[c.rmse_fault]);
    return std::isfinite(a) ? a : num(f[c.rmse]);
  }
  // Whether rmse() is the RMSE after the fault (else over the whole flight: no fault in it).
  bool rmse_after_fault() const { return std::isfinite(num(f[c.rmse_fault])); }
};

struct Agg {
  std::int64_t n = 0, success = 0, completed = 0;
  double sum = 0, lo = std::numeric_limits<double>::infinity(),
         hi = -std::numeric_limits<double>::infinity();
  void add(const Row& r) {
    ++n;
    const Class k = r.cls();
    success += k == kSuccess;
    if (k == kSuccess || k == kNotRecovered) {
      const double e = r.rmse();
      if (std::isfinite(e)) {
        ++completed;
        sum += e;
        lo = std::min(lo, e);
        hi = std::max(hi, e);
      }
    }
  }
  double rate() const {
    return n ? 100.0 * static_cast<double>(success) / static_cast<double>(n) : std::nan("");
  }
  double mean() const { return completed ? sum / static_cast<double>(completed) : std::nan(""); }
};

enum class Fmt { kG4, kG6, kF1 };
std::string fmt(double v, Fmt f = Fmt::kG4) {
  if (!std::isfinite(v)) return "";
  switch (f) {
    case Fmt::kG4:
      return text::general_text(v, 4);
    case Fmt::kG6:
      return text::general_text(v, 6);
    case Fmt::kF1:
      break;
  }
  return text::fixed_text(v, 1);
}

// Reads runs.csv row by row.
template <class Fn>
void for_each_row(const fs::path& file, const Columns& cols, std::size_t n_fields, Fn&& fn) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    if (in.eof() && line.empty()) break;
    Row r{text::split_csv(line), cols};
    if (r.f.size() != n_fields) continue;
    fn(r);
  }
}

struct Binner {
  std::set<double> exact;
  bool binned = false;
  double lo = std::numeric_limits<double>::infinity(),
         hi = -std::numeric_limits<double>::infinity();
  std::size_t cap;
  explicit Binner(std::size_t c) : cap(c) {}
  void see(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    if (!binned) {
      exact.insert(v);
      if (exact.size() > cap) binned = true;
    }
  }
};

// ---- pass 1: counts, distinct losses and onsets, missing runs
// ------------------------------------

// One declared metric (scenario::metric_specs(), combined over runs by its spread) over the
// completed runs: its columns in runs.csv (one per rotor for a per-rotor metric, reduced per
// run as declared) and the running mean, min and max.
struct MetricStat {
  const scenario::MetricSpec* spec;
  std::vector<std::size_t> columns;
  std::int64_t n = 0;
  double sum = 0, lo = std::numeric_limits<double>::infinity(),
         hi = -std::numeric_limits<double>::infinity();
  void add(const std::vector<std::string>& f) {
    double v = std::nan("");
    int k = 0;
    for (const std::size_t c : columns) {
      const double x = num(f[c]);
      if (!std::isfinite(x)) continue;
      ++k;
      if (spec->over_rotors == scenario::OverRotors::kMax)
        v = k == 1 ? x : std::max(v, x);
      else
        v = k == 1 ? x : v + x;  // sum; a mean below
    }
    if (k == 0) return;
    if (spec->over_rotors == scenario::OverRotors::kMean) v /= k;
    ++n;
    sum += v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

std::vector<MetricStat> metric_stats(const std::vector<std::string>& h) {
  std::vector<MetricStat> out;
  for (const auto& m : scenario::metric_specs()) {
    if (!m.tables || m.over_runs != scenario::OverRuns::kSpread) continue;
    MetricStat st{&m, {}};
    for (std::size_t i = 0; i < h.size(); ++i) {
      const bool per_rotor =
          m.type == scenario::MetricType::kPerRotor && h[i].rfind(m.name + "_", 0) == 0 &&
          h[i].find_first_not_of("0123456789", m.name.size() + 1) == std::string::npos &&
          h[i].size() > m.name.size() + 1;
      if (per_rotor || (m.type != scenario::MetricType::kPerRotor && h[i] == m.name))
        st.columns.push_back(i);
    }
    if (!st.columns.empty()) out.push_back(std::move(st));
  }
  return out;
}

// Fault isolation scored against the truth (the isolation metrics' columns; controllers that
// isolate write isolation_correct, the others leave it empty).
struct IsolationCounts {
  std::size_t alarm = Columns::kNone, wrong = Columns::kNone, correct = Columns::kNone;
  struct Part {
    std::int64_t runs = 0, false_alarm = 0, false_isolation = 0, correct = 0;
  } healthy, faulty;  // no rotor fault in the run / one at least
  explicit IsolationCounts(const std::vector<std::string>& h) {
    for (std::size_t i = 0; i < h.size(); ++i) {
      if (h[i] == "false_alarm") alarm = i;
      if (h[i] == "false_isolations") wrong = i;
      if (h[i] == "isolation_correct") correct = i;
    }
  }
  void add(const Row& r) {
    if (correct == Columns::kNone || alarm == Columns::kNone || wrong == Columns::kNone) return;
    const double c = num(r.get(correct));
    if (!std::isfinite(c)) return;  // a controller without isolation, or an error row
    Part& p = r.loss() > 0.0 ? faulty : healthy;
    ++p.runs;
    p.false_alarm += r.get(alarm) == "true";
    p.false_isolation += num(r.get(wrong)) > 0.0;
    p.correct += c == 1.0;
  }
};

// Each varied key's values against failure (a run that did not succeed): which keys the
// failures go with. Keys with a value that is not a number (or true/false) are left out.
struct KeyFailure {
  std::string key;
  bool numeric = true;
  std::int64_t n = 0, n_fail = 0;
  double sum_fail = 0, sum_ok = 0, sx = 0, sxx = 0, sxy = 0;
  std::set<std::string> distinct;  // up to 2 kept: a key with one value says nothing
  void add(const std::string& cell, bool failed) {
    if (!numeric) return;
    double x = 0.0;
    if (cell == "true" || cell == "false") {
      x = cell == "true" ? 1.0 : 0.0;
    } else if (!text::parse_finite_double(cell, &x)) {
      numeric = false;
      return;
    }
    if (distinct.size() < 2) distinct.insert(cell);
    ++n;
    n_fail += failed;
    (failed ? sum_fail : sum_ok) += x;
    sx += x;
    sxx += x * x;
    sxy += failed ? x : 0.0;
  }
  bool usable() const { return numeric && distinct.size() > 1 && n_fail > 0 && n_fail < n; }
  /// Pearson correlation of the value with the failure indicator (point-biserial).
  double correlation() const {
    const double N = static_cast<double>(n), F = static_cast<double>(n_fail);
    const double cov = sxy / N - (sx / N) * (F / N);
    const double vx = sxx / N - (sx / N) * (sx / N), vy = (F / N) * (1.0 - F / N);
    return vx > 0 && vy > 0 ? cov / std::sqrt(vx * vy) : std::nan("");
  }
  double mean_fail() const {
    return sum_fail / static_cast<double>(std::max<std::int64_t>(n_fail, 1));
  }
  double mean_ok() const {
    return sum_ok / static_cast<double>(std::max<std::int64_t>(n - n_fail, 1));
  }
};

struct Counts {
  std::vector<MetricStat> metrics;  // over the completed runs
  IsolationCounts isolation{{}};
  std::vector<KeyFailure> keys;  // one per varied key, in column order
  std::map<std::string, std::int64_t> by_status;
  Binner losses{kMaxExactLosses}, onsets{kMaxExactOnsets};
  std::int64_t success = 0;
  std::vector<std::int64_t> missing;  // the first 20 runs of the shard not in runs.csv
};

Counts count_runs(const fs::path& runs_csv, const Columns& cols, std::size_t n_fields,
                  const DirInfo& info, SummaryResult* result) {
  Counts c;
  c.metrics = metric_stats(cols.header);
  c.isolation = IsolationCounts(cols.header);
  for (const auto& k : cols.keys) {
    KeyFailure f;
    f.key = k;
    c.keys.push_back(std::move(f));
  }
  std::vector<bool> seen(static_cast<std::size_t>(std::max<std::int64_t>(info.runs, 0)), false);
  for_each_row(runs_csv, cols, n_fields, [&](const Row& r) {
    ++result->rows;
    ++c.by_status[r.get(cols.status)];
    if (r.get(cols.status) == "completed")
      for (auto& m : c.metrics) m.add(r.f);
    c.success += r.cls() == kSuccess;
    c.isolation.add(r);
    for (std::size_t k = 0; k < c.keys.size(); ++k)
      c.keys[k].add(r.get(cols.first_key + k), r.cls() != kSuccess);
    c.losses.see(r.loss());
    c.onsets.see(r.onset());
    const std::int64_t i = row_index(r.get(cols.index) + ",");
    if (i >= 0 && i < info.runs) seen[static_cast<std::size_t>(i)] = true;
  });
  for (std::int64_t i = info.shard.index; i < info.runs; i += info.shard.count)
    if (!seen[static_cast<std::size_t>(i)]) {
      ++result->missing;
      if (c.missing.size() < 20) c.missing.push_back(i);
    }
  return c;
}

// Loss and onset values as grouped: exact, or binned when there are too many distinct ones.
struct Bins {
  const Counts& counts;
  double onset_w;
  explicit Bins(const Counts& c)
      : counts(c),
        onset_w(c.onsets.binned && c.onsets.hi > c.onsets.lo
                    ? (c.onsets.hi - c.onsets.lo) / kOnsetBins
                    : 0.0) {}
  double loss(double v) const {
    return counts.losses.binned ? std::round(v / kLossBin) * kLossBin : v;
  }
  double onset(double v) const {
    if (!std::isfinite(v)) return std::nan("");
    if (onset_w <= 0) return v;
    const int b = std::min(kOnsetBins - 1, static_cast<int>((v - counts.onsets.lo) / onset_w));
    return counts.onsets.lo + (b + 0.5) * onset_w;
  }
};

// ---- pass 2: groups and worst cases
// ----------------------------------------------------------------

using CurveKey = std::pair<std::string, std::string>;  // condition, rotor

struct Worst {
  Class cls;
  double loss, rmse;
  bool rmse_after_fault;
  std::int64_t index;
  std::vector<std::string> f;
};

// Failures first (at the smallest loss: most surprising), then the largest RMSE.
bool worse(const Worst& a, const Worst& b) {
  if (a.cls != b.cls) return a.cls < b.cls;
  if (a.cls != kSuccess && a.loss != b.loss) return a.loss < b.loss;
  if (a.rmse != b.rmse) return a.rmse > b.rmse || (std::isnan(b.rmse) && !std::isnan(a.rmse));
  return a.index < b.index;
}

struct Groups {
  std::map<CurveKey, std::map<double, Agg>> by_loss;
  std::map<std::pair<CurveKey, double>, std::map<double, Agg>> by_onset;
  std::vector<Worst> worst;
};

Groups group_runs(const fs::path& runs_csv, const Columns& cols, std::size_t n_fields,
                  const Bins& bins, std::size_t n_worst) {
  Groups g;
  for_each_row(runs_csv, cols, n_fields, [&](const Row& r) {
    const CurveKey curve{r.condition(), r.rotor()};
    const double l = bins.loss(r.loss());
    g.by_loss[curve][l].add(r);
    g.by_onset[{curve, bins.onset(r.onset())}][l].add(r);
    Worst w{r.cls(), r.loss(), r.rmse(), r.rmse_after_fault(), row_index(r.get(cols.index) + ","),
            r.f};
    if (g.worst.size() < n_worst || worse(w, g.worst.back())) {
      g.worst.push_back(std::move(w));
      std::sort(g.worst.begin(), g.worst.end(), worse);
      if (g.worst.size() > n_worst) g.worst.pop_back();
    }
  });
  return g;
}

// Envelope: largest loss up to which every run of the (condition, rotor, onset) succeeded.
struct Env {
  CurveKey curve;
  double onset, recovered, any;
};

std::vector<Env> envelope_of(const Groups& g) {
  std::vector<Env> envelope;
  for (const auto& [key, m] : g.by_onset) {
    double all_ok = std::nan(""), any = std::nan("");
    bool broken = false;
    for (const auto& [l, a] : m) {
      if (a.success == a.n && !broken)
        all_ok = l;
      else
        broken = true;
      if (a.success > 0) any = l;
    }
    envelope.push_back(Env{key.first, key.second, all_ok, any});
  }
  return envelope;
}

// ---- figure data and figures
// ----------------------------------------------------------------------

std::string curve_title(const CurveKey& c) {
  return (c.second == "none" ? std::string("no fault") : "rotor " + c.second) + ", " + c.first;
}

void write_by_loss_csv(const fs::path& figdir, const std::vector<CurveKey>& curves,
                       const std::set<double>& all_losses, const Groups& g) {
  std::ostringstream o;
  o << "loss";
  for (std::size_t k = 0; k < curves.size(); ++k)
    o << ",success_" << k << ",rmse_mean_" << k << ",rmse_min_" << k << ",rmse_max_" << k
      << ",runs_" << k;
  o << "\n";
  for (const double l : all_losses) {
    o << number_text(l);
    for (const auto& c : curves) {
      const auto& m = g.by_loss.at(c);
      const auto it = m.find(l);
      if (it == m.end()) {
        o << ",,,,,";
        continue;
      }
      const Agg& a = it->second;
      o << "," << fmt(a.rate(), Fmt::kG6) << "," << fmt(a.mean(), Fmt::kG6) << ","
        << fmt(a.completed ? a.lo : std::nan(""), Fmt::kG6) << ","
        << fmt(a.completed ? a.hi : std::nan(""), Fmt::kG6) << "," << a.n;
    }
    o << "\n";
  }
  text::write_text_file_atomic((figdir / "by_loss.csv").string(), o.str());
}

void write_envelope_csv(const fs::path& figdir, const std::vector<CurveKey>& curves,
                        const std::set<double>& all_onsets, const std::vector<Env>& envelope) {
  std::ostringstream o;
  o << "onset_s";
  for (std::size_t k = 0; k < curves.size(); ++k) o << ",recovered_" << k << ",any_" << k;
  o << "\n";
  for (const double t : all_onsets) {
    o << number_text(t);
    for (const auto& c : curves) {
      const auto it = std::find_if(envelope.begin(), envelope.end(),
                                   [&](const Env& e) { return e.curve == c && e.onset == t; });
      if (it == envelope.end())
        o << ",,";
      else
        o << "," << fmt(it->recovered, Fmt::kG6) << "," << fmt(it->any, Fmt::kG6);
    }
    o << "\n";
  }
  text::write_text_file_atomic((figdir / "envelope.csv").string(), o.str());
}

std::vector<XyFigure> loss_figures(const DirInfo& info, const std::vector<CurveKey>& curves) {
  XyFigure s{"success_vs_loss",
             info.name + ": success rate against loss of effectiveness",
             "loss of effectiveness f",
             "success rate (%): completed and recovered",
             "by_loss.csv",
             "loss",
             {},
             false,
             -2.0,
             102.0};
  XyFigure e{"rmse_vs_loss",
             info.name + ": position RMSE after the fault (completed runs; bars: min to max)",
             "loss of effectiveness f",
             "position RMSE after fault (m)",
             "by_loss.csv",
             "loss",
             {},
             true,
             0.0,
             0.0};
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const std::string ks = std::to_string(k);
    s.curves.push_back({"success_" + ks, curve_title(curves[k]), "", ""});
    e.curves.push_back(
        {"rmse_mean_" + ks, curve_title(curves[k]), "rmse_min_" + ks, "rmse_max_" + ks});
  }
  return {std::move(s), std::move(e)};
}

std::optional<XyFigure> envelope_figure(const DirInfo& info, const std::vector<CurveKey>& curves) {
  XyFigure f{"envelope",
             info.name + ": fault-tolerance envelope (largest loss every run recovered from)",
             "fault onset time (s)",
             "largest loss recovered",
             "envelope.csv",
             "onset_s",
             {},
             false,
             -0.02,
             1.02};
  for (std::size_t k = 0; k < curves.size(); ++k)
    if (curves[k].second != "none")
      f.curves.push_back({"recovered_" + std::to_string(k), curve_title(curves[k]), "", ""});
  if (f.curves.empty()) return std::nullopt;
  return f;
}

// Paper-style titles: no campaign id, the key where the curves are not.
XyPaperText paper_text(const XyFigure& f, std::int64_t rows) {
  if (f.name == "success_vs_loss")
    return {"Success rate against loss of effectiveness",
            std::to_string(rows) + " runs; success: completed and recovered", "bottom left",
            "success rate (%)"};
  if (f.name == "rmse_vs_loss")
    return {"Position RMSE after the fault", "completed runs: mean, bars from min to max",
            "top left", "RMSE after fault (m)"};
  return {"Fault-tolerance envelope", "largest loss every run recovered from", "bottom right",
          "largest loss recovered"};
}

// Writes the figures' data into figdir, then their scripts and images (paper style too, into
// figdir/paper, when asked). Returns the figures (default style) and what went wrong.
std::vector<XyFigure> write_summary_figures(const fs::path& figdir, const DirInfo& info,
                                            const Groups& g, const std::vector<Env>& envelope,
                                            std::int64_t rows, const SummaryOptions& options,
                                            std::vector<std::string>* messages) {
  text::create_output_folder(figdir);
  std::vector<CurveKey> curves;
  for (const auto& [c, _] : g.by_loss) curves.push_back(c);
  std::set<double> all_losses;
  for (const auto& [c, m] : g.by_loss)
    for (const auto& [l, a] : m) all_losses.insert(l);
  write_by_loss_csv(figdir, curves, all_losses, g);
  std::set<double> all_onsets;
  for (const auto& e : envelope)
    if (std::isfinite(e.onset)) all_onsets.insert(e.onset);
  write_envelope_csv(figdir, curves, all_onsets, envelope);
  std::vector<XyFigure> figures;
  if (!all_losses.empty()) figures = loss_figures(info, curves);
  if (!all_onsets.empty()) {
    if (auto f = envelope_figure(info, curves)) figures.push_back(std::move(*f));
  }
  *messages = write_figures(figures, figdir, options.plot);
  if (options.paper) {
    const fs::path paper_dir = figdir / "paper";
    text::create_output_folder(paper_dir);
    for (const char* data : {"by_loss.csv", "envelope.csv"})
      text::write_text_file_atomic((paper_dir / data).string(),
                                   text::read_text_file((figdir / data).string()));
    std::vector<XyPaperText> text;
    for (const auto& f : figures) text.push_back(paper_text(f, rows));
    const auto more = write_paper_figures(figures, text, paper_dir, options.plot);
    messages->insert(messages->end(), more.begin(), more.end());
  }
  return figures;
}

// ---- kept logs and their views ------------------------------------------------------------------

constexpr std::size_t kMaxViews = 20;  // view.html pages the summary writes (about 1 MB each)

struct KeptRun {
  std::string name;    // folder under runs/
  std::string status;  // "crashed at 3.1 s", from its metrics.json
  bool view = false;   // runs/<name>/view.html exists
};

std::string status_of(const fs::path& metrics) {
  std::ifstream in(metrics);
  if (!in) return "";
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("status") || !j["status"].is_string()) return "";
  std::string s = j["status"].get<std::string>();
  if (j.contains("status_time_s") && j["status_time_s"].is_number())
    s += " at " + fmt(j["status_time_s"].get<double>(), Fmt::kG4) + " s";
  return s;
}

// The kept run directories (runs/<index>/ with a log.csv), in order; writes the view.html of
// each that has none while fewer than kMaxViews exist (options.views).
std::vector<KeptRun> kept_log_views(const fs::path& dir, const SummaryOptions& options,
                                    std::vector<std::string>* messages) {
  std::vector<KeptRun> kept;
  const fs::path runs = dir / kRunDirs;
  std::error_code ec;
  if (!fs::is_directory(runs, ec)) return kept;
  for (const auto& e : fs::directory_iterator(runs, ec))
    if (e.is_directory() && !e.is_symlink() && fs::exists(e.path() / "log.csv") &&
        e.path().filename().string().find_first_not_of("0123456789") == std::string::npos)
      kept.push_back({e.path().filename().string(), "", false});
  std::sort(kept.begin(), kept.end(),
            [](const KeptRun& a, const KeptRun& b) { return a.name < b.name; });
  std::size_t views = 0;
  for (const auto& k : kept) views += fs::exists(runs / k.name / "view.html");
  for (auto& k : kept) {
    const fs::path run = runs / k.name;
    k.status = status_of(run / "metrics.json");
    if (options.views && !fs::exists(run / "view.html") && views < kMaxViews) {
      try {
        viewer::write_view(run.string());
        ++views;
      } catch (const std::exception& e) {
        messages->push_back("view of " + run.string() + " not written: " + e.what());
      }
    }
    k.view = fs::exists(run / "view.html");
  }
  return kept;
}

void md_kept_logs(std::ostream& md, const fs::path& dir, const std::vector<KeptRun>& kept) {
  if (kept.empty()) return;
  md << "\n## Kept logs\n\n"
     << kept.size()
     << " runs kept their log (`--keep-logs`). Each view is a 3D replay of the flight that opens "
        "in a browser from the file, with no server or network (docs/viewer.md); the summary "
        "writes at most "
     << kMaxViews << ", `rotorftc view` writes the others.\n\n";
  for (const auto& k : kept) {
    const std::string run = std::string(kRunDirs) + "/" + k.name;
    md << "- ";
    if (k.view)
      md << "[run " << k.name << "](" << run << "/view.html)";
    else
      md << "run " << k.name;
    if (!k.status.empty()) md << ": " << md_text(k.status);
    md << "; log " << md_code(run + "/log.csv");
    if (!k.view)
      md << "; view: "
         << md_code("rotorftc view " + shell_quote((dir / kRunDirs / k.name).string()));
    md << "\n";
  }
}

// ---- summary.md
// -------------------------------------------------------------------------------------

double share(std::int64_t n, std::int64_t rows) {
  return 100.0 * static_cast<double>(n) / static_cast<double>(std::max<std::int64_t>(rows, 1));
}

void md_overview(std::ostream& md, const fs::path& dir, const DirInfo& info, const Counts& counts,
                 const SummaryResult& result) {
  md << "# Campaign " << md_text(info.name) << "\n\n"
     << "Base scenario " << md_code(info.base);
  if (!info.sets.empty()) {
    md << " with";
    for (const auto& s : info.sets) md << " " << md_code(s);
  }
  md << "; " << info.runs << " runs";
  if (info.shard.count > 1)
    md << ", this directory is shard " << info.shard.text() << " (" << info.shard.size(info.runs)
       << " runs)";
  md << "; " << result.rows << " in runs.csv";
  if (result.missing > 0) {
    md << ", **" << result.missing << " missing** (first:";
    for (const auto i : counts.missing) md << " " << i;
    md << "; finish them with "
       << md_code("rotorftc campaign " + shell_quote(info.source) + " --out " +
                  shell_quote(dir.string()) + " --resume" +
                  (info.shard.count > 1 ? " --shard " + info.shard.text() : std::string()))
       << ")";
  }
  md << ".\n\nA run **succeeds** when the flight completed and, with a fault, recovered: the RMS "
        "position error "
        "over a sliding `metrics.recovery_window_s` came back inside `metrics.recovery_band_m` and "
        "stayed there to "
        "the end.\n\n";
  md << "| status | runs | share |\n|---|---:|---:|\n";
  for (const auto& [s, n] : counts.by_status)
    md << "| " << md_text(s) << " | " << n << " | " << fmt(share(n, result.rows), Fmt::kF1)
       << "% |\n";
  md << "| **succeeded** | " << counts.success << " | "
     << fmt(share(counts.success, result.rows), Fmt::kF1) << "% |\n\n";
}

void md_envelope(std::ostream& md, const std::vector<Env>& envelope, const Counts& counts) {
  md << "## Fault-tolerance envelope\n\nLargest loss of effectiveness up to which every run "
        "recovered (all lower loss "
        "levels too), and the largest with at least one success"
     << (counts.onsets.binned ? "; onset times in " + std::to_string(kOnsetBins) + " equal bins"
                              : std::string())
     << (counts.losses.binned ? "; losses in bins of " + fmt(kLossBin) : std::string()) << ".\n\n"
     << "| condition | rotor | fault onset (s) | largest loss recovered | largest loss with a "
        "success |\n|---|---|---:|---:|---:|\n";
  for (const auto& e : envelope) {
    if (e.curve.second == "none") continue;
    md << "| " << md_text(e.curve.first) << " | " << md_text(e.curve.second) << " | "
       << fmt(e.onset) << " | "
       << (std::isfinite(e.recovered) ? fmt(e.recovered) : std::string("none")) << " | "
       << (std::isfinite(e.any) ? fmt(e.any) : std::string("none")) << " |\n";
  }
}

void md_by_loss(std::ostream& md, const Groups& g) {
  md << "\n## Success rate and position RMSE by loss level\n\nRMSE: position RMSE after the fault "
        "(whole flight without "
        "one) of the completed runs, mean and range.\n\n"
     << "| condition | rotor | loss | runs | success | RMSE mean (m) | RMSE min (m) | RMSE max (m) "
        "|\n"
     << "|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [c, m] : g.by_loss)
    for (const auto& [l, a] : m)
      md << "| " << md_text(c.first) << " | " << md_text(c.second) << " | " << fmt(l) << " | "
         << a.n << " | " << fmt(a.rate(), Fmt::kF1) << "% | " << fmt(a.mean()) << " | "
         << fmt(a.completed ? a.lo : std::nan("")) << " | "
         << fmt(a.completed ? a.hi : std::nan("")) << " |\n";
}

void md_worst(std::ostream& md, const fs::path& dir, const DirInfo& info, const Columns& cols,
              const std::vector<Worst>& worst) {
  md << "\n## Worst cases\n\nFailures first (errors, then flights that did not complete (diverged, "
        "crashed, lost_control), then not recovered; "
        "at the smallest loss "
        "first), then the largest position RMSE (after the fault, where the flight has one). Each "
        "command flies the run alone, with its log and figures; run it from this directory (the "
        "paths are relative to it).\n\n";
  const fs::path abs_dir = fs::absolute(dir).lexically_normal();
  const fs::path base = fs::path(info.base).lexically_relative(abs_dir);
  for (const auto& w : worst) {
    md << "- run " << w.index << ":";
    std::vector<std::string> sets = info.sets;
    for (std::size_t k = 0; k < cols.n_keys; ++k) {
      md << " " << md_text(cols.keys[k]) << " = " << md_text(w.f[cols.first_key + k])
         << (k + 1 < cols.n_keys ? "," : "");
      sets.push_back(cols.keys[k] + "=" + w.f[cols.first_key + k]);
    }
    sets.push_back("seed=" + w.f[cols.seed]);
    md << (cols.n_keys ? ";" : "") << " **" << md_text(w.f[cols.status])
       << "** at t = " << md_text(w.f[cols.time]) << " s";
    if (w.f[cols.status] == "completed")
      md << (w.f[cols.recovered] == "true" ? ", recovered" : ", not recovered");
    if (std::isfinite(w.rmse))
      md << (w.rmse_after_fault ? ", position RMSE after the fault " : ", position RMSE ")
         << fmt(w.rmse) << " m";
    if (!w.f[cols.message].empty()) md << " (" << md_text(w.f[cols.message]) << ")";
    std::string cmd = rerun_command(base.empty() ? info.base : base.string(), sets,
                                    (fs::path("rerun") / std::to_string(w.index)).string());
    for (auto& ch : cmd)  // one line in the code block
      if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = ' ';
    const std::string fence = md_fence(cmd);
    md << "\n\n  " << fence << "\n  " << cmd << "\n  " << fence << "\n";
  }
}

void md_metrics(std::ostream& md, const Counts& counts) {
  if (counts.metrics.empty()) return;
  md << "\n## Metrics of the completed runs\n\nEvery metric runs.csv holds that combines over "
        "runs (docs/file-formats.md, metrics.json): mean, smallest and largest over the "
        "completed runs that have it; a per-rotor metric is first reduced over the rotors of "
        "each run (the largest rotor's, or the rotors' mean).\n\n"
     << "| metric | unit | runs | mean | min | max |\n|---|---|---:|---:|---:|---:|\n";
  for (const auto& m : counts.metrics) {
    std::string name = m.spec->name;
    if (m.spec->over_rotors == scenario::OverRotors::kMax) name += " (largest rotor)";
    if (m.spec->over_rotors == scenario::OverRotors::kMean) name += " (mean of the rotors)";
    md << "| " << md_text(name) << " | " << md_text(m.spec->unit) << " | " << m.n << " | "
       << fmt(m.n ? m.sum / static_cast<double>(m.n) : std::nan("")) << " | "
       << fmt(m.n ? m.lo : std::nan("")) << " | " << fmt(m.n ? m.hi : std::nan("")) << " |\n";
  }
}

void md_isolation(std::ostream& md, const IsolationCounts& iso) {
  if (iso.healthy.runs + iso.faulty.runs == 0) return;
  md << "\n## Fault isolation\n\nThe runs whose controller isolates faulty rotors, scored "
        "against the truth: a false alarm is an isolation before the first rotor fault (or with "
        "none); a false isolation blames a rotor that has no fault; correct means the rotors "
        "isolated are exactly the faulty ones (a small loss left unisolated counts as not "
        "correct).\n\n"
     << "| runs | count | false alarm | false isolation | isolated correctly |\n"
        "|---|---:|---:|---:|---:|\n";
  auto row = [&md](const char* what, const IsolationCounts::Part& p) {
    if (p.runs == 0) return;
    md << "| " << what << " | " << p.runs << " | " << p.false_alarm << " | " << p.false_isolation
       << " | " << p.correct << " (" << fmt(share(p.correct, p.runs), Fmt::kF1) << "%) |\n";
  };
  row("no rotor fault", iso.healthy);
  row("a rotor fault", iso.faulty);
}

void md_key_failures(std::ostream& md, const std::vector<KeyFailure>& keys) {
  std::vector<const KeyFailure*> usable;
  for (const auto& k : keys)
    if (k.usable()) usable.push_back(&k);
  if (usable.empty()) return;
  std::stable_sort(usable.begin(), usable.end(), [](const KeyFailure* a, const KeyFailure* b) {
    return std::fabs(a->correlation()) > std::fabs(b->correlation());
  });
  md << "\n## Failures against the varied keys\n\nFor each grid or sampled key with number "
        "values: its mean over the runs that did not succeed and over those that did, and the "
        "correlation of the value with failure (point-biserial, -1 to 1; positive: failures at "
        "larger values), largest magnitude first. With n runs, |r| below about 2 / sqrt(n) is "
        "within chance.\n\n"
     << "| key | runs | failed | mean when failed | mean when succeeded | correlation with failure "
        "|\n|---|---:|---:|---:|---:|---:|\n";
  for (const KeyFailure* k : usable)
    md << "| " << md_text(k->key) << " | " << k->n << " | " << k->n_fail << " | "
       << fmt(k->mean_fail()) << " | " << fmt(k->mean_ok()) << " | "
       << text::fixed_text(k->correlation(), 2) << " |\n";
}

void md_figures(std::ostream& md, const std::vector<XyFigure>& figures,
                const std::vector<std::string>& messages, bool paper) {
  md << "\n## Figures\n\n";
  for (const auto& f : figures)
    md << "- `figures/" << f.name << ".png` (`.svg`, data `" << f.data_file << "`, script `"
       << f.name << ".gp`): " << md_text(f.title) << "\n";
  if (paper && !figures.empty())
    md << "\nPaper style (`--style paper`): `figures/paper/<name>_single.pdf` (3.5 in) and "
          "`_double.pdf` (7.16 in), scripts `figures/paper/<name>.gp`.\n";
  if (!messages.empty()) {
    md << "\nFigures not drawn:\n";
    for (const auto& m : messages) md << "- " << md_text(m) << "\n";
  }
}

}  // namespace

SummaryResult write_summary(const fs::path& dir, const SummaryOptions& options) {
  SummaryResult result;
  const DirInfo info = read_dir_info(dir);
  const fs::path runs_csv = dir / kRunsFile;
  const auto header = read_header(runs_csv);
  if (header.empty())
    throw text::InputError(text::located(runs_csv.string(), 0, "missing or empty"));
  const Columns cols(header, runs_csv.string());

  const Counts counts = count_runs(runs_csv, cols, header.size(), info, &result);
  const Groups groups = group_runs(runs_csv, cols, header.size(), Bins(counts), options.worst);
  const std::vector<Env> envelope = envelope_of(groups);
  const auto figures = write_summary_figures(dir / kFiguresDir, info, groups, envelope, result.rows,
                                             options, &result.messages);
  std::vector<std::string> view_messages;
  const auto kept = kept_log_views(dir, options, &view_messages);

  std::ostringstream md;
  md_overview(md, dir, info, counts, result);
  md_envelope(md, envelope, counts);
  md_by_loss(md, groups);
  md_worst(md, dir, info, cols, groups.worst);
  md_isolation(md, counts.isolation);
  md_key_failures(md, counts.keys);
  md_metrics(md, counts);
  md_kept_logs(md, dir, kept);
  md_figures(md, figures, result.messages, options.paper);
  text::write_text_file_atomic((dir / kSummaryFile).string(), md.str());
  result.messages.insert(result.messages.end(), view_messages.begin(), view_messages.end());
  return result;
}

}  // namespace rotorftc::campaign
