#include "dagger/collector.hpp"

#include <chrono>

#include "engine/config_io.hpp"
#include "engine/metrics.hpp"
#include "engine/rollout.hpp"
#include "dagger/mixing.hpp"

namespace swarmsim::dagger {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
}  // namespace

void CollectStats::add(const CollectStats& o) {
  episodes += o.episodes;
  successes += o.successes;
  agent_steps += o.agent_steps;
  student_steps += o.student_steps;
  expert_failures += o.expert_failures;
  observe_s += o.observe_s;
  student_s += o.student_s;
  expert_s += o.expert_s;
  record_s += o.record_s;
  advance_s += o.advance_s;
}

Collected collect(const engine::Model& m, const policies::StudentConfig& student_cfg,
                  Labeller& labeller, policies::Policy* student, const CollectRequest& req) {
  if (!m.render_frames)
    throw engine::ConfigError("dagger: the model does not render frames (sensors.render: never?)");
  if (req.iteration > 0 && !student)
    throw engine::ConfigError("dagger: iteration " + std::to_string(req.iteration) + " needs a student");
  const int K = m.cfg.sensors.max_detections;
  const int raw_h = m.cfg.sensors.depth.height, raw_w = m.cfg.sensors.depth.width;
  const int pixels = student_cfg.depth_height * student_cfg.depth_width;
  const int total = static_cast<int>(req.seeds.size());

  Collected out;
  std::vector<float> pooled(pixels);
  std::vector<std::vector<engine::Vec3>> a_std;
  for (int first = 0; first < total; first += req.parallel_episodes) {
    const int count = std::min(req.parallel_episodes, total - first);
    std::vector<engine::Data> batch;
    std::vector<engine::Data*> ptrs;
    batch.reserve(count);
    for (int k = 0; k < count; ++k) batch.push_back(engine::make_data(m, req.seeds[first + k]));
    for (int k = 0; k < count; ++k) batch[k].slot = k, ptrs.push_back(&batch[k]);
    // demos[k * n + i]: agent i of batch episode k.
    std::vector<Demo> demos(std::size_t(count) * m.n_agents);
    for (int k = 0; k < count; ++k)
      for (int i = 0; i < m.n_agents; ++i) {
        Demo& demo = demos[std::size_t(k) * m.n_agents + i];
        demo.episode = first + k;
        demo.agent = i;
        demo.seed = req.seeds[first + k];
        demo.seq.max_boxes = K;
      }
    labeller.begin(m, ptrs);
    if (student) student->begin(m, ptrs);

    CollectStats& st = out.stats;
    Clock::time_point act_start, act_end;
    const engine::ActFn act = [&](std::span<engine::Data* const> live) {
      act_start = Clock::now();
      a_std.resize(live.size());
      if (student) {
        student->act(m, live);
        for (std::size_t e = 0; e < live.size(); ++e) a_std[e] = live[e]->action;
      }
      const auto t_student = Clock::now();
      const auto plans = labeller.plan(m, live);
      const auto t_expert = Clock::now();
      for (std::size_t e = 0; e < live.size(); ++e) {
        engine::Data& d = *live[e];
        for (int i = 0; i < d.n; ++i) {
          const expert::Plan& plan = plans[e][i];
          if (d.crashed[i]) {
            d.action[i] = plan.command;
            continue;
          }
          const bool by_expert =
              !student || expert_executes(req.mix, req.beta, req.iteration, m, d, i, a_std[e][i], plan.command);
          d.action[i] = by_expert ? plan.command : a_std[e][i];
          d.action_from_expert[i] = by_expert ? 1 : 0;
          Demo& demo = demos[std::size_t(d.slot) * m.n_agents + i];
          policies::pool_depth(d.depth.data() + std::size_t(i) * raw_h * raw_w, raw_h, raw_w,
                               student_cfg, pooled.data());
          demo.seq.push_back(
              std::span<const float>(d.detections.data() + std::size_t(i) * K * 4, std::size_t(K) * 4),
              std::min(d.detection_count[i], K), pooled,
              std::span<const float>(d.imu.data() + std::size_t(i) * engine::kImuSize, engine::kImuSize),
              plan.command);
          demo.executed_expert.push_back(by_expert ? 1 : 0);
          ++st.agent_steps;
          if (!by_expert) ++st.student_steps;
        }
      }
      act_end = Clock::now();
      st.student_s += seconds(act_start, t_student);
      st.expert_s += seconds(t_student, t_expert);
      st.record_s += seconds(t_expert, act_end);
    };

    std::vector<engine::Data*> live;
    for (;;) {
      live.clear();
      for (auto& d : batch)
        if (!d.done) live.push_back(&d);
      if (live.empty()) break;
      const auto t0 = Clock::now();
      engine::tick(m, live, act);
      const auto t1 = Clock::now();
      st.observe_s += seconds(t0, act_start);
      st.advance_s += seconds(act_end, t1);
    }
    for (int k = 0; k < count; ++k) {
      const engine::EpisodeMetrics em = engine::episode_metrics(m, batch[k]);
      ++st.episodes;
      if (em.success) ++st.successes;
      st.expert_failures += batch[k].policy_failures;
      for (int i = 0; i < m.n_agents; ++i) {
        Demo& demo = demos[std::size_t(k) * m.n_agents + i];
        demo.success = em.success;
        if (demo.seq.ticks > 0) out.demos.push_back(std::move(demo));
      }
    }
  }
  return out;
}

}  // namespace swarmsim::dagger
