#include "engine/config_io.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace swarmsim::engine {

namespace {
std::string where(const std::string& file, const YAML::Node& node) {
  std::ostringstream s;
  s << file;
  if (node.Mark().line >= 0) s << ":" << node.Mark().line + 1;
  return s.str();
}
}  // namespace

YamlReader::YamlReader(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  // A document of one value or a list: operator[] on it would throw yaml-cpp's BadSubscript.
  if (path_.empty() && node_.IsDefined() && !node_.IsNull() && !node_.IsMap())
    throw ConfigError(where(file_, node_) + ": expected a mapping of keys at the top level");
}

void YamlReader::fail(const YAML::Node& node, const std::string& path,
                      const std::string& what) const {
  throw ConfigError(where(file_, node) + ": key '" + path + "': " + what);
}

void YamlReader::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& item : node_) {
    if (!item.first.IsScalar())
      throw ConfigError(where(file_, item.first) + ": a key must be a name, not a list or mapping");
    const auto key = item.first.Scalar();
    if (std::find(seen_.begin(), seen_.end(), key) == seen_.end()) {
      std::string known;
      for (const auto& s : seen_) known += (known.empty() ? "" : ", ") + s;
      throw ConfigError(where(file_, item.first) + ": unknown key '" + join(key.c_str()) +
                        "' (known here: " + known + ")");
    }
  }
}

void YamlReader::read_scalar(const YAML::Node& node, const std::string& path, double& v,
                             Range r) {
  if (!node.IsScalar()) fail(node, path, "expected a number");
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(node, path, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v) || v < r.lo || v > r.hi) {
    std::ostringstream s;
    s << "value " << node.Scalar() << " is out of range [" << r.lo << ", " << r.hi << "]";
    fail(node, path, s.str());
  }
}

void YamlReader::read_scalar(const YAML::Node& node, const std::string& path, int& v, Range r) {
  double d = 0;
  read_scalar(node, path, d, r);
  if (d != std::floor(d) || std::abs(d) > 2e9) fail(node, path, "expected a whole number");
  v = static_cast<int>(d);
}

void YamlReader::read_scalar(const YAML::Node& node, const std::string& path, std::uint64_t& v,
                             Range r) {
  if (!node.IsScalar()) fail(node, path, "expected a whole number");
  try {
    v = node.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    fail(node, path, "expected a non-negative whole number, got '" + node.Scalar() + "'");
  }
  if (static_cast<double>(v) < r.lo || static_cast<double>(v) > r.hi)
    fail(node, path, "value " + node.Scalar() + " is out of range");
}

void YamlReader::read_scalar(const YAML::Node& node, const std::string& path, bool& v, Range) {
  if (!node.IsScalar()) fail(node, path, "expected true or false");
  try {
    v = node.as<bool>();
  } catch (const YAML::Exception&) {
    fail(node, path, "expected true or false, got '" + node.Scalar() + "'");
  }
}

void YamlReader::read_scalar(const YAML::Node& node, const std::string& path, std::string& v,
                             Range) {
  if (!node.IsScalar()) fail(node, path, "expected a string");
  v = node.Scalar();
}

YAML::Node load_yaml_file(const std::string& file) {
  std::error_code ec;  // a folder opens as a stream on Linux, and reading it throws (fuzz_experiment)
  if (std::filesystem::is_directory(file, ec)) throw ConfigError(file + ": is a folder, not a YAML file");
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot open file");
  try {
    return YAML::Load(in);
  } catch (const std::ios_base::failure& e) {
    throw ConfigError(file + ": cannot read file: " + e.what());
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " +
                      e.msg);
  }
}

void apply_override(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set '" + assignment + "': expected key=value");
  const std::string key = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::ParserException& e) {
    throw ConfigError("--set " + key + ": cannot parse value: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError("--set " + key + ": the document is not a mapping of keys");
  // Walk with fresh node handles: yaml-cpp's operator= on a handle would rebind, not assign.
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw ConfigError("--set '" + assignment + "': empty key segment");
    parts.push_back(part);
  }
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next.IsDefined() && !next.IsNull() && !next.IsMap())
      throw ConfigError("--set " + key + ": '" + parts[i] + "' is not a mapping");
    if (!next.IsDefined() || next.IsNull()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

}  // namespace swarmsim::engine
