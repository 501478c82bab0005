#include "dagger/recorder.hpp"

#include "dagger/mixing.hpp"
#include "engine/batch.hpp"
#include "engine/config_io.hpp"
#include "engine/failure.hpp"
#include "engine/metrics.hpp"
#include "engine/rollout.hpp"
#include "policies/encoder.hpp"

namespace swarmsim::dagger {

void RecordStats::add(const RecordStats& o) {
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

Recorded record_demonstrations(const engine::Model& m, const policies::StudentConfig& student_cfg,
                               Labeller& labeller, policies::Policy* student, const RecordRequest& req) {
  if (!m.render_frames)
    throw engine::ConfigError("dagger: the model does not render frames (sensors.render: never?)");
  if (req.iteration > 0 && !student)
    throw engine::ConfigError("dagger: iteration " + std::to_string(req.iteration) + " needs a student");
  const int total = static_cast<int>(req.seeds.size());

  Recorded out;
  RecordStats& st = out.stats;
  policies::ObservationEncoder encode(student_cfg);
  std::vector<std::vector<engine::Vec3>> a_std;
  for (int first = 0; first < total; first += req.parallel_episodes) {
    const int count = std::min(req.parallel_episodes, total - first);
    engine::Batch batch(m, req.seeds.subspan(first, count));
    // demos[k * n + i]: agent i of batch episode k.
    std::vector<Demo> demos(std::size_t(count) * m.n_agents);
    for (int k = 0; k < count; ++k)
      for (int i = 0; i < m.n_agents; ++i) {
        Demo& demo = demos[std::size_t(k) * m.n_agents + i];
        demo.episode = first + k;
        demo.agent = i;
        demo.seed = req.seeds[first + k];
        demo.seq.max_boxes = m.cfg.sensors.max_detections;
        demo.seq.imu_size = policies::imu_inputs(student_cfg);
      }
    labeller.begin(m, batch.all());
    if (student) student->begin(m, batch.all());

    // The act stage: the student's batch, the expert's plans, then the mixing rule and the record.
    const engine::ActFn act = [&](std::span<engine::Data* const> live) {
      const double t0 = engine::wall_s();
      a_std.resize(live.size());
      if (student) {
        student->act(m, live);
        for (std::size_t e = 0; e < live.size(); ++e) a_std[e] = live[e]->action;
      }
      const double t1 = engine::wall_s();
      const auto plans = labeller.plan(m, live);
      const double t2 = engine::wall_s();
      for (std::size_t e = 0; e < live.size(); ++e) {
        engine::Data& d = *live[e];
        for (int i = 0; i < d.n; ++i) {
          const expert::Plan& plan = plans[e][i];
          if (d.crashed[i] || engine::failed(d, i)) {  // no demonstration from a drone that cannot act
            d.action[i] = plan.command;
            continue;
          }
          const bool by_expert =
              !student || expert_executes(req.mix, req.beta, req.iteration, m, d, i, a_std[e][i], plan.command);
          d.action[i] = by_expert ? plan.command : a_std[e][i];
          Demo& demo = demos[std::size_t(d.slot) * m.n_agents + i];
          demo.seq.push_back(encode(m, d, i), plan.command);
          demo.executed_expert.push_back(by_expert ? 1 : 0);
          ++st.agent_steps;
          if (!by_expert) ++st.student_steps;
        }
      }
      st.student_s += t1 - t0;
      st.expert_s += t2 - t1;
      st.record_s += engine::wall_s() - t2;
    };

    engine::TickTimer timer;
    const double start = engine::wall_s();
    double last_report = start;
    for (auto live = engine::tick(m, batch, act, &timer); !live.empty(); live = engine::tick(m, batch, act, &timer)) {
      if (!req.progress || engine::wall_s() - last_report < req.progress_every) continue;
      last_report = engine::wall_s();
      req.progress({st.episodes, total, req.seeds[first], req.seeds[first + count - 1], live[0]->t,
                    static_cast<int>(live.size()), last_report - start});
    }
    const engine::StageTimes& t = timer.times;
    st.observe_s += t.seconds[engine::kRender] + t.seconds[engine::kPerception];
    st.advance_s += t.seconds[engine::kDynamics] + t.seconds[engine::kBookkeeping];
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
