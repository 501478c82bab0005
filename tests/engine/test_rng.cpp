#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "engine/rng.hpp"

namespace swarmsim::engine {
namespace {

TEST(Rng, DrawIsAPureFunctionOfItsKey) {
  const RngKey k{42, 3, 17, Stream::kLos};
  EXPECT_EQ(uniform(k, 5), uniform(k, 5));
  EXPECT_NE(uniform(k, 5), uniform(k, 6));
  EXPECT_NE(uniform(k), uniform(RngKey{43, 3, 17, Stream::kLos}));
  EXPECT_NE(uniform(k), uniform(RngKey{42, 4, 17, Stream::kLos}));
  EXPECT_NE(uniform(k), uniform(RngKey{42, 3, 18, Stream::kLos}));
  EXPECT_NE(uniform(k), uniform(RngKey{42, 3, 17, Stream::kStart}));
}

TEST(Rng, UniformAndNormalHaveTheRightMoments) {
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const RngKey k{7, 0, static_cast<std::uint64_t>(i), Stream::kUser};
    const double u = uniform(k), g = normal(k);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u, su2 += u * u, sn += g, sn2 += g * g;
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(su2 / n - 0.25, 1.0 / 12, 0.005);  // E[u^2] - E[u]^2
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.02);
}

TEST(Rng, NeighbouringKeysDoNotCollide) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t a = 0; a < 50; ++a)
    for (std::uint64_t s = 0; s < 50; ++s) seen.insert(hash_key(RngKey{1, a, s, Stream::kLos}, 0));
  EXPECT_EQ(seen.size(), 2500u);
}

}  // namespace
}  // namespace swarmsim::engine
