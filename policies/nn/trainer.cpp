#include "policies/nn/trainer.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "engine/config_io.hpp"
#include "engine/rng.hpp"

namespace swarmsim::policies {

namespace {

std::vector<float> init_params(const nn::Network& net, std::uint64_t seed) {
  std::vector<float> p(net.size());
  net.init(seed, p.data());
  return p;
}

double learning_rate(const TrainConfig& c, int epoch) {
  if (c.lr_schedule == LrSchedule::kCosine)
    return c.lr_min + 0.5 * (c.lr - c.lr_min) * (1 + std::cos(M_PI * epoch / c.epochs));
  if (c.lr_schedule == LrSchedule::kStep) return c.lr * std::pow(c.lr_step_gamma, epoch / c.lr_step_epochs);
  return c.lr;
}

}  // namespace

Trainer::Trainer(const StudentConfig& cfg, double output_scale, std::optional<Frames> frames)
    : w_{cfg, output_scale, InputStats(nn::box_features(cfg), imu_inputs(cfg)), {}, std::move(frames)},
      net_(cfg, output_scale),
      features_(cfg, w_.frames ? &w_.frames->gray : nullptr) {
  w_.params = init_params(net_, cfg.train.seed);
}

Trainer::Trainer(Weights w)
    : w_(std::move(w)),
      net_(w_.config, w_.output_scale),
      features_(w_.config, w_.frames ? &w_.frames->gray : nullptr),
      stats_fitted_(true) {}

std::vector<Trainer::Chunk> Trainer::chunks(std::span<const Sequence> data,
                                            std::span<const int> seqs) const {
  const int len = w_.config.train.chunk_ticks, ctx = net_.window() - 1;
  std::vector<Chunk> out;
  for (int s : seqs)
    for (int start = 0; start < data[s].ticks; start += len)
      out.push_back({s, start, std::min(len, data[s].ticks - start), std::min(ctx, start)});
  return out;
}

void Trainer::make_batch(std::span<const Sequence> data, std::span<const Chunk> task, bool train,
                         int epoch, nn::Batch<float>& b) const {
  const int S = int(task.size());
  int T = 0, boxes = 0;
  for (const Chunk& c : task) {
    T = std::max(T, c.context + c.ticks);
    for (int t = c.start - c.context; t < c.start + c.ticks; ++t) boxes += data[c.seq].detection_count[t];
  }
  const int pixels = w_.config.depth_height * w_.config.depth_width, imu_size = imu_inputs(w_.config);
  // Padding after a chunk's end: causal layers never let it reach the loss ticks.
  static thread_local std::vector<float> zeros, boxes_m, depth_m, imu_m;
  zeros.assign(std::max(pixels, imu_size), 0.0f);
  depth_m.resize(pixels);
  imu_m.resize(imu_size);
  b.sequences = S;
  b.ticks = T;
  b.train = train;
  b.dropout_seed = w_.config.train.seed;
  b.dropout_epoch = std::uint64_t(epoch);
  b.seq_id.resize(S);
  b.tick0.resize(S);
  reset_inputs(b.in, T * S, boxes, features_.size(), pixels, imu_size);
  for (int s = 0; s < S; ++s) {
    b.seq_id[s] = std::uint64_t(task[s].seq);
    b.tick0[s] = task[s].start - task[s].context;
  }
  for (int t = 0; t < T; ++t)
    for (int s = 0; s < S; ++s) {
      const Chunk& c = task[s];
      const Sequence& q = data[c.seq];
      const int tick = c.start - c.context + t;
      if (t < c.context + c.ticks) {
        InputTick in = q.tick(tick);
        if (c.mirrored) {
          boxes_m.resize(in.boxes.size());
          mirror_observation(in.boxes.data(), in.count(), in.depth.data(), w_.config.depth_height,
                             w_.config.depth_width, in.imu.data(), imu_size, boxes_m.data(), depth_m.data(),
                             imu_m.data());
          in = {boxes_m, depth_m, imu_m};
        }
        fill_column(b.in, w_.stats, features_, t * S + s, in);
      } else
        fill_column(b.in, w_.stats, features_, t * S + s, InputTick{{}, std::span(zeros).first(pixels), std::span(zeros).first(imu_size)});
    }
}

double Trainer::task_loss(std::span<const Sequence> data, std::span<const Chunk> task, bool train,
                          int epoch, double scale, float* g, nn::Tape<float>& tape) const {
  nn::Batch<float> b;
  make_batch(data, task, train, epoch, b);
  net_.forward(w_.params.data(), b, tape);
  const bool l1 = w_.config.train.loss == Loss::kL1;
  nn::Mat<float> dout = nn::Mat<float>::Zero(nn::kActionSize, tape.out.cols());
  double loss = 0;
  const int S = b.sequences;
  for (int s = 0; s < S; ++s) {
    const Chunk& c = task[s];
    for (int t = c.context; t < c.context + c.ticks; ++t) {
      const int col = t * S + s;
      const int tick = c.start - c.context + t;
      float label[3];
      const float* action = data[c.seq].actions.data() + std::size_t(tick) * 3;
      if (c.mirrored)
        mirror_action(action, label);
      else
        std::copy(action, action + 3, label);
      const double w = data[c.seq].weight_at(tick);
      for (int k = 0; k < nn::kActionSize; ++k) {
        const double diff = double(tape.out(k, col)) - label[k];
        loss += w * (l1 ? std::abs(diff) : diff * diff);
        dout(k, col) = float(scale * w * (l1 ? (diff > 0) - (diff < 0) : 2 * diff));
      }
    }
  }
  if (g) net_.backward(w_.params.data(), g, b, tape, dout);
  return loss;
}

namespace {
// The tasks of a list of chunks: consecutive groups of task_chunks.
std::vector<std::span<const Trainer::Chunk>> split_tasks(std::span<const Trainer::Chunk> all,
                                                         int task_chunks) {
  std::vector<std::span<const Trainer::Chunk>> tasks;
  for (std::size_t i = 0; i < all.size(); i += task_chunks)
    tasks.push_back(all.subspan(i, std::min<std::size_t>(task_chunks, all.size() - i)));
  return tasks;
}

long long loss_ticks(std::span<const Trainer::Chunk> cs) {
  long long n = 0;
  for (const auto& c : cs) n += c.ticks;
  return n;
}

// Sum of the loss weights of the chunks' loss ticks, in chunk order.
double loss_weight(std::span<const Sequence> data, std::span<const Trainer::Chunk> cs) {
  double w = 0;
  for (const auto& c : cs)
    for (int t = c.start; t < c.start + c.ticks; ++t) w += data[c.seq].weight_at(t);
  return w;
}
}  // namespace

double Trainer::mean_loss(std::span<const Sequence> data, std::span<const Chunk> all,
                          int threads) const {
  const auto tasks = split_tasks(all, w_.config.train.task_chunks);
  std::vector<double> loss(tasks.size());
  std::vector<nn::Tape<float>> tapes(threads);
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (int i = 0; i < int(tasks.size()); ++i)
    loss[i] = task_loss(data, tasks[i], false, 0, 0, nullptr, tapes[omp_get_thread_num()]);
  const double total = std::accumulate(loss.begin(), loss.end(), 0.0);  // task order
  const double w = loss_weight(data, all);
  return w > 0 ? total / w : 0.0;
}

double Trainer::evaluate(std::span<const Sequence> data, int threads) const {
  std::vector<int> all(data.size());
  std::iota(all.begin(), all.end(), 0);
  const auto cs = chunks(data, all);
  return mean_loss(data, cs, threads);
}

std::vector<float> Trainer::predict(const Sequence& s) const {
  const Chunk c{0, 0, s.ticks, 0};
  nn::Batch<float> b;
  make_batch(std::span(&s, 1), std::span(&c, 1), false, 0, b);
  nn::Tape<float> tape;
  net_.forward(w_.params.data(), b, tape);
  return std::vector<float>(tape.out.data(), tape.out.data() + tape.out.size());
}

TrainReport Trainer::fit(std::span<const Sequence> data, int threads, const EpochFn& after_epoch) {
  const TrainConfig& tc = w_.config.train;
  threads = std::max(1, threads);
  std::vector<int> train_ids, val_ids;
  for (int i = 0; i < int(data.size()); ++i) {
    const engine::RngKey key{tc.seed, std::uint64_t(i), 0, engine::Stream::kShuffle};
    (engine::uniform(key, 1) < tc.val_fraction ? val_ids : train_ids).push_back(i);
  }
  if (train_ids.empty()) std::swap(train_ids, val_ids);
  if (train_ids.empty()) throw engine::ConfigError("student training: no sequences to train on");
  for (const Sequence& q : data)
    if (q.imu_size != imu_inputs(w_.config))
      throw engine::ConfigError("student training: the data holds " + std::to_string(q.imu_size) +
                                " IMU entries a tick and the student reads " + std::to_string(imu_inputs(w_.config)) +
                                " (student.altitude_input " + (w_.config.altitude_input ? "on" : "off") +
                                "); data for the other setting has to be collected anew");
  if (tc.mirror > 0 && w_.frames && w_.frames->mount[1] != 0)
    throw engine::ConfigError("student.train.mirror: the cameras are mounted to the side (sensors.mount has a "
                              "nonzero y), so a mirrored frame is not what the mirrored drone would see; set "
                              "mirror to 0");
  if (!stats_fitted_) {
    std::vector<Sequence> train_data;
    for (int i : train_ids) train_data.push_back(data[i]);
    w_.stats = fit_stats(train_data, features_);
    stats_fitted_ = true;
  }
  const std::vector<Chunk> train_chunks = chunks(data, train_ids), val_chunks = chunks(data, val_ids);

  const std::size_t n = net_.size();
  const int tasks_per_batch = (tc.batch_chunks + tc.task_chunks - 1) / tc.task_chunks;
  std::vector<std::vector<float>> grads(tasks_per_batch, std::vector<float>(n));
  std::vector<float> grad(n), m(n, 0.0f), v(n, 0.0f), best = w_.params;
  std::vector<nn::Tape<float>> tapes(threads);
  double best_loss = INFINITY;
  long long adam_t = 0;
  int since_best = 0;
  TrainReport rep;
  const auto t0 = std::chrono::steady_clock::now();

  for (int epoch = 0; epoch < tc.epochs; ++epoch) {
    // Minibatch order: chunks sorted by a counter-based key of (seed, chunk, epoch).
    std::vector<std::pair<double, int>> keyed(train_chunks.size());
    for (int i = 0; i < int(train_chunks.size()); ++i)
      keyed[i] = {engine::uniform({tc.seed, std::uint64_t(i), std::uint64_t(epoch), engine::Stream::kShuffle}), i};
    std::sort(keyed.begin(), keyed.end());
    std::vector<Chunk> order(train_chunks.size());
    for (std::size_t i = 0; i < keyed.size(); ++i) {
      const int id = keyed[i].second;
      order[i] = train_chunks[id];
      order[i].mirrored =
          engine::uniform({tc.seed, std::uint64_t(id), std::uint64_t(epoch), engine::Stream::kMirror}) < tc.mirror;
    }

    const double lr = learning_rate(tc, epoch);
    double epoch_loss = 0;
    for (std::size_t b0 = 0; b0 < order.size(); b0 += tc.batch_chunks) {
      const std::span<const Chunk> batch =
          std::span(order).subspan(b0, std::min<std::size_t>(tc.batch_chunks, order.size() - b0));
      const auto tasks = split_tasks(batch, tc.task_chunks);
      const double scale = 1.0 / std::max(loss_weight(data, batch), 1e-12);
      std::vector<double> loss(tasks.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic)
      for (int i = 0; i < int(tasks.size()); ++i) {
        std::fill(grads[i].begin(), grads[i].end(), 0.0f);
        loss[i] = task_loss(data, tasks[i], true, epoch, scale, grads[i].data(), tapes[omp_get_thread_num()]);
      }
      // Fixed-order reduction: task 0 + task 1 + ... whoever computed them.
      grad = grads[0];
      for (std::size_t i = 1; i < tasks.size(); ++i)
        for (std::size_t k = 0; k < n; ++k) grad[k] += grads[i][k];
      for (double l : loss) epoch_loss += l;
      rep.samples += loss_ticks(batch);

      double norm2 = 0;
      for (float x : grad) norm2 += double(x) * x;
      const double norm = std::sqrt(norm2);
      const float clip = tc.clip_norm > 0 && norm > tc.clip_norm ? float(tc.clip_norm / norm) : 1.0f;
      ++adam_t;
      const double c1 = 1 - std::pow(tc.beta1, double(adam_t)), c2 = 1 - std::pow(tc.beta2, double(adam_t));
      const float step = float(lr * std::sqrt(c2) / c1);
      const float b1 = float(tc.beta1), b2 = float(tc.beta2);
      const float eps = float(tc.eps * std::sqrt(c2));  // eps on the bias-corrected second moment
      for (std::size_t k = 0; k < n; ++k) {
        const float gk = grad[k] * clip;
        m[k] = b1 * m[k] + (1 - b1) * gk;
        v[k] = b2 * v[k] + (1 - b2) * gk * gk;
        w_.params[k] -= step * m[k] / (std::sqrt(v[k]) + eps);
      }
    }
    rep.train_loss.push_back(epoch_loss / std::max(loss_weight(data, train_chunks), 1e-12));
    const double val = val_chunks.empty() ? rep.train_loss.back() : mean_loss(data, val_chunks, threads);
    rep.val_loss.push_back(val);
    rep.epochs = epoch + 1;
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const bool improved = val < best_loss;
    if (improved) {
      best_loss = val;
      best = w_.params;
      rep.best_epoch = epoch;
      since_best = 0;
    }
    if (after_epoch) after_epoch(rep);
    if (!improved && ++since_best >= tc.patience) break;
  }
  w_.params = std::move(best);
  return rep;
}

}  // namespace swarmsim::policies
