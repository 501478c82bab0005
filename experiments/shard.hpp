// Which cells of a sweep this process runs: cell i belongs to shard i mod count. The shard comes
// from --shard K/N, else from a Slurm array task and/or the MPI rank (task-major), else 0/1.
#pragma once

#include <functional>
#include <optional>
#include <string>

namespace swarmsim::experiments {

struct Shard {
  int index = 0;  // K, in [0, count)
  int count = 1;  // N
  bool owns(int cell) const { return cell % count == index; }
};

// "K/N" with 0 <= K < N; ConfigError otherwise.
Shard parse_shard(const std::string& text);

using Getenv = std::function<const char*(const char*)>;
// SLURM_ARRAY_TASK_ID minus SLURM_ARRAY_TASK_MIN (divided by the array step) of
// SLURM_ARRAY_TASK_COUNT; nullopt outside an array job.
std::optional<Shard> slurm_array_shard(const Getenv& getenv);

// MPI_Init when the process was started by mpirun/srun (and MPI_Finalize on destruction); a
// single process otherwise or when built without SWARMSIM_WITH_MPI.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  void barrier() const;  // waits for every rank (no-op for one process)
 private:
  [[maybe_unused]] bool active_ = false;  // this process called MPI_Init (read only with SWARMSIM_WITH_MPI)
  int rank_ = 0;
  int size_ = 1;
};

// The combined shard: the Slurm array task's slice split again among the MPI ranks.
Shard environment_shard(const Getenv& getenv, const MpiSession& mpi);

}  // namespace swarmsim::experiments
