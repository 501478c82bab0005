// Result files: metrics.json (ARCHITECTURE.md, Metrics), per-episode trajectories, Table 1 rows.
// They are written through engine::write_file_atomic, so a crash never leaves half a file.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/data.hpp"
#include "engine/metrics.hpp"

namespace swarmsim::experiments {

struct EpisodeResult {
  std::uint64_t seed = 0;
  engine::EpisodeMetrics metrics;
  double wall_time_s = 0;
  std::string digest;  // 32 hex digits
};

nlohmann::json metrics_json(const std::vector<EpisodeResult>& episodes);
// Reads a metrics.json back (for collect); ConfigError when malformed.
std::vector<EpisodeResult> read_metrics_json(const std::string& file);

// "| Scene | Method | d_min_obs | d_min_uav | d_g | phi_order | V | Success |" and its row.
std::string table_header();
std::string table_row(const std::string& scene, const std::string& method,
                      const std::vector<EpisodeResult>& episodes);

// Appends one CSV row per agent for the tick just finished.
void append_trajectory(std::string& csv, const engine::Model& m, const engine::Data& d);
std::string trajectory_header();

// Starts a result folder: removes an earlier run's metrics.json and digest.txt (the files that
// mark a folder finished), then writes config.yaml, so a run killed later is never read as done.
void begin_result_folder(const std::string& out, const std::string& config_yaml);
// Finishes it: digest.txt, then metrics.json, the marker `sweep` and `collect` go by.
void finish_result_folder(const std::string& out, const std::vector<EpisodeResult>& episodes,
                          const std::string& digest);

}  // namespace swarmsim::experiments
