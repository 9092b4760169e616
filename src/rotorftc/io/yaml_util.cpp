#include "rotorftc/io/yaml_util.hpp"

#include <cmath>
#include <map>
#include <set>
#include <string>

#include "rotorftc/text/error.hpp"
#include "rotorftc/text/text_file.hpp"

namespace rotorftc::io {

namespace {

// A string for a message, with its NUL characters shown as \0 (a message is a C string too).
std::string visible(const std::string& s) {
  std::string out;
  for (const char c : s) out += c == '\0' ? std::string("\\0") : std::string(1, c);
  return out.size() > 60 ? out.substr(0, 57) + "..." : out;
}

// What YAML::Load accepts but rotorftc must not: a key twice in one mapping (the first would be
// silently dropped or kept, depending on the reader), and a NUL character in a string (a path or
// a name ends there in every C interface, so "s500.yaml\0junk" would load s500.yaml). Each
// mapping and list is visited once, however many aliases name it.
class Checker {
 public:
  explicit Checker(std::string origin) : origin_(std::move(origin)) {}

  void node(const YAML::Node& n, const std::string& path) {
    if (n.IsScalar()) return scalar(n, path);
    if (!n.IsMap() && !n.IsSequence()) return;
    if (!seen_.insert(n.Mark().pos).second) return;  // an alias of a node already checked
    if (n.IsSequence()) {
      std::size_t i = 0;
      for (const auto& item : n) node(item, path + "[" + std::to_string(i++) + "]");
      return;
    }
    std::map<std::string, long> lines;  // key -> line of its first appearance
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) continue;  // refused by read_key where it is read
      const std::string& key = kv.first.Scalar();
      const std::string sub = path.empty() ? key : path + "." + key;
      scalar(kv.first, sub + " (key)");
      const auto [it, fresh] = lines.emplace(key, line_of(kv.first));
      if (!fresh)
        throw text::InputError(text::located(
            origin_, line_of(kv.first),
            "key '" + visible(sub) + "' appears twice in one mapping (lines " +
                std::to_string(it->second) + " and " + std::to_string(line_of(kv.first)) +
                "): expected each key once; remove one of them"));
      node(kv.second, sub);
    }
  }

 private:
  void scalar(const YAML::Node& n, const std::string& path) const {
    const std::string& s = n.Scalar();
    if (s.find('\0') == std::string::npos) return;
    throw text::InputError(
        text::located(origin_, line_of(n),
                      (path.empty() ? std::string("value") : visible(path)) + " = '" + visible(s) +
                          "': a NUL character (\\0) in a string: expected text without "
                          "NUL characters"));
  }

  std::string origin_;
  std::set<std::size_t> seen_;
};

}  // namespace

YAML::Node load_yaml_string(const std::string& text, const std::string& origin) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw text::InputError(text::located(origin, e.mark.is_null() ? 0 : e.mark.line + 1,
                                         "YAML syntax error: " + e.msg));
  }
  Checker(origin).node(n, "");
  return n;
}

YAML::Node load_yaml_file(const std::string& path) {
  const std::string text = text::read_text_file(path);
  YAML::Node n = load_yaml_string(text, path);
  if (!n || n.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!n.IsMap())
    throw text::InputError(
        text::located(path, line_of(n), "expected a YAML mapping of key: value at the top"));
  return n;
}

long line_of(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark m = node.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "(empty)";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  YAML::Emitter e;
  e << YAML::Flow << n;
  std::string s = e.c_str();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

void fail_at(const YAML::Node& n, const std::string& file, const std::string& key,
             const std::string& expected) {
  throw text::InputError(
      text::located(file, line_of(n), key + " = " + describe(n) + ": expected " + expected));
}

double read_double(const YAML::Node& n, const std::string& file, const std::string& key) {
  double v = 0.0;
  if (!n.IsScalar()) fail_at(n, file, key, "a number");
  const std::string& s = n.Scalar();
  if (s == ".inf" || s == "inf" || s == "+.inf") return INFINITY;
  if (s == "-.inf" || s == "-inf") return -INFINITY;
  if (!text::parse_finite_double(s, &v)) fail_at(n, file, key, "a finite number");
  return v;
}

long read_int(const YAML::Node& n, const std::string& file, const std::string& key) {
  const double v = read_double(n, file, key);
  if (v != std::floor(v) || std::fabs(v) > 1e15) fail_at(n, file, key, "an integer");
  return static_cast<long>(v);
}

bool read_bool(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "False" || s == "no" || s == "off") return false;
  }
  fail_at(n, file, key, "true or false");
}

std::string read_key(const YAML::Node& k, const std::string& file) {
  if (!k.IsScalar()) fail_at(k, file, "(key)", "a plain key name");
  return k.Scalar();
}

std::string read_string(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (!n.IsScalar()) fail_at(n, file, key, "a string");
  return n.Scalar();
}

Vec3 read_vec3(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (!n.IsSequence() || n.size() != 3) fail_at(n, file, key, "a list of 3 numbers [a, b, c]");
  Vec3 v;
  for (std::size_t i = 0; i < 3; ++i)
    v[static_cast<int>(i)] = read_double(n[i], file, key + "[" + std::to_string(i) + "]");
  return v;
}

}  // namespace rotorftc::io
