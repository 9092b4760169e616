#include "rotorftc/campaign/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "rotorftc/text/format.hpp"
#include "rotorftc/campaign/sampler.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/text/text_file.hpp"
#include "rotorftc/io/vehicle_file.hpp"
#include "rotorftc/io/yaml_util.hpp"
#include "rotorftc/scenario/keys.hpp"

namespace rotorftc::campaign {
namespace {

namespace fs = std::filesystem;

// Grid points checked one by one (cross-field validation) before anything runs.
constexpr std::int64_t kMaxCheckedPoints = 20000;
constexpr std::int64_t kMaxGridValues = 1'000'000;

[[noreturn]] void fail(const std::string& file, long line, const std::string& message) {
  throw text::InputError(text::located(file, line, message));
}

// Campaign texts (name, set, grid and choice values) go into runs.csv rows, campaign.yaml,
// summary.md and terminal lines: refused when they hold a control character (C0, DEL or C1)
// or bytes that are not UTF-8 (docs/campaigns.md, "Names and values").
void check_text(const std::string& file, long line, const std::string& what,
                const std::string& text) {
  const std::string bad = text_problem(text);
  if (!bad.empty())
    fail(file, line,
         what + " = \"" + display_text(text) + "\": " + bad +
             "; campaign names and values are printable UTF-8 text without control characters");
}

std::string flow_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// Strips the "ORIGIN assignment[:line]: " prefix apply_override puts before its message.
std::string override_message(const std::string& what, const std::string& where) {
  if (what.rfind(where, 0) != 0) return what;
  std::size_t i = where.size();
  if (i < what.size() && what[i] == ':') {
    std::size_t j = i + 1;
    while (j < what.size() && std::isdigit(static_cast<unsigned char>(what[j]))) ++j;
    if (j < what.size() && what[j] == ':') i = j;
  }
  if (what.compare(i, 2, ": ") == 0) i += 2;
  return what.substr(i);
}

// Applies key=text to s; rethrows errors as "FILE:LINE: context: message".
void apply(scenario::Scenario& s, const std::string& key, const std::string& text,
           const std::string& file, long line, const std::string& context) {
  const std::string assignment = key + "=" + text;
  const std::string origin = "campaign";
  try {
    scenario::apply_override(s, assignment, origin);
  } catch (const text::InputError& e) {
    std::string rest = override_message(e.what(), origin + " " + assignment);
    // The registry names list items generically ("faults[].loss"): name the concrete key.
    int index = -1;
    if (const scenario::KeySpec* k = scenario::find_key(key, &index);
        k != nullptr && rest.rfind(k->path, 0) == 0)
      rest = key + rest.substr(k->path.size());
    fail(file, line, context + ": " + rest);
  }
}

void validate_at(const scenario::Scenario& s, const std::string& file, long line,
                 const std::string& context) {
  try {
    s.validate("campaign");
  } catch (const text::InputError& e) {
    fail(file, line, context + ": " + override_message(e.what(), "campaign"));
  }
}

// The registry entry of a varied key, with a clear error for lists and unknown keys.
const scenario::KeySpec& require_key(const scenario::Scenario& base, const std::string& key,
                                     const std::string& probe, const std::string& file, long line,
                                     const std::string& section) {
  for (const auto& l : scenario::scenario_keys().lists)
    if (l.path == key)
      fail(file, line,
           section + ": " + key + ": a whole list cannot be varied; vary its items' keys, e.g. " +
               key + ".0." + (key == "faults" ? "loss" : "<item key>"));
  int index = -1;
  const scenario::KeySpec* k = scenario::find_key(key, &index);
  if (k == nullptr) {
    // apply_override words the error (with a suggestion of the nearest key).
    scenario::Scenario copy = base;
    apply(copy, key, probe, file, line, section);
    fail(file, line, section + ": " + key + ": not a scenario key (see docs/scenarios.md)");
  }
  return *k;
}

double read_number(const YAML::Node& n, const std::string& file, const std::string& what) {
  return io::read_double(n, file, what);
}

std::int64_t read_count(const YAML::Node& n, const std::string& file, const std::string& what,
                        std::int64_t lo, std::int64_t hi) {
  double v = 0.0;
  if (!n.IsScalar() || !text::parse_finite_double(n.Scalar(), &v) || v != std::floor(v) ||
      v < static_cast<double>(lo) || v > static_cast<double>(hi))
    fail(file, io::line_of(n),
         what + " = " + io::describe(n) + ": expected a whole number in [" + std::to_string(lo) +
             ", " + std::to_string(hi) + "]");
  return static_cast<std::int64_t>(v);
}

// Flattens `set:` (nested maps or dotted keys) into "key=value" overrides.
void flatten_sets(const YAML::Node& n, const std::string& prefix, const std::string& file,
                  std::vector<std::pair<std::string, long>>* out_key_line,
                  std::vector<std::string>* out) {
  for (const auto& kv : n) {
    const std::string key = io::read_key(kv.first, file);
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    int index = -1;
    bool is_list = false;
    for (const auto& l : scenario::scenario_keys().lists) is_list = is_list || l.path == path;
    if (kv.second.IsMap() && scenario::find_key(path, &index) == nullptr && !is_list) {
      flatten_sets(kv.second, path, file, out_key_line, out);
      continue;
    }
    out->push_back(path + "=" + flow_text(kv.second));
    check_text(file, io::line_of(kv.first), "set: " + path, out->back().substr(path.size() + 1));
    out_key_line->emplace_back(path, io::line_of(kv.first));
  }
}

std::vector<std::string> grid_values(const YAML::Node& n, const std::string& key,
                                     const std::string& file) {
  std::vector<std::string> values;
  const long line = io::line_of(n);
  if (n.IsSequence()) {
    for (const auto& v : n) {
      values.push_back(flow_text(v));
      check_text(file, io::line_of(v), "grid: " + key, values.back());
    }
  } else if (n.IsMap() && n["from"] && n["to"] && n["step"]) {
    for (const auto& kv : n) {
      const std::string f = io::read_key(kv.first, file);
      if (f != "from" && f != "to" && f != "step")
        fail(file, io::line_of(kv.first),
             "grid: " + key + ": unknown field '" + f + "' (expected from, to, step)");
    }
    const double from = read_number(n["from"], file, "grid: " + key + ".from");
    const double to = read_number(n["to"], file, "grid: " + key + ".to");
    const double step = read_number(n["step"], file, "grid: " + key + ".step");
    if (!(step > 0) || !std::isfinite(from) || !std::isfinite(to))
      fail(file, line, "grid: " + key + ": expected finite from and to and a step > 0");
    if (to < from)
      fail(file, line,
           "grid: " + key + ": empty range (to " + number_text(to) + " < from " +
               number_text(from) + ")");
    const double count = std::floor((to - from) / step + 1e-9) + 1.0;
    if (count > static_cast<double>(kMaxGridValues))
      fail(file, line,
           "grid: " + key + ": more than " + std::to_string(kMaxGridValues) + " values");
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(count); ++i) {
      // from + i step, rounded to 12 significant digits so 0.01 steps give 0.03, not
      // 0.030000000000000002.
      double v = 0.0;
      text::parse_finite_double(text::general_text(from + static_cast<double>(i) * step, 12), &v);
      values.push_back(number_text(v));
    }
  } else {
    fail(file, line,
         "grid: " + key + " = " + io::describe(n) +
             ": expected a list of values [a, b, ...] or {from: a, to: b, step: h}");
  }
  if (values.empty()) fail(file, line, "grid: " + key + ": empty list of values");
  return values;
}

// Reads [lo, hi] or {lo: a, hi: b}.
std::pair<double, double> read_bounds(const YAML::Node& n, const std::string& file,
                                      const std::string& what) {
  if (n.IsSequence() && n.size() == 2)
    return {read_number(n[0], file, what + " lo"), read_number(n[1], file, what + " hi")};
  if (n.IsMap() && n["lo"] && n["hi"] && n.size() == 2)
    return {read_number(n["lo"], file, what + ".lo"), read_number(n["hi"], file, what + ".hi")};
  fail(file, io::line_of(n),
       what + " = " + io::describe(n) + ": expected [lo, hi] or {lo: a, hi: b}");
}

SampledKey read_sampled(const std::string& key, const YAML::Node& n, const scenario::KeySpec& spec,
                        const std::string& file) {
  SampledKey k;
  k.key = key;
  k.line = io::line_of(n);
  const std::string what = "sample: " + key;
  if (!n.IsMap() || n.size() != 1)
    fail(file, k.line,
         what + " = " + io::describe(n) +
             ": expected one of {uniform: [lo, hi]}, {normal: {mean: m, sd: s}}, {integer: [lo, "
             "hi]}, {choice: [a, b, ...]}");
  const std::string dist = io::read_key(n.begin()->first, file);
  const YAML::Node arg = n.begin()->second;
  const bool numeric = spec.kind == param::Kind::kNumber;
  const bool integral =
      numeric || spec.kind == param::Kind::kInteger || spec.kind == param::Kind::kIndex;
  if (dist == "uniform" || dist == "integer") {
    k.dist = dist == "uniform" ? Distribution::kUniform : Distribution::kInteger;
    if (k.dist == Distribution::kUniform && !numeric)
      fail(file, k.line,
           what + ": uniform needs a number key (this one is " + spec.type_text() +
               "; use integer or choice)");
    if (k.dist == Distribution::kInteger && !integral)
      fail(file, k.line,
           what + ": integer needs a number or integer key (this one is " + spec.type_text() +
               "; use choice)");
    std::tie(k.lo, k.hi) = read_bounds(arg, file, what + "." + dist);
    if (!std::isfinite(k.lo) || !std::isfinite(k.hi))
      fail(file, k.line,
           what + "." + dist + " = [" + number_text(k.lo) + ", " + number_text(k.hi) +
               "]: a bound is not finite; expected finite bounds lo <= hi");
    if (!(k.hi >= k.lo) || (k.dist == Distribution::kUniform && k.hi == k.lo))
      fail(file, k.line,
           what + "." + dist + ": empty range [" + number_text(k.lo) + ", " + number_text(k.hi) +
               "]");
    if (k.dist == Distribution::kInteger && (k.lo != std::floor(k.lo) || k.hi != std::floor(k.hi)))
      fail(file, k.line, what + ".integer: expected whole-number bounds");
  } else if (dist == "normal") {
    k.dist = Distribution::kNormal;
    if (!numeric)
      fail(file, k.line,
           what + ": normal needs a number key (this one is " + spec.type_text() + ")");
    if (!arg.IsMap() || !arg["mean"] || !arg["sd"])
      fail(file, k.line,
           what + ".normal = " + io::describe(arg) + ": expected {mean: m, sd: s[, lo: a, hi: b]}");
    for (const auto& kv : arg) {
      const std::string f = io::read_key(kv.first, file);
      if (f != "mean" && f != "sd" && f != "lo" && f != "hi")
        fail(file, io::line_of(kv.first),
             what + ".normal: unknown field '" + f + "' (expected mean, sd, lo, hi)");
    }
    k.mean = read_number(arg["mean"], file, what + ".normal.mean");
    k.sd = read_number(arg["sd"], file, what + ".normal.sd");
    // Clipped to lo/hi, by default the key's own range.
    k.lo = arg["lo"] ? read_number(arg["lo"], file, what + ".normal.lo") : spec.range.lo;
    k.hi = arg["hi"] ? read_number(arg["hi"], file, what + ".normal.hi") : spec.range.hi;
    if (!(k.sd > 0) || !std::isfinite(k.mean))
      fail(file, k.line, what + ".normal: expected a finite mean and sd > 0");
    if (!(k.hi > k.lo))
      fail(file, k.line,
           what + ".normal: empty clipping range [" + number_text(k.lo) + ", " + number_text(k.hi) +
               "]");
    // An open end of the key's range cannot be reached by clipping: stay just inside.
    if (!arg["lo"] && spec.range.lo_open) k.lo = std::nextafter(k.lo, k.hi);
    if (!arg["hi"] && spec.range.hi_open) k.hi = std::nextafter(k.hi, k.lo);
  } else if (dist == "choice") {
    k.dist = Distribution::kChoice;
    if (!arg.IsSequence())
      fail(file, k.line, what + ".choice = " + io::describe(arg) + ": expected a list [a, b, ...]");
    for (const auto& v : arg) {
      k.choices.push_back(flow_text(v));
      check_text(file, io::line_of(v), what + ".choice", k.choices.back());
    }
    if (k.choices.empty()) fail(file, k.line, what + ".choice: empty list");
  } else {
    fail(file, k.line,
         what + ": unknown distribution '" + dist +
             "' (expected uniform, normal, integer or choice)");
  }
  return k;
}

// The values a sampled key can take that are checked against the key's range before any run.
std::vector<std::string> probe_values(const SampledKey& k) {
  switch (k.dist) {
    case Distribution::kChoice:
      return k.choices;
    case Distribution::kNormal: {
      std::vector<std::string> v;
      for (double x : {k.lo, k.hi, std::clamp(k.mean, k.lo, k.hi)})
        if (std::isfinite(x)) v.push_back(number_text(x));
      return v;
    }
    case Distribution::kUniform:
    case Distribution::kInteger:
      break;
  }
  return {number_text(k.lo), number_text(k.hi)};
}

}  // namespace

std::int64_t CampaignSpec::grid_size() const {
  std::int64_t n = 1;
  for (const auto& a : grid) n *= static_cast<std::int64_t>(a.values.size());
  return n;
}
std::int64_t CampaignSpec::points() const {
  return grid_size() * std::max<std::int64_t>(samples, 1);
}
std::int64_t CampaignSpec::runs() const { return points() * seeds; }

std::vector<std::string> CampaignSpec::varied_keys() const {
  std::vector<std::string> keys;
  for (const auto& a : grid) keys.push_back(a.key);
  for (const auto& s : sampled) keys.push_back(s.key);
  return keys;
}

namespace {

void check_top_level_keys(const YAML::Node& root, const std::string& file) {
  static const std::set<std::string> known = {"name", "description", "base", "set",
                                              "seed", "seeds",       "grid", "sample"};
  for (const auto& kv : root) {
    const std::string key = io::read_key(kv.first, file);
    if (!known.count(key))
      fail(file, io::line_of(kv.first),
           "unknown campaign key '" + key +
               "' (expected name, description, base, set, seed, seeds, grid, sample)");
  }
}

// name, base (resolved against the campaign file's folder), seed and seeds.
void read_header(const YAML::Node& root, const std::string& file, CampaignSpec* c) {
  c->name =
      root["name"] ? io::read_string(root["name"], file, "name") : fs::path(file).stem().string();
  check_text(file, root["name"] ? io::line_of(root["name"]) : 0, "name", c->name);
  if (!root["base"])
    fail(file, 0, "base: missing: expected the base scenario file (relative to the campaign file)");
  const std::string base = io::read_string(root["base"], file, "base");
  const fs::path bp =
      fs::path(base).is_relative() ? fs::path(file).parent_path() / base : fs::path(base);
  c->base_path = fs::absolute(bp).lexically_normal().string();
  std::error_code ec;
  if (!fs::is_regular_file(c->base_path, ec))
    fail(file, io::line_of(root["base"]),
         "base = '" + base + "': no such scenario file (" + c->base_path +
             (ec ? ": " + ec.message() : std::string()) + ")");
  if (root["seed"]) {
    const YAML::Node n = root["seed"];
    try {
      if (!n.IsScalar() || n.Scalar().empty() || n.Scalar()[0] == '-')
        throw YAML::Exception(YAML::Mark(), "");
      c->seed = n.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      fail(file, io::line_of(n),
           "seed = " + io::describe(n) + ": expected a whole number in [0, 2^64)");
    }
  }
  if (root["seeds"]) c->seeds = read_count(root["seeds"], file, "seeds", 1, kMaxRuns);
}

// The base scenario with the campaign's `set:` overrides; their errors name the campaign file
// and line.
void read_base(const YAML::Node& root, const std::string& file, CampaignSpec* c) {
  std::vector<std::pair<std::string, long>> set_lines;
  if (root["set"]) {
    if (!root["set"].IsMap())
      fail(file, io::line_of(root["set"]), "set: expected a mapping of key: value");
    flatten_sets(root["set"], "", file, &set_lines, &c->base_sets);
  }
  try {
    c->base = scenario::load_scenario(c->base_path);
  } catch (const text::InputError& e) {
    fail(file, io::line_of(root["base"]), std::string("base: ") + e.what());
  }
  for (std::size_t i = 0; i < c->base_sets.size(); ++i) {
    const auto eq = c->base_sets[i].find('=');
    apply(c->base, c->base_sets[i].substr(0, eq), c->base_sets[i].substr(eq + 1), file,
          set_lines[i].second, "set");
  }
  validate_at(c->base, file, root["set"] ? io::line_of(root["set"]) : 0, "set");
}

// The rotor columns runs.csv needs for a run with this scenario, and the content hash of a
// vehicle file a varied `vehicle` value names (the identity covers what the runs fly).
void note_vehicle(const std::string& key, const scenario::Scenario& s, CampaignSpec* c) {
  c->rotor_columns = std::max(c->rotor_columns, s.vehicle.n_rotors());
  if (key != "vehicle" || s.vehicle_file.empty()) return;
  for (const auto& [f, h] : c->vehicle_files)
    if (f == s.vehicle_file) return;
  c->vehicle_files.emplace_back(s.vehicle_file, campaign_id(text::read_text_file(s.vehicle_file)));
}

// A key may be varied once, and never the per-run seed.
class VariedKeys {
 public:
  explicit VariedKeys(const std::string& file) : file_(file) {}
  void add(const std::string& key, long line, const std::string& section) {
    if (!seen_.insert(key).second)
      fail(file_, line, section + ": " + key + ": varied twice (in grid and sample, or repeated)");
    if (key == "seed")
      fail(file_, line,
           section +
               ": seed: the scenario seed is derived per run; vary `seeds:` (replicates) or set "
               "the campaign `seed:`");
  }

 private:
  const std::string& file_;
  std::set<std::string> seen_;
};

// grid: {key: [values]}; every value is applied to a copy of the base so that a bad one fails
// before any run.
void read_grid(const YAML::Node& g, const std::string& file, VariedKeys* varied, CampaignSpec* c) {
  if (!g.IsMap() || g.size() == 0)
    fail(file, io::line_of(g), "grid: expected a mapping of key: [values]");
  double size = 1.0;
  for (const auto& kv : g) {
    GridAxis a;
    a.key = io::read_key(kv.first, file);
    a.line = io::line_of(kv.first);
    varied->add(a.key, a.line, "grid");
    a.values = grid_values(kv.second, a.key, file);
    require_key(c->base, a.key, a.values.front(), file, a.line, "grid");
    for (const auto& v : a.values) {
      scenario::Scenario copy = c->base;
      apply(copy, a.key, v, file, a.line, "grid");
      note_vehicle(a.key, copy, c);
    }
    size *= static_cast<double>(a.values.size());
    if (size > static_cast<double>(kMaxRuns))
      fail(file, a.line, "grid: more than " + std::to_string(kMaxRuns) + " grid points");
    c->grid.push_back(std::move(a));
  }
}

// sample: {samples: N, keys: {key: distribution}}; each distribution's reachable extremes are
// applied to a copy of the base.
void read_sample(const YAML::Node& s, const std::string& file, VariedKeys* varied,
                 CampaignSpec* c) {
  const long line = io::line_of(s);
  if (!s.IsMap()) fail(file, line, "sample: expected {samples: N, keys: {key: distribution, ...}}");
  for (const auto& kv : s) {
    const std::string f = io::read_key(kv.first, file);
    if (f != "samples" && f != "keys")
      fail(file, io::line_of(kv.first),
           "sample: unknown field '" + f + "' (expected samples, keys)");
  }
  if (!s["samples"])
    fail(file, line, "sample: samples: missing: expected the number of random points");
  c->samples = read_count(s["samples"], file, "sample: samples", 1, kMaxRuns);
  const YAML::Node keys = s["keys"];
  if (!keys || !keys.IsMap() || keys.size() == 0)
    fail(file, keys ? io::line_of(keys) : line,
         "sample: keys: expected a mapping of key: distribution");
  for (const auto& kv : keys) {
    const std::string key = io::read_key(kv.first, file);
    const long kline = io::line_of(kv.first);
    varied->add(key, kline, "sample");
    const scenario::KeySpec& spec = require_key(c->base, key, "0", file, kline, "sample");
    SampledKey k = read_sampled(key, kv.second, spec, file);
    k.line = kline;
    for (const auto& v : probe_values(k)) {
      scenario::Scenario copy = c->base;
      apply(copy, key, v, file, kline, "sample");
      note_vehicle(key, copy, c);
    }
    c->sampled.push_back(std::move(k));
  }
}

// The run count within the limit, and the cross-field checks of every grid point (e.g.
// controller.rate_hz with sim.dt_s).
void check_size_and_points(const YAML::Node& root, const std::string& file, const CampaignSpec& c) {
  const double runs = static_cast<double>(c.grid_size()) *
                      static_cast<double>(std::max<std::int64_t>(c.samples, 1)) *
                      static_cast<double>(c.seeds);
  if (runs > static_cast<double>(kMaxRuns))
    fail(file, root["seeds"] ? io::line_of(root["seeds"]) : 0,
         "grid x samples x seeds = " + number_text(runs) + " runs: more than the limit of " +
             std::to_string(kMaxRuns));
  const std::int64_t gsize = c.grid_size();
  if (c.grid.empty() || gsize > kMaxCheckedPoints) return;
  for (std::int64_t g = 0; g < gsize; ++g) {
    RunSpec r = run_spec(c, g * std::max<std::int64_t>(c.samples, 1) * c.seeds);
    scenario::Scenario s = c.base;
    std::string combo;
    for (std::size_t i = 0; i < c.grid.size(); ++i) {
      apply(s, c.grid[i].key, r.values[i], file, c.grid[i].line, "grid");
      combo += (i ? ", " : "") + c.grid[i].key + "=" + r.values[i];
    }
    validate_at(s, file, c.grid.front().line, "grid point " + combo);
  }
}

}  // namespace

CampaignSpec load_campaign(const std::string& path) {
  const YAML::Node root = io::load_yaml_file(path);
  CampaignSpec c;
  c.file = path;
  check_top_level_keys(root, path);
  read_header(root, path, &c);
  read_base(root, path, &c);
  c.rotor_columns = c.base.vehicle.n_rotors();
  VariedKeys varied(path);
  if (root["grid"]) read_grid(root["grid"], path, &varied, &c);
  if (root["sample"]) read_sample(root["sample"], path, &varied, &c);
  check_size_and_points(root, path, c);
  return c;
}

RunSpec run_spec(const CampaignSpec& c, std::int64_t index) {
  RunSpec r;
  r.index = index;
  r.point = index / c.seeds;
  r.replicate = index % c.seeds;
  r.seed = run_seed(c.seed, index);
  const std::int64_t per_grid = std::max<std::int64_t>(c.samples, 1);
  std::int64_t g = r.point / per_grid;
  r.values.resize(c.grid.size() + c.sampled.size());
  for (std::size_t i = c.grid.size(); i-- > 0;) {  // last axis fastest
    const auto n = static_cast<std::int64_t>(c.grid[i].values.size());
    r.values[i] = c.grid[i].values[static_cast<std::size_t>(g % n)];
    g /= n;
  }
  for (std::size_t j = 0; j < c.sampled.size(); ++j)
    r.values[c.grid.size() + j] = sample_value(c.sampled[j], c.seed, r.point, j);
  return r;
}

std::vector<std::string> run_overrides(const CampaignSpec& c, const RunSpec& r) {
  std::vector<std::string> sets = c.base_sets;
  const auto keys = c.varied_keys();
  for (std::size_t i = 0; i < keys.size(); ++i) sets.push_back(keys[i] + "=" + r.values[i]);
  sets.push_back("seed=" + std::to_string(r.seed));
  return sets;
}

scenario::Scenario make_scenario(const CampaignSpec& c, const RunSpec& r) {
  scenario::Scenario s = c.base;
  const auto keys = c.varied_keys();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const long line = i < c.grid.size() ? c.grid[i].line : c.sampled[i - c.grid.size()].line;
    apply(s, keys[i], r.values[i], c.file, line, "run " + std::to_string(r.index));
  }
  s.seed = r.seed;
  validate_at(s, c.file, 0, "run " + std::to_string(r.index));
  return s;
}

std::string identity_yaml(const CampaignSpec& c) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << c.name;
  e << YAML::Key << "base" << YAML::Value << c.base_path;
  e << YAML::Key << "set" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : c.base_sets) e << YAML::DoubleQuoted << s;
  e << YAML::EndSeq;
  e << YAML::Key << "seed" << YAML::Value << c.seed;
  e << YAML::Key << "seeds" << YAML::Value << c.seeds;
  e << YAML::Key << "grid" << YAML::Value << YAML::BeginSeq;
  for (const auto& a : c.grid) {
    e << YAML::BeginMap << YAML::Key << "key" << YAML::Value << a.key << YAML::Key << "values"
      << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& v : a.values) e << YAML::DoubleQuoted << v;
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "samples" << YAML::Value << c.samples;
  e << YAML::Key << "sample" << YAML::Value << YAML::BeginSeq;
  for (const auto& k : c.sampled) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "key" << YAML::Value << k.key;
    switch (k.dist) {
      case Distribution::kUniform:
      case Distribution::kInteger:
        e << YAML::Key << (k.dist == Distribution::kUniform ? "uniform" : "integer") << YAML::Value
          << YAML::Flow << YAML::BeginSeq << number_text(k.lo) << number_text(k.hi) << YAML::EndSeq;
        break;
      case Distribution::kNormal:
        e << YAML::Key << "normal" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
          << "mean" << YAML::Value << number_text(k.mean) << YAML::Key << "sd" << YAML::Value
          << number_text(k.sd) << YAML::Key << "lo" << YAML::Value << number_text(k.lo) << YAML::Key
          << "hi" << YAML::Value << number_text(k.hi) << YAML::EndMap;
        break;
      case Distribution::kChoice:
        e << YAML::Key << "choice" << YAML::Value << YAML::Flow << YAML::BeginSeq;
        for (const auto& v : k.choices) e << YAML::DoubleQuoted << v;
        e << YAML::EndSeq;
        break;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "runs" << YAML::Value << c.runs();
  e << YAML::Key << "rotor_columns" << YAML::Value << c.rotor_columns;
  e << YAML::Key << "vehicle_files" << YAML::Value << YAML::BeginSeq;
  for (const auto& [f, h] : c.vehicle_files)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "file" << YAML::Value << YAML::DoubleQuoted
      << f << YAML::Key << "fnv1a" << YAML::Value << h << YAML::EndMap;
  e << YAML::EndSeq;
  e << YAML::Key << "base_scenario" << YAML::Value << YAML::Literal << scenario::to_yaml(c.base);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string text_problem(const std::string& text) {
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char b = p[i];
    if (b < 0x20 || b == 0x7f) return "a control character at byte " + std::to_string(i + 1);
    if (b < 0x80) {
      ++i;
      continue;
    }
    const std::size_t len = b >= 0xf0 && b < 0xf5   ? 4
                            : b >= 0xe0             ? 3
                            : b >= 0xc2 && b < 0xe0 ? 2
                                                    : 0;
    bool ok = len > 0 && b < 0xf5 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) ok = (p[i + k] & 0xc0) == 0x80;
    if (ok && len == 3 && b == 0xe0) ok = p[i + 1] >= 0xa0;  // overlong
    if (ok && len == 3 && b == 0xed) ok = p[i + 1] < 0xa0;   // surrogates
    if (ok && len == 4 && b == 0xf0) ok = p[i + 1] >= 0x90;  // overlong
    if (ok && len == 4 && b == 0xf4) ok = p[i + 1] < 0x90;   // beyond U+10FFFF
    if (!ok) return "not UTF-8 at byte " + std::to_string(i + 1);
    if (len == 2 && b == 0xc2 && p[i + 1] < 0xa0)
      return "a control character (C1) at byte " + std::to_string(i + 1);
    i += len;
  }
  return "";
}

std::string display_text(const std::string& text) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char b = p[i];
    const bool c1 = b == 0xc2 && i + 1 < text.size() && p[i + 1] >= 0x80 && p[i + 1] < 0xa0;
    if (b < 0x20 || b == 0x7f || c1) {
      const unsigned char v = c1 ? p[++i] : b;
      out += c1 ? "\\u00" : "\\x";
      out += kHex[v >> 4];
      out += kHex[v & 0xf];
    } else {
      out += static_cast<char>(b);
    }
  }
  return out;
}

std::string campaign_id(const std::string& identity) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char ch : identity) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  static const char* const kHex = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = kHex[h & 0xf];
  return out;
}

}  // namespace rotorftc::campaign
