#include "policies/weights.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>

#include <xxhash.h>

#include "engine/atomic_file.hpp"
#include "engine/config_io.hpp"
#include "policies/nn/network.hpp"

namespace swarmsim::policies {

namespace {

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

void put_floats(std::string& out, const float* v, std::size_t n) {
  out.append(reinterpret_cast<const char*>(v), n * sizeof(float));
}

// Sequential reader over the file bytes; running past the end is a truncated file.
struct Reader {
  const std::string& bytes;
  const std::string& path;
  std::size_t at = 0;
  std::size_t end;
  void need(std::size_t n) const {
    if (end - at < n) throw engine::ConfigError(path + ": truncated student weight file");
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  // A u64 length, then that many bytes.
  std::string get_block() {
    const auto n = get<std::uint64_t>();
    need(n);
    at += n;
    return bytes.substr(at - n, n);
  }
  void get_floats(float* v, std::size_t n) {
    if (n > (end - at) / sizeof(float)) need(n * sizeof(float));
    std::memcpy(v, bytes.data() + at, n * sizeof(float));
    at += n * sizeof(float);
  }
};

template <class T>
T parse_block(const std::string& yaml, const std::string& path, const std::string& what) {
  try {
    return engine::read_config<T>(YAML::Load(yaml), path + " (embedded " + what + ")");
  } catch (const YAML::Exception& e) {
    throw engine::ConfigError(path + ": unreadable embedded " + what + ": " + e.what());
  }
}

// Box mean and std, depth mean and std, IMU mean and std.
std::size_t stats_floats(const StudentConfig& c) { return 2 * std::size_t(nn::box_features(c)) + 2 + 2 * engine::kImuSize; }

InputStats unpack_stats(const StudentConfig& c, const float* f) {
  InputStats s(nn::box_features(c));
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

void check_frames(const Frames& trained, const engine::SensorConfig& experiment, const std::string& source) {
  const YAML::Node want = YAML::Load(engine::write_config(trained));
  const YAML::Node have = YAML::Load(engine::write_config(frames_of(experiment)));
  if (const auto d = first_difference(have, want))
    throw engine::ConfigError("sensors." + d->key + ": the experiment has " + d->have + ", the student (" +
                              source + ") was trained with " + d->want);
}

void save_weights(const std::string& path, const Weights& w) {
  const nn::Network net(w.config, w.output_scale);
  if (w.params.size() != net.size())
    throw engine::ConfigError(path + ": refusing to save " + std::to_string(w.params.size()) +
                              " parameters for an architecture of " + std::to_string(net.size()));
  std::string out(kWeightsMagic, sizeof(kWeightsMagic));
  put(out, kWeightsVersion);
  for (const std::string& yaml : {engine::write_config(w.config),
                                  w.frames ? engine::write_config(*w.frames) : std::string()}) {
    put(out, std::uint64_t(yaml.size()));
    out += yaml;
  }
  put(out, w.output_scale);
  const std::vector<float> stats = pack_stats(w.stats);
  if (stats.size() != stats_floats(w.config))
    throw engine::ConfigError(path + ": refusing to save input statistics of " +
                              std::to_string(w.stats.box_mean.size()) + " box features for student.det_features " +
                              engine::name_of(w.config.det_features));
  put_floats(out, stats.data(), stats.size());
  put(out, std::uint64_t(w.params.size()));
  put_floats(out, w.params.data(), w.params.size());
  put(out, std::uint64_t(XXH3_64bits(out.data(), out.size())));

  engine::write_file_atomic(path, out);
}

Weights load_weights(const std::string& path, const StudentConfig* expect) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw engine::ConfigError(path + ": cannot open student weight file");
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (bytes.size() < sizeof(kWeightsMagic) ||
      std::memcmp(bytes.data(), kWeightsMagic, sizeof(kWeightsMagic)) != 0)
    throw engine::ConfigError(path + ": not a student weight file (bad magic)");
  Reader r{bytes, path, sizeof(kWeightsMagic), bytes.size()};
  const auto version = r.get<std::uint32_t>();
  if (version != 1 && version != kWeightsVersion)
    throw engine::ConfigError(path + ": student weight file version " + std::to_string(version) +
                              ", this build reads versions 1 to " + std::to_string(kWeightsVersion));
  if (bytes.size() < r.at + 8) throw engine::ConfigError(path + ": truncated student weight file");
  r.end = bytes.size() - 8;  // the checksum trails everything it covers
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + r.end, 8);
  if (stored != XXH3_64bits(bytes.data(), r.end))
    throw engine::ConfigError(path + ": student weight file is corrupt or truncated (checksum mismatch)");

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
  if (r.at != r.end) throw engine::ConfigError(path + ": trailing bytes in student weight file");

  if (expect)
    if (const auto d = first_difference(architecture(w.config), architecture(*expect)))
      throw engine::ConfigError(path + ": architecture mismatch at student." + d->key + ": file has " + d->have +
                                ", config has " + d->want);
  return w;
}

}  // namespace swarmsim::policies
