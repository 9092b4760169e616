#include "rotorftc/scenario/keys.hpp"

#include "rotorftc/io/schema_yaml.hpp"

namespace rotorftc::scenario {

const param::FieldTable<Scenario>& scenario_keys() { return param::field_table<Scenario>(); }

const KeySpec* find_key(const std::string& path, int* index) {
  return scenario_keys().find(path, index);
}

int add_default_item(const KeySpec& k, Scenario& s) {
  if (!k.in_list()) return -1;
  const auto& l = scenario_keys().lists[k.list];
  if (l.size(s) == 0) l.resize(s, 1);
  return 0;
}

std::string default_text(const KeySpec& k) {
  Scenario s;
  const int index = add_default_item(k, s);
  if (k.optional && std::isnan(k.number(s, index))) return "(the vehicle's)";
  YAML::Emitter e;
  e << YAML::Flow << io::get_field(k, s, index);
  return e.c_str();
}

}  // namespace rotorftc::scenario
