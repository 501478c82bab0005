#include "engine/timers.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>

#include <omp.h>

namespace swarmsim::engine {

double thread_cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double makespan(std::span<const double> items, int threads) {
  std::vector<double> free_at(std::max(threads, 1), 0.0);
  for (double c : items) *std::min_element(free_at.begin(), free_at.end()) += c;
  return *std::max_element(free_at.begin(), free_at.end());
}

double StageTimes::total() const {
  double sum = 0;
  for (double s : seconds) sum += s;
  return sum;
}

double StageTimes::cpu_total() const {
  double sum = 0;
  for (double s : cpu) sum += s;
  return sum;
}

StageTimes& StageTimes::operator+=(const StageTimes& o) {
  for (int s = 0; s < kStageCount; ++s) seconds[s] += o.seconds[s], cpu[s] += o.cpu[s];
  idle_estimate += o.idle_estimate;
  return *this;
}

void TickTimer::begin_region(int items) {
  threads_.resize(omp_get_max_threads());
  items_.assign(items, 0.0);
}

ItemClock TickTimer::item(int k) { return {&threads_[omp_get_thread_num()], &items_[k]}; }

void TickTimer::end_region(double wall, int lanes) {
  std::array<double, kStageCount> sum{};
  double all = 0;
  for (auto& th : threads_) {
    for (int s = 0; s < kStageCount; ++s) sum[s] += th.wall[s], all += th.wall[s], times.cpu[s] += th.cpu[s];
    th = ThreadTimes{};
  }
  times.idle_estimate += makespan(items_, lanes);
  if (all <= 0) {
    times.seconds[kBookkeeping] += wall;
    return;
  }
  for (int s = 0; s < kStageCount; ++s) times.seconds[s] += wall * sum[s] / all;
}

}  // namespace swarmsim::engine
