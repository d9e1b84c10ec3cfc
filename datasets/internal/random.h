// Reproducible random numbers for the generators: std::mt19937_64 (whose
// output sequence the standard fixes) with our own uniform and Gaussian
// transforms, since the std:: distributions are implementation-defined.
// The same seed gives the same numbers with every standard library.
#ifndef LIEGRAPH_DATASETS_INTERNAL_RANDOM_H_
#define LIEGRAPH_DATASETS_INTERNAL_RANDOM_H_

#include <Eigen/Geometry>
#include <cstdint>
#include <random>

namespace liegraph {

class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}

  // A seed for an independent stream number `stream` derived from `seed`
  // (SplitMix64 of their combination), so that e.g. the noise does not
  // change when the outlier selection draws more or fewer numbers.
  static uint64_t StreamSeed(uint64_t seed, uint64_t stream);

  // Uniform on [0, 1) with 53 random bits.
  double Uniform();
  // Uniform on [low, high).
  double Uniform(double low, double high) {
    return low + (high - low) * Uniform();
  }
  // Uniform on {0, …, count − 1}, unbiased (rejection); count ≥ 1.
  uint64_t UniformIndex(uint64_t count);
  // Standard normal (Box–Muller; the second value of each pair is kept
  // for the next call).
  double Gaussian();
  // Uniform on SO(3): a normalised 4-D standard Gaussian, w ≥ 0.
  Eigen::Quaterniond UniformRotation();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace liegraph

#endif  // LIEGRAPH_DATASETS_INTERNAL_RANDOM_H_
