// swarmsim render: one agent's frames at one control tick, as images a person can check.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <utility>

#include <nlohmann/json.hpp>

#include "engine/atomic_file.hpp"
#include "engine/detector.hpp"
#include "engine/render.hpp"
#include "engine/rollout.hpp"
#include "engine/step.hpp"
#include "experiments/commands.hpp"
#include "experiments/draw.hpp"
#include "experiments/png.hpp"
#include "experiments/policy_factory.hpp"
#include "experiments/results.hpp"
#include "experiments/runner.hpp"

namespace swarmsim::experiments {

namespace {

namespace fs = std::filesystem;

struct RenderCommand {
  ExperimentOptions exp;
  int step = 0;
  int agent = 0;
  std::string isa;
  std::string out;
};

nlohmann::json box_json(const engine::NormBox& b) {
  return {{"x", b[0]}, {"y", b[1]}, {"size_x", b[2]}, {"size_y", b[3]}};
}

void render_command(const RenderCommand& c) {
  ExperimentOptions opt = c.exp;
  if (!c.isa.empty()) opt.overrides.push_back("sensors.isa=" + c.isa);
  const Experiment e = load(opt);
  auto policy = make_policy(e, e.policy);
  const engine::Model m = compile_model(with_swarm_size_of(e, e.seed), policy->reads_frames(), true, true);
  if (c.agent < 0 || c.agent >= m.n_agents)
    throw engine::ConfigError("--agent " + std::to_string(c.agent) + ": the scene has " +
                              std::to_string(m.n_agents) + " drones");
  engine::Batch batch(m, e.seed, 1);
  engine::Data& d = batch[0];
  policy->begin(m, batch.all());
  const engine::ActFn act = [&](std::span<engine::Data* const> l) { policy->act(m, l); };
  while (d.step < c.step) {
    if (d.done)
      throw engine::ConfigError("--step " + std::to_string(c.step) + ": the episode ended at step " +
                                std::to_string(d.step));
    engine::tick(m, batch, act);
  }
  engine::observe(m, d);

  const auto& s = m.cfg.sensors;
  const int gw = s.gray.width, gh = s.gray.height, dw = s.depth.width, dh = s.depth.height;
  const std::uint8_t* gray = engine::gray_of(m, std::as_const(d), c.agent).data();
  const float* depth = engine::depth_of(m, std::as_const(d), c.agent).data();

  // Near is red, far (and nothing within max_range) dark blue; a scale bar from 0 m (left) to
  // max_range (right) runs under the frame.
  constexpr int kBar = 10;  // px
  std::vector<std::uint8_t> depth_rgb(static_cast<std::size_t>(dw) * (dh + kBar) * 3, 255);
  for (std::size_t p = 0; p < static_cast<std::size_t>(dw) * dh; ++p)
    turbo(1.0 - depth[p] / s.max_range, &depth_rgb[3 * p]);
  for (int y = dh + 2; y < dh + kBar; ++y)
    for (int x = 0; x < dw; ++x)
      turbo(1.0 - (x + 0.5) / dw, &depth_rgb[3 * (static_cast<std::size_t>(y) * dw + x)]);

  std::vector<int> ids;
  engine::render_drone_ids(m, d, c.agent, ids);
  std::vector<engine::NormBox> truth;
  nlohmann::json truth_json = nlohmann::json::array();
  for (const auto& b : engine::id_boxes(ids, gw, gh, s.gray.wraps())) {
    engine::NormBox n;
    engine::normalise_box(b, gw, gh, n.data());
    truth.push_back(n);
    nlohmann::json j = box_json(n);
    j["drone"] = ids[b.first];
    j["pixels"] = b.pixels;
    truth_json.push_back(j);
  }
  const float* det = engine::detections_of(m, d, c.agent).data();
  const int count = d.detection_count[c.agent];
  nlohmann::json det_json = nlohmann::json::array();
  std::vector<std::uint8_t> boxes_rgb(static_cast<std::size_t>(gw) * gh * 3);
  for (std::size_t p = 0; p < static_cast<std::size_t>(gw) * gh; ++p)
    std::fill_n(&boxes_rgb[3 * p], 3, gray[p]);
  const std::uint8_t red[3] = {230, 40, 40}, green[3] = {40, 220, 60};
  for (const auto& t : truth) draw_box(boxes_rgb, gw, gh, t, red);
  for (int k = 0; k < count; ++k) {
    const float* box = det + engine::kBoxSize * k;
    const engine::NormBox b{box[0], box[1], box[2], box[3]};
    draw_box(boxes_rgb, gw, gh, b, green);
    det_json.push_back(box_json(b));
  }
  const engine::DetectionScore score = engine::score_detections(det, count, truth);
  const nlohmann::json doc = {
      {"step", d.step},
      {"agent", c.agent},
      {"seed", d.seed},
      {"isa", engine::render_isa(*m.world->render)},
      {"gray_size", {gw, gh}},
      {"depth_png", "turbo colour map: red = near, dark blue = max_range m; bar below: 0 m (left) to max_range (right)"},
      {"max_range", s.max_range},
      {"detections", det_json},
      {"ground_truth", truth_json},
      {"precision", score.precision()},
      {"recall", score.recall()},
      {"note", "boxes are [x, y] centre and size normalised to the gray image; "
               "boxes.png: green = detections, red = ground truth"}};

  fs::create_directories(c.out);
  const fs::path out(c.out);
  engine::write_file_atomic((out / "gray.png").string(), encode_png(gw, gh, 1, gray));
  engine::write_file_atomic((out / "depth.png").string(), encode_png(dw, dh + kBar, 3, depth_rgb.data()));
  engine::write_file_atomic((out / "boxes.png").string(), encode_png(gw, gh, 3, boxes_rgb.data()));
  engine::write_file_atomic((out / "boxes.json").string(), doc.dump(2) + "\n");
  engine::write_file_atomic((out / "scene.yaml").string(), engine::write_config(d.world->scene));  // the episode's own
  std::cout << "step " << d.step << " agent " << c.agent << ": " << count << " detections, "
            << truth.size() << " visible drones, isa=" << engine::render_isa(*m.world->render) << "\n";
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto r = std::make_shared<RenderCommand>();
  auto* cmd = app.add_subcommand("render", "write one agent's gray, depth and boxes at a control tick");
  add_experiment_options(cmd, r->exp);
  cmd->add_option("--step", r->step, "control tick to render (0 = the start)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--agent", r->agent, "agent index")->check(CLI::NonNegativeNumber);
  cmd->add_option("--isa", r->isa, "Embree ISA (overrides sensors.isa)")
      ->check(CLI::IsMember({"auto", "sse4.2", "avx2", "avx512"}));
  cmd->add_option("--out", r->out, "output folder")->required();
  cmd->callback([r] { render_command(*r); });
}

}  // namespace swarmsim::experiments
