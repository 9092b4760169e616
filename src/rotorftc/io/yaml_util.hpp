#pragma once
// Helpers to read YAML with errors that name the file, the line, the key, the value found and
// what was expected.
#include <string>

#include <yaml-cpp/yaml.h>

#include "rotorftc/math/types.hpp"

namespace rotorftc::io {

/// Parses a YAML file; throws InputError (missing, binary, syntax error with its line).
YAML::Node load_yaml_file(const std::string& path);
/// Parses YAML text (for --set values); `origin` names where it came from in messages.
YAML::Node load_yaml_string(const std::string& text, const std::string& origin);

/// 1-based line of a node, 0 when unknown.
long line_of(const YAML::Node& node);

/// Short text of a node for messages ("-1", "[1, 2]", "{...}").
std::string describe(const YAML::Node& node);

/// Readers: throw InputError "file:line: key = value: expected ...".
double read_double(const YAML::Node& n, const std::string& file, const std::string& key);
long read_int(const YAML::Node& n, const std::string& file, const std::string& key);
bool read_bool(const YAML::Node& n, const std::string& file, const std::string& key);
std::string read_string(const YAML::Node& n, const std::string& file, const std::string& key);
Vec3 read_vec3(const YAML::Node& n, const std::string& file, const std::string& key);

/// Text of a mapping key; throws InputError "file:line: (key) = ...: expected a plain key name"
/// for a complex key (a list or a mapping used as a key, `? [a, b]: 1`).
std::string read_key(const YAML::Node& key, const std::string& file);

[[noreturn]] void fail_at(const YAML::Node& n, const std::string& file, const std::string& key,
                          const std::string& expected);

}  // namespace rotorftc::io
