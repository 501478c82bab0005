// swarmsim collect DIR...: results.csv and results.md from finished result folders.
#include <filesystem>
#include <iostream>

#include "engine/atomic_file.hpp"
#include "experiments/collect.hpp"
#include "experiments/commands.hpp"

namespace swarmsim::experiments {

namespace fs = std::filesystem;

void add_collect_command(CLI::App& app) {
  struct Options {
    std::vector<std::string> dirs;  // result folders
    std::string out;                // where results.csv/.md go (default: the first folder)
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("collect", "merge result folders into results.csv and a Table 1 (results.md)");
  cmd->add_option("dirs", o->dirs, "sweep or run output folders")->required();
  cmd->add_option("--out", o->out, "folder for results.csv and results.md (default: the first DIR)");
  cmd->callback([o] {
    const auto cells = collect_cells(o->dirs);
    if (cells.empty()) throw engine::ConfigError("collect: no metrics.json under the given folders");
    const fs::path out = o->out.empty() ? fs::path(o->dirs.front()) : fs::path(o->out);
    fs::create_directories(out);
    const std::string md = results_markdown(cells);
    engine::write_file_atomic((out / "results.csv").string(), results_csv(cells));
    engine::write_file_atomic((out / "results.md").string(), md);
    std::cout << md << "wrote " << (out / "results.csv").string() << " and " << (out / "results.md").string()
              << "\n";
  });
}

}  // namespace swarmsim::experiments
