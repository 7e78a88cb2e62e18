// The generator's random numbers: reproducible, in range, with the right moments.

#include <pcl_hierarchical_seg/generator/random.h>

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace {
using namespace hps::generator;

TEST(GeneratorRandom, SameSeedSameStream)
{
  Random a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    differs = differs || x != c.uniform();
  }
  EXPECT_TRUE(differs);
}

TEST(GeneratorRandom, KnownFirstValues)
{
  // Pins the conversion: mt19937_64 (fully specified by the standard) >> 11, times 2^-53.
  std::mt19937_64 reference(5489u);
  Random r(5489u);
  EXPECT_EQ(r.uniform(), double(reference() >> 11) * 0x1.0p-53);
}

TEST(GeneratorRandom, UniformAndNormalMoments)
{
  Random r(1);
  constexpr int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0);
    ASSERT_LT(u, 1);
    su += u;
    su2 += u * u;
    const double g = r.normal();
    sn += g;
    sn2 += g * g;
  }
  EXPECT_NEAR(su / n, 0.5, 0.003);
  EXPECT_NEAR(su2 / n - 0.25, 1.0 / 12, 0.002);
  EXPECT_NEAR(sn / n, 0, 0.01);
  EXPECT_NEAR(sn2 / n, 1, 0.01);
}

TEST(GeneratorRandom, BelowCoversItsRange)
{
  Random r(2);
  std::set<std::size_t> seen;
  for (int i = 0; i < 1000; ++i) {
    const std::size_t k = r.below(7);
    ASSERT_LT(k, 7u);
    seen.insert(k);
  }
  EXPECT_EQ(seen.size(), 7u);
  EXPECT_EQ(r.below(1), 0u);
}

TEST(GeneratorRandom, MixedSeedsGiveDistinctStreams)
{
  std::set<std::uint64_t> seeds;
  for (std::uint64_t seed = 0; seed < 10; ++seed)
    for (std::uint64_t stream = 0; stream < 10; ++stream)
      seeds.insert(mixSeed(seed, stream));
  EXPECT_EQ(seeds.size(), 100u);
}

} // namespace
