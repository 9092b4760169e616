#pragma once
// The registry of scenario keys: one entry per key with its type, unit, range and meaning. The
// parser, --set, the resolved scenario.yaml, campaigns and docs/scenarios.md all use it.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "rotorftc/scenario/scenario.hpp"

namespace rotorftc::scenario {

enum class KeyType { kNumber, kInteger, kBool, kString, kVec3, kEnum };

/// Where a value came from, for messages ("file.yaml:12" or "--set x=1").
struct Origin {
  std::string file;
  long line = 0;
  std::string where() const;
};

struct KeySpec {
  std::string path;          // dotted; list items as "faults[].loss"
  KeyType type = KeyType::kNumber;
  std::string unit;          // "" for none
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;  // (lo, hi) versus [lo, hi]
  std::vector<std::string> choices;       // kEnum
  std::string description;
  // index is the list item for "[]" keys, -1 otherwise.
  std::function<void(Scenario&, int index, const YAML::Node&, const Origin&)> set;
  std::function<YAML::Node(const Scenario&, int index)> get;

  bool is_list_item() const { return path.find("[]") != std::string::npos; }
  std::string type_text() const;   // "number", "integer", "bool", "string", "[x, y, z]", "a | b"
  std::string range_text() const;  // "[0, 1]", "(0, inf)", "a | b", "" for strings
  std::string default_text() const;  // from a default Scenario
};

/// Every key, in documentation order.
const std::vector<KeySpec>& scenario_keys();

/// Looks up a key by its concrete path ("faults.0.loss" matches "faults[].loss"); returns null
/// when there is none. *index receives the list index.
const KeySpec* find_key(const std::string& path, int* index);

/// Lists, which hold items of several keys.
struct ListSpec {
  std::string path;  // "faults"
  std::string description;
};
const std::vector<ListSpec>& scenario_lists();

}  // namespace rotorftc::scenario
