// Graduated non-convexity (robust.h): the closed-form weights and schedule
// against hand-computed values, the χ² quantile against published tables,
// exact classification of planted outliers, the outlier-free identity, and
// the classification against a ground truth.
#include "liegraph/solver/robust.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/generate.h"
#include "liegraph/datasets/outliers.h"
#include "liegraph/solver/initialize.h"
#include "liegraph/solver/internal/gnc.h"
#include "liegraph/solver/internal/solve_stages.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/solver/objectives.h"
#include "liegraph/solver/planar.h"
#include "liegraph/solver/solve.h"

namespace liegraph {
namespace {

using internal::GncInitialMu;
using internal::GncNextMu;
using internal::GncWeight;
using ::testing::ElementsAre;
using ::testing::ElementsAreArray;

TEST(ChiSquareQuantileTest, MatchesPublishedTables) {
  // Abramowitz & Stegun, table 26.8 (and R's qchisq).
  EXPECT_NEAR(ChiSquareQuantile(0.99, 6), 16.8119, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 3), 7.81473, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.5, 1), 0.454936, 1e-6);
  EXPECT_NEAR(ChiSquareQuantile(0.999, 6), 22.4577, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.9999, 6), 27.8563, 1e-4);
  // dof 2: the quantile is −2 ln(1 − p) exactly.
  for (const double p : {0.1, 0.5, 0.9, 0.999999})
    EXPECT_NEAR(ChiSquareQuantile(p, 2), -2 * std::log(1 - p),
                1e-12 * (-2 * std::log(1 - p)));
  EXPECT_TRUE(std::isnan(ChiSquareQuantile(1.0, 6)));
  EXPECT_TRUE(std::isnan(ChiSquareQuantile(0.5, 0)));
}

TEST(GncWeightTest, TruncatedLeastSquaresHasThreeRegions) {
  const double c2 = 4.0, mu = 1.0;  // band (μ/(μ+1)c̄², (μ+1)/μ c̄²) = (2, 8)
  EXPECT_EQ(GncWeight(Robust::kGncTls, 1.9, mu, c2), 1.0);
  EXPECT_EQ(GncWeight(Robust::kGncTls, 2.0, mu, c2), 1.0);
  EXPECT_EQ(GncWeight(Robust::kGncTls, 8.0, mu, c2), 0.0);
  EXPECT_EQ(GncWeight(Robust::kGncTls, 100.0, mu, c2), 0.0);
  // In between: c̄ √(μ(μ+1)) / |r| − μ = 2·√2/√4.5 − 1 at r² = 4.5.
  EXPECT_NEAR(GncWeight(Robust::kGncTls, 4.5, mu, c2),
              2 * std::sqrt(2.0) / std::sqrt(4.5) - 1, 1e-15);
  // Continuous at both ends of the band.
  EXPECT_NEAR(GncWeight(Robust::kGncTls, 2.0 + 1e-9, mu, c2), 1.0, 1e-8);
  EXPECT_NEAR(GncWeight(Robust::kGncTls, 8.0 - 1e-9, mu, c2), 0.0, 1e-8);
  // The band closes around c̄² as μ grows: binary weights.
  EXPECT_EQ(GncWeight(Robust::kGncTls, 3.99, 1e4, c2), 1.0);
  EXPECT_EQ(GncWeight(Robust::kGncTls, 4.01, 1e4, c2), 0.0);
}

TEST(GncWeightTest, GemanMcClure) {
  // (μc̄² / (r² + μc̄²))²: ¼ at r² = μc̄², 1 at 0, → 0.
  EXPECT_EQ(GncWeight(Robust::kGncGm, 0.0, 2.0, 3.0), 1.0);
  EXPECT_NEAR(GncWeight(Robust::kGncGm, 6.0, 2.0, 3.0), 0.25, 1e-15);
  EXPECT_NEAR(GncWeight(Robust::kGncGm, 18.0, 2.0, 3.0), 1.0 / 16, 1e-15);
  EXPECT_EQ(GncWeight(Robust::kNone, 1e9, 1.0, 1.0), 1.0);
}

TEST(GncScheduleTest, InitialAndNextMu) {
  // TLS: μ₀ = c̄²/(2 r²max − c̄²), growing by the step; everything an inlier
  // already when 2 r²max ≤ c̄².
  EXPECT_NEAR(GncInitialMu(Robust::kGncTls, 100.0, 4.0), 4.0 / 196.0, 1e-15);
  EXPECT_EQ(GncInitialMu(Robust::kGncTls, 1.0, 4.0), 1.0);
  bool last = true;
  EXPECT_NEAR(GncNextMu(Robust::kGncTls, 2.0, 1.4, &last), 2.8, 1e-15);
  EXPECT_FALSE(last);
  // GM: μ₀ = 2 r²max / c̄², shrinking by the step down to 1.
  EXPECT_EQ(GncInitialMu(Robust::kGncGm, 100.0, 4.0), 50.0);
  EXPECT_NEAR(GncNextMu(Robust::kGncGm, 2.8, 1.4, &last), 2.0, 1e-15);
  EXPECT_FALSE(last);
  EXPECT_EQ(GncNextMu(Robust::kGncGm, 1.2, 1.4, &last), 1.0);
  EXPECT_TRUE(last);
}

// A scalar x measured by a trusted z₀ = 0 and an untrusted z₁ = a, unit
// information, r_e = z_e − x: the weighted solve is the weighted mean.
// Without e₁, r₁² = a² (the prediction); with it, x = a/2 and r₁² = a²/4;
// letting e₁ in costs r₀² + r₁² = a²/2, which is √(a² · a²/4) exactly.
struct ScalarMean {
  std::vector<double> z;
  double x = 0;
  int solves = 0;
  std::vector<double> Squared() const {
    std::vector<double> squared;
    for (const double value : z) squared.push_back((value - x) * (value - x));
    return squared;
  }
  Status Solve(const std::vector<double>& weights) {
    double sum = 0, total = 0;
    for (size_t e = 0; e < z.size(); ++e) {
      sum += weights[e] * z[e];
      total += weights[e];
    }
    x = sum / total;
    ++solves;
    return Status::Ok();
  }
  // The schedule on this mean, from its residuals now, without progress.
  Status Run(const internal::GncSchedule& schedule,
             const std::vector<char>& trusted, internal::GncOutcome* outcome) {
    return internal::RunGncSchedule(
        schedule, trusted, Squared(),
        [this](const std::vector<double>& w) { return Solve(w); },
        [this] { return Squared(); }, {}, outcome);
  }
};

TEST(GncScheduleTest, ReadmissionTakesBackWhatLowersTheTruncatedCost) {
  const double c2 = 4;
  // a² = 6: held out, TLS costs c̄² = 4; let in, 6/2 = 3 (r₁² = 1.5 < c̄²,
  // so both are fixed points of the schedule). a² = 10: let in costs 5:
  // stays out. a² = 20 > kReadmissionBound · c̄²: not even tried.
  for (const double a2 : {6.0, 10.0, 20.0}) {
    for (const bool readmit : {false, true}) {
      SCOPED_TRACE("a² = " + std::to_string(a2) +
                   (readmit ? ", readmit" : ", no readmission"));
      ScalarMean mean{{0.0, std::sqrt(a2)}};
      internal::GncSchedule schedule;
      schedule.threshold = c2;
      schedule.initial_mu = 1e6;  // binary weights from the first step
      schedule.readmit = readmit;
      internal::GncOutcome outcome;
      ASSERT_TRUE(mean.Run(schedule, {1, 0}, &outcome).ok());
      const bool in = readmit && a2 / 2 <= c2;
      const double cost = in ? a2 / 2 : c2;  // Σ min(r², c̄²) at the end
      EXPECT_EQ(outcome.weights[1], in ? 1.0 : 0.0);
      EXPECT_NEAR(mean.x, in ? std::sqrt(a2) / 2 : 0.0, 1e-12);
      EXPECT_NEAR(outcome.squared[1], in ? a2 / 4 : a2, 1e-12);
      EXPECT_NEAR(
          std::min(outcome.squared[0], c2) + std::min(outcome.squared[1], c2),
          cost, 1e-12);
      // One solve at the binary weights; the trial with e₁ in, and (when
      // it stays out) one more back at the weights it started from. (Let
      // in, it is no removal candidate in the same step.)
      const bool tried = readmit && a2 <= internal::kReadmissionBound * c2;
      EXPECT_EQ(mean.solves, 1 + (tried ? (in ? 1 : 2) : 0));
    }
  }
}

TEST(GncScheduleTest, ACheckpointPutsBackWhatATrialTurnedDownWithoutASolve) {
  // c̄² = 4, z = 0 (trusted), a. a² = 10: the trial with e₁ in costs
  // 5 > 4, it stays out; a = 2.5 (kept at x = a/2): the trial without e₁
  // costs more, it stays in (RemovalHoldsOutWhatCostsMoreThanItSaves). The
  // checkpoint puts x back exactly, in place of the solve back.
  const double c2 = 4;
  for (const double a : {std::sqrt(10.0), 2.5}) {
    for (const bool checkpointed : {false, true}) {
      SCOPED_TRACE("a = " + std::to_string(a) +
                   (checkpointed ? ", checkpoint" : ", solved back"));
      const bool kept = a == 2.5;
      ScalarMean mean{{0.0, a}, kept ? a / 2 : 0.0};
      internal::GncSchedule schedule;
      schedule.threshold = c2;
      schedule.initial_mu = 1e6;
      schedule.readmit = true;
      int saved = 0, restored = 0;
      if (checkpointed)
        schedule.checkpoint = [&]() -> std::function<void()> {
          ++saved;
          return [&mean, &restored, x = mean.x] {
            mean.x = x;
            ++restored;
          };
        };
      internal::GncOutcome outcome;
      ASSERT_TRUE(mean.Run(schedule, {1, 0}, &outcome).ok());
      EXPECT_THAT(outcome.weights, ElementsAreArray({1.0, kept ? 1.0 : 0.0}));
      const double x = kept ? a / 2 : 0.0;
      EXPECT_EQ(mean.x, x);  // put back, or solved back to the same mean
      EXPECT_NEAR(outcome.squared[1], (a - x) * (a - x), 1e-12);
      // The fixed point's solve, the trial, and the solve back without a
      // checkpoint.
      EXPECT_EQ(mean.solves, checkpointed ? 2 : 3);
      EXPECT_EQ(saved, checkpointed ? 1 : 0);
      EXPECT_EQ(restored, saved);
    }
  }
}

TEST(GncScheduleTest, ReadmissionKeepsTheSubsetThatPays) {
  // z = 0 (trusted), 2.5, 3.9; c̄² = 4. The fixed point holds both out
  // (x = 0, truncated cost 0 + 4 + 4 = 8), both candidates (r² = 6.25 and
  // 15.21 ≤ 4 c̄²). The trial with both in: x = 6.4/3, r₁² = 0.134,
  // r₂² = 3.12; bounds √(6.25·0.134) = 0.92 (kept) and √(15.21·3.12) = 6.9
  // (out). With e₁ alone, x = 1.25 and the cost is 1.5625 + 1.5625 + 4 =
  // 7.125 < 8: kept, and the schedule goes on and stops at once.
  const double c2 = 4;
  ScalarMean mean{{0.0, 2.5, 3.9}};
  internal::GncSchedule schedule;
  schedule.threshold = c2;
  schedule.initial_mu = 1e6;
  schedule.readmit = true;
  std::vector<int> steps;
  internal::GncOutcome outcome;
  ASSERT_TRUE(
      internal::RunGncSchedule(
          schedule, {1, 0, 0}, mean.Squared(),
          [&](const std::vector<double>& w) { return mean.Solve(w); },
          [&] { return mean.Squared(); },
          [&](int iteration, double, const std::vector<double>&,
              const std::vector<double>&) { steps.push_back(iteration); },
          &outcome)
          .ok());
  EXPECT_THAT(outcome.weights, ElementsAreArray({1.0, 1.0, 0.0}));
  EXPECT_NEAR(mean.x, 1.25, 1e-12);
  EXPECT_NEAR(outcome.squared[2], 2.65 * 2.65, 1e-12);
  // Solves: the fixed point's, the trial, the kept subset's (e₁, just let
  // in, is no removal candidate). Steps: the solve, the unchanged weights,
  // the readmission, unchanged again.
  EXPECT_EQ(mean.solves, 3);
  EXPECT_THAT(steps, ElementsAreArray({1, 2, 3, 4}));
  EXPECT_EQ(outcome.iterations, 4);
  // At the last step no readmission: none when the iterations run out.
  schedule.max_iterations = 2;
  mean.x = 0;
  mean.solves = 0;
  ASSERT_TRUE(mean.Run(schedule, {1, 0, 0}, &outcome).ok());
  EXPECT_THAT(outcome.weights, ElementsAreArray({1.0, 0.0, 0.0}));
  EXPECT_EQ(outcome.iterations, 2);
  EXPECT_EQ(mean.solves, 1);
}

TEST(GncScheduleTest, RemovalHoldsOutWhatCostsMoreThanItSaves) {
  // z = 0 (trusted), a; c̄² = 4, from x = a/2, where e₁ fits (r₁² = a²/4)
  // and the binary weights are a fixed point. Held out, r_p² = a². a = 3:
  // √(2.25 · 9) = 4.5 > c̄²; the truncated cost goes from 2.25 + 2.25 to
  // 0 + 4: out. a = 2.5: √(1.5625 · 6.25) = 3.125 ≤ c̄²: stays in.
  const double c2 = 4;
  for (const double a : {3.0, 2.5}) {
    SCOPED_TRACE("a = " + std::to_string(a));
    ScalarMean mean{{0.0, a}, a / 2};
    internal::GncSchedule schedule;
    schedule.threshold = c2;
    schedule.initial_mu = 1e6;
    schedule.readmit = true;
    internal::GncOutcome outcome;
    ASSERT_TRUE(mean.Run(schedule, {1, 0}, &outcome).ok());
    const bool out = a == 3.0;
    EXPECT_THAT(outcome.weights, ElementsAreArray({1.0, out ? 0.0 : 1.0}));
    EXPECT_NEAR(mean.x, out ? 0.0 : a / 2, 1e-12);
    // The fixed point's solve and the trial without e₁; when it stays in,
    // the solve back.
    EXPECT_EQ(mean.solves, out ? 2 : 3);
  }
}

TEST(GncScheduleTest, RemovalCandidatesAreTheLargestKeptUntrustedUpToTheCap) {
  // c̄² = 4: the floor is c̄²/4 = 1. Edge e has r² = e / 10 + 0.05 (e ≥ 10
  // is at the floor or above) and weight 1, except the held-out, trusted
  // and excluded ones below.
  const int m = 100;
  std::vector<double> weights(m, 1.0), squared(m);
  for (int e = 0; e < m; ++e) squared[e] = e / 10.0 + 0.05;
  std::vector<char> trusted(m, 0), exclude(m, 0);
  weights[99] = 0;    // held out
  trusted[98] = 1;    // trusted
  exclude[97] = 1;    // let in in the same step
  squared[96] = NAN;  // not finite
  // Candidates 10 … 95: 86 of them, more than the cap; the largest 32 are
  // 64 … 95, in index order.
  std::vector<int> expected;
  for (int e = 95 - internal::kMaxRemovalCandidates + 1; e <= 95; ++e)
    expected.push_back(e);
  EXPECT_THAT(
      internal::RemovalCandidates(weights, squared, trusted, 4, exclude),
      ElementsAreArray(expected));
  // Without the exclusion 97 is one of them (and 64 drops out).
  expected.erase(expected.begin());
  expected.push_back(97);
  EXPECT_THAT(internal::RemovalCandidates(weights, squared, trusted, 4),
              ElementsAreArray(expected));
  // Under the cap: every edge at the floor or above.
  EXPECT_THAT(
      internal::RemovalCandidates(weights, squared, trusted, 36, exclude),
      ElementsAre(90, 91, 92, 93, 94, 95));
}

TEST(GncScheduleTest, GroupReadmissionTakesBackWhatPaysTogether) {
  // z = 0 (trusted) and six untrusted z = 5; c̄² = 4. Held out, each
  // predicts r² = 25 > kReadmissionBound · c̄²: no single edge is tried.
  // Together in: x = 30/7, r² = (5/7)² each, and the truncated cost falls
  // from 6 · 4 = 24 to (30/7)² + 6 (5/7)² = 150/7 ≈ 21.4.
  const double c2 = 4;
  for (const bool grouped : {false, true}) {
    SCOPED_TRACE(grouped ? "with the group" : "single edges only");
    ScalarMean mean{{0.0, 5, 5, 5, 5, 5, 5}};
    internal::GncSchedule schedule;
    schedule.threshold = c2;
    schedule.initial_mu = 1e6;
    schedule.readmit = true;
    std::vector<std::vector<double>> asked;
    if (grouped)
      schedule.consistent_groups = [&](const std::vector<double>& weights) {
        asked.push_back(weights);
        return std::vector<std::vector<int>>{{1, 2, 3, 4, 5, 6}};
      };
    internal::GncOutcome outcome;
    ASSERT_TRUE(mean.Run(schedule, {1, 0, 0, 0, 0, 0, 0}, &outcome).ok());
    const double w = grouped ? 1.0 : 0.0;
    EXPECT_THAT(outcome.weights, ElementsAreArray({1.0, w, w, w, w, w, w}));
    EXPECT_NEAR(mean.x, grouped ? 30.0 / 7 : 0.0, 1e-12);
    // The fixed point's solve, and the group's trial, which all of it
    // passes (r² = 0.51 < c̄²/4: no removal candidate either).
    EXPECT_EQ(mean.solves, grouped ? 2 : 1);
    // Asked once, at the fixed point's weights.
    if (grouped) {
      ASSERT_EQ(asked.size(), 1u);
      EXPECT_THAT(asked[0],
                  ElementsAreArray({1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}));
    }
  }
}

GeneratedGraph Sphere(double outlier_ratio, uint64_t seed) {
  GenerateOptions options;
  options.shape = GeneratorShape::kSphere;
  options.poses = 400;
  options.outlier_ratio = outlier_ratio;
  options.seed = seed;
  GeneratedGraph generated;
  EXPECT_TRUE(Generate(options, &generated).ok());
  return generated;
}

std::vector<int> PlantedOutliers(const GeneratedGraph& generated) {
  std::vector<int> planted;
  for (size_t e = 0; e < generated.edge_is_outlier.size(); ++e)
    if (generated.edge_is_outlier[e]) planted.push_back(static_cast<int>(e));
  return planted;
}

TEST(RobustSolveTest, PlantedOutliersAreFoundExactly) {
  for (const auto& [robust, start] :
       {std::pair{Robust::kGncTls, GncStart::kChordal},
        std::pair{Robust::kGncGm, GncStart::kChordal},
        std::pair{Robust::kGncTls, GncStart::kJointChordal},
        std::pair{Robust::kGncGm, GncStart::kJointChordal},
        std::pair{Robust::kGncTls, GncStart::kTrustedTree},
        std::pair{Robust::kGncGm, GncStart::kTrustedTree}}) {
    SCOPED_TRACE(std::string(NameOf(robust)) + " from " +
                 std::string(NameOf(start)));
    const GeneratedGraph generated = Sphere(0.3, 4);
    ASSERT_GT(PlantedOutliers(generated).size(), 50u);
    SolveOptions options;
    options.robust = robust;
    options.gnc_start = start;
    SolveReport report;
    ASSERT_TRUE(Solve(generated.graph, options, &report).ok());
    EXPECT_TRUE(report.usable);
    EXPECT_THAT(report.outlier_edges,
                ElementsAreArray(PlantedOutliers(generated)));
    EXPECT_GT(report.gnc_solves, 1);
    // c̄² of the information divided by the start's scales, times the
    // estimated noise's factor.
    EXPECT_NEAR(report.inlier_threshold_squared,
                27.8563 * report.inlier_scale_factor,
                1e-5 * report.inlier_threshold_squared);
    if (robust == Robust::kGncTls) {
      // The last solve the report shows held the kept edges alone: the
      // removal's trial, which holds some of them out too and is turned
      // down, is put back with the edges and summary from before it.
      EXPECT_EQ(report.summary.num_residual_blocks,
                generated.graph.num_edges() -
                    static_cast<int>(report.outlier_edges.size()));
    }
    // The weights: odometry (trusted) 1, the outliers (nearly) 0.
    for (int e = 0; e < generated.graph.num_edges(); ++e) {
      if (generated.edge_is_odometry[e]) {
        EXPECT_EQ(report.edge_weights[e], 1);
      }
      if (generated.edge_is_outlier[e]) {
        EXPECT_LT(report.edge_weights[e], 1e-3);
      }
    }
    // And against the ground truth file's edges.
    const OutlierClassification quality = ClassifyOutliers(
        generated.graph, report.outlier_edges, TrueGraph(generated));
    EXPECT_EQ(quality.true_outliers,
              static_cast<int>(PlantedOutliers(generated).size()));
    EXPECT_EQ(quality.precision, 1.0);
    EXPECT_EQ(quality.recall, 1.0);
  }
}

TEST(RobustSolveTest, WithoutOutliersItIsThePlainSolve) {
  const GeneratedGraph generated = Sphere(0.0, 5);
  SolveReport plain;
  ASSERT_TRUE(Solve(generated.graph, SolveOptions(), &plain).ok());
  for (const GncStart start :
       {GncStart::kChordal, GncStart::kJointChordal, GncStart::kTrustedTree}) {
    SCOPED_TRACE(std::string(NameOf(start)));
    SolveOptions options;
    options.robust = Robust::kGncTls;
    options.gnc_start = start;
    SolveReport robust;
    ASSERT_TRUE(Solve(generated.graph, options, &robust).ok());
    EXPECT_TRUE(robust.outlier_edges.empty());
    EXPECT_NEAR(robust.g2o_chi2_final, plain.g2o_chi2_final,
                1e-6 * plain.g2o_chi2_final);
  }
}

// The robust benchmark's sphere, seed 3, without wrong closures, by the
// information's threshold (InlierScale::kInformation): two closures end up
// held out at the schedule's fixed point (prediction
// residuals r² ≈ 55 and 58 against c̄² = 27.86). Letting the first back
// in costs √(r_p² r_i²) ≈ 26.7 < c̄²: readmitted. The second's 28.1 is
// above: it stays out, as the truncated cost says it should.
TEST(RobustSolveTest, ReadmissionKeepsTheInlierWhoseInclusionPays) {
  GenerateOptions generate;
  generate.shape = GeneratorShape::kSphere;
  generate.rings = 30;
  generate.per_ring = 34;
  generate.seed = 3;
  GeneratedGraph generated;
  ASSERT_TRUE(Generate(generate, &generated).ok());
  SolveOptions options;
  options.robust = Robust::kGncTls;
  // Measured against the residuals the graph has (a start at 0.64× the
  // information's variance in translation, 1.1× in rotation; then a tail of
  // ν ≈ 55 and a threshold 1.5× c̄²), neither closure is held out.
  SolveReport estimated;
  ASSERT_TRUE(Solve(generated.graph, options, &estimated).ok());
  EXPECT_TRUE(estimated.outlier_edges.empty());
  // By the information's χ² alone:
  options.inlier_scale = InlierScale::kInformation;
  SolveReport report;
  ASSERT_TRUE(Solve(generated.graph, options, &report).ok());
  ASSERT_EQ(report.outlier_edges.size(), 1u);
  const int held_out = report.outlier_edges[0];
  EXPECT_EQ(report.edge_weights[held_out], 0.0);
  // Held out, its prediction is above the threshold, and within the
  // readmission bound, so it was tried.
  const double c2 = report.inlier_threshold_squared;
  SolveReport all_in;
  ASSERT_TRUE(Solve(generated.graph, SolveOptions(), &all_in).ok());
  // ‖r‖² of the se3log objective (objectives.h) at either solution.
  const Edge& edge = generated.graph.edges()[held_out];
  const EdgeEnds ends = generated.graph.topology().ends(held_out);
  const auto squared = [&](const std::vector<SE3d>& poses) {
    const Vector6<double> log =
        se3::Log(edge.measurement.Inverse() *
                 (poses[ends.from].Inverse() * poses[ends.to]));
    return log.dot(InformationOverRotationVector(edge.information) * log);
  };
  const double included = squared(all_in.poses);
  const double predicted = squared(report.poses);
  EXPECT_GT(predicted, c2);
  EXPECT_LE(predicted, internal::kReadmissionBound * c2);
  EXPECT_GT(std::sqrt(predicted * included), c2);
}

TEST(RobustSolveTest, AutoStartIsTheTrustedTreeWhereItCanRun) {
  const GeneratedGraph generated = Sphere(0.2, 9);
  const auto start_of = [](const PoseGraph& graph, SolveOptions options) {
    options.robust = Robust::kGncTls;
    SolveReport report;
    EXPECT_TRUE(Solve(graph, options, &report).ok());
    return report.gnc_start;
  };
  SolveOptions options;
  EXPECT_EQ(options.gnc_start, GncStart::kAuto);
  EXPECT_EQ(start_of(generated.graph, options), GncStart::kTrustedTree);
  options.trusted_edges = TrustedEdges::kNone;
  EXPECT_EQ(start_of(generated.graph, options), GncStart::kChordal);
  options.init = Initialization::kOdometry;
  EXPECT_EQ(start_of(generated.graph, options), GncStart::kLeastSquares);
  options.trusted_edges = TrustedEdges::kOdometry;
  EXPECT_EQ(start_of(generated.graph, options), GncStart::kTrustedTree);
  options.init = Initialization::kFile;  // the tree would replace the file
  EXPECT_EQ(start_of(generated.graph, options), GncStart::kLeastSquares);
  // Without one odometry edge the trusted edges leave a vertex behind.
  PoseGraphBuilder builder("broken chain");
  for (const auto& vertex : generated.graph.vertices())
    builder.AddVertex(vertex.id, vertex.pose);
  bool dropped = false;
  for (int e = 0; e < generated.graph.num_edges(); ++e) {
    const Edge& edge = generated.graph.edges()[e];
    if (generated.edge_is_odometry[e] && edge.from == 100 && !dropped) {
      dropped = true;
      continue;
    }
    builder.AddEdge(edge.from, edge.to, edge.measurement, edge.information);
  }
  ASSERT_TRUE(dropped);
  PoseGraph broken;
  ASSERT_TRUE(builder.Build(&broken).ok());
  EXPECT_EQ(start_of(broken, SolveOptions()), GncStart::kChordal);
  // Planar graphs keep the chordal start (robust.h).
  GenerateOptions planar_options;
  planar_options.shape = GeneratorShape::kManhattan;
  planar_options.poses = 300;
  planar_options.outlier_ratio = 0.2;
  GeneratedGraph2D planar;
  ASSERT_TRUE(GeneratePlanar(planar_options, &planar).ok());
  SolveOptions robust;
  robust.robust = Robust::kGncTls;
  PlanarSolveReport planar_report;
  ASSERT_TRUE(SolvePlanar(planar.graph, robust, &planar_report).ok());
  EXPECT_EQ(planar_report.gnc_start, GncStart::kChordal);
  // Named starts are kept as they are.
  options = SolveOptions();
  options.gnc_start = GncStart::kJointChordal;
  EXPECT_EQ(start_of(generated.graph, options), GncStart::kJointChordal);
}

TEST(RobustSolveTest, TrustedTreeStartComposesTheOdometryAlone) {
  // The start is the trusted chain composed from the anchor, whatever the
  // other edges say: with the solver held at its start (no iteration), the
  // poses are those of InitializeOdometry through the trusted edges, and
  // every untrusted edge above the threshold there is out of the problem.
  const GeneratedGraph generated = Sphere(0.3, 7);
  SolveOptions options;
  options.robust = Robust::kGncTls;
  options.gnc_start = GncStart::kTrustedTree;
  options.max_iterations = 0;
  SolveReport report;
  ASSERT_TRUE(Solve(generated.graph, options, &report).ok());
  EdgeMask odometry(generated.graph.num_edges(), 0);
  for (int e = 0; e < generated.graph.num_edges(); ++e)
    odometry[e] = generated.edge_is_odometry[e];
  std::vector<SE3d> chain;
  ASSERT_TRUE(InitializeOdometry(generated.graph,
                                 GaugeVertices(generated.graph, false),
                                 odometry, &chain)
                  .ok());
  ASSERT_EQ(report.initial_poses.size(), chain.size());
  for (size_t v = 0; v < chain.size(); ++v) {
    EXPECT_LT(
        (report.initial_poses[v].translation() - chain[v].translation()).norm(),
        1e-9);
  }
}

TEST(RobustSolveTest, TrustedTreeStartNeedsTrustedEdgesEverywhere) {
  const GeneratedGraph generated = Sphere(0.1, 8);
  SolveOptions options;
  options.robust = Robust::kGncTls;
  options.gnc_start = GncStart::kTrustedTree;
  options.trusted_edges = TrustedEdges::kNone;
  SolveReport report;
  const Status status = Solve(generated.graph, options, &report);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(status.message(),
              ::testing::HasSubstr("not connected to an anchor through the "
                                   "trusted edges"));
}

// A sphere whose noise is 100× (σ) smaller than its information says, and
// `count` wrong loop closures 0.5 m off the truth: 2.5 stated σ, inliers by
// the information (χ² ≈ 6 < 27.9), but 250 true σ.
PoseGraph LooseInformationWithNearOutliers(int count,
                                           std::vector<int>* planted) {
  GenerateOptions options;
  options.shape = GeneratorShape::kSphere;
  options.poses = 400;
  options.translation_sigma = 0.002;
  options.rotation_sigma = 0.0005;
  options.seed = 11;
  GeneratedGraph generated;
  EXPECT_TRUE(Generate(options, &generated).ok());
  const PoseGraph& graph = generated.graph;
  PoseGraphBuilder builder("loose information");
  for (const auto& vertex : graph.vertices())
    builder.AddVertex(vertex.id, vertex.pose);
  for (const auto& edge : graph.edges())
    builder.AddEdge(edge.from, edge.to, edge.measurement,
                    1e-4 * edge.information);
  const auto& truth = generated.ground_truth.vertices();
  const int n = graph.num_vertices();
  planted->clear();
  for (int k = 0; k < count; ++k) {
    const int i = (37 * k) % n, j = (i + 50 + 13 * k) % n;
    const SE3d wrong = truth[i].pose.Inverse() * truth[j].pose *
                       SE3d(Eigen::Quaterniond::Identity(),
                            Eigen::Vector3d(0.3, -0.3, 0.2828));
    builder.AddEdge(graph.vertices()[i].id, graph.vertices()[j].id, wrong,
                    1e-4 * graph.edges()[0].information);
    planted->push_back(graph.num_edges() + k);
  }
  PoseGraph loose;
  EXPECT_TRUE(builder.Build(&loose).ok());
  return loose;
}

TEST(RobustSolveTest, EstimatedInlierScaleFindsOutliersTheInformationHides) {
  std::vector<int> planted;
  const PoseGraph graph = LooseInformationWithNearOutliers(8, &planted);
  SolveOptions options;
  options.robust = Robust::kGncTls;
  options.gnc_start = GncStart::kTrustedTree;
  // By the information as given, the near outliers are inliers.
  options.inlier_scale = InlierScale::kInformation;
  SolveReport given;
  ASSERT_TRUE(Solve(graph, options, &given).ok());
  EXPECT_EQ(given.inlier_scale_factor, 1.0);
  EXPECT_EQ(given.inlier_scale_rounds, 0);
  EXPECT_EQ(given.inlier_translation_scale, 1.0);
  int found = 0;
  for (const int e : planted)
    found +=
        std::count(given.outlier_edges.begin(), given.outlier_edges.end(), e);
  EXPECT_EQ(found, 0);
  // Measured against the innovations and residuals, every one is found,
  // and nothing else.
  options.inlier_scale = InlierScale::kEstimated;
  SolveReport estimated;
  ASSERT_TRUE(Solve(graph, options, &estimated).ok());
  EXPECT_THAT(estimated.outlier_edges, ElementsAreArray(planted));
  // The noise's variance is 1e-4 × the information's, in both blocks.
  for (const double scale :
       {estimated.inlier_translation_scale, estimated.inlier_rotation_scale}) {
    EXPECT_GT(scale, 0.3e-4);
    EXPECT_LT(scale, 3e-4);
  }
  EXPECT_GE(estimated.inlier_scale_rounds, 1);
  // The answer is the plain solve of the right edges, with the file's
  // information.
  PoseGraphBuilder builder("right edges");
  for (const auto& vertex : graph.vertices())
    builder.AddVertex(vertex.id, vertex.pose);
  for (int e = 0; e < graph.num_edges(); ++e)
    if (std::find(planted.begin(), planted.end(), e) == planted.end()) {
      const Edge& edge = graph.edges()[e];
      builder.AddEdge(edge.from, edge.to, edge.measurement, edge.information);
    }
  PoseGraph right;
  ASSERT_TRUE(builder.Build(&right).ok());
  SolveReport plain;
  ASSERT_TRUE(Solve(right, SolveOptions(), &plain).ok());
  EXPECT_NEAR(G2oChi2(right, estimated.poses), plain.g2o_chi2_final,
              1e-6 * plain.g2o_chi2_final);
}

// Every information matrix × k (a front-end that misstates its σ by √k):
// the same edges rejected, the start's scales (the noise's variance over
// the information's) × k, the same poses.
TEST(RobustSolveTest, InformationOfAnyScaleRejectsTheSameEdges) {
  const GeneratedGraph generated = Sphere(0.3, 12);
  const std::vector<int> planted = PlantedOutliers(generated);
  ASSERT_GT(planted.size(), 50u);
  SolveOptions options;
  options.robust = Robust::kGncTls;
  SolveReport one;
  ASSERT_TRUE(Solve(generated.graph, options, &one).ok());
  EXPECT_THAT(one.outlier_edges, ElementsAreArray(planted));
  for (const double k : {1e-2, 1e-1, 10.0, 1e2}) {
    SCOPED_TRACE("information x " + std::to_string(k));
    PoseGraph scaled;
    ASSERT_TRUE(ScaleInformation(generated.graph, k, &scaled).ok());
    SolveReport report;
    ASSERT_TRUE(Solve(scaled, options, &report).ok());
    EXPECT_THAT(report.outlier_edges, ElementsAreArray(planted));
    EXPECT_NEAR(report.inlier_translation_scale / k,
                one.inlier_translation_scale,
                1e-2 * one.inlier_translation_scale);
    EXPECT_NEAR(report.inlier_rotation_scale / k, one.inlier_rotation_scale,
                1e-9 * one.inlier_rotation_scale);
    EXPECT_NEAR(report.g2o_chi2_final / k, one.g2o_chi2_final,
                1e-6 * one.g2o_chi2_final);
  }
}

// Without wrong closures, information × 0.01 … × 100: nothing rejected and
// the plain solve's χ².
TEST(RobustSolveTest, MisstatedInformationWithoutOutliersIsThePlainSolve) {
  const GeneratedGraph generated = Sphere(0.0, 13);
  for (const double k : {1e-2, 1.0, 1e2}) {
    SCOPED_TRACE("information x " + std::to_string(k));
    PoseGraph scaled;
    ASSERT_TRUE(ScaleInformation(generated.graph, k, &scaled).ok());
    SolveReport plain;
    ASSERT_TRUE(Solve(scaled, SolveOptions(), &plain).ok());
    SolveOptions options;
    options.robust = Robust::kGncTls;
    SolveReport robust;
    ASSERT_TRUE(Solve(scaled, options, &robust).ok());
    EXPECT_TRUE(robust.outlier_edges.empty());
    EXPECT_NEAR(robust.g2o_chi2_final, plain.g2o_chi2_final,
                1e-9 * plain.g2o_chi2_final);
  }
}

// Perceptual aliasing: groups of consecutive closures that agree with each
// other and with the odometry, one stretch closed onto another moved by 3 m
// and 20°. Each closure alone passes the per-edge test at a solution the
// group has bent; the group test (internal/gnc.h) sees what the group does
// to the rest of the graph.
TEST(RobustSolveTest, GroupsOfAgreeingWrongClosuresAreRejected) {
  for (const OutlierPolicy policy :
       {OutlierPolicy::kRandomGrouped, OutlierPolicy::kLocalGrouped}) {
    SCOPED_TRACE(std::string(NameOf(policy)));
    const GeneratedGraph generated = Sphere(0.0, 14);
    OutlierOptions outliers;
    outliers.policy = policy;
    outliers.count = 30;
    outliers.group_size = 10;
    outliers.offset_translation = 3.0;
    outliers.offset_rotation = 0.35;
    outliers.seed = 5;
    std::vector<SE3d> truth;
    for (const auto& vertex : generated.ground_truth.vertices())
      truth.push_back(vertex.pose);
    PoseGraph corrupted;
    std::vector<bool> is_outlier;
    ASSERT_TRUE(
        AddOutliers(generated.graph, outliers, truth, &corrupted, &is_outlier)
            .ok());
    std::vector<int> planted;
    for (size_t e = 0; e < is_outlier.size(); ++e)
      if (is_outlier[e]) planted.push_back(static_cast<int>(e));
    ASSERT_EQ(planted.size(), 30u);
    SolveOptions options;
    options.robust = Robust::kGncTls;
    SolveReport report;
    ASSERT_TRUE(Solve(corrupted, options, &report).ok());
    EXPECT_THAT(report.outlier_edges, ElementsAreArray(planted));
    SolveReport clean;
    ASSERT_TRUE(Solve(generated.graph, SolveOptions(), &clean).ok());
    // The same gauge (the first pose held): the same poses.
    ASSERT_EQ(report.poses.size(), clean.poses.size());
    double farthest = 0;
    for (size_t v = 0; v < clean.poses.size(); ++v)
      farthest = std::max(farthest, (report.poses[v].translation() -
                                     clean.poses[v].translation())
                                        .norm());
    EXPECT_LT(farthest, 1e-6);
  }
}

TEST(RobustSolveTest, PublishedScheduleFromALeastSquaresStartRunsToo) {
  // The published form (every edge in a least-squares start) on a mildly
  // corrupted graph: it runs the whole schedule and finds the outliers.
  const GeneratedGraph generated = Sphere(0.05, 6);
  SolveOptions options;
  options.robust = Robust::kGncTls;
  options.gnc_start = GncStart::kLeastSquares;
  SolveReport report;
  ASSERT_TRUE(Solve(generated.graph, options, &report).ok());
  EXPECT_GT(report.gnc_iterations, 5);
  EXPECT_EQ(report.start_gnc_iterations, 0);
  const OutlierClassification quality = ClassifyOutliers(
      generated.graph, report.outlier_edges, TrueGraph(generated));
  EXPECT_GE(quality.recall, 0.9);
  // Rejecting every closure would meet the recall: the right ones stay.
  EXPECT_GE(quality.precision, 0.9);
}

TEST(RobustSolveTest, BadOptionsAreInvalidArguments) {
  const GeneratedGraph generated = Sphere(0.0, 7);
  SolveReport report;
  SolveOptions options;
  options.robust = Robust::kGncTls;
  options.loss = Loss::kCauchy;
  EXPECT_EQ(Solve(generated.graph, options, &report).code(),
            StatusCode::kInvalidArgument);
  options.loss = Loss::kNone;
  options.objective = Objective::kChordal;
  EXPECT_EQ(Solve(generated.graph, options, &report).code(),
            StatusCode::kInvalidArgument);
  options.objective = Objective::kSe3Log;
  options.inlier_threshold = 1.0;
  EXPECT_EQ(Solve(generated.graph, options, &report).code(),
            StatusCode::kInvalidArgument);
  options.inlier_threshold = 0.99;
  options.gnc_mu_step = 1.0;
  EXPECT_EQ(Solve(generated.graph, options, &report).code(),
            StatusCode::kInvalidArgument);
  options.gnc_mu_step = 1.4;
  options.trusted_edge_indices = {generated.graph.num_edges()};
  EXPECT_EQ(Solve(generated.graph, options, &report).code(),
            StatusCode::kInvalidArgument);
  options.trusted_edge_indices = {};
  options.inlier_scale_margin = 0.5;
  EXPECT_EQ(Solve(generated.graph, options, &report).code(),
            StatusCode::kInvalidArgument);
  options.inlier_scale_margin = 1;
  options.gnc_start = GncStart::kTrustedTree;  // makes its own start
  options.init = Initialization::kFile;
  EXPECT_EQ(Solve(generated.graph, options, &report).code(),
            StatusCode::kInvalidArgument);
}

TEST(ClassifyOutliersTest, CountsAgainstTheTrueEdgesWithMultiplicity) {
  const GeneratedGraph generated = Sphere(0.2, 8);
  const std::vector<int> planted = PlantedOutliers(generated);
  const PoseGraph truth = TrueGraph(generated);
  EXPECT_EQ(truth.num_edges(),
            generated.graph.num_edges() - static_cast<int>(planted.size()));
  // Half the outliers found, plus two inliers taken for outliers.
  std::vector<int> found(planted.begin(), planted.begin() + planted.size() / 2);
  found.push_back(0);
  found.push_back(1);
  const OutlierClassification q =
      ClassifyOutliers(generated.graph, found, truth);
  EXPECT_EQ(q.true_outliers, static_cast<int>(planted.size()));
  EXPECT_EQ(q.true_positives, static_cast<int>(planted.size() / 2));
  EXPECT_NEAR(q.precision, q.true_positives / double(found.size()), 1e-15);
  EXPECT_NEAR(q.recall, q.true_positives / double(planted.size()), 1e-15);
  const OutlierClassification none =
      ClassifyOutliers(generated.graph, {}, generated.graph);
  EXPECT_EQ(none.precision, 1.0);
  EXPECT_EQ(none.recall, 1.0);
}

}  // namespace
}  // namespace liegraph
