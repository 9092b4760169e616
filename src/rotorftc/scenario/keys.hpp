#pragma once
// The scenario's keys: the flattened Scenario::fields() declaration (param/schema.hpp). The
// parser, --set, the resolved scenario.yaml, campaigns, `rotorftc keys` and docs/scenarios.md
// all read this one table.
#include <string>

#include "rotorftc/param/schema.hpp"
#include "rotorftc/scenario/scenario.hpp"

namespace rotorftc::scenario {

using KeySpec = param::Field<Scenario>;
using ListSpec = param::ListField<Scenario>;

/// Every key, in documentation order.
const param::FieldTable<Scenario>& scenario_keys();

/// The key of a concrete path ("faults.0.loss" matches "faults[].loss"), or null; *index
/// receives the list index.
const KeySpec* find_key(const std::string& path, int* index);

/// Default of a key as YAML text (list items: a default item's).
std::string default_text(const KeySpec& k);
/// Gives `s` one item in k's list when k belongs to a list that is empty by default; returns the
/// index to read k at (0 in a list, -1 outside one).
int add_default_item(const KeySpec& k, Scenario& s);

}  // namespace rotorftc::scenario
