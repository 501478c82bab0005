#include "experiments/shard.hpp"

#include <regex>

#include "engine/config_io.hpp"

#ifdef SWARMSIM_WITH_MPI
#include <mpi.h>
#endif

namespace swarmsim::experiments {

using engine::ConfigError;

Shard parse_shard(const std::string& text) {
  static const std::regex form(R"((\d{1,9})/(\d{1,9}))");
  std::smatch m;
  if (!std::regex_match(text, m, form)) throw ConfigError("--shard '" + text + "': expected K/N, e.g. 0/4");
  Shard s{std::stoi(m[1]), std::stoi(m[2])};
  if (s.count < 1 || s.index >= s.count)
    throw ConfigError("--shard '" + text + "': needs N >= 1 and 0 <= K < N");
  return s;
}

namespace {
int env_int(const Getenv& getenv, const char* name, int fallback) {
  const char* v = getenv(name);
  if (!v || !*v) return fallback;
  try {
    std::size_t used = 0;
    const int x = std::stoi(v, &used);
    if (v[used] == '\0') return x;
  } catch (const std::exception&) {
  }
  throw ConfigError(std::string("environment variable ") + name + "='" + v + "' is not an integer");
}
}  // namespace

std::optional<Shard> slurm_array_shard(const Getenv& getenv) {
  const char* id = getenv("SLURM_ARRAY_TASK_ID");
  if (!id || !*id) return std::nullopt;
  const int task = env_int(getenv, "SLURM_ARRAY_TASK_ID", 0);
  const int min = env_int(getenv, "SLURM_ARRAY_TASK_MIN", 0);
  const int step = env_int(getenv, "SLURM_ARRAY_TASK_STEP", 1);
  const int count = env_int(getenv, "SLURM_ARRAY_TASK_COUNT", -1);
  if (count < 1) throw ConfigError("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not; use --shard K/N");
  if (step < 1 || (task - min) % step != 0) throw ConfigError("SLURM_ARRAY_TASK_STEP does not fit the task id");
  const Shard s{(task - min) / step, count};
  if (s.index < 0 || s.index >= s.count)
    throw ConfigError("Slurm array task " + std::to_string(task) + " is outside " + std::to_string(min) + ".." +
                      std::to_string(min + (count - 1) * step) + "; use a contiguous --array");
  return s;
}

// The PMPI_ entry points: MUMPS's sequential library (under Ipopt) exports stub MPI_Init,
// MPI_Comm_rank and MPI_Finalize that would otherwise shadow Open MPI's.
MpiSession::MpiSession() {
#ifdef SWARMSIM_WITH_MPI
  // Only under a launcher: a singleton MPI_Init would start a runtime for nothing.
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_RANK");
  if (!launched) return;
  int ready = 0;
  PMPI_Initialized(&ready);
  if (!ready) PMPI_Init(nullptr, nullptr);
  active_ = true;
  PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  PMPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

MpiSession::~MpiSession() {
#ifdef SWARMSIM_WITH_MPI
  if (active_) PMPI_Finalize();
#endif
}

void MpiSession::barrier() const {
#ifdef SWARMSIM_WITH_MPI
  if (active_) PMPI_Barrier(MPI_COMM_WORLD);
#endif
}

Shard environment_shard(const Getenv& getenv, const MpiSession& mpi) {
  const Shard task = slurm_array_shard(getenv).value_or(Shard{});
  return {task.index * mpi.size() + mpi.rank(), task.count * mpi.size()};
}

}  // namespace swarmsim::experiments
