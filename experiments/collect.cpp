#include "experiments/collect.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "engine/atomic_file.hpp"
#include "engine/config_io.hpp"
#include "engine/digest.hpp"

namespace swarmsim::experiments {

namespace fs = std::filesystem;
using engine::ConfigError;
using nlohmann::json;

namespace {

CollectedCell read_cell(const fs::path& dir) {
  CollectedCell c;
  c.dir = dir.string();
  c.name = dir.filename().string();
  const fs::path config = dir / "config.yaml";
  if (!fs::exists(config)) throw ConfigError(c.dir + ": metrics.json without config.yaml");
  const YAML::Node cfg = engine::load_yaml_file(config.string());
  try {
    c.scene = cfg["scene"] && cfg["scene"]["name"] ? cfg["scene"]["name"].as<std::string>() : "?";
    c.policy = cfg["policy"] ? cfg["policy"].as<std::string>() : "?";
  } catch (const YAML::Exception& e) {  // a list, or a mapping where a name belongs
    throw ConfigError(config.string() + ": not a resolved experiment: " + e.what());
  }
  const fs::path cell = dir / "cell.json";
  if (fs::exists(cell)) {
    std::ifstream in(cell);
    try {
      const json j = json::parse(in);
      c.index = j.at("index").get<int>();
      c.name = j.at("name").get<std::string>();
      for (const auto& kv : j.at("keys")) c.keys.emplace_back(kv.at(0).get<std::string>(), kv.at(1).get<std::string>());
    } catch (const json::exception& e) {
      throw ConfigError(cell.string() + ": malformed cell file: " + e.what());
    }
  }
  c.episodes = read_metrics_json((dir / "metrics.json").string());
  return c;
}

bool fixed_column(const std::string& key) { return key == "scene" || key == "policy" || key == "seed"; }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

std::vector<CollectedCell> collect_cells(const std::vector<std::string>& dirs) {
  std::vector<CollectedCell> out;
  for (const auto& d : dirs) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) throw ConfigError("collect: '" + d + "' is not a folder");
    std::vector<fs::path> found;
    if (fs::exists(fs::path(d) / "metrics.json")) found.push_back(d);
    for (const auto& entry : fs::recursive_directory_iterator(d))
      if (entry.is_regular_file() && entry.path().filename() == "metrics.json" && entry.path().parent_path() != fs::path(d))
        found.push_back(entry.path().parent_path());
    std::vector<CollectedCell> cells;
    for (const auto& f : found) cells.push_back(read_cell(f));
    std::sort(cells.begin(), cells.end(), [](const CollectedCell& a, const CollectedCell& b) {
      return a.index != b.index ? a.index < b.index : a.dir < b.dir;
    });
    out.insert(out.end(), cells.begin(), cells.end());
  }
  return out;
}

std::string results_csv(const std::vector<CollectedCell>& cells) {
  std::vector<std::string> keys;
  for (const auto& c : cells)
    for (const auto& [k, v] : c.keys)
      if (!fixed_column(k) && std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  auto line = [](const std::vector<std::string>& fields) {
    std::string out;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i) out += ',';
      out += csv_field(fields[i]);
    }
    out += '\n';
    return out;
  };
  std::vector<std::string> header{"cell", "scene", "policy", "seed"};
  header.insert(header.end(), keys.begin(), keys.end());
  for (const char* m : {"d_min_obs", "d_min_uav", "d_g", "phi_order", "speed", "success", "crashes",
                        "expert_failures", "sim_time_s", "wall_time_s", "digest"})
    header.emplace_back(m);
  std::string s = line(header);
  for (const auto& c : cells) {
    std::map<std::string, std::string> values(c.keys.begin(), c.keys.end());
    for (const auto& e : c.episodes) {
      const auto& m = e.metrics;
      std::vector<std::string> row{c.name, c.scene, c.policy, std::to_string(e.seed)};
      for (const auto& k : keys) row.push_back(values.count(k) ? values[k] : "");
      for (const std::string& x :
           {m.d_min_obs ? number(*m.d_min_obs) : std::string(), number(m.d_min_uav), number(m.d_g),
            number(m.phi_order), number(m.speed), std::string(m.success ? "1" : "0"), std::to_string(m.crashes),
            std::to_string(m.policy_failures), number(m.sim_time_s), number(e.wall_time_s), e.digest})
        row.push_back(x);
      s += line(row);
    }
  }
  return s;
}

std::string results_markdown(const std::vector<CollectedCell>& cells) {
  struct Group {
    std::string scene, method;
    std::vector<EpisodeResult> episodes;
  };
  // A base that only picks the scene (as in table1.yaml) says nothing the Scene column does not.
  std::map<std::string, std::set<std::string>> bases;
  for (const auto& c : cells)
    for (const auto& [k, v] : c.keys)
      if (k == "base") bases[c.scene].insert(v);
  const bool base_is_scene = std::all_of(bases.begin(), bases.end(), [](const auto& b) { return b.second.size() == 1; });
  std::vector<Group> groups;
  std::vector<std::string> digests;
  std::size_t episodes = 0;
  for (const auto& c : cells) {
    std::string extra;
    for (const auto& [k, v] : c.keys)
      if (!fixed_column(k) && !(k == "base" && base_is_scene)) extra += (extra.empty() ? "" : ", ") + k + "=" + v;
    const std::string method = extra.empty() ? c.policy : c.policy + " (" + extra + ")";
    auto g = std::find_if(groups.begin(), groups.end(),
                          [&](const Group& x) { return x.scene == c.scene && x.method == method; });
    if (g == groups.end()) g = groups.insert(groups.end(), Group{c.scene, method, {}});
    g->episodes.insert(g->episodes.end(), c.episodes.begin(), c.episodes.end());
    for (const auto& e : c.episodes) digests.push_back(e.digest);
    episodes += c.episodes.size();
  }
  std::string s = table_header();
  for (const auto& g : groups) s += table_row(g.scene, g.method, g.episodes);
  s += '\n';
  s += std::to_string(episodes) + " episodes in " + std::to_string(cells.size()) +
       " result folders; digest of all episodes in order: " + engine::combine_digests(digests) + "\n";
  return s;
}

void write_cell_json(const std::string& dir, const std::string& sweep_file, int index, const std::string& name,
                     const std::vector<std::pair<std::string, std::string>>& keys) {
  json k = json::array();
  for (const auto& [key, value] : keys) k.push_back({key, value});
  const json j = {{"sweep", sweep_file}, {"index", index}, {"name", name}, {"keys", k}};
  engine::write_file_atomic((fs::path(dir) / "cell.json").string(), j.dump(2) + "\n");
}

}  // namespace swarmsim::experiments
