#include "expert/solver_pool.hpp"

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <malloc.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

namespace swarmsim::expert {

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool read_all(int fd, char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

// One message: 4-byte length, then the payload.
bool send_msg(int fd, const std::vector<char>& body) {
  const std::uint32_t n = static_cast<std::uint32_t>(body.size());
  return write_all(fd, reinterpret_cast<const char*>(&n), sizeof n) &&
         write_all(fd, body.data(), body.size());
}

bool recv_msg(int fd, std::vector<char>& body) {
  std::uint32_t n = 0;
  if (!read_all(fd, reinterpret_cast<char*>(&n), sizeof n)) return false;
  body.resize(n);
  return read_all(fd, body.data(), n);
}

[[noreturn]] void worker_main(const ExpertConfig& cfg, int fd) {
  // Single-threaded BLAS/OpenMP inside the worker (ARCHITECTURE.md, Determinism).
  ::setenv("OMP_NUM_THREADS", "1", 1);
  ::setenv("OPENBLAS_NUM_THREADS", "1", 1);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the simulation
  // MUMPS allocates and frees its workspace every factorization: keep it on the heap instead
  // of fresh mmap pages (page faults were a quarter of a solve's time).
  ::mallopt(M_MMAP_THRESHOLD, 256 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 512 << 20);
  int code = 0;
  try {
    NmpcSolver solver(cfg);
    std::vector<char> buf;
    Problem problem;
    while (recv_msg(fd, buf)) {
      Solution s;
      if (deserialize(buf.data(), buf.size(), problem)) s = solver.solve(problem);
      serialize(s, buf);
      if (!send_msg(fd, buf)) break;
    }
  } catch (...) {
    code = 1;
  }
  ::_exit(code);  // no atexit handlers or destructors of the parent's objects
}

}  // namespace

SolverPool::SolverPool(const ExpertConfig& cfg) : cfg_(cfg) {
  if (cfg.workers == 0) {
    local_ = std::make_unique<NmpcSolver>(cfg);
    return;
  }
  workers_.resize(cfg.workers);
  for (int k = 0; k < cfg.workers; ++k) spawn(k);
}

SolverPool::~SolverPool() {
  for (Worker& w : workers_)
    if (w.fd >= 0) ::close(w.fd);
  for (Worker& w : workers_)
    if (w.pid > 0) ::waitpid(w.pid, nullptr, 0);
}

void SolverPool::spawn(int k) {
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    throw std::runtime_error("expert: socketpair failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("expert: fork failed");
  if (pid == 0) {
    ::close(sv[0]);
    for (const Worker& w : workers_)  // so that the others see EOF when the parent closes
      if (w.fd >= 0) ::close(w.fd);
    worker_main(cfg_, sv[1]);
  }
  ::close(sv[1]);
  workers_[k] = Worker{pid, sv[0], -1, 0};
}

void SolverPool::reap(int k) {
  Worker& w = workers_[k];
  ::kill(w.pid, SIGKILL);
  ::close(w.fd);
  ::waitpid(w.pid, nullptr, 0);
  w = Worker{};
  ++respawns_;
  spawn(k);
}

void SolverPool::kill_worker(int k) {
  ::kill(workers_.at(k).pid, SIGKILL);
  ::waitpid(workers_[k].pid, nullptr, 0);
  workers_[k].pid = -1;  // reaped; the next send or receive fails and triggers a respawn
}

void SolverPool::solve(std::span<const Problem> problems, std::span<Solution> out) {
  if (local_) {
    for (std::size_t k = 0; k < problems.size(); ++k) out[k] = local_->solve(problems[k]);
    return;
  }
  // A hung worker is killed after this wall time (Ipopt's own max_cpu_time should come first).
  const double guard = 10.0 * cfg_.ipopt.max_cpu_time + 2.0;
  std::vector<char> buf;
  std::size_t next = 0, done = 0;
  auto fail = [&](int k) {
    Solution s;
    s.status = Solution::kCrashed;
    out[workers_[k].job] = std::move(s);
    ++done;
    if (workers_[k].pid < 0) {  // killed by kill_worker(): already reaped
      ::close(workers_[k].fd);
      workers_[k] = Worker{};
      ++respawns_;
      spawn(k);
    } else {
      reap(k);
    }
  };
  auto dispatch = [&](int k) {
    while (next < problems.size()) {
      Worker& w = workers_[k];
      w.job = static_cast<int>(next++);
      w.since = now_s();
      serialize(problems[w.job], buf);
      if (w.pid > 0 && send_msg(w.fd, buf)) return;
      fail(k);  // respawned: try the next problem on the fresh worker
    }
    workers_[k].job = -1;
  };
  for (int k = 0; k < workers(); ++k) dispatch(k);
  std::vector<pollfd> fds(workers_.size());
  while (done < problems.size()) {
    for (int k = 0; k < workers(); ++k)
      fds[k] = pollfd{workers_[k].job >= 0 ? workers_[k].fd : -1, POLLIN, 0};
    const int r = ::poll(fds.data(), fds.size(), 100);
    if (r < 0 && errno != EINTR) throw std::runtime_error("expert: poll failed");
    for (int k = 0; k < workers(); ++k) {
      Worker& w = workers_[k];
      if (w.job < 0) continue;
      if (fds[k].revents != 0) {
        Solution s;
        if (recv_msg(w.fd, buf) && deserialize(buf.data(), buf.size(), s)) {
          out[w.job] = std::move(s);
          ++done;
        } else {
          fail(k);
        }
        dispatch(k);
      } else if (now_s() - w.since > guard) {
        fail(k);
        dispatch(k);
      }
    }
  }
}

}  // namespace swarmsim::expert
