// The small building blocks of the datasets layer: field splitting, strict
// numbers, information packing and the reproducible random numbers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "liegraph/core/pose_graph.h"
#include "liegraph/datasets/internal/random.h"
#include "liegraph/datasets/internal/text_fields.h"
#include "liegraph/datasets/internal/upper_triangle.h"

namespace liegraph {
namespace {

using ::testing::ElementsAre;

TEST(TextFieldsTest, SplitsOnSpacesTabsAndCrAndStopsAtComments) {
  EXPECT_THAT(SplitFields("  a\tbb  c\r"), ElementsAre("a", "bb", "c"));
  EXPECT_THAT(SplitFields("x y#z w"), ElementsAre("x", "y"));
  EXPECT_TRUE(SplitFields("# all comment").empty());
  EXPECT_TRUE(SplitFields("").empty());
}

TEST(TextFieldsTest, ParsesOnlyWholeFiniteNumbers) {
  double value = 0;
  std::string reason;
  EXPECT_TRUE(ParseFiniteDouble("-1.5e-3", &value, &reason));
  EXPECT_EQ(value, -1.5e-3);
  EXPECT_TRUE(ParseFiniteDouble("+2", &value, &reason));
  EXPECT_EQ(value, 2.0);
  for (const char* bad :
       {"1.0abc", "", "+", "+-1", "1e", "0x1p3", " 1", "--1"}) {
    EXPECT_FALSE(ParseFiniteDouble(bad, &value, &reason)) << bad;
    EXPECT_EQ(reason, "is not a number") << bad;
  }
  for (const char* bad : {"nan", "-inf", "INF", "infinity"}) {
    EXPECT_FALSE(ParseFiniteDouble(bad, &value, &reason)) << bad;
    EXPECT_EQ(reason, "is not finite") << bad;
  }
  EXPECT_FALSE(ParseFiniteDouble("1e400", &value, &reason));
  EXPECT_EQ(reason, "is out of range");

  int64_t id = 0;
  EXPECT_TRUE(ParseInt64("-9223372036854775808", &id, &reason));
  EXPECT_EQ(id, INT64_MIN);
  EXPECT_FALSE(ParseInt64("9223372036854775808", &id, &reason));
  EXPECT_EQ(reason, "is out of range");
  EXPECT_FALSE(ParseInt64("3.0", &id, &reason));
  EXPECT_EQ(reason, "is not an integer");
}

TEST(InformationTest, UpperTrianglePacksRowByRowAndRoundTrips) {
  std::array<double, kUpperTriangleSize> upper{};
  for (int k = 0; k < kUpperTriangleSize; ++k) upper[k] = k + 1;
  const Matrix6d information = InformationFromUpperTriangle<6>(upper);
  EXPECT_EQ(information(0, 5), 6);
  EXPECT_EQ(information(5, 0), 6);
  EXPECT_EQ(information(1, 1), 7);
  EXPECT_EQ(information(5, 5), 21);
  EXPECT_EQ(information, information.transpose());
  EXPECT_EQ(UpperTriangle(information), upper);
}

TEST(RandomTest, UsesTheStandardMersenneTwisterSequence) {
  // The standard fixes the 10000th output of mt19937_64 seeded with 5489.
  Random random(5489);
  double value = 0;
  for (int k = 0; k < 10000; ++k) value = random.Uniform();
  EXPECT_EQ(value,
            static_cast<double>(9981545732273789042ULL >> 11) * 0x1.0p-53);
}

TEST(RandomTest, GaussianAndUniformHaveTheirMoments) {
  Random random(7);
  const int n = 200000;
  double sum = 0, sum2 = 0, uniform_sum = 0;
  for (int k = 0; k < n; ++k) {
    const double g = random.Gaussian();
    sum += g;
    sum2 += g * g;
    uniform_sum += random.Uniform();
  }
  EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(uniform_sum / n, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / n));
}

TEST(RandomTest, UniformIndexCoversItsRangeEvenly) {
  Random random(3);
  std::vector<int> counts(7, 0);
  for (int k = 0; k < 70000; ++k) ++counts[random.UniformIndex(7)];
  for (const int count : counts) EXPECT_NEAR(count, 10000, 500);
  EXPECT_EQ(random.UniformIndex(1), 0u);
}

TEST(RandomTest, StreamsDifferAndAreReproducible) {
  EXPECT_NE(Random::StreamSeed(1, 1), Random::StreamSeed(1, 2));
  EXPECT_NE(Random::StreamSeed(1, 1), Random::StreamSeed(2, 1));
  EXPECT_EQ(Random::StreamSeed(9, 3), Random::StreamSeed(9, 3));
  Random a(Random::StreamSeed(9, 3)), b(Random::StreamSeed(9, 3));
  for (int k = 0; k < 10; ++k) EXPECT_EQ(a.Gaussian(), b.Gaussian());
}

TEST(RandomTest, UniformRotationsAreUnitWithNonNegativeW) {
  Random random(11);
  Eigen::Vector4d mean = Eigen::Vector4d::Zero();
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const Eigen::Quaterniond q = random.UniformRotation();
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_GE(q.w(), 0.0);
    mean += q.coeffs();
  }
  mean /= n;
  // Uniform on S³ folded to w ≥ 0: w has density (4/π)√(1 − w²) on [0, 1],
  // so E[w] = 4/(3π); the vector part has mean 0.
  constexpr double kPi = 3.14159265358979323846;
  EXPECT_NEAR(mean.w(), 4.0 / (3.0 * kPi), 0.01);
  EXPECT_NEAR(mean.x(), 0.0, 0.01);
  EXPECT_NEAR(mean.y(), 0.0, 0.01);
  EXPECT_NEAR(mean.z(), 0.0, 0.01);
}

}  // namespace
}  // namespace liegraph
