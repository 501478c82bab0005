// Runs NMPC solves in forked worker processes: Ipopt 3.11 with sequential MUMPS is not
// thread-safe, so parallel solves need separate address spaces. Each solve is a pure function
// of its Problem, so the results do not depend on which worker ran it or in what order.
#pragma once

#include <span>
#include <sys/types.h>
#include <vector>

#include "expert/nmpc.hpp"

namespace swarmsim::expert {

class SolverPool {
 public:
  // Forks cfg.workers processes (each with its own NmpcSolver); workers = 0 keeps one
  // solver in this process and solves one problem at a time.
  explicit SolverPool(const ExpertConfig& cfg);
  ~SolverPool();  // closes the pipes; the workers see EOF, exit and are reaped
  SolverPool(const SolverPool&) = delete;
  SolverPool& operator=(const SolverPool&) = delete;

  // out[k] = solve(problems[k]). A worker that dies (or exceeds the wall-time guard) yields a
  // Solution with status kCrashed for its problem and is replaced by a fresh one.
  void solve(std::span<const Problem> problems, std::span<Solution> out);

  int workers() const { return static_cast<int>(workers_.size()); }
  int respawns() const { return respawns_; }  // workers replaced after a crash
  // Sends SIGKILL to worker k (tests use it to exercise crash recovery).
  void kill_worker(int k);

 private:
  struct Worker {
    pid_t pid = -1;
    int fd = -1;     // parent end of the socket pair
    int job = -1;    // index of the problem it is solving, -1 when idle
    double since = 0;  // s, monotonic time the job was sent
  };
  void spawn(int k);
  void reap(int k);

  ExpertConfig cfg_;
  std::vector<Worker> workers_;
  std::unique_ptr<NmpcSolver> local_;  // workers == 0
  int respawns_ = 0;
};

}  // namespace swarmsim::expert
