#pragma once
// One declaration per parameter. A parameter struct lists each of its fields once, in a static
// `template <class V> static void fields(V& v)`, with its key, unit, range (open or closed ends),
// a one-line doc and the member; the default is the member's initialiser. Everything else is
// generated from that list: parsing of scenario and vehicle files, --set, `rotorftc keys`,
// docs/scenarios.md, the resolved scenario.yaml, campaign keys and the per-field range checks
// (check_fields). A struct's validate() keeps only the checks that involve several fields.
//
//   struct FilterParams {
//     double natural_freq_radps = 50.0;
//     template <class V> static void fields(V& v) {
//       v.number("natural_freq_radps", &FilterParams::natural_freq_radps, "rad/s",
//                Range::open_closed(0, 1e4), "omega_n of C(s) (Eq. 17)");
//     }
//   };
//
// This header knows nothing of YAML or files: FieldTable<Root> is the flattened list of fields
// of a root struct with type-erased accessors; io/schema_yaml.hpp binds it to YAML.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <string>
#include <utility>
#include <vector>

#include "rotorftc/math/types.hpp"

namespace rotorftc::param {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Shortest text that reads back to the same double ("0.1", "1e-05", "inf").
std::string format_number(double v);

/// An interval of admissible values, each end open or closed.
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;

  static constexpr Range closed(double a, double b) { return {a, b, false, false}; }
  static constexpr Range open(double a, double b) { return {a, b, true, true}; }
  static constexpr Range open_closed(double a, double b) { return {a, b, true, false}; }
  static constexpr Range closed_open(double a, double b) { return {a, b, false, true}; }
  static constexpr Range any() { return {-kInf, kInf, true, true}; }

  /// NaN is never contained; an infinite value only where the end is closed at infinity.
  bool contains(double v) const {
    if (std::isnan(v)) return false;
    const bool lo_ok = lo_open ? v > lo : v >= lo;
    const bool hi_ok = hi_open ? v < hi : v <= hi;
    return lo_ok && hi_ok;
  }
  /// "[0, 1]", "(0, inf)".
  std::string text() const {
    std::string s(1, lo_open ? '(' : '[');
    s.append(format_number(lo)).append(", ").append(format_number(hi));
    s.push_back(hi_open ? ')' : ']');
    return s;
  }
};

inline std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os.precision(15);
  os << v;
  return os.str();
}

enum class Kind {
  kNumber,   // double
  kInteger,  // whole number (int, long, std::uint64_t members)
  kIndex,    // 1-based in files, 0-based in memory (rotor numbers)
  kBool,
  kString,
  kVec3,  // three numbers, each in the range
  kEnum,  // one of the choices
};

/// One field of a root struct, flattened (dotted path, list items as "faults[].loss").
/// Accessors take the root and the list index (ignored outside lists).
template <class Root>
struct Field {
  std::string path;
  Kind kind = Kind::kNumber;
  std::string unit;  // "" for none
  Range range = Range::any();
  std::string doc;
  std::vector<std::string> choices;                 // kEnum
  std::size_t list = static_cast<std::size_t>(-1);  // index into FieldTable::lists, or none
  bool optional = false;  // kNumber: NaN means "not set" (e.g. a rotor inherits the vehicle's)

  std::function<double&(Root&, int)> number;               // kNumber
  std::function<Vec3&(Root&, int)> vec3;                   // kVec3
  std::function<bool&(Root&, int)> flag;                   // kBool
  std::function<std::string&(Root&, int)> text;            // kString
  std::function<long long(const Root&, int)> get_integer;  // kInteger, kIndex (0-based), kEnum
  std::function<void(Root&, int, long long)> set_integer;

  bool in_list() const { return list != static_cast<std::size_t>(-1); }
  /// Type in words for docs: "number", "integer", "bool", "string", "[x, y, z]", "enum".
  std::string type_text() const {
    switch (kind) {
      case Kind::kNumber:
        return "number";
      case Kind::kInteger:
      case Kind::kIndex:
        return "integer";
      case Kind::kBool:
        return "bool";
      case Kind::kString:
        return "string";
      case Kind::kVec3:
        return "[x, y, z]";
      case Kind::kEnum:
        return "enum";
    }
    return "?";
  }
  /// Range in words for docs and messages: "[0, 1]", "a, b", "true, false", "" for strings.
  std::string range_text() const {
    switch (kind) {
      case Kind::kEnum: {
        std::string s;
        for (const auto& c : choices) s += (s.empty() ? "" : ", ") + c;
        return s;
      }
      case Kind::kBool:
        return "true, false";
      case Kind::kString:
        return "";
      default:
        return range.text();
    }
  }
  /// "a value in [0, 1] rad/s", "one of a, b", ... for "expected ..." in messages.
  std::string expected_text() const {
    const std::string u = unit.empty() ? "" : " " + unit;
    switch (kind) {
      case Kind::kNumber:
        return "a number in " + range.text() + u;
      case Kind::kInteger:
      case Kind::kIndex:
        return "an integer in " + range.text() + u;
      case Kind::kBool:
        return "true or false";
      case Kind::kString:
        return "printable text (no control characters such as tab, carriage return or newline)";
      case Kind::kVec3:
        return "a list of 3 numbers [a, b, c], each in " + range.text() + u;
      case Kind::kEnum:
        return "one of " + range_text();
    }
    return "?";
  }
};

/// A list of items of one struct type (faults, waypoints, rotors).
template <class Root>
struct ListField {
  std::string path;
  std::string doc;
  std::string unit;  // for vehicle files' value/unit/provenance form
  std::size_t max_items = 0;
  std::function<std::size_t(const Root&)> size;
  std::function<void(Root&, std::size_t)> resize;
};

template <class Root>
struct FieldTable {
  std::vector<Field<Root>> fields;
  std::vector<ListField<Root>> lists;

  /// The field of a concrete path ("faults.3.loss" is "faults[].loss" with index 3), or null.
  const Field<Root>* find(const std::string& path, int* index) const;
  const ListField<Root>* find_list(const std::string& path) const {
    for (const auto& l : lists)
      if (l.path == path) return &l;
    return nullptr;
  }
  /// True when some field's path starts with "prefix.".
  bool has_section(const std::string& prefix) const {
    const std::string dotted = prefix + ".";
    for (const auto& f : fields)
      if (f.path.rfind(dotted, 0) == 0) return true;
    return false;
  }
};

/// Collects the fields of Owner (reached from Root through `access`) into a FieldTable<Root>.
/// This is the visitor that the fields() declarations call.
template <class Root, class Owner>
class Collector {
 public:
  using Access = std::function<Owner&(Root&, int)>;
  Collector(FieldTable<Root>& table, std::string prefix, Access access,
            std::size_t list = static_cast<std::size_t>(-1))
      : table_(table), prefix_(std::move(prefix)), access_(std::move(access)), list_(list) {}

  void number(const char* key, double Owner::*m, const char* unit, Range r, const char* doc) {
    Field<Root>& f = add(key, Kind::kNumber, unit, r, doc);
    auto a = access_;
    f.number = [a, m](Root& root, int i) -> double& { return a(root, i).*m; };
  }
  /// A number that may be left unset (NaN); unset values are not written out.
  void optional_number(const char* key, double Owner::*m, const char* unit, Range r,
                       const char* doc) {
    number(key, m, unit, r, doc);
    table_.fields.back().optional = true;
  }
  void vec3(const char* key, Vec3 Owner::*m, const char* unit, Range r, const char* doc) {
    Field<Root>& f = add(key, Kind::kVec3, unit, r, doc);
    auto a = access_;
    f.vec3 = [a, m](Root& root, int i) -> Vec3& { return a(root, i).*m; };
  }
  void boolean(const char* key, bool Owner::*m, const char* doc) {
    Field<Root>& f = add(key, Kind::kBool, "", Range::any(), doc);
    auto a = access_;
    f.flag = [a, m](Root& root, int i) -> bool& { return a(root, i).*m; };
  }
  void text(const char* key, std::string Owner::*m, const char* doc) {
    Field<Root>& f = add(key, Kind::kString, "", Range::any(), doc);
    auto a = access_;
    f.text = [a, m](Root& root, int i) -> std::string& { return a(root, i).*m; };
  }
  template <class I>
  void integer(const char* key, I Owner::*m, const char* unit, Range r, const char* doc) {
    Field<Root>& f = add(key, Kind::kInteger, unit, r, doc);
    integer_access(f, m);
  }
  /// A 0-based index member written 1-based in files (rotor numbers).
  void index1(const char* key, int Owner::*m, Range r_one_based, const char* doc) {
    Field<Root>& f = add(key, Kind::kIndex, "", r_one_based, doc);
    integer_access(f, m);
  }
  template <class E>
  void enumeration(const char* key, E Owner::*m, std::vector<std::pair<const char*, E>> names,
                   const char* doc) {
    Field<Root>& f = add(key, Kind::kEnum, "", Range::any(), doc);
    for (const auto& n : names) f.choices.emplace_back(n.first);
    auto a = access_;
    f.get_integer = [a, m, names](const Root& root, int i) -> long long {
      const E v = a(const_cast<Root&>(root), i).*m;
      for (std::size_t k = 0; k < names.size(); ++k)
        if (names[k].second == v) return static_cast<long long>(k);
      return 0;
    };
    f.set_integer = [a, m, names](Root& root, int i, long long k) {
      a(root, i).*m = names[static_cast<std::size_t>(k)].second;
    };
  }
  /// A string member that must be one of `choices` (e.g. a registry's names).
  void choice(const char* key, std::string Owner::*m, std::vector<std::string> choices,
              const char* doc) {
    Field<Root>& f = add(key, Kind::kEnum, "", Range::any(), doc);
    f.choices = choices;
    auto a = access_;
    f.get_integer = [a, m, choices](const Root& root, int i) -> long long {
      const std::string& v = a(const_cast<Root&>(root), i).*m;
      for (std::size_t k = 0; k < choices.size(); ++k)
        if (choices[k] == v) return static_cast<long long>(k);
      return 0;
    };
    f.set_integer = [a, m, choices](Root& root, int i, long long k) {
      a(root, i).*m = choices[static_cast<std::size_t>(k)];
    };
  }
  /// A nested struct, its keys under "key.".
  template <class Sub>
  void section(const char* key, Sub Owner::*m) {
    auto a = access_;
    Collector<Root, Sub> sub(
        table_, path(key), [a, m](Root& root, int i) -> Sub& { return a(root, i).*m; }, list_);
    Sub::fields(sub);
  }
  /// A list of items of type Item (Item::fields declares the item keys).
  template <class Item, class Alloc>
  void list(const char* key, std::vector<Item, Alloc> Owner::*m, std::size_t max_items,
            const char* unit, const char* doc) {
    auto a = access_;
    ListField<Root> l;
    l.path = path(key);
    l.doc = doc;
    l.unit = unit;
    l.max_items = max_items;
    l.size = [a, m](const Root& root) { return (a(const_cast<Root&>(root), -1).*m).size(); };
    l.resize = [a, m](Root& root, std::size_t n) { (a(root, -1).*m).resize(n); };
    table_.lists.push_back(l);
    const std::size_t index = table_.lists.size() - 1;
    Collector<Root, Item> items(
        table_, l.path + "[]",
        [a, m](Root& root, int i) -> Item& {
          return (a(root, -1).*m)[static_cast<std::size_t>(i)];
        },
        index);
    Item::fields(items);
  }

 private:
  std::string path(const char* key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + key;
  }
  Field<Root>& add(const char* key, Kind kind, const char* unit, Range r, const char* doc) {
    Field<Root> f;
    f.path = path(key);
    f.kind = kind;
    f.unit = unit;
    f.range = r;
    f.doc = doc;
    f.list = list_;
    table_.fields.push_back(std::move(f));
    return table_.fields.back();
  }
  template <class I>
  void integer_access(Field<Root>& f, I Owner::*m) {
    auto a = access_;
    f.get_integer = [a, m](const Root& root, int i) -> long long {
      return static_cast<long long>(a(const_cast<Root&>(root), i).*m);
    };
    f.set_integer = [a, m](Root& root, int i, long long v) { a(root, i).*m = static_cast<I>(v); };
  }

  FieldTable<Root>& table_;
  std::string prefix_;
  Access access_;
  std::size_t list_;
};

/// The flattened fields of T (built once per type).
template <class T>
const FieldTable<T>& field_table() {
  static const FieldTable<T> table = [] {
    FieldTable<T> t;
    Collector<T, T> c(t, "", [](T& root, int) -> T& { return root; });
    T::fields(c);
    return t;
  }();
  return table;
}

template <class Root>
const Field<Root>* FieldTable<Root>::find(const std::string& path, int* index) const {
  *index = -1;
  for (const auto& f : fields) {
    if (!f.in_list()) {
      if (f.path == path) return &f;
      continue;
    }
    // "faults[].loss" matches "faults.3.loss".
    const auto br = f.path.find("[]");
    const std::string prefix = f.path.substr(0, br) + ".";
    const std::string suffix = f.path.substr(br + 2);
    if (path.rfind(prefix, 0) != 0 || path.size() <= prefix.size() + suffix.size()) continue;
    if (path.compare(path.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    const std::string idx = path.substr(prefix.size(), path.size() - prefix.size() - suffix.size());
    if (idx.empty() || idx.size() > 4 || idx.find_first_not_of("0123456789") != std::string::npos)
      continue;
    int i = 0;
    const auto [ptr, ec] = std::from_chars(idx.data(), idx.data() + idx.size(), i);
    if (ec != std::errc() || ptr != idx.data() + idx.size()) continue;
    *index = i;
    return &f;
  }
  return nullptr;
}

/// "key = value: expected ..." as std::invalid_argument (validate() functions use this form;
/// the file layers add where the value came from).
[[noreturn]] inline void fail(const std::string& key, const std::string& value,
                              const std::string& expected) {
  throw std::invalid_argument(key + " = " + value + ": expected " + expected);
}

/// Checks every field of `obj` against its declared range; throws std::invalid_argument
/// "prefix<key> = value: expected ..." for the first that is out of range or not finite.
template <class T>
void check_fields(const T& obj, const std::string& prefix = "") {
  const FieldTable<T>& table = field_table<T>();
  T& o = const_cast<T&>(obj);
  for (const auto& f : table.fields) {
    const int n_items = f.in_list() ? static_cast<int>(table.lists[f.list].size(obj)) : 1;
    for (int i = 0; i < n_items; ++i) {
      const int idx = f.in_list() ? i : -1;
      std::string key = prefix;
      if (f.in_list()) {
        const std::size_t br = f.path.find("[]");
        key.append(f.path, 0, br).append(".").append(std::to_string(i)).append(f.path, br + 2);
      } else {
        key += f.path;
      }
      switch (f.kind) {
        case Kind::kNumber: {
          const double v = f.number(o, idx);
          if (f.optional && std::isnan(v)) break;
          if (!f.range.contains(v)) fail(key, format_number(v), f.expected_text());
          break;
        }
        case Kind::kVec3: {
          const Vec3& v = f.vec3(o, idx);
          for (int k = 0; k < 3; ++k)
            if (!f.range.contains(v[k]))
              fail(key + "[" + std::to_string(k) + "]", format_number(v[k]), f.expected_text());
          break;
        }
        case Kind::kInteger: {
          const double v = static_cast<double>(f.get_integer(o, idx));
          if (!f.range.contains(v)) fail(key, format_number(v), f.expected_text());
          break;
        }
        case Kind::kIndex: {
          const double v = static_cast<double>(f.get_integer(o, idx) + 1);
          if (!f.range.contains(v)) fail(key, format_number(v), f.expected_text());
          break;
        }
        case Kind::kString: {
          // Control characters do not survive a write and read back (YAML folds line breaks
          // and trims), so a vehicle written from a run would not be the vehicle flown. Shown
          // as \xHH like campaign::display_text, which param, below text, cannot call.
          const std::string& s = f.text(o, idx);
          for (const char c : s)
            if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
              std::string shown = "\"";
              for (const char d : s) {
                const auto u = static_cast<unsigned char>(d);
                if (u < 0x20 || u == 0x7f) {
                  static const char* hex = "0123456789abcdef";
                  shown += std::string("\\x") + hex[u >> 4] + hex[u & 15];
                } else {
                  shown += d;
                }
              }
              fail(key, shown + "\"", f.expected_text());
            }
          break;
        }
        case Kind::kBool:
        case Kind::kEnum:
          break;
      }
    }
  }
}

/// Runs `f` and prefixes the key of any std::invalid_argument it throws ("filter." + message),
/// so a nested struct's validate() reports the full key.
template <class F>
void with_prefix(const std::string& prefix, F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(prefix + e.what());
  }
}

}  // namespace rotorftc::param
