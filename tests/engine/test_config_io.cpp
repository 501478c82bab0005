#include <gtest/gtest.h>

#include <cmath>

#include "engine/config.hpp"
#include "engine/config_io.hpp"

namespace swarmsim::engine {
namespace {

EngineConfig parse(const std::string& text) {
  return read_config<EngineConfig>(YAML::Load(text), "test.yaml");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigIo, MissingKeysKeepDefaults) {
  const auto cfg = parse("limits: {v_max: 5.5}\n");
  EXPECT_EQ(cfg.limits.v_max, 5.5);
  EXPECT_EQ(cfg.limits.a_max, LimitsConfig{}.a_max);
  EXPECT_EQ(cfg.sensors.gray.width, 720);
}

TEST(ConfigIo, UnknownKeyNamesFileKeyAndLine) {
  const auto msg = error_of("sim:\n  dt_control: 0.1\n  t_maks: 3\n");
  EXPECT_NE(msg.find("test.yaml:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sim.t_maks"), std::string::npos) << msg;
}

TEST(ConfigIo, WrongTypeAndOutOfRangeAreRejected) {
  EXPECT_NE(error_of("limits: {v_max: fast}\n").find("limits.v_max"), std::string::npos);
  EXPECT_NE(error_of("limits: {v_max: -1}\n").find("out of range"), std::string::npos);
  EXPECT_NE(error_of("sim: {inner_steps: 2.5}\n").find("whole number"), std::string::npos);
  EXPECT_NE(error_of("quad: {inertia: [1, 2]}\n").find("list of 3"), std::string::npos);
  EXPECT_NE(error_of("quad: {method: rk4}\n").find("not one of"), std::string::npos);
  EXPECT_NE(error_of("sim: 3\n").find("expected a mapping"), std::string::npos);
  EXPECT_NE(error_of("sensors: {gray_frame: drones}\n").find("sensors.gray_frame': 'drones' is not one of: auto, full"),
            std::string::npos);
  EXPECT_EQ(parse("sensors: {gray_frame: full}\n").sensors.gray_frame, GrayFrame::kFull);
}

TEST(ConfigIo, OverridesCreateNestedKeysAndWin) {
  YAML::Node root = YAML::Load("limits: {v_max: 2}\n");
  apply_override(root, "limits.v_max=7");
  apply_override(root, "quad.inertia=[0.1, 0.2, 0.3]");
  apply_override(root, "sim.t_max=9");
  const auto cfg = read_config<EngineConfig>(root, "x");
  EXPECT_EQ(cfg.limits.v_max, 7);
  EXPECT_EQ(cfg.quad.inertia[2], 0.3);
  EXPECT_EQ(cfg.sim.t_max, 9);
  EXPECT_THROW(apply_override(root, "novalue"), ConfigError);
  EXPECT_THROW(apply_override(root, "limits.v_max.deeper=1"), ConfigError);
}

TEST(ConfigIo, WrittenConfigReadsBackIdentically) {
  EngineConfig cfg;
  cfg.limits.v_max = 1.0 / 3.0;
  cfg.quad.method = Integration::kBdf;
  cfg.fov.omega_deg = 97.25;
  const auto text = write_config(cfg);
  const auto back = read_config<EngineConfig>(YAML::Load(text), "round");
  EXPECT_EQ(back.limits.v_max, cfg.limits.v_max);  // 17 digits survive exactly
  EXPECT_EQ(back.quad.method, Integration::kBdf);
  EXPECT_EQ(back.fov.omega_deg, 97.25);
  EXPECT_EQ(write_config(back), text);
}

TEST(ConfigIo, MissingFileAndSyntaxErrorsAreConfigErrors) {
  EXPECT_THROW(load_yaml_file("/nonexistent/file.yaml"), ConfigError);
}

// A field a scene distribution draws from: one number or [min, max], written back the same way.
struct Drawn {
  Interval gap{3, 3};
  template <class V>
  void visit(V& v) { v("gap", gap, Range{0, 10}); }
};

TEST(ConfigIo, IntervalsReadAsANumberOrARangeAndRoundTrip) {
  auto read = [](const std::string& text) { return read_config<Drawn>(YAML::Load(text), "drawn.yaml"); };
  EXPECT_EQ(read("gap: 2.5\n").gap.lo, 2.5);
  EXPECT_EQ(read("gap: 2.5\n").gap.hi, 2.5);
  const Drawn r = read("gap: [1.5, 4]\n");
  EXPECT_EQ(r.gap.lo, 1.5);
  EXPECT_EQ(r.gap.hi, 4.0);
  EXPECT_EQ(r.gap.at(0.5), 2.75);
  EXPECT_EQ(write_config(r), "gap: [1.5, 4]\n");
  EXPECT_EQ(write_config(read("gap: 2.5\n")), "gap: 2.5\n");
  EXPECT_EQ(read(write_config(r)).gap.hi, 4.0);
  auto error = [&](const std::string& text) {
    try {
      read(text);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("gap: [4, 1.5]\n"), "drawn.yaml:1: key 'gap': min 4 exceeds max 1.5");
  EXPECT_NE(error("gap: [1, 11]\n").find("key 'gap[1]': value 11 is out of range [0, 10]"), std::string::npos);
  EXPECT_NE(error("gap: {lo: 1}\n").find("expected a number or a range [min, max]"), std::string::npos);
}

// A count: drawn uniformly from the integers lo..hi, both ends included.
struct Counted {
  CountInterval count{5, 5};
  template <class V>
  void visit(V& v) { v("count", count, Range{1, 1000}); }
};

TEST(ConfigIo, CountIntervalsDrawEveryIntegerOfTheRangeAlike) {
  auto read = [](const std::string& text) { return read_config<Counted>(YAML::Load(text), "counted.yaml"); };
  EXPECT_TRUE(read("count: 4\n").count.fixed());
  EXPECT_EQ(read("count: 4\n").count.at(0.99), 4);
  const CountInterval c = read("count: [3, 10]\n").count;
  EXPECT_EQ(write_config(Counted{c}), "count: [3, 10]\n");
  EXPECT_EQ(c.at(0.0), 3);
  EXPECT_EQ(c.at(std::nextafter(1.0, 0.0)), 10);
  std::vector<int> hits(11, 0);
  for (int k = 0; k < 8000; ++k) ++hits[c.at((k + 0.5) / 8000)];
  for (int n = 3; n <= 10; ++n) EXPECT_EQ(hits[n], 1000) << n;
  EXPECT_THROW(read("count: [3, 2.5]\n"), ConfigError);  // not an integer
  EXPECT_THROW(read("count: [0, 4]\n"), ConfigError);    // out of range
}

}  // namespace
}  // namespace swarmsim::engine
