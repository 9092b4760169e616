#pragma once
// The scenario key reference as Markdown (docs/scenarios.md embeds it; a test keeps them equal).
#include <string>

namespace rotorftc::scenario {

/// One table row per key: | key | type | unit | default | range | meaning |
std::string key_reference_markdown();

}  // namespace rotorftc::scenario
