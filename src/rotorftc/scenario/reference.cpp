#include "rotorftc/scenario/reference.hpp"

#include <sstream>

#include "rotorftc/scenario/keys.hpp"

namespace rotorftc::scenario {

std::string key_reference_markdown() {
  std::ostringstream os;
  os << "| key | type | unit | default | range | meaning |\n|:---|:---|:---|:---|:---|:---|\n";
  for (const auto& l : scenario_lists())
    os << "| `" << l.path << "` | list | | `[]` | at most 64 items | " << l.description << " |\n";
  for (const auto& k : scenario_keys()) {
    std::string def = k.default_text();
    if (def.empty()) def = "\"\"";
    os << "| `" << k.path << "` | " << k.type_text() << " | " << k.unit << " | `" << def << "` | "
       << k.range_text() << " | " << k.description << " |\n";
  }
  return os.str();
}

}  // namespace rotorftc::scenario
