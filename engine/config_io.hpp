// Config structs serialise themselves (Drake habit): each declares its fields once, in
//   template <class V> void visit(V& v) { v("v_max", v_max, Range{0.1, 30}); ... }
// and the visitors below read them from YAML (rejecting unknown keys, wrong types and
// out-of-range values with file, key and line) or write the resolved config back out.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace swarmsim::engine {

// Bad user input; the command line prints what() and exits with code 2.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Inclusive bounds for a numeric field.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
};

// A number a scene distribution draws per episode: `0.5` (fixed) or `[0.4, 0.8]` (uniform
// between), read and written in those two spellings; min above max is an error. A count
// (CountInterval) is drawn uniformly from the integers lo..hi, both included.
template <class T>
struct BasicInterval {
  T lo = 0, hi = 0;
  bool fixed() const { return lo == hi; }
  T at(double u) const {  // u in [0, 1): lo exactly when fixed
    if constexpr (std::is_integral_v<T>) return lo + std::min(static_cast<T>((hi - lo + 1.0) * u), T(hi - lo));
    else return lo + (hi - lo) * u;
  }
};
using Interval = BasicInterval<double>;
using CountInterval = BasicInterval<int>;

namespace detail {
template <class T>
struct is_interval : std::false_type {};
template <class T>
struct is_interval<BasicInterval<T>> : std::true_type {};
}  // namespace detail

// A choice field is an enum with its YAML spellings, in enumerator order, declared beside it as
//   enum class Loss { kL1, kL2 };
//   constexpr std::array<const char*, 2> enum_names(Loss) { return {"l1", "l2"}; }
// It reads as one of the spellings (anything else is an error naming them) and writes as one.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) { enum_names(e)[0]; };

template <NamedEnum E>
const char* name_of(E e) {
  return enum_names(e)[static_cast<std::size_t>(e)];
}

// The enumerator spelled `name`, if any.
template <NamedEnum E>
std::optional<E> enum_from_name(const std::string& name) {
  const auto names = enum_names(E{});
  for (std::size_t k = 0; k < names.size(); ++k)
    if (name == names[k]) return static_cast<E>(k);
  return std::nullopt;
}

namespace detail {
template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};
template <class T>
struct is_array : std::false_type {};
template <class T, std::size_t N>
struct is_array<std::array<T, N>> : std::true_type {};
template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};
struct Probe {
  template <class... A>
  void operator()(A&&...) {}
};
template <class T>
concept HasVisit = requires(T& t, Probe& p) { t.visit(p); };
}  // namespace detail

// Reads a struct from a YAML mapping; every key of the mapping must be visited.
class YamlReader {
 public:
  YamlReader(YAML::Node node, std::string file, std::string path = "");

  template <class T>
  void operator()(const char* key, T& value, Range range = {}) {
    seen_.emplace_back(key);
    YAML::Node child = node_[key];
    if (!child.IsDefined() || child.IsNull()) return;  // keep the default
    read_value(child, join(key), value, range);
  }
  // Rejects keys nobody visited; call after visit().
  void finish() const;

  const std::string& file() const { return file_; }

  // Reads `value` from `node` at `path` (public so that nested visitors can recurse).
  template <class T>
  void read_value(const YAML::Node& node, const std::string& path, T& value, Range range) {
    if constexpr (detail::HasVisit<T>) {
      if (!node.IsMap()) fail(node, path, "expected a mapping");
      YamlReader sub(node, file_, path);
      value.visit(sub);
      sub.finish();
    } else if constexpr (detail::is_optional<T>::value) {
      typename T::value_type inner{};
      read_value(node, path, inner, range);
      value = std::move(inner);
    } else if constexpr (detail::is_vector<T>::value) {
      if (!node.IsSequence()) fail(node, path, "expected a list");
      value.clear();
      for (std::size_t i = 0; i < node.size(); ++i) {
        typename T::value_type item{};
        read_value(node[i], path + "[" + std::to_string(i) + "]", item, range);
        value.push_back(std::move(item));
      }
    } else if constexpr (detail::is_interval<T>::value) {
      read_interval(node, path, value, range);
    } else if constexpr (NamedEnum<T>) {
      std::string name;
      read_scalar(node, path, name, range);
      read_enum(node, path, name, value);
    } else if constexpr (detail::is_array<T>::value) {
      if (!node.IsSequence() || node.size() != value.size())
        fail(node, path, "expected a list of " + std::to_string(value.size()) + " numbers");
      for (std::size_t i = 0; i < value.size(); ++i)
        read_value(node[i], path + "[" + std::to_string(i) + "]", value[i], range);
    } else {
      read_scalar(node, path, value, range);
    }
  }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                         const std::string& what) const;

 private:
  std::string join(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  void read_scalar(const YAML::Node& node, const std::string& path, double& v, Range r);
  void read_scalar(const YAML::Node& node, const std::string& path, int& v, Range r);
  void read_scalar(const YAML::Node& node, const std::string& path, std::uint64_t& v, Range r);
  void read_scalar(const YAML::Node& node, const std::string& path, bool& v, Range r);
  void read_scalar(const YAML::Node& node, const std::string& path, std::string& v, Range r);
  template <class T>
  void read_interval(const YAML::Node& node, const std::string& path, BasicInterval<T>& v, Range r) {
    if (node.IsScalar()) {
      read_scalar(node, path, v.lo, r);
      v.hi = v.lo;
      return;
    }
    if (!node.IsSequence() || node.size() != 2) fail(node, path, "expected a number or a range [min, max]");
    read_scalar(node[0], path + "[0]", v.lo, r);
    read_scalar(node[1], path + "[1]", v.hi, r);
    if (v.lo > v.hi) fail(node, path, "min " + node[0].Scalar() + " exceeds max " + node[1].Scalar());
  }
  template <NamedEnum E>
  void read_enum(const YAML::Node& node, const std::string& path, const std::string& name, E& value) {
    if (const auto e = enum_from_name<E>(name)) {
      value = *e;
      return;
    }
    std::string list;
    for (const char* n : enum_names(value)) list += (list.empty() ? "" : ", ") + std::string(n);
    fail(node, path, "'" + name + "' is not one of: " + list);
  }

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::vector<std::string> seen_;
};

// Writes a struct as a YAML mapping (the resolved config stored next to every result).
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}

  template <class T, class Extra = Range>
  void operator()(const char* key, const T& value, const Extra& = {}) {
    out_ << YAML::Key << key << YAML::Value;
    write_value(value);
  }

  template <class T>
  void write_value(const T& value) {
    if constexpr (detail::HasVisit<T>) {
      out_ << YAML::BeginMap;
      const_cast<T&>(value).visit(*this);
      out_ << YAML::EndMap;
    } else if constexpr (detail::is_optional<T>::value) {
      if (value) write_value(*value);
      else out_ << YAML::Null;
    } else if constexpr (detail::is_vector<T>::value || detail::is_array<T>::value) {
      constexpr bool scalar = std::is_arithmetic_v<typename T::value_type> ||
                              detail::is_array<typename T::value_type>::value;
      out_ << (scalar ? YAML::Flow : YAML::Block) << YAML::BeginSeq;
      for (const auto& item : value) write_value(item);
      out_ << YAML::EndSeq;
    } else if constexpr (detail::is_interval<T>::value) {
      if (value.fixed()) write_value(value.lo);
      else out_ << YAML::Flow << YAML::BeginSeq << YAML::Precision(17) << value.lo << value.hi << YAML::EndSeq;
    } else if constexpr (NamedEnum<T>) {
      out_ << name_of(value);
    } else if constexpr (std::is_same_v<T, double>) {
      out_ << YAML::Precision(17) << value;
    } else {
      out_ << value;
    }
  }

 private:
  YAML::Emitter& out_;
};

// Loads a YAML file; a missing or unparsable file is a ConfigError naming it.
YAML::Node load_yaml_file(const std::string& file);

// Applies `--set a.b.c=value` to a document: creates missing mappings, parses value as YAML.
void apply_override(YAML::Node& root, const std::string& assignment);

// Reads a whole config struct from the root of a document.
template <class T>
T read_config(const YAML::Node& root, const std::string& file) {
  T value{};
  YamlReader reader(root, file);
  value.visit(reader);
  reader.finish();
  return value;
}

template <class T>
std::string write_config(const T& value) {
  YAML::Emitter out;
  YamlWriter writer(out);
  writer.write_value(value);
  return std::string(out.c_str()) + "\n";
}

}  // namespace swarmsim::engine
