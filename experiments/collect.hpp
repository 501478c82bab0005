// `swarmsim collect DIR...`: gathers finished result folders (sweep cells or `run --out` folders)
// into results.csv (one row per episode) and results.md (Table 1 rows, mean ± std over seeds).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "experiments/results.hpp"

namespace swarmsim::experiments {

struct CollectedCell {
  std::string dir;                                        // the folder holding metrics.json
  std::string name;                                       // cell name (folder name for plain runs)
  int index = -1;                                         // expansion index, -1 outside a sweep
  std::vector<std::pair<std::string, std::string>> keys;  // the cell's axis values
  std::string scene;                                      // scene name from config.yaml
  std::string policy;                                     // policy from config.yaml
  std::vector<EpisodeResult> episodes;                    // in seed order
};

// Every folder under DIRS (or DIRS themselves) with a complete metrics.json, in sweep order
// (by folder given, then cell index, then path).
std::vector<CollectedCell> collect_cells(const std::vector<std::string>& dirs);

std::string results_csv(const std::vector<CollectedCell>& cells);
// Groups episodes by scene, policy and every axis but the seed; ends with the fold of all
// episode digests in order, which is the same however the sweep was sharded.
std::string results_markdown(const std::vector<CollectedCell>& cells);

// cell.json, written by a sweep into each cell folder: its index, name and axis values.
void write_cell_json(const std::string& dir, const std::string& sweep_file, int index, const std::string& name,
                     const std::vector<std::pair<std::string, std::string>>& keys);

}  // namespace swarmsim::experiments
