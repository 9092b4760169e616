#pragma once
// YAML for the parameter schema (param/schema.hpp): reading a value into a field with its
// declared type and range, writing it back in shortest round-trip form, and applying a whole
// YAML mapping to a root struct (sections, lists, unknown keys with a "did you mean"). Scenario
// files, --set, vehicle files and vehicle overrides all go through here, so they give the same
// messages: "FILE:LINE: key = value: expected ...".
#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>

#include "rotorftc/text/error.hpp"
#include "rotorftc/text/text_file.hpp"
#include "rotorftc/io/yaml_util.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::io {

/// Where a value came from, for messages ("file.yaml:12" or "--set x=1").
struct Origin {
  std::string file;
  long line = 0;
  std::string where() const { return line > 0 ? file + ":" + std::to_string(line) : file; }
};

/// Concrete key ("faults.0.loss") -> where its value was last set.
using OriginMap = std::map<std::string, Origin>;

[[noreturn]] inline void fail_value(const Origin& o, const std::string& key, const YAML::Node& n,
                                    const std::string& expected) {
  throw text::InputError(o.where() + ": " + key + " = " + describe(n) + ": expected " + expected);
}

/// A YAML scalar as a number: finite decimal, or .inf / -.inf. False when it is neither.
inline bool yaml_number(const YAML::Node& n, double* v) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  if (s == ".inf" || s == "inf" || s == "+.inf") {
    *v = param::kInf;
    return true;
  }
  if (s == "-.inf" || s == "-inf") {
    *v = -param::kInf;
    return true;
  }
  return text::parse_finite_double(s, v);
}

/// Shortest round-trip YAML scalar of a double (".inf" for infinities).
inline YAML::Node number_node(double v) {
  if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return YAML::Node(std::string(buf, r.ptr));
}

/// Reads `n` into field `f` of `root` (list item `index`), checking type and range.
template <class Root>
void set_field(const param::Field<Root>& f, Root& root, int index, const YAML::Node& n,
               const std::string& key, const Origin& o) {
  using param::Kind;
  auto number_in_range = [&](const YAML::Node& x, const std::string& k) {
    double v = 0.0;
    if (!yaml_number(x, &v) || !f.range.contains(v)) fail_value(o, k, x, f.expected_text());
    return v;
  };
  switch (f.kind) {
    case Kind::kNumber:
      f.number(root, index) = number_in_range(n, key);
      return;
    case Kind::kInteger:
    case Kind::kIndex: {
      const double v = number_in_range(n, key);
      if (v != std::floor(v) || std::fabs(v) > 9e15) fail_value(o, key, n, f.expected_text());
      f.set_integer(root, index, static_cast<long long>(v) - (f.kind == Kind::kIndex ? 1 : 0));
      return;
    }
    case Kind::kBool:
      if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false")) {
        f.flag(root, index) = n.Scalar() == "true";
        return;
      }
      fail_value(o, key, n, f.expected_text());
    case Kind::kString:
      if (!n.IsScalar()) fail_value(o, key, n, f.expected_text());
      f.text(root, index) = n.Scalar();
      return;
    case Kind::kVec3: {
      if (!n.IsSequence() || n.size() != 3) fail_value(o, key, n, f.expected_text());
      Vec3 v;
      for (std::size_t j = 0; j < 3; ++j)
        v[static_cast<int>(j)] = number_in_range(n[j], key + "[" + std::to_string(j) + "]");
      f.vec3(root, index) = v;
      return;
    }
    case Kind::kEnum:
      if (n.IsScalar())
        for (std::size_t k = 0; k < f.choices.size(); ++k)
          if (n.Scalar() == f.choices[k]) {
            f.set_integer(root, index, static_cast<long long>(k));
            return;
          }
      fail_value(o, key, n, f.expected_text());
  }
}

/// The field's value as YAML (numbers in shortest round-trip form).
template <class Root>
YAML::Node get_field(const param::Field<Root>& f, const Root& root, int index) {
  using param::Kind;
  Root& r = const_cast<Root&>(root);
  switch (f.kind) {
    case Kind::kNumber:
      return number_node(f.number(r, index));
    case Kind::kInteger:
      return YAML::Node(f.get_integer(root, index));
    case Kind::kIndex:
      return YAML::Node(f.get_integer(root, index) + 1);
    case Kind::kBool:
      return YAML::Node(f.flag(r, index) ? "true" : "false");
    case Kind::kString:
      return YAML::Node(f.text(r, index));
    case Kind::kVec3: {
      YAML::Node n(YAML::NodeType::Sequence);
      const Vec3& v = f.vec3(r, index);
      for (int k = 0; k < 3; ++k) n.push_back(number_node(v[k]));
      n.SetStyle(YAML::EmitterStyle::Flow);
      return n;
    }
    case Kind::kEnum:
      return YAML::Node(f.choices[static_cast<std::size_t>(f.get_integer(root, index))]);
  }
  return YAML::Node();
}

std::size_t edit_distance(const std::string& a, const std::string& b);

/// "; did you mean 'x'?" for the closest of `candidates`, or `otherwise`.
std::string suggestion(const std::string& path, const std::vector<std::string>& candidates,
                       const std::string& otherwise);

/// Key text of a YAML map key, rejecting keys that are not plain scalars.
inline std::string key_text(const YAML::Node& k, const Origin& o) {
  if (!k.IsScalar()) fail_value(o, "(key)", k, "a plain key name");
  return k.Scalar();
}

/// Applies YAML to a root struct through its FieldTable.
template <class Root>
class SchemaApplier {
 public:
  /// Called after each value is set, with the concrete key (e.g. to load a vehicle file).
  using OnSet = std::function<void(const std::string& key, const YAML::Node& value, const Origin&)>;

  SchemaApplier(const param::FieldTable<Root>& table, Root& root, std::string file,
                OriginMap* origins = nullptr, std::string docs_hint = "", OnSet on_set = nullptr)
      : t_(table),
        root_(root),
        file_(std::move(file)),
        origins_(origins),
        hint_(std::move(docs_hint)),
        on_set_(std::move(on_set)) {}

  /// A whole mapping, keys relative to `prefix` ("" at the top). `skip` names top-level keys
  /// the caller handles itself.
  void map(const std::string& prefix, const YAML::Node& n,
           const std::vector<std::string>& skip = {}) {
    for (const auto& kv : n) {
      const std::string key = key_text(kv.first, at(kv.first));
      if (prefix.empty() && std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
      value(prefix.empty() ? key : prefix + "." + key, kv.second, kv.first);
    }
  }

  /// One concrete key ("controller.rate_hz", "faults.1.loss", "faults") with its value.
  void value(const std::string& path, const YAML::Node& n, const YAML::Node& key_node) {
    if (const param::ListField<Root>* l = t_.find_list(path)) return list(*l, n);
    int index = -1;
    if (const param::Field<Root>* f = t_.find(path, &index)) {
      if (index >= 0) {
        const param::ListField<Root>& l = t_.lists[f->list];
        const std::size_t size = l.size(root_);
        if (static_cast<std::size_t>(index) > size ||
            static_cast<std::size_t>(index) >= l.max_items)
          throw text::InputError(at(n).where() + ": " + path + ": item " + std::to_string(index) +
                                 " does not exist (" + l.path + " has " + std::to_string(size) +
                                 " items; the next new one is " + std::to_string(size) +
                                 ", at most " + std::to_string(l.max_items) + ")");
        if (static_cast<std::size_t>(index) == size) l.resize(root_, size + 1);
      }
      return set(*f, index, path, n);
    }
    if (n.IsMap() && t_.has_section(path)) return map(path, n);
    throw text::InputError(at(key_node.IsDefined() ? key_node : n).where() + ": unknown key '" +
                           path + "'" + suggest(path));
  }

 private:
  Origin at(const YAML::Node& n) const { return Origin{file_, line_of(n)}; }

  void set(const param::Field<Root>& f, int index, const std::string& path, const YAML::Node& n) {
    set_field(f, root_, index, n, path, at(n));
    if (origins_ != nullptr) (*origins_)[path] = at(n);
    if (on_set_) on_set_(path, n, at(n));
  }

  void list(const param::ListField<Root>& l, const YAML::Node& n) {
    if (!n.IsSequence())
      throw text::InputError(at(n).where() + ": " + l.path + " = " + describe(n) +
                             ": expected a list of items (- {key: value, ...})");
    if (n.size() > l.max_items)
      throw text::InputError(at(n).where() + ": " + l.path + ": " + std::to_string(n.size()) +
                             " items: expected at most " + std::to_string(l.max_items));
    l.resize(root_, 0);
    l.resize(root_, n.size());
    // The list and each item have an origin of their own, so that a check across fields
    // (more items than rotors, an empty item) names where they were set.
    if (origins_ != nullptr) (*origins_)[l.path] = at(n);
    for (std::size_t i = 0; i < n.size(); ++i) {
      const YAML::Node item = n[i];
      if (origins_ != nullptr) (*origins_)[l.path + "." + std::to_string(i)] = at(item);
      if (!item.IsMap())
        throw text::InputError(at(item).where() + ": " + l.path + "." + std::to_string(i) + " = " +
                               describe(item) + ": expected a mapping of keys");
      for (const auto& kv : item) {
        const std::string key = key_text(kv.first, at(kv.first));
        const std::string concrete = l.path + "." + std::to_string(i) + "." + key;
        int index = -1;
        const param::Field<Root>* f = t_.find(concrete, &index);
        if (f == nullptr)
          throw text::InputError(at(kv.first).where() + ": unknown key '" + l.path + "[]." + key +
                                 "'" + suggest(l.path + "[]." + key));
        set(*f, index, concrete, kv.second);
      }
    }
  }

  std::string suggest(const std::string& path) const {
    std::vector<std::string> c;
    for (const auto& f : t_.fields) c.push_back(f.path);
    for (const auto& l : t_.lists) c.push_back(l.path);
    return suggestion(path, c, hint_);
  }

  const param::FieldTable<Root>& t_;
  Root& root_;
  std::string file_;
  OriginMap* origins_;
  std::string hint_;
  OnSet on_set_;
};

/// Every field of `root` as a nested YAML mapping (lists as sequences of mappings).
template <class Root>
YAML::Node to_yaml_tree(const param::FieldTable<Root>& t, const Root& root) {
  YAML::Node out(YAML::NodeType::Map);
  auto put = [](YAML::Node& r, const std::string& path, const YAML::Node& v) {
    const std::vector<std::string_view> parts = text::split(path, '.');
    std::vector<YAML::Node> chain{r};
    for (std::size_t i = 0; i + 1 < parts.size(); ++i)
      chain.push_back(chain.back()[std::string(parts[i])]);
    chain.back()[std::string(parts.back())] = v;
  };
  for (const auto& f : t.fields) {
    if (f.in_list()) continue;
    if (f.optional && std::isnan(f.number(const_cast<Root&>(root), -1))) continue;  // unset
    put(out, f.path, get_field(f, root, -1));
  }
  for (std::size_t li = 0; li < t.lists.size(); ++li) {
    const auto& l = t.lists[li];
    YAML::Node seq(YAML::NodeType::Sequence);
    const std::size_t n = l.size(root);
    for (std::size_t i = 0; i < n; ++i) {
      YAML::Node item(YAML::NodeType::Map);
      for (const auto& f : t.fields)
        if (f.list == li) {
          if (f.optional && std::isnan(f.number(const_cast<Root&>(root), static_cast<int>(i))))
            continue;  // unset optional value (inherits)
          item[f.path.substr(l.path.size() + 3)] = get_field(f, root, static_cast<int>(i));
        }
      item.SetStyle(YAML::EmitterStyle::Flow);
      seq.push_back(item);
    }
    put(out, l.path, seq);
  }
  return out;
}

}  // namespace rotorftc::io
