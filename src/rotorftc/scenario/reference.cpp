#include "rotorftc/scenario/reference.hpp"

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

}  // namespace rotorftc::scenario
