// Uniform, Gaussian and rotation draws on top of std::mt19937_64.
#include "liegraph/datasets/internal/random.h"

#include <cmath>
#include <limits>

namespace liegraph {

uint64_t Random::StreamSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double Random::Uniform() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

uint64_t Random::UniformIndex(uint64_t count) {
  // Reject the top partial block of 2⁶⁴ so every residue is equally likely.
  const uint64_t max = std::numeric_limits<uint64_t>::max();
  const uint64_t limit = max - max % count;
  uint64_t draw = engine_();
  while (draw >= limit) draw = engine_();
  return draw % count;
}

double Random::Gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  const double u1 = 1.0 - Uniform();  // (0, 1]: log is finite
  const double u2 = Uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  spare_ = radius * std::sin(kTwoPi * u2);
  has_spare_ = true;
  return radius * std::cos(kTwoPi * u2);
}

Eigen::Quaterniond Random::UniformRotation() {
  Eigen::Quaterniond q;
  do {
    const double w = Gaussian();
    const double x = Gaussian();
    const double y = Gaussian();
    const double z = Gaussian();
    q = Eigen::Quaterniond(w, x, y, z);
  } while (q.squaredNorm() < 1e-12);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  return q;
}

}  // namespace liegraph
