#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "engine/config_io.hpp"
#include "scenes/random_forest.hpp"
#include "scenes/scene_loader.hpp"
#include "scene_text.hpp"

namespace swarmsim::scenes {
namespace {

const std::string kScenes = std::string(SWARMSIM_SOURCE_DIR) + "/scenes/";

TEST(SceneLoader, ForestIsThePapersGrid) {
  const auto s = load_scene(kScenes + "forest.yaml");
  ASSERT_EQ(s.cylinders.size(), 49u);
  EXPECT_EQ(s.starts.size(), 5u);
  EXPECT_EQ(s.waypoints.size(), 4u);  // three targets, then back to the start
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const auto& c : s.cylinders) {
    EXPECT_EQ(c.radius, 1.0);
    x0 = std::min(x0, c.x), x1 = std::max(x1, c.x), y0 = std::min(y0, c.y), y1 = std::max(y1, c.y);
  }
  EXPECT_DOUBLE_EQ(x1 - x0, 6 * 7.0);
  EXPECT_DOUBLE_EQ(y1 - y0, 6 * 10.0);
  EXPECT_LE(x1 + 1 - (x0 - 1), 49.0);
  EXPECT_LE(y1 + 1 - (y0 - 1), 75.0);
  // Formation: 2 m lateral and longitudinal separation.
  EXPECT_DOUBLE_EQ(s.starts[1][0] - s.starts[0][0], 2.0);
  EXPECT_DOUBLE_EQ(s.starts[1][1] - s.starts[0][1], 2.0);
}

TEST(SceneLoader, StreetStartsAbout2p5MetresApartAtFiveMetres) {
  const auto s = load_scene(kScenes + "street.yaml");
  EXPECT_EQ(s.waypoints.size(), 3u);
  EXPECT_EQ(s.acceptance_radius, 3.0);
  EXPECT_FALSE(s.obstacle_metric);
  for (const auto& p : s.starts) EXPECT_EQ(p[2], 5.0);
  for (std::size_t i = 0; i < s.starts.size(); ++i)
    for (std::size_t j = i + 1; j < s.starts.size(); ++j)
      EXPECT_GE(std::hypot(s.starts[i][0] - s.starts[j][0], s.starts[i][1] - s.starts[j][1]), 2.5 - 1e-9);
}

// Found by tests/fuzz/fuzz_scene (corpus/scene/document_is_a_scalar): yaml-cpp's BadSubscript escaped.
TEST(SceneLoader, ADocumentThatIsNotAMappingIsAConfigError) {
  for (const char* text : {"just a line of text", "- [0, 0, 1]\n- [1, 0, 1]\n", "42"})
    EXPECT_NE(error_of(text).find("bad.yaml:1: expected a mapping of keys at the top level"), std::string::npos)
        << text << ": " << error_of(text);
}

TEST(SceneLoader, BadScenesAreRejectedWithFileAndKey) {
  const std::string ok = "starts: [[0, 0, 1]]\nwaypoints: [[0, 5, 1]]\n";
  EXPECT_EQ(error_of(ok), "");
  EXPECT_NE(error_of(ok + "trees: []\n").find("unknown key 'trees'"), std::string::npos);
  EXPECT_NE(error_of(ok + "cylinders: [{x: 0, y: 0, radius: -1}]\n").find("cylinders[0].radius"),
            std::string::npos);
  EXPECT_NE(error_of("waypoints: [[0, 5, 1]]\n").find("starts"), std::string::npos);
  EXPECT_NE(error_of(ok + "boxes: [{min: [1, 1, 1], max: [0, 2, 2]}]\n").find("boxes[0]"),
            std::string::npos);
  EXPECT_NE(error_of(ok + "acceptance_radius: wide\n").find("bad.yaml:3"), std::string::npos);
}

// Found by tests/fuzz/fuzz_scene (corpus/scene/cylinder_at_1e88_m): the obstacle grid's cell index
// overflowed an int (UB), and a scene spanning kilometres would have allocated billions of cells.
TEST(SceneLoader, CoordinatesBeyondAHundredKilometresAreRejected) {
  const std::string ok = "starts: [[0, 0, 1]]\nwaypoints: [[0, 5, 1]]\n";
  EXPECT_EQ(error_of(ok + "cylinders: [{x: 99999, y: -99999}]\n"), "");
  for (const auto& [text, key] : std::vector<std::pair<std::string, std::string>>{
           {ok + "cylinders: [{x: 3e88, y: 0}]\n", "cylinders[0]"},
           {ok + "boxes: [{min: [0, 0, 0], max: [1, 1, 1e6]}]\n", "boxes[0]"},
           {"starts: [[0, 0, 1], [2e5, 0, 1]]\nwaypoints: [[0, 5, 1]]\n", "starts[1]"},
           {"starts: [[0, 0, 1]]\nwaypoints: [[0, -1e6, 1]]\n", "waypoints[0]"},
           {ok + "random_forest: {enabled: true, region_max: [1e9, 10, 0]}\n", "random_forest.region_max"}})
    EXPECT_NE(error_of(text).find("key '" + key + "': coordinates must be finite and within 100 km"), std::string::npos)
        << text << ": " << error_of(text);
  // Non-finite numbers never reach the check: the reader refuses them first, naming the key.
  EXPECT_NE(error_of(ok + "cylinders: [{x: 0, y: .nan}]\n").find("key 'cylinders[0].y'"), std::string::npos);
}

TEST(RandomForest, IsDeterministicRespectsGapsAndClearings) {
  engine::RandomForest p;
  p.enabled = true;
  p.seed = 9;
  p.keep_clear = {{20.0, 0.0, 6.0}};
  const auto a = generate_forest(p), b = generate_forest(p);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 20u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_GE(a[i].radius, p.radius_min);
    EXPECT_LE(a[i].radius, p.radius_max);
    EXPECT_GE(std::hypot(a[i].x - 20.0, a[i].y), 6.0 + a[i].radius);
    for (std::size_t j = i + 1; j < a.size(); ++j)
      EXPECT_GE(std::hypot(a[i].x - a[j].x, a[i].y - a[j].y), a[i].radius + a[j].radius + p.min_gap.lo);
  }
  p.seed = 10;
  EXPECT_NE(generate_forest(p).front().x, a.front().x);
}

TEST(RandomForest, LoaderExpandsIt) {
  const auto s = from_text(
      "starts: [[0, -5, 1]]\nwaypoints: [[0, 5, 1]]\n"
      "random_forest: {enabled: true, density: 0.01, seed: 3}\n");
  EXPECT_GT(s.cylinders.size(), 10u);
  EXPECT_FALSE(s.random_forest.enabled);  // resolved scenes list the trees themselves
}

}  // namespace
}  // namespace swarmsim::scenes
