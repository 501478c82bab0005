// swarmsim: the command line (ARCHITECTURE.md, Command line). Bad input exits with code 2.
#include <csignal>
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "engine/atomic_file.hpp"
#include "engine/config_io.hpp"
#include "engine/step.hpp"
#include "experiments/commands.hpp"

int main(int argc, char** argv) {
  using namespace swarmsim;
  // Past a file-size limit (ulimit -f) a write then fails with EFBIG and says so, instead of
  // the process dying of SIGXFSZ with a core dump.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"swarmsim: deterministic multi-drone swarm simulation and imitation learning"};
  app.require_subcommand(1);
  experiments::add_run_commands(app);
  experiments::add_render_command(app);
  experiments::add_video_command(app);
  experiments::add_train_command(app);
  experiments::add_bench_command(app);
  experiments::add_sweep_command(app);
  experiments::add_collect_command(app);
  experiments::add_verify_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const engine::ConfigError& e) {
    std::fprintf(stderr, "swarmsim: error: %s\n", e.what());
    return 2;
  } catch (const engine::WriteError& e) {
    std::fprintf(stderr, "swarmsim: error: %s\n", e.what());
    return 1;
  } catch (const engine::NumericFault& e) {
    std::fprintf(stderr, "swarmsim: error: %s\n", e.what());
    return 1;
  } catch (const experiments::CommandFailed& e) {
    std::fprintf(stderr, "swarmsim: %s\n", e.what());
    return e.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmsim: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
