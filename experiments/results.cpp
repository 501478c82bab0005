#include "experiments/results.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/atomic_file.hpp"
#include "engine/config_io.hpp"
#include "engine/obstacles.hpp"
#include "engine/step.hpp"

namespace swarmsim::experiments {

using nlohmann::json;

namespace {
json summary_of(const std::vector<double>& values) {
  const auto s = engine::mean_std(values);
  return {{"mean", s.mean}, {"std", s.std}};
}

json crash_log(const std::vector<engine::Crash>& crashes) {
  json out = json::array();
  for (const auto& c : crashes) out.push_back({{"agent", c.agent}, {"t", c.t}, {"hit", engine::name_of(c.hit)}});
  return out;
}
}  // namespace

json metrics_json(const std::vector<EpisodeResult>& episodes) {
  json list = json::array();
  std::vector<double> obs, uav, group, order, speed;
  int successes = 0;
  bool has_failures = false;
  std::map<std::string, int> first_crash;  // episodes by what their first crash hit
  for (const auto& e : episodes) {
    const auto& m = e.metrics;
    // JSON has no NaN (nlohmann writes null): a non-finite metric is a bug to report, not a value.
    for (const double v : {m.d_min_obs.value_or(0.0), m.d_min_uav, m.d_g, m.phi_order, m.speed, m.sim_time_s})
      if (!std::isfinite(v))
        throw engine::NumericFault("episode seed " + std::to_string(e.seed) + ": a metric is not finite");
    list.push_back({{"seed", e.seed},
                    {"d_min_obs", m.d_min_obs ? json(*m.d_min_obs) : json(nullptr)},
                    {"d_min_uav", m.d_min_uav},
                    {"d_g", m.d_g},
                    {"phi_order", m.phi_order},
                    {"speed", m.speed},
                    {"success", m.success},
                    {"crashes", m.crashes},
                    {"crash_log", crash_log(m.crash_log)},
                    {"expert_failures", m.policy_failures},
                    {"sim_time_s", m.sim_time_s},
                    {"wall_time_s", e.wall_time_s},
                    {"digest", e.digest}});
    if (m.failed_agents) {
      json failed = json::array();
      for (const auto& f : *m.failed_agents) failed.push_back({{"agent", f.agent}, {"t", f.t}, {"mode", f.mode}});
      list.back()["failed_agents"] = failed;
      has_failures = true;
    }
    if (m.d_min_obs) obs.push_back(*m.d_min_obs);
    uav.push_back(m.d_min_uav), group.push_back(m.d_g), order.push_back(m.phi_order);
    speed.push_back(m.speed);
    successes += m.success;
    if (!m.crash_log.empty()) ++first_crash[engine::name_of(m.crash_log.front().hit)];
  }
  json summary = {{"d_min_obs", obs.empty() ? json(nullptr) : summary_of(obs)},
                  {"d_min_uav", summary_of(uav)},
                  {"d_g", summary_of(group)},
                  {"phi_order", summary_of(order)},
                  {"speed", summary_of(speed)},
                  {"success_rate", episodes.empty() ? 0.0 : double(successes) / episodes.size()},
                  {"first_crash", {{"ground", first_crash["ground"]}, {"obstacle", first_crash["obstacle"]},
                                   {"drone", first_crash["drone"]}}},
                  {"episodes", episodes.size()}};
  if (has_failures)
    summary["failed_agents"] = "left out: success and every metric are over the drones that did not fail";
  return {{"episodes", list}, {"summary", summary}};
}

std::vector<EpisodeResult> read_metrics_json(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw engine::ConfigError(file + ": cannot open file");
  std::vector<EpisodeResult> out;
  try {
    const json doc = json::parse(in);
    for (const auto& e : doc.at("episodes")) {
      EpisodeResult r;
      r.seed = e.at("seed").get<std::uint64_t>();
      if (!e.at("d_min_obs").is_null()) r.metrics.d_min_obs = e.at("d_min_obs").get<double>();
      r.metrics.d_min_uav = e.at("d_min_uav").get<double>();
      r.metrics.d_g = e.at("d_g").get<double>();
      r.metrics.phi_order = e.at("phi_order").get<double>();
      r.metrics.speed = e.at("speed").get<double>();
      r.metrics.success = e.at("success").get<bool>();
      r.metrics.crashes = e.at("crashes").get<int>();
      r.metrics.policy_failures = e.at("expert_failures").get<int>();
      r.metrics.sim_time_s = e.at("sim_time_s").get<double>();
      r.wall_time_s = e.at("wall_time_s").get<double>();
      r.digest = e.value("digest", "");
      out.push_back(r);
    }
  } catch (const json::exception& ex) {
    throw engine::ConfigError(file + ": malformed metrics file: " + ex.what());
  }
  return out;
}

std::string table_header() {
  return "| Scene | Method | d_min_obs (m) | d_min_uav (m) | d_g (m) | phi_order | V (m/s) | "
         "Success |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
}

std::string table_row(const std::string& scene, const std::string& method,
                      const std::vector<EpisodeResult>& episodes) {
  std::vector<double> obs, uav, group, order, speed;
  int successes = 0;
  for (const auto& e : episodes) {
    if (e.metrics.d_min_obs) obs.push_back(*e.metrics.d_min_obs);
    uav.push_back(e.metrics.d_min_uav), group.push_back(e.metrics.d_g);
    order.push_back(e.metrics.phi_order), speed.push_back(e.metrics.speed);
    successes += e.metrics.success;
  }
  auto cell = [](const std::vector<double>& v) {
    if (v.empty()) return std::string("—");
    const auto s = engine::mean_std(v);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f ± %.3f", s.mean, s.std);
    return std::string(buf);
  };
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.2f", episodes.empty() ? 0.0 : double(successes) / episodes.size());
  return "| " + scene + " | " + method + " | " + cell(obs) + " | " + cell(uav) + " | " +
         cell(group) + " | " + cell(order) + " | " + cell(speed) + " | " + rate + " |\n";
}

std::string trajectory_header() {
  return "t,agent,x,y,z,vx,vy,vz,cmd_x,cmd_y,cmd_z,heading,waypoint,crashed,neighbours,d_obs,failed\n";
}

void append_trajectory(std::string& csv, const engine::Model& m, const engine::Data& d) {
  char buf[512];
  for (int i = 0; i < d.n; ++i) {
    const engine::World& w = *d.world;
    const double d_obs = w.obstacles.empty() ? NAN : w.obstacles.distance(w.scene, d.pos[i], 50.0);
    std::snprintf(buf, sizeof buf, "%.2f,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%d,%.4f,%d\n",
                  d.t, i, d.pos[i].x(), d.pos[i].y(), d.pos[i].z(), d.vel[i].x(), d.vel[i].y(),
                  d.vel[i].z(), d.cmd[i].x(), d.cmd[i].y(), d.cmd[i].z(), d.heading[i],
                  d.waypoint[i], int(d.crashed[i]), d.nb_offset[i + 1] - d.nb_offset[i], d_obs, int(d.failed[i]));
    csv += buf;
  }
}

void begin_result_folder(const std::string& out, const std::string& config_yaml) {
  namespace fs = std::filesystem;
  fs::create_directories(out);
  fs::remove(fs::path(out) / "metrics.json");
  fs::remove(fs::path(out) / "digest.txt");
  engine::write_file_atomic((fs::path(out) / "config.yaml").string(), config_yaml);
}

void finish_result_folder(const std::string& out, const std::vector<EpisodeResult>& episodes,
                          const std::string& digest) {
  namespace fs = std::filesystem;
  engine::write_file_atomic((fs::path(out) / "digest.txt").string(), digest + "\n");
  engine::write_file_atomic((fs::path(out) / "metrics.json").string(), metrics_json(episodes).dump(2) + "\n");
}

}  // namespace swarmsim::experiments
