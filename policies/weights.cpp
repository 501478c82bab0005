#include "policies/weights.hpp"

#include <optional>

#include "engine/config_io.hpp"
#include "policies/binary_file.hpp"
#include "policies/nn/network.hpp"

namespace swarmsim::policies {

namespace {

using binary::put;
using binary::parse_block;
using binary::put_floats;
const std::string kWhat = "student weight file";

// Box mean and std, depth mean and std, IMU mean and std.
std::size_t stats_floats(const StudentConfig& c) { return 2 * std::size_t(nn::box_features(c)) + 2 + 2 * std::size_t(nn::imu_inputs(c)); }

InputStats unpack_stats(const StudentConfig& c, const float* f) {
  InputStats s(nn::box_features(c), nn::imu_inputs(c));
  std::size_t k = 0;
  for (float& v : s.box_mean) v = f[k++];
  for (float& v : s.box_std) v = f[k++];
  s.depth_mean = f[k++];
  s.depth_std = f[k++];
  for (float& v : s.imu_mean) v = f[k++];
  for (float& v : s.imu_std) v = f[k++];
  return s;
}

// The architecture part of a config as YAML (everything but the training settings).
YAML::Node architecture(const StudentConfig& c) {
  YAML::Node n = YAML::Load(engine::write_config(c));
  n.remove("train");
  return n;
}

struct Difference {
  std::string key, have, want;
};

// The first key of `want` (dotted below nested maps) whose value (as YAML) differs in `have`.
std::optional<Difference> first_difference(const YAML::Node& have, const YAML::Node& want,
                                           const std::string& prefix = "") {
  for (auto it = want.begin(); it != want.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    if (it->second.IsMap()) {
      if (auto d = first_difference(have[key], it->second, prefix + key + ".")) return d;
      continue;
    }
    YAML::Emitter a, b;
    a << have[key];
    b << it->second;
    if (std::string(a.c_str()) != b.c_str()) return Difference{prefix + key, a.c_str(), b.c_str()};
  }
  return std::nullopt;
}

}  // namespace

std::vector<float> pack_stats(const InputStats& s) {
  std::vector<float> f(s.box_mean.begin(), s.box_mean.end());
  f.insert(f.end(), s.box_std.begin(), s.box_std.end());
  f.push_back(s.depth_mean);
  f.push_back(s.depth_std);
  f.insert(f.end(), s.imu_mean.begin(), s.imu_mean.end());
  f.insert(f.end(), s.imu_std.begin(), s.imu_std.end());
  return f;
}

Frames frames_of(const engine::SensorConfig& s) {
  return {.gray = s.gray,
          .depth = s.depth,
          .max_range = s.max_range,
          .max_detections = s.max_detections,
          .min_box_pixels = s.min_box_pixels,
          .mount = s.mount,
          .mount_pitch_deg = s.mount_pitch_deg};
}

void check_frames(const Frames& trained, const engine::SensorConfig& experiment, const std::string& source,
                  const std::string& who) {
  const YAML::Node want = YAML::Load(engine::write_config(trained));
  const YAML::Node have = YAML::Load(engine::write_config(frames_of(experiment)));
  if (const auto d = first_difference(have, want))
    throw engine::ConfigError("sensors." + d->key + ": the experiment has " + d->have + ", the " + who + " (" +
                              source + ") was trained with " + d->want);
}

void save_weights(const std::string& path, const Weights& w) {
  const nn::Network net(w.config, w.output_scale);
  if (w.params.size() != net.size())
    throw engine::ConfigError(path + ": refusing to save " + std::to_string(w.params.size()) +
                              " parameters for an architecture of " + std::to_string(net.size()));
  std::string out(kWeightsMagic, sizeof(kWeightsMagic));
  put(out, kWeightsVersion);
  binary::put_block(out, engine::write_config(w.config));
  binary::put_block(out, w.frames ? engine::write_config(*w.frames) : std::string());
  put(out, w.output_scale);
  const std::vector<float> stats = pack_stats(w.stats);
  if (stats.size() != stats_floats(w.config))
    throw engine::ConfigError(path + ": refusing to save input statistics of " +
                              std::to_string(w.stats.box_mean.size()) + " box features for student.det_features " +
                              engine::name_of(w.config.det_features));
  put_floats(out, stats.data(), stats.size());
  put(out, std::uint64_t(w.params.size()));
  put_floats(out, w.params.data(), w.params.size());
  binary::write_checked(path, std::move(out));
}

Weights load_weights(const std::string& path, const StudentConfig* expect) {
  const std::string bytes = binary::read_magic(path, kWeightsMagic, kWhat);
  binary::Reader r{bytes, path, kWhat};
  const auto version = r.get<std::uint32_t>();
  if (version != 1 && version != kWeightsVersion)
    throw engine::ConfigError(path + ": student weight file version " + std::to_string(version) +
                              ", this build reads versions 1 to " + std::to_string(kWeightsVersion));
  r.check_sum();

  Weights w;
  w.config = parse_block<StudentConfig>(r.get_block(), path, "student config");
  if (version >= 2) {
    const std::string frames = r.get_block();
    if (!frames.empty()) w.frames = parse_block<Frames>(frames, path, "frames record");
  }
  w.output_scale = r.get<double>();
  std::vector<float> stats(stats_floats(w.config));
  r.get_floats(stats.data(), stats.size());
  w.stats = unpack_stats(w.config, stats.data());
  const auto n = r.get<std::uint64_t>();
  const nn::Network net(w.config, w.output_scale);
  if (n != net.size())
    throw engine::ConfigError(path + ": holds " + std::to_string(n) + " parameters, its architecture needs " +
                              std::to_string(net.size()));
  w.params.resize(n);
  r.get_floats(w.params.data(), n);
  r.finish();

  if (expect)
    if (const auto d = first_difference(architecture(w.config), architecture(*expect)))
      throw engine::ConfigError(path + ": architecture mismatch at student." + d->key + ": file has " + d->have +
                                ", config has " + d->want);
  return w;
}

}  // namespace swarmsim::policies
