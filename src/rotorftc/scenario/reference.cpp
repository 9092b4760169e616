#include "rotorftc/scenario/reference.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rotorftc/scenario/keys.hpp"

namespace rotorftc::scenario {

std::string key_reference_markdown() {
  std::ostringstream os;
  os << "| key | type | unit | default | range | meaning |\n|:---|:---|:---|:---|:---|:---|\n";
  const Scenario def;
  for (const auto& l : scenario_keys().lists)
    os << "| `" << l.path << "` | list | | " << l.size(def) << " items | at most " << l.max_items
       << " items | " << l.doc << " |\n";
  for (const auto& k : scenario_keys().fields) {
    std::string d = default_text(k);
    if (d.empty()) d = "\"\"";
    os << "| `" << k.path << "` | " << k.type_text() << " | " << k.unit << " | `" << d << "` | "
       << k.range_text() << " | " << k.doc << " |\n";
  }
  return os.str();
}

namespace {

nlohmann::ordered_json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json default_value(const KeySpec& k) {
  Scenario s;
  const int index = add_default_item(k, s);
  switch (k.kind) {
    case param::Kind::kNumber:
      return finite_or_null(k.number(s, index));
    case param::Kind::kInteger:
      return k.get_integer(s, index);
    case param::Kind::kIndex:
      return k.get_integer(s, index) + 1;
    case param::Kind::kBool:
      return k.flag(s, index);
    case param::Kind::kString:
      return k.text(s, index);
    case param::Kind::kVec3: {
      const Vec3& v = k.vec3(s, index);
      return {finite_or_null(v.x()), finite_or_null(v.y()), finite_or_null(v.z())};
    }
    case param::Kind::kEnum:
      return k.choices[static_cast<std::size_t>(k.get_integer(s, index))];
  }
  return nullptr;
}

}  // namespace

std::string key_reference_json() {
  nlohmann::ordered_json keys = nlohmann::ordered_json::array();
  for (const auto& k : scenario_keys().fields) {
    nlohmann::ordered_json j;
    j["key"] = k.path;
    j["type"] = k.type_text();
    j["unit"] = k.unit;
    j["default"] = default_value(k);
    const bool ranged = k.kind == param::Kind::kNumber || k.kind == param::Kind::kInteger ||
                        k.kind == param::Kind::kIndex || k.kind == param::Kind::kVec3;
    j["range"] = ranged ? nlohmann::ordered_json{{"min", finite_or_null(k.range.lo)},
                                         {"max", finite_or_null(k.range.hi)},
                                         {"min_inclusive", !k.range.lo_open},
                                         {"max_inclusive", !k.range.hi_open}}
                        : nlohmann::ordered_json(nullptr);
    if (k.kind == param::Kind::kEnum)
      j["choices"] = k.choices;
    else if (k.kind == param::Kind::kBool)
      j["choices"] = {true, false};
    j["description"] = k.doc;
    keys.push_back(std::move(j));
  }
  nlohmann::ordered_json lists = nlohmann::ordered_json::array();
  const Scenario def;
  for (const auto& l : scenario_keys().lists)
    lists.push_back({{"key", l.path},
                     {"max_items", l.max_items},
                     {"default_items", l.size(def)},
                     {"description", l.doc}});
  return nlohmann::ordered_json{{"keys", keys}, {"lists", lists}}.dump(2) + "\n";
}

}  // namespace rotorftc::scenario
