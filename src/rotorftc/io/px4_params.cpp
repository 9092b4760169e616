#include "rotorftc/io/px4_params.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "rotorftc/io/vehicle_file.hpp"
#include "rotorftc/io/yaml_util.hpp"
#include "rotorftc/param/schema.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/text/text_file.hpp"

namespace rotorftc::io {
namespace {

constexpr double kRpmPerRadps = 60.0 / (2.0 * std::numbers::pi);
// PX4's defaults for a parameter the file does not hold (control_allocator/module.yaml).
constexpr double kPx4DefaultCt = 6.5;
constexpr double kPx4DefaultKm = 0.05;

std::string num(double v) { return param::format_number(v); }

std::vector<std::string_view> fields_of(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

/// The PX4 parameters of a conversion, with where each value came from.
class Px4Source {
 public:
  Px4Source(const std::map<std::string, Px4Param>& px4, const std::string& path)
      : px4_(px4), path_(path) {}
  bool has(const std::string& name) const { return px4_.count(name) != 0; }
  double get(const std::string& name) const { return px4_.at(name).value; }
  /// The value, or `fallback` (noted as PX4's default) when the file does not hold it.
  double get_or(const std::string& name, double fallback, std::string* note) const {
    const auto it = px4_.find(name);
    if (it != px4_.end()) {
      *note += (note->empty() ? "" : ", ") + name + " = " + num(it->second.value) + " (" +
               at(name) + ")";
      return it->second.value;
    }
    *note += (note->empty() ? "" : ", ") + name + " = " + num(fallback) +
             " (PX4's default, not in " + path_ + ")";
    return fallback;
  }
  double required(const std::string& name, const std::string& what) const {
    const auto it = px4_.find(name);
    if (it == px4_.end())
      throw text::InputError(text::located(path_, 0, "no " + name + "; expected " + what));
    return it->second.value;
  }
  long line(const std::string& name) const {
    const auto it = px4_.find(name);
    return it == px4_.end() ? 0 : it->second.line;
  }
  std::string at(const std::string& name) const {
    return path_ + ":" + std::to_string(px4_.at(name).line);
  }
  [[noreturn]] void fail(const std::string& name, const std::string& why) const {
    throw text::InputError(
        text::located(path_, px4_.count(name) ? px4_.at(name).line : 0,
                      name + (px4_.count(name) ? " = " + num(get(name)) : "") + ": " + why));
  }
  const std::string& path() const { return path_; }

 private:
  const std::map<std::string, Px4Param>& px4_;
  std::string path_;
};

/// A props value (plain or {value, unit, provenance}) as a number, or NaN when absent.
double props_number(const YAML::Node& props, const std::string& key, const std::string& path) {
  const YAML::Node n = props[key];
  if (!n) return std::nan("");
  const YAML::Node v = n.IsMap() ? n["value"] : n;
  double out = 0.0;
  if (!v || !yaml_number(v, &out) || !std::isfinite(out))
    throw text::InputError(
        text::located(path, line_of(n), key + " = " + describe(v) + ": expected a number"));
  return out;
}

/// Omega_max (or min) of rotor i: the keys YAML's, else SIM_GZ_EC_MAXi (MINi) in rad/s, else
/// `fallback` (NaN: none, an error for the maximum).
double rotor_speed(const Px4Source& src, const std::string& gz, double props_rpm, double fallback,
                   std::string* note) {
  if (std::isfinite(props_rpm)) {
    *note = "the vehicle keys' value";
    return props_rpm;
  }
  if (src.has(gz)) {
    *note = gz + " = " + num(src.get(gz)) + " rad/s (" + src.at(gz) + ")";
    return src.get(gz) * kRpmPerRadps;
  }
  *note = "rotorftc's default";
  return fallback;
}

struct RotorFromPx4 {
  Vec3 position_m, axis;
  double b = 0.0, d = 0.0, speed_max_rpm = 0.0, speed_min_rpm = 0.0;
  bool ccw = true;
  std::string provenance, max_note, min_note;
};

RotorFromPx4 px4_rotor(const Px4Source& src, int i, double props_max_rpm, double props_min_rpm) {
  const std::string p = "CA_ROTOR" + std::to_string(i) + "_";
  RotorFromPx4 r;
  std::string note;
  const double px = src.required(p + "PX", "the rotor's x position (m, FRD)");
  const double py = src.required(p + "PY", "the rotor's y position (m, FRD)");
  note = p + "PX/PY (" + src.at(p + "PX") + ", " + src.at(p + "PY") + ")";
  const double pz = src.get_or(p + "PZ", 0.0, &note);
  r.position_m = Vec3(px, py, pz);
  const double ax = src.get_or(p + "AX", 0.0, &note);
  const double ay = src.get_or(p + "AY", 0.0, &note);
  const double az = src.get_or(p + "AZ", -1.0, &note);
  const Vec3 axis(ax, ay, az);
  if (!(axis.norm() > 1e-6))
    src.fail(src.has(p + "AZ") ? p + "AZ" : p + "AX",
             "the thrust axis [" + num(ax) + ", " + num(ay) + ", " + num(az) +
                 "] has no direction; expected a non-zero vector (PX4 ignores such a rotor)");
  r.axis = axis / axis.norm();
  const double ct = src.get_or(p + "CT", kPx4DefaultCt, &note);
  if (!(ct > 0.0)) src.fail(p + "CT", "expected a thrust coefficient > 0 N (thrust = CT u^2)");
  const double km = src.get_or(p + "KM", kPx4DefaultKm, &note);
  if (km == 0.0 || !(std::abs(km) <= 1.0))
    src.fail(p + "KM",
             "expected a moment coefficient in [-1, 1] other than 0 (> 0: ccw rotor, < 0: cw)");
  const std::string gz_max = "SIM_GZ_EC_MAX" + std::to_string(i + 1);
  r.speed_max_rpm = rotor_speed(src, gz_max, props_max_rpm, std::nan(""), &r.max_note);
  if (!(r.speed_max_rpm > 0.0 && r.speed_max_rpm < 1e6))
    throw text::InputError(text::located(
        src.path(), src.line(gz_max),
        "rotor " + std::to_string(i) + ": rotor speed at full command " +
            (std::isnan(r.speed_max_rpm) ? std::string("unknown") : num(r.speed_max_rpm) + " rpm") +
            "; give rotor_speed_max_rpm in the vehicle keys (the speed at u = 1, in (0, 1e6) "
            "rpm) or " +
            gz_max + " (rad/s) in the parameter file"));
  r.speed_min_rpm =
      rotor_speed(src, "SIM_GZ_EC_MIN" + std::to_string(i + 1), props_min_rpm, 0.0, &r.min_note);
  r.b = ct / (r.speed_max_rpm * r.speed_max_rpm);
  r.d = std::abs(km) * r.b;
  r.ccw = km > 0.0;
  r.provenance = note + ", Omega_max from " + r.max_note + "; b = CT / Omega_max^2, d = |KM| b";
  return r;
}

YAML::Node seq3(const Vec3& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int k = 0; k < 3; ++k) n.push_back(v[k]);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

/// The rotors block: a key per rotor only where it differs from the vehicle-wide value.
YAML::Node rotors_node(const std::vector<RotorFromPx4>& rotors) {
  YAML::Node list(YAML::NodeType::Sequence);
  const RotorFromPx4& r0 = rotors.front();
  for (const auto& r : rotors) {
    YAML::Node item(YAML::NodeType::Map);
    item["position_m"] = seq3(r.position_m);
    item["spin"] = r.ccw ? "ccw" : "cw";
    if ((r.axis - Vec3(0.0, 0.0, -1.0)).norm() > 0.0) item["axis"] = seq3(r.axis);
    if (r.b != r0.b) item["thrust_coeff_N_per_rpm2"] = r.b;
    if (r.d != r0.d) item["torque_coeff_Nm_per_rpm2"] = r.d;
    if (r.speed_max_rpm != r0.speed_max_rpm) item["speed_max_rpm"] = r.speed_max_rpm;
    if (r.speed_min_rpm != r0.speed_min_rpm) item["speed_min_rpm"] = r.speed_min_rpm;
    item.SetStyle(YAML::EmitterStyle::Flow);
    list.push_back(item);
  }
  return list;
}

const char* const kFromPx4[] = {"rotors", "thrust_coeff_N_per_rpm2", "torque_coeff_Nm_per_rpm2"};

/// The props mapping, checked: a mapping, without the keys the parameter file decides.
void check_props(const YAML::Node& props, const std::string& path) {
  if (!props || props.IsNull()) return;
  if (!props.IsMap())
    throw text::InputError(
        text::located(path, line_of(props),
                      "expected a mapping of vehicle keys (mass_kg, inertia_kgm2, "
                      "rotor_speed_max_rpm, motor_bandwidth_radps, ...)"));
  for (const auto& kv : props)
    for (const char* k : kFromPx4)
      if (kv.first.IsScalar() && kv.first.Scalar() == k)
        throw text::InputError(text::located(
            path, line_of(kv.first),
            std::string(k) + ": comes from the PX4 parameter file (CA_ROTORi_PX/PY/PZ, "
                             "_AX/_AY/_AZ, _CT, _KM); remove it from the vehicle-keys YAML"));
}

std::string props_provenance(const YAML::Node& n, const std::string& path) {
  if (n.IsMap() && n["provenance"] && n["provenance"].IsScalar())
    return n["provenance"].Scalar() + " (" + path + ":" + std::to_string(line_of(n)) + ")";
  return path + ":" + std::to_string(line_of(n));
}

}  // namespace

std::map<std::string, Px4Param> parse_px4_params(const std::string& text, const std::string& path) {
  std::map<std::string, Px4Param> out;
  long lineno = 0;
  for (std::string_view raw : text::split(text, '\n')) {
    ++lineno;
    const std::string_view line = text::trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const auto f = fields_of(line);
    if (f.size() != 5)
      throw text::InputError(
          text::located(path, lineno,
                        "'" + std::string(line) + "': " + std::to_string(f.size()) +
                            " fields, expected 5: VEHICLE_ID COMPONENT_ID NAME VALUE TYPE "
                            "(QGroundControl's parameter file)"));
    const std::string name(f[2]);
    double value = 0.0;
    if (!text::parse_finite_double(f[3], &value))
      throw text::InputError(text::located(
          path, lineno, name + " = '" + std::string(f[3]) + "': expected a finite number"));
    const auto [it, fresh] = out.emplace(name, Px4Param{value, lineno});
    if (!fresh)
      throw text::InputError(text::located(path, lineno,
                                           name + " is given twice (lines " +
                                               std::to_string(it->second.line) + " and " +
                                               std::to_string(lineno) + "); expected it once"));
  }
  if (out.empty())
    throw text::InputError(
        text::located(path, 0, "no parameters; expected QGroundControl's parameter file"));
  return out;
}

std::map<std::string, Px4Param> read_px4_params(const std::string& path) {
  return parse_px4_params(text::read_text_file(path), path);
}

Px4Vehicle vehicle_from_px4(const std::map<std::string, Px4Param>& px4,
                            const std::string& params_path, const YAML::Node& props,
                            const std::string& props_path, const std::string& name) {
  check_props(props, props_path);
  const Px4Source src(px4, params_path);
  const double count = src.required("CA_ROTOR_COUNT", "the number of rotors (1 to 8)");
  if (count != std::floor(count) || count < 1 || count > kMaxRotors)
    src.fail("CA_ROTOR_COUNT",
             "expected a whole number of rotors from 1 to " + std::to_string(kMaxRotors));
  for (const char* k : {"mass_kg", "inertia_kgm2"})
    if (!props || !props.IsMap() || !props[k])
      throw text::InputError(text::located(
          props_path.empty() ? src.path() : props_path, 0,
          std::string("no ") + k + "; expected it among the vehicle keys (--keys FILE or --set " +
              k + "=...): a PX4 parameter file holds no mass or inertia"));
  const double max_rpm = props_number(props, "rotor_speed_max_rpm", props_path);
  const double min_rpm = props_number(props, "rotor_speed_min_rpm", props_path);
  std::vector<RotorFromPx4> rotors;
  for (int i = 0; i < static_cast<int>(count); ++i)
    rotors.push_back(px4_rotor(src, i, max_rpm, min_rpm));

  YAML::Node doc(YAML::NodeType::Map);
  Px4Vehicle out;
  if (props && props.IsMap())
    for (const auto& kv : props) {
      doc[kv.first.Scalar()] = kv.second;
      out.provenance[kv.first.Scalar()] = props_provenance(kv.second, props_path);
    }
  if (!name.empty()) doc["name"] = name;
  const RotorFromPx4& r0 = rotors.front();
  doc["thrust_coeff_N_per_rpm2"] = r0.b;
  doc["torque_coeff_Nm_per_rpm2"] = r0.d;
  if (!doc["rotor_speed_max_rpm"]) doc["rotor_speed_max_rpm"] = r0.speed_max_rpm;
  if (!doc["rotor_speed_min_rpm"]) doc["rotor_speed_min_rpm"] = r0.speed_min_rpm;
  doc["rotors"] = rotors_node(rotors);
  std::string rotor_notes;
  for (std::size_t i = 0; i < rotors.size(); ++i)
    rotor_notes += (i ? "; " : "") + std::string("rotor ") + std::to_string(i + 1) +
                   " = PX4 rotor " + std::to_string(i) + ": " + rotors[i].provenance;
  const std::string from_px4 = "PX4 parameter file " + params_path;
  out.provenance["rotors"] = from_px4 + ", CA_ROTOR_COUNT = " + num(count) + " (" +
                             src.at("CA_ROTOR_COUNT") + "); " + rotor_notes;
  out.provenance["thrust_coeff_N_per_rpm2"] = from_px4 + ": rotor 1's b = CT / Omega_max^2";
  out.provenance["torque_coeff_Nm_per_rpm2"] = from_px4 + ": rotor 1's d = |KM| b";
  if (!out.provenance.count("rotor_speed_max_rpm"))
    out.provenance["rotor_speed_max_rpm"] = from_px4 + ": rotor 1's, " + r0.max_note;
  if (!out.provenance.count("rotor_speed_min_rpm"))
    out.provenance["rotor_speed_min_rpm"] = from_px4 + ": rotor 1's, " + r0.min_note;
  if (!name.empty()) out.provenance["name"] = "--name";
  out.params = parse_vehicle(doc, props_path.empty() ? params_path : props_path);
  out.yaml = vehicle_yaml(out.params, [&](const std::string& key) {
    const auto it = out.provenance.find(key);
    return it != out.provenance.end() ? it->second
                                      : std::string("rotorftc's default (in neither ") +
                                            params_path + " nor " + props_path + ")";
  });
  return out;
}

}  // namespace rotorftc::io
