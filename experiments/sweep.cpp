#include "experiments/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include "engine/config_io.hpp"

namespace swarmsim::experiments {

namespace fs = std::filesystem;
using engine::ConfigError;

namespace {

// One value of one key at one point of an axis.
struct AxisValue {
  std::string key;       // dotted key
  std::string display;   // the value as written (scalars unquoted)
  std::string override;  // key=value for load_experiment ("" for `base`)
  std::string base;      // the experiment file, for the `base` key
};
using Axis = std::vector<std::vector<AxisValue>>;  // points, each setting one or more keys

std::string where(const std::string& file, const YAML::Node& n, const std::string& key) {
  return file + ":" + std::to_string(n.Mark().line + 1) + ": key '" + key + "'";
}

std::string flow_yaml(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// A mapping key as written; yaml-cpp would throw its own BadConversion for a list or mapping key.
std::string key_of(const std::string& file, const YAML::Node& k) {
  if (!k.IsScalar())
    throw ConfigError(file + ":" + std::to_string(k.Mark().line + 1) + ": a key must be a name, not a list or mapping");
  return k.Scalar();
}

std::string base_file(const std::string& file, const YAML::Node& n, const std::string& key, const fs::path& dir) {
  if (!n.IsScalar()) throw ConfigError(where(file, n, key) + ": expected an experiment file name");
  const std::string path = (dir / n.Scalar()).lexically_normal().string();
  std::error_code ec;  // a name the OS refuses (too long) does not exist either
  if (!fs::exists(path, ec)) throw ConfigError(where(file, n, key) + ": file '" + path + "' does not exist");
  return path;
}

// Scene and base files in a sweep are relative to the sweep file (the base resolves its own).
AxisValue axis_value(const std::string& file, const std::string& key, const YAML::Node& n, const fs::path& dir) {
  const std::string display = n.IsScalar() ? n.Scalar() : flow_yaml(n);
  if (key == "base") return {key, display, "", base_file(file, n, key, dir)};
  if (key == "scene" && n.IsScalar() && fs::path(n.Scalar()).is_relative()) {
    const std::string path = fs::absolute(dir / n.Scalar()).lexically_normal().string();
    return {key, display, key + "=" + flow_yaml(YAML::Node(path)), ""};
  }
  return {key, display, key + "=" + flow_yaml(n), ""};
}

// The values of a grid or zip entry: a non-empty list or range(a,b).
std::vector<YAML::Node> axis_values(const std::string& file, const std::string& key, const YAML::Node& n) {
  std::vector<YAML::Node> out;
  if (n.IsScalar() && n.Scalar().rfind("range", 0) == 0) {
    for (const auto v : parse_range(n.Scalar(), where(file, n, key))) out.push_back(YAML::Node(v));
  } else if (n.IsSequence()) {
    for (const auto& item : n) out.push_back(item);
  } else {
    throw ConfigError(where(file, n, key) + ": expected a list of values or range(a,b)");
  }
  if (out.empty()) throw ConfigError(where(file, n, key) + ": no values");
  return out;
}

}  // namespace

std::vector<std::int64_t> parse_range(const std::string& text, const std::string& where) {
  static const std::regex form(R"(\s*range\(\s*(-?\d+)\s*,\s*(-?\d+)\s*(?:,\s*(-?\d+)\s*)?\)\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, form)) {
    const bool split = text.find(')') == std::string::npos;  // a flow mapping's comma cut it
    throw ConfigError(where + ": '" + text + "' is not range(a,b) or range(a,b,step) with integers" +
                      (split ? " (inside {...} quote it: 'range(a,b)')" : ""));
  }
  const auto integer = [&](const std::string& digits) {
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (ec != std::errc() || end != digits.data() + digits.size())
      throw ConfigError(where + ": '" + text + "': " + digits + " does not fit a 64-bit integer");
    return v;
  };
  const std::int64_t a = integer(m[1]), b = integer(m[2]);
  const std::int64_t step = m[3].matched ? integer(m[3]) : 1;
  if (step <= 0) throw ConfigError(where + ": '" + text + "': step must be positive");
  if (b <= a) throw ConfigError(where + ": '" + text + "' is empty (needs a < b)");
  // Unsigned: b - a can exceed the int64 range, never the uint64 one.
  const std::uint64_t span = std::uint64_t(b) - std::uint64_t(a), count = (span - 1) / std::uint64_t(step) + 1;
  if (count > kMaxSweepCells)
    throw ConfigError(where + ": '" + text + "' has " + std::to_string(count) + " values; a sweep holds at most " +
                      std::to_string(kMaxSweepCells) + " cells");
  std::vector<std::int64_t> out;
  for (std::uint64_t k = 0; k < count; ++k) out.push_back(std::int64_t(std::uint64_t(a) + k * std::uint64_t(step)));
  return out;
}

std::string name_piece(const std::string& value) {
  std::string v = value;
  const auto slash = v.find('/');
  if (slash != std::string::npos) {
    const auto colon = v.find(':');
    const std::string prefix = colon != std::string::npos && colon < slash ? v.substr(0, colon) : "";
    const std::string stem = fs::path(prefix.empty() ? v : v.substr(colon + 1)).stem().string();
    v = prefix.empty() ? stem : prefix + "-" + stem;
  }
  std::string out;
  for (const char c : v) {
    const bool safe = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '+';
    if (safe || c == '-') out += c;
    else if (!out.empty() && out.back() != '-') out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "_" : out;
}

Sweep load_sweep(const std::string& file, const std::vector<std::string>& overrides) {
  const YAML::Node root = engine::load_yaml_file(file);
  if (!root.IsMap()) throw ConfigError(file + ": expected a mapping with base, set, grid, zip");
  static const std::set<std::string> known{"base", "name", "set", "grid", "zip"};
  for (const auto& kv : root) {
    const auto key = key_of(file, kv.first);
    if (!known.count(key))
      throw ConfigError(where(file, kv.first, key) + ": unknown key (expected base, name, set, grid, zip)");
  }
  const fs::path dir = fs::path(file).parent_path();
  Sweep s;
  s.file = file;
  if (root["name"] && !root["name"].IsScalar())
    throw ConfigError(where(file, root["name"], "name") + ": expected a name");
  s.name = root["name"] ? root["name"].Scalar() : fs::path(file).stem().string();

  if (const YAML::Node base = root["base"]) s.base = base_file(file, base, "base", dir);

  // The axes: grid keys in file order, then zip groups.
  std::vector<Axis> axes;
  std::map<std::string, YAML::Node> axis_nodes;
  auto claim = [&](const std::string& key, const YAML::Node& n) {
    if (axis_nodes.count(key) || (key == "base" && !s.base.empty()))
      throw ConfigError(where(file, n, key) + ": varies in two places");
    axis_nodes[key] = n;
    s.axes.push_back(key);
  };
  if (const YAML::Node grid = root["grid"]) {
    if (!grid.IsMap()) throw ConfigError(where(file, grid, "grid") + ": expected a mapping of key: [values]");
    for (const auto& kv : grid) {
      const auto key = key_of(file, kv.first);
      claim(key, kv.first);
      Axis axis;
      for (const auto& v : axis_values(file, "grid." + key, kv.second)) axis.push_back({axis_value(file, key, v, dir)});
      axes.push_back(std::move(axis));
    }
  }
  if (const YAML::Node zip = root["zip"]) {
    std::vector<YAML::Node> groups;
    if (zip.IsMap()) groups.push_back(zip);
    else if (zip.IsSequence())
      for (const auto& g : zip) groups.push_back(g);
    else
      throw ConfigError(where(file, zip, "zip") + ": expected a mapping or a list of mappings");
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const std::string label = "zip[" + std::to_string(g) + "]";
      if (!groups[g].IsMap() || groups[g].size() == 0)
        throw ConfigError(where(file, groups[g], label) + ": expected a mapping of key: [values]");
      Axis axis;
      std::string first_key;
      for (const auto& kv : groups[g]) {
        const auto key = key_of(file, kv.first);
        claim(key, kv.first);
        const auto values = axis_values(file, label + "." + key, kv.second);
        if (axis.empty()) axis.resize(values.size()), first_key = key;
        if (values.size() != axis.size())
          throw ConfigError(where(file, kv.first, label + "." + key) + ": has " + std::to_string(values.size()) +
                            " values but '" + first_key + "' has " + std::to_string(axis.size()) +
                            " (zipped lists must be equally long)");
        for (std::size_t i = 0; i < values.size(); ++i) axis[i].push_back(axis_value(file, key, values[i], dir));
      }
      axes.push_back(std::move(axis));
    }
  }

  // Fixed overrides: `set:` then the command line, neither may touch an axis.
  std::vector<std::string> fixed;
  if (const YAML::Node set = root["set"]) {
    if (!set.IsMap()) throw ConfigError(where(file, set, "set") + ": expected a mapping of key: value");
    for (const auto& kv : set) {
      const auto key = key_of(file, kv.first);
      if (axis_nodes.count(key))
        throw ConfigError(where(file, kv.first, "set." + key) + ": also varies in the grid or zip");
      if (key == "base") throw ConfigError(where(file, kv.first, "set.base") + ": base is a top-level key");
      fixed.push_back(axis_value(file, key, kv.second, dir).override);
    }
  }
  std::vector<std::string> command_line;
  for (const auto& o : overrides) {
    const std::string key = o.substr(0, o.find('='));
    if (axis_nodes.count(key))
      throw ConfigError("--set " + key + ": '" + key + "' is an axis of " + file + "; change the sweep instead");
    if (key != "scene") {
      command_line.push_back(o);
      continue;
    }
    std::error_code ec;  // an empty or unresolvable path is the user's, not an internal error
    const fs::path scene = fs::absolute(o.substr(o.find('=') + 1), ec);
    if (ec) throw ConfigError("--set " + o + ": not a scene file path (" + ec.message() + ")");
    command_line.push_back(key + "=" + scene.string());
  }

  if (s.base.empty() && !axis_nodes.count("base"))
    throw ConfigError(file + ": key 'base': missing (the experiment file the cells start from)");

  // Cartesian product, last axis fastest; its size is checked axis by axis so it cannot overflow.
  std::size_t total = 1;
  std::string sizes;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    sizes += (a ? " x " : "") + std::to_string(axes[a].size());
    if (total > kMaxSweepCells / axes[a].size())
      throw ConfigError(file + ": the axes make more than " + std::to_string(kMaxSweepCells) + " cells (" + sizes +
                        (a + 1 < axes.size() ? " x ..." : "") + "); split the study into several sweeps");
    total *= axes[a].size();
  }
  std::map<std::string, int> names;
  for (std::size_t i = 0; i < total; ++i) {
    SweepCell c;
    c.index = static_cast<int>(i);
    c.overrides = fixed;
    c.base = s.base;
    std::size_t rest = i;
    std::vector<const std::vector<AxisValue>*> points(axes.size());
    for (std::size_t a = axes.size(); a-- > 0;) points[a] = &axes[a][rest % axes[a].size()], rest /= axes[a].size();
    for (const auto* p : points)
      for (const auto& v : *p) {
        c.keys.emplace_back(v.key, v.display);
        if (v.key == "base") c.base = v.base;
        else c.overrides.push_back(v.override);
        const bool file = v.key == "base" || v.key == "scene";  // named by the file's stem
        c.name += (c.name.empty() ? "" : "__") + name_piece(v.key) + "-" +
                  name_piece(file ? fs::path(v.display).stem().string() : v.display);
      }
    if (c.name.empty()) c.name = "base";
    c.overrides.insert(c.overrides.end(), command_line.begin(), command_line.end());
    if (const auto [it, fresh] = names.emplace(c.name, c.index); !fresh)
      throw ConfigError(file + ": cells " + std::to_string(it->second) + " and " + std::to_string(c.index) +
                        " would share the folder name '" + c.name + "' (values differing only in directory?)");
    s.cells.push_back(std::move(c));
  }
  return s;
}

Experiment load_cell(const Sweep& s, const SweepCell& c) {
  try {
    return load_experiment(c.base, c.overrides);
  } catch (const ConfigError& e) {
    throw ConfigError(s.file + ": cell '" + c.name + "': " + e.what());
  }
}

}  // namespace swarmsim::experiments
