#include <pcl_hierarchical_seg/generator/frame.h>
#include <pcl_hierarchical_seg/generator/random.h>

#include <cmath>

namespace hps::generator {

std::uint64_t
mixSeed(std::uint64_t seed, std::uint64_t stream)
{
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double
Random::uniform()
{
  // The top 53 bits make every double in [0, 1) with spacing 2^-53 equally likely.
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double
Random::normal()
{
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  const double u1 = 1.0 - uniform(); // (0, 1]: the logarithm stays finite
  const double u2 = uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * kPi * u2;
  spare_normal_ = radius * std::sin(angle);
  has_spare_normal_ = true;
  return radius * std::cos(angle);
}

std::size_t
Random::below(std::size_t n)
{
  const auto k = static_cast<std::size_t>(uniform() * static_cast<double>(n));
  return k < n ? k : n - 1;
}

} // namespace hps::generator
