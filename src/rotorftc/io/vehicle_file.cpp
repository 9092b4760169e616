#include "rotorftc/io/vehicle_file.hpp"

#include <sstream>
#include <stdexcept>

#include "rotorftc/text/error.hpp"
#include "rotorftc/text/text_file.hpp"
#include "rotorftc/io/yaml_util.hpp"

namespace rotorftc::io {
namespace {

const param::FieldTable<model::VehicleParams>& table() {
  return param::field_table<model::VehicleParams>();
}

std::string normalise_unit(const std::string& u) {
  std::string out;
  for (char c : u)
    if (c != ' ' && c != '*' && c != '.') out += c;
  return out == "1" ? "" : out;
}

/// The declared unit of a top-level vehicle key, or null when there is no such key.
const std::string* declared_unit(const std::string& key) {
  if (const auto* l = table().find_list(key)) return &l->unit;
  int index = -1;
  if (const auto* f = table().find(key, &index); f != nullptr && index < 0) return &f->unit;
  return nullptr;
}

[[noreturn]] void reject_old_form(const YAML::Node& root, const std::string& file) {
  double l = 0.0;
  const YAML::Node a = root["arm_length_m"];
  const YAML::Node v = a.IsMap() ? a["value"] : a;
  std::ostringstream os;
  os << "arm_length_m: the old vehicle form (one arm length, the \"+\" layout) is no longer read; "
        "replace it with the rotor geometry, e.g. for the \"+\" layout:\n"
        "rotors:\n  value:\n";
  const std::string ls = yaml_number(v, &l) ? param::format_number(l) : "L";
  os << "    - {position_m: [0.0, " << ls << ", 0.0], spin: ccw}   # 1 right\n"
     << "    - {position_m: [0.0, -" << ls << ", 0.0], spin: ccw}  # 2 left\n"
     << "    - {position_m: [" << ls << ", 0.0, 0.0], spin: cw}    # 3 front\n"
     << "    - {position_m: [-" << ls << ", 0.0, 0.0], spin: cw}   # 4 rear\n"
     << "  unit: m\n  provenance: \"...\"\n(docs/file-formats.md)";
  long line = 0;
  for (const auto& kv : root)
    if (kv.first.IsScalar() && kv.first.Scalar() == "arm_length_m") line = line_of(kv.first);
  throw text::InputError(text::located(file, line, os.str()));
}

}  // namespace

void apply_vehicle_value(model::VehicleParams& p, const std::string& key, const YAML::Node& value,
                         const Origin& origin) {
  OriginMap unused;
  SchemaApplier<model::VehicleParams>(table(), p, origin.file, nullptr,
                                      "see docs/file-formats.md for the vehicle keys")
      .value(key, value, YAML::Node());
  (void)unused;
}

void validate_vehicle(const model::VehicleParams& p, const std::string& prefix,
                      const OriginMap& origins, const std::string& fallback_origin) {
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    const std::string key = msg.substr(0, msg.find_first_of(" ["));
    auto it = origins.find(prefix + key);
    // A rotor's key: the list's origin when the item's own is unknown.
    if (it == origins.end()) it = origins.find(prefix + key.substr(0, key.find('.')));
    const std::string where = it != origins.end() ? it->second.where() : fallback_origin;
    throw text::InputError(where + ": " + prefix + msg);
  }
}

model::VehicleParams parse_vehicle(const YAML::Node& root, const std::string& file) {
  if (root["arm_length_m"] && !root["rotors"]) reject_old_form(root, file);
  model::VehicleParams p;
  OriginMap origins;
  std::string keys;
  for (const auto& f : table().fields)
    if (!f.in_list()) keys += (keys.empty() ? "" : ", ") + f.path;
  for (const auto& l : table().lists) keys += ", " + l.path;
  SchemaApplier<model::VehicleParams> apply(table(), p, file, &origins,
                                            "expected one of: " + keys + " (docs/file-formats.md)");
  for (const auto& kv : root) {
    const Origin at{file, line_of(kv.first)};
    const std::string key = key_text(kv.first, at);
    const std::string* unit = declared_unit(key);
    if (unit == nullptr) {
      apply.value(key, kv.second, kv.first);  // throws: unknown key, with a suggestion
      continue;
    }
    YAML::Node value = kv.second;
    if (value.IsMap()) {
      for (const auto& f : value) {
        const std::string fk = key_text(f.first, at);
        if (fk != "value" && fk != "unit" && fk != "provenance")
          throw text::InputError(text::located(
              file, line_of(f.first),
              key + ": unknown field '" + fk + "', expected value, unit or provenance"));
      }
      if (const YAML::Node u = value["unit"]) {
        if (!u.IsScalar() || normalise_unit(u.Scalar()) != normalise_unit(*unit))
          throw text::InputError(text::located(file, line_of(u),
                                               key + ".unit = " + describe(u) + ": expected '" +
                                                   (unit->empty() ? "1" : *unit) + "'"));
      }
      if (!value["value"])
        throw text::InputError(
            text::located(file, line_of(value), key + ": missing field 'value'"));
      value = value["value"];
    }
    apply.value(key, value, kv.first);
  }
  validate_vehicle(p, "", origins, file);
  return p;
}

model::VehicleParams load_vehicle_file(const std::string& path) {
  return parse_vehicle(load_yaml_file(path), path);
}

std::string vehicle_yaml(const model::VehicleParams& p, const std::string& provenance) {
  return vehicle_yaml(p, [&](const std::string&) { return provenance; });
}

std::string vehicle_yaml(const model::VehicleParams& p,
                         const std::function<std::string(const std::string&)>& provenance_of,
                         const std::string& header) {
  const YAML::Node tree = to_yaml_tree(table(), p);
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : tree) {
    const std::string key = kv.first.Scalar();
    if (key == "name") {
      out[key] = kv.second;
      continue;
    }
    YAML::Node entry(YAML::NodeType::Map);
    entry["value"] = kv.second;
    const std::string* unit = declared_unit(key);
    entry["unit"] = unit == nullptr || unit->empty() ? std::string("1") : *unit;
    entry["provenance"] = provenance_of(key);
    out[key] = entry;
  }
  YAML::Emitter e;
  e << out;
  std::string text;
  for (std::string_view line : text::split(header, '\n')) text += "# " + std::string(line) + "\n";
  return text + e.c_str() + "\n";
}

}  // namespace rotorftc::io
