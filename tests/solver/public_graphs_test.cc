// The solver on the public benchmark graphs (read from ../shared/datasets;
// skipped with a message when that folder is absent):
// - objective chordal from the chordal initialisation reaches SE-Sync's
//   certified optimum (Rosen et al., IJRR 2019, Table 2) to 4 significant
//   digits;
// - GNC (TLS) on parking-garage with four wrong loop closures added per
//   right one finds exactly the added ones, and the outlier-free answer;
// - objective g2o from the chordal initialisation ends at a g2o χ² no higher
//   than the best that g2o, Ceres' example and GTSAM reach and not more than
//   0.2 % below it (those values: ../shared/datasets/README.md, "Best g2o χ²
//   known", measured with the peers on this machine class; torus3D: g2o's LM
//   from the chordal start). The χ² is that of the written solution, read
//   back and evaluated by an independent implementation
//   (tests/support/independent_metrics.h).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/generate.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/solver/solve.h"
#include "liegraph/tests/support/independent_metrics.h"

namespace liegraph {
namespace {

struct PublishedValue {
  std::string file;
  double value;
};
void PrintTo(const PublishedValue& v, std::ostream* os) {
  *os << v.file << " " << v.value;
}

bool ReadShared(const std::string& file, PoseGraph* graph) {
  const std::string path = std::string(LIEGRAPH_DATASETS_DIR) + "/" + file;
  if (!std::filesystem::exists(path)) return false;
  const Status status = ReadG2o(path, graph, nullptr);
  EXPECT_TRUE(status.ok()) << status.message();
  return status.ok();
}

// Rounds to 4 significant digits.
double FourDigits(double x) {
  const double scale = std::pow(10.0, 3 - std::floor(std::log10(std::abs(x))));
  return std::round(x * scale) / scale;
}

class SeSyncOptimum : public ::testing::TestWithParam<PublishedValue> {};

TEST_P(SeSyncOptimum, ChordalObjectiveReachesTheCertifiedOptimum) {
  PoseGraph graph;
  if (!ReadShared(GetParam().file, &graph))
    GTEST_SKIP() << GetParam().file << " not found in "
                 << LIEGRAPH_DATASETS_DIR;
  SolveOptions options;
  options.objective = Objective::kChordal;
  options.max_iterations = 500;
  options.certify = true;
  SolveReport report;
  const Status status = Solve(graph, options, &report);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_TRUE(report.usable) << report.message;
  EXPECT_EQ(FourDigits(report.chordal_final), GetParam().value)
      << "SE-Sync objective " << report.chordal_final << " after "
      << report.iterations << " iterations";
  // And it is proved the global optimum.
  ASSERT_TRUE(report.certificate.has_value());
  EXPECT_TRUE(report.certificate->certified)
      << "lambda_min " << report.certificate->min_eigenvalue;
  EXPECT_LE(report.certificate->relative_suboptimality_bound, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    PublicGraphs, SeSyncOptimum,
    ::testing::Values(PublishedValue{"sphere2500.g2o", 1.687e3},
                      PublishedValue{"torus3D.g2o", 2.423e4},
                      PublishedValue{"parking-garage.g2o", 1.263e0},
                      PublishedValue{"smallGrid3D.g2o", 1.025e3},
                      PublishedValue{"tinyGrid3D.g2o", 1.852e1}),
    [](const auto& info) {
      std::string name = info.param.file.substr(0, info.param.file.find('.'));
      for (char& c : name)
        if (c == '-') c = '_';
      return name;
    });

class G2oChi2 : public ::testing::TestWithParam<PublishedValue> {};

TEST_P(G2oChi2, NoHigherThanThePeers) {
  PoseGraph graph;
  if (!ReadShared(GetParam().file, &graph))
    GTEST_SKIP() << GetParam().file << " not found in "
                 << LIEGRAPH_DATASETS_DIR;
  SolveOptions options;
  options.objective = Objective::kG2o;
  SolveReport report;
  const Status status = Solve(graph, options, &report);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_TRUE(report.usable) << report.message;
  // Write the solution, read it back, evaluate the χ² another way.
  const std::string path = ::testing::TempDir() + "liegraph_public_" +
                           std::to_string(::getpid()) + "_" + GetParam().file;
  ASSERT_TRUE(WriteG2o(graph.WithPoses(report.poses), path).ok());
  PoseGraph written;
  ASSERT_TRUE(ReadG2o(path, &written).ok());
  std::filesystem::remove(path);
  const double chi2 = testing::IndependentG2oChi2(written, written.poses());
  EXPECT_NEAR(chi2, report.g2o_chi2_final, 1e-9 * chi2);
  EXPECT_LE(chi2, GetParam().value);
  EXPECT_GE(chi2, 0.998 * GetParam().value);
}

INSTANTIATE_TEST_SUITE_P(
    PublicGraphs, G2oChi2,
    ::testing::Values(PublishedValue{"sphere2500.g2o", 727.15},
                      PublishedValue{"torus3D.g2o", 14574.75},
                      PublishedValue{"parking-garage.g2o", 1.23997},
                      PublishedValue{"smallGrid3D.g2o", 458.154}),
    [](const auto& info) {
      std::string name = info.param.file.substr(0, info.param.file.find('.'));
      for (char& c : name)
        if (c == '-') c = '_';
      return name;
    });

// The robust benchmark's protocol (bench/robust_benchmark.py) at 80 %,
// seed 3: the plain solve is the truth, and random closures are added. From
// the trusted tree's start, whose drift is largest where the trajectory
// closes on itself, TLS used to reject the 139 right closures between the
// first 40 poses and the last 40 with the wrong ones (0.67 m from the
// truth); the group readmission (internal/gnc.h) brings them back. With
// the start's noise estimated (internal/tree_innovations.h) the same holds
// only if β is estimated over the plausible closures, not all of them: over
// all, at 80 % wrong it came out 8× too large, α could not be placed, and
// the start held out the same 139 right closures.
TEST(RobustOnPublicGraphs, ParkingGarageWithFourWrongClosuresPerRightOne) {
  PoseGraph graph;
  if (!ReadShared("parking-garage.g2o", &graph))
    GTEST_SKIP() << "parking-garage.g2o not found in " << LIEGRAPH_DATASETS_DIR;
  SolveReport plain;
  ASSERT_TRUE(Solve(graph, SolveOptions(), &plain).ok());
  const PoseGraph truth = graph.WithPoses(plain.poses);
  int closures = 0;
  for (const Edge& edge : truth.edges())
    closures += std::abs(edge.to - edge.from) != 1;
  PoseGraph corrupted;
  std::vector<bool> added;
  ASSERT_TRUE(AddOutliers(truth, 4 * closures, 3, &corrupted, &added).ok());
  SolveOptions options;
  options.robust = Robust::kGncTls;
  SolveReport report;
  ASSERT_TRUE(Solve(corrupted, options, &report).ok());
  EXPECT_TRUE(report.usable) << report.message;
  std::vector<int> planted;
  for (size_t e = 0; e < added.size(); ++e)
    if (added[e]) planted.push_back(static_cast<int>(e));
  EXPECT_EQ(report.outlier_edges, planted);
  TrajectoryErrors errors;
  ASSERT_TRUE(
      CompareToGroundTruth(corrupted.WithPoses(report.poses), truth, &errors)
          .ok());
  EXPECT_LT(errors.ate_rmse_m, 1e-3);
}

}  // namespace
}  // namespace liegraph
