// Per-stage clocks of the control tick (in the spirit of MuJoCo's timers). engine::tick() books
// the wall and thread-CPU time of each stage when it is given a TickTimer, and calls no clock
// at all when it is not.
#pragma once

#include <array>
#include <span>
#include <vector>

namespace swarmsim::engine {

enum Stage : int { kRender, kPerception, kAct, kDynamics, kBookkeeping, kStageCount };
inline constexpr std::array<const char*, kStageCount> kStageNames{"render", "perception", "act",
                                                                  "dynamics", "bookkeeping"};

// Seconds per stage. Wall: a parallel region's wall time split between the stages it runs in
// proportion to their thread-seconds, so fork-join and imbalance land on the stage they slow.
// CPU: thread CPU time summed over threads, blind to preemption by other processes (the
// machine is shared) and to idle threads (imbalance).
struct StageTimes {
  std::array<double, kStageCount> seconds{};  // s, wall
  std::array<double, kStageCount> cpu{};      // s, thread CPU
  double idle_estimate = 0;                   // s, the same work on an idle machine (makespan)
  double total() const;                       // s, wall
  double cpu_total() const;                   // s, thread CPU
  StageTimes& operator+=(const StageTimes& o);
};

// Wall time of `items` (CPU seconds each) handed out in order to the first free of `threads`
// threads, as OpenMP's schedule(dynamic, 1) does on an otherwise idle machine.
double makespan(std::span<const double> items, int threads);
double thread_cpu_s();  // s, CPU time of the calling thread
double wall_s();        // s, a steady clock

// Seconds per stage of one thread in one parallel region (own cache line each).
struct alignas(64) ThreadTimes {
  std::array<double, kStageCount> wall{};  // s
  std::array<double, kStageCount> cpu{};   // s, thread CPU
};

// The clocks of the thread running work item k of a region.
struct ItemClock {
  ThreadTimes* thread;
  double* item_cpu;  // s, CPU time of the item (for the idle-machine estimate)
  template <class F>
  void run(Stage stage, F&& f) {
    const double w0 = wall_s(), c0 = thread_cpu_s();
    f();
    const double cpu = thread_cpu_s() - c0;
    thread->wall[stage] += wall_s() - w0;
    thread->cpu[stage] += cpu;
    *item_cpu += cpu;
  }
};

// Runs f, booked on `stage` when there is a clock.
template <class F>
void timed(ItemClock* clock, Stage stage, F&& f) {
  if (clock) clock->run(stage, f);
  else f();
}

// What one caller's ticks have cost so far, and the scratch of the region being timed.
class TickTimer {
 public:
  StageTimes times;  // accumulated over every tick timed with this timer

  // A parallel region of `items` work items (engine::tick's loops).
  void begin_region(int items);
  ItemClock item(int k);  // for the calling thread
  // Books the region: `wall` split over its stages, CPU as measured, and the idle-machine
  // estimate of its items replayed on `lanes` threads.
  void end_region(double wall, int lanes);
  // A serial region of one stage on the calling thread. `own_work` false when the work runs
  // in other processes (the expert's solver workers): its CPU is then not this process's.
  template <class F>
  void serial(Stage stage, bool own_work, F&& f) {
    const double w0 = wall_s(), c0 = thread_cpu_s();
    f();
    const double cpu = thread_cpu_s() - c0;
    times.seconds[stage] += wall_s() - w0;
    times.cpu[stage] += cpu;
    if (own_work) times.idle_estimate += cpu;
  }

 private:
  std::vector<ThreadTimes> threads_;
  std::vector<double> items_;  // s, CPU time per work item of the region
};

}  // namespace swarmsim::engine
