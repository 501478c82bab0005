#include "policies/rl_actor.hpp"

#include <algorithm>
#include <cmath>

#include "engine/config_io.hpp"
#include "policies/binary_file.hpp"

namespace swarmsim::policies {

namespace {
const std::string kWhat = "RL actor file";

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw engine::ConfigError(path + ": " + kWhat + " " + why);
}

// Throws naming the file when the layer sizes do not fit the feature layout and a velocity.
void check_layers(const Actor& a, const std::string& path) {
  if (a.sizes.size() < 2) fail(path, "has no layers");
  for (int s : a.sizes)
    if (s < 1) fail(path, "has a layer of size " + std::to_string(s));
  const int F = feature_size(a.layout);
  if (a.sizes.front() != F)
    fail(path, "takes " + std::to_string(a.sizes.front()) + " inputs, its feature layout has " + std::to_string(F));
  if (a.sizes.back() != 3) fail(path, "outputs " + std::to_string(a.sizes.back()) + " values, a velocity has 3");
}

// Throws naming the file when the shapes of `a` do not fit together.
void check_shapes(const Actor& a, const std::string& path) {
  check_layers(a, path);
  const int F = a.sizes.front();
  if (a.mean.size() != std::size_t(F) || a.std.size() != std::size_t(F))
    fail(path, "holds feature statistics of " + std::to_string(a.mean.size()) + " features for " + std::to_string(F));
  if (std::any_of(a.std.begin(), a.std.end(), [](float s) { return !(s > 0.0f); }))
    fail(path, "holds a feature std that is not positive");
  if (!(a.clip > 0.0f)) fail(path, "holds a clip that is not positive");
  if (!(a.action_scale > 0.0)) fail(path, "holds an action scale that is not positive");
  if (a.params.size() != actor_parameters(a.sizes))
    fail(path, "holds " + std::to_string(a.params.size()) + " parameters, its layers need " +
         std::to_string(actor_parameters(a.sizes)));
}
}  // namespace

std::size_t actor_parameters(const std::vector<int>& sizes) {
  std::size_t n = 0;
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) n += std::size_t(sizes[l] + 1) * sizes[l + 1];
  return n;
}

void save_actor(const std::string& path, const Actor& a) {
  check_shapes(a, path);
  std::string out(kActorMagic, sizeof(kActorMagic));
  binary::put(out, kActorVersion);
  binary::put(out, std::uint32_t(kFeatureLayoutId));
  binary::put_block(out, engine::write_config(a.layout));
  binary::put_block(out, engine::write_config(a.frames));
  binary::put_block(out, a.algorithm);
  binary::put(out, std::uint32_t(a.activation));
  binary::put(out, std::uint32_t(a.sizes.size() - 1));
  for (int s : a.sizes) binary::put(out, std::uint32_t(s));
  binary::put(out, a.action_scale);
  binary::put(out, a.clip);
  binary::put_floats(out, a.mean.data(), a.mean.size());
  binary::put_floats(out, a.std.data(), a.std.size());
  binary::put(out, std::uint64_t(a.params.size()));
  binary::put_floats(out, a.params.data(), a.params.size());
  binary::write_checked(path, std::move(out));
}

Actor load_actor(const std::string& path) {
  const std::string bytes = binary::read_magic(path, kActorMagic, kWhat);
  binary::Reader r{bytes, path, kWhat};
  if (const auto version = r.get<std::uint32_t>(); version != kActorVersion)
    throw engine::ConfigError(path + ": " + kWhat + " version " + std::to_string(version) + ", this build reads version " +
                              std::to_string(kActorVersion));
  r.check_sum();
  if (const auto id = r.get<std::uint32_t>(); id != std::uint32_t(kFeatureLayoutId))
    throw engine::ConfigError(path + ": " + kWhat + " reads feature layout " + std::to_string(id) +
                              ", this build computes layout " + std::to_string(kFeatureLayoutId));
  Actor a;
  a.layout = binary::parse_block<FeatureLayout>(r.get_block(), path, "feature layout");
  a.frames = binary::parse_block<Frames>(r.get_block(), path, "frames record");
  a.algorithm = r.get_block();
  const auto activation = r.get<std::uint32_t>();
  if (activation > std::uint32_t(Activation::kRelu))
    throw engine::ConfigError(path + ": " + kWhat + " has unknown activation " + std::to_string(activation));
  a.activation = Activation(activation);
  const auto layers = r.get<std::uint32_t>();
  r.need(std::size_t(layers + 1) * 4);
  for (std::uint32_t l = 0; l <= layers; ++l) a.sizes.push_back(int(r.get<std::uint32_t>()));
  check_layers(a, path);  // before the sizes say how much to read
  a.action_scale = r.get<double>();
  a.clip = r.get<float>();
  const int F = a.sizes.front();
  a.mean.resize(std::size_t(F));
  a.std.resize(std::size_t(F));
  r.get_floats(a.mean.data(), a.mean.size());
  r.get_floats(a.std.data(), a.std.size());
  const auto n = r.get<std::uint64_t>();
  if (n > (r.end - r.at) / sizeof(float)) r.need(n * sizeof(float));
  a.params.resize(n);
  r.get_floats(a.params.data(), n);
  r.finish();
  check_shapes(a, path);
  return a;
}

ActorNetwork::ActorNetwork(const Actor& a)
    : activation_(a.activation), scale_(a.action_scale), clip_(a.clip),
      mean_(Eigen::Map<const Eigen::VectorXf>(a.mean.data(), Eigen::Index(a.mean.size())).cast<double>()),
      std_(Eigen::Map<const Eigen::VectorXf>(a.std.data(), Eigen::Index(a.std.size())).cast<double>()) {
  const float* p = a.params.data();
  for (std::size_t l = 0; l + 1 < a.sizes.size(); ++l) {
    const int in = a.sizes[l], out = a.sizes[l + 1];
    w_.push_back(Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(p, out, in)
                     .cast<double>());
    p += std::size_t(out) * in;
    b_.push_back(Eigen::Map<const Eigen::VectorXf>(p, out).cast<double>());
    p += out;
  }
}

Eigen::Vector3d ActorNetwork::operator()(const float* features) const {
  Eigen::VectorXd x = ((Eigen::Map<const Eigen::VectorXf>(features, mean_.size()).cast<double>() - mean_).array() /
                       std_.array()).cwiseMax(-clip_).cwiseMin(clip_).matrix();
  for (std::size_t l = 0; l < w_.size(); ++l) {
    x = w_[l] * x + b_[l];
    if (l + 1 == w_.size()) break;
    if (activation_ == Activation::kTanh)
      x = x.array().tanh().matrix();
    else
      x = x.cwiseMax(0.0);
  }
  return scale_ * x.array().tanh().matrix();
}

RlActorPolicy::RlActorPolicy(const std::string& path) : actor_(load_actor(path)), source_(path), net_(actor_) {}

void RlActorPolicy::check(const engine::EngineConfig& cfg) const {
  check_frames(actor_.frames, cfg.sensors, source_, "RL actor");
  const auto& cam = cfg.sensors.depth;
  if (cam.height < actor_.layout.depth_height || cam.width < actor_.layout.depth_width)
    throw engine::ConfigError("sensors.depth: " + std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                              " frames are smaller than the actor's (" + source_ + ") " +
                              std::to_string(actor_.layout.depth_width) + "x" +
                              std::to_string(actor_.layout.depth_height) + " pooled depth");
}

void RlActorPolicy::begin(const engine::Model& m, std::span<engine::Data* const>) {
  check(m.cfg);
  encoder_ = std::make_unique<FeatureEncoder>(actor_.layout, m.cfg.sensors.gray);
  features_.resize(std::size_t(encoder_->size()));
}

void RlActorPolicy::act(const engine::Model& m, std::span<engine::Data* const> live) {
  for (engine::Data* d : live)
    for (int i = 0; i < d->n; ++i) {
      (*encoder_)(m, *d, i, features_.data());
      d->action[i] = net_(features_.data());
    }
}

}  // namespace swarmsim::policies
