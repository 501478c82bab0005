// A sweep file: a base experiment, fixed overrides and the axes that vary (ARCHITECTURE.md, Command line).
//   base: forest.yaml                      # relative to the sweep file
//   set:  {sim.t_max: 30, episodes: 1}     # applied to every cell
//   grid: {policy: [goal, flocking], seed: range(0,20)}   # Cartesian product, last key fastest
//   zip:  [{scene: [a.yaml, b.yaml], swarm.count: [5, 10]}]  # each group is one axis
// `base` itself may be an axis (a list of experiment files), e.g. zipped with `policy`.
// Each cell is one experiment run into DIR/<cell name>/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "experiments/experiment.hpp"

namespace swarmsim::experiments {

// The most cells one sweep expands to; past it the file is refused before any cell is checked
// (a million cells would take gigabytes and an hour to check). Split a bigger study into sweeps.
inline constexpr std::size_t kMaxSweepCells = 10000;

struct SweepCell {
  int index = 0;                                          // position in expansion order
  std::string name;                                       // folder name, from the axis values
  std::vector<std::pair<std::string, std::string>> keys;  // axis key -> value as written in the sweep
  std::vector<std::string> overrides;                     // key=value: set:, the axes, then --set
  std::string base;                                       // the experiment file the cell starts from
};

struct Sweep {
  std::string file;               // the sweep file as given
  std::string name;               // `name:` or the file's stem (Slurm job name)
  std::string base;               // `base:` resolved against the sweep file ("" when it is an axis)
  std::vector<std::string> axes;  // the dotted keys that vary, in order
  std::vector<SweepCell> cells;   // in expansion order
};

// Parses FILE and expands its cells; `overrides` (the command line's --set) win over `set:` and
// must not name an axis. Shape errors are ConfigErrors naming the file and key; the cells'
// experiments are checked by load_cell.
Sweep load_sweep(const std::string& file, const std::vector<std::string>& overrides = {});

// The cell's experiment; a ConfigError names the sweep file and the cell.
Experiment load_cell(const Sweep& s, const SweepCell& c);

// "range(a,b)" or "range(a,b,step)" -> a, a+step, ... < b (Python's half-open range).
std::vector<std::int64_t> parse_range(const std::string& text, const std::string& where);

// A value as a filesystem-safe piece of a cell name: "../scenes/forest.yaml" -> "forest",
// "student:models/forest.weights" -> "student-forest", "0.5" -> "0.5".
std::string name_piece(const std::string& value);

}  // namespace swarmsim::experiments
