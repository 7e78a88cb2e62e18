#pragma once
/// \file random.h
/// \brief The generator's random numbers: reproducible bit for bit from a seed.
///
/// std::mt19937_64 is specified exactly by the C++ standard, but std::uniform_real_distribution
/// and std::normal_distribution are not (libstdc++ and libc++ give different streams). The
/// conversions here are written out, so the same seed gives the same model with any standard
/// library (and the same libm).

#include <cstddef>
#include <cstdint>
#include <random>

namespace hps::generator {

/// Mixes a seed and a stream number into an independent seed (SplitMix64's finaliser), so
/// that sampling, noise, outliers and shuffling each draw from their own stream: adding noise
/// or outliers does not move the surface points of the same seed.
std::uint64_t
mixSeed(std::uint64_t seed, std::uint64_t stream);

/// A seeded source of uniform and normal variates. Not thread-safe: one per thread.
class Random
{
public:
  explicit Random(std::uint64_t seed) : engine_(seed)
  {}

  /// Uniform in [0, 1), 53 random bits.
  double
  uniform();
  /// Uniform in [lo, hi).
  double
  uniform(double lo, double hi)
  {
    return lo + (hi - lo) * uniform();
  }
  /// Standard normal (Box-Muller; both variates are used, the second one on the next call).
  double
  normal();
  /// Uniform integer in [0, n), n >= 1 (bias below n / 2^53).
  std::size_t
  below(std::size_t n);

private:
  std::mt19937_64 engine_;
  double spare_normal_ = 0;
  bool has_spare_normal_ = false;
};

} // namespace hps::generator
