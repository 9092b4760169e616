#pragma once
// The scenario key reference as Markdown (docs/scenarios.md embeds it; a test keeps them equal).
#include <string>

namespace rotorftc::scenario {

/// One table row per key: | key | type | unit | default | range | meaning |
std::string key_reference_markdown();

/// The same table as JSON (`rotorftc keys --json`): {"keys": [{"key", "type", "unit",
/// "default", "range", "choices", "description"}, ...], "lists": [{"key", "max_items",
/// "default_items", "description"}, ...]}. "default" is typed (number, integer, bool, string,
/// [x, y, z]; null when it inherits, e.g. a rotor's own coefficient); "range" is {"min", "max",
/// "min_inclusive", "max_inclusive"} with null for an infinite end, or null where a range does
/// not apply (strings, bools, enumerations, which list their "choices").
std::string key_reference_json();

}  // namespace rotorftc::scenario
