// SolvePlanar on the public 2-D benchmark graphs (read from
// ../shared/datasets; skipped with a message when a file is absent):
// - objective chordal from the chordal initialisation reaches SE-Sync's
//   optimum f* (../shared/datasets/README.md, "2-D", the values SE-Sync
//   9b631b6 computed, 7 significant figures) to 1e-6 relative, the
//   objective evaluated at the solution by the report and again here by an
//   implementation of its formula of the test's own;
// - on kitti_00 (edge-only) the default objective lowers the g2o χ² of the
//   start, and its recorded f* is that of the file as SE-Sync reads it.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "liegraph/datasets/g2o.h"
#include "liegraph/solver/planar.h"

namespace liegraph {
namespace {

struct PublishedOptimum {
  std::string file;
  int edges;
  bool edge_only;  // no VERTEX_SE2 lines
  double optimum;
};
void PrintTo(const PublishedOptimum& v, std::ostream* os) {
  *os << v.file << " " << v.optimum;
}

std::string SharedPath(const std::string& file) {
  return std::string(LIEGRAPH_DATASETS_DIR) + "/" + file;
}

bool ReadShared(const std::string& file, PoseGraph2D* graph,
                G2oReadReport* report) {
  const std::string path = SharedPath(file);
  if (!std::filesystem::exists(path)) return false;
  const Status status = ReadG2o(path, graph, report);
  EXPECT_TRUE(status.ok()) << status.message();
  return status.ok();
}

// SE-Sync's objective (IJRR 2019, eq. 12, no ½) with its 2-D weights
// κ = Ω_θθ, τ = 2/tr(Ω_t⁻¹), from rotation matrices built here.
double IndependentPlanarChordal(const PoseGraph2D& graph,
                                const std::vector<SE2d>& poses) {
  auto rotation = [](double angle) {
    Eigen::Matrix2d R;
    R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    return R;
  };
  double sum = 0;
  for (int e = 0; e < graph.num_edges(); ++e) {
    const Edge2D& edge = graph.edges()[e];
    const SE2d& gi = poses[graph.ends(e).from];
    const SE2d& gj = poses[graph.ends(e).to];
    const double kappa = edge.information(2, 2);
    const double tau =
        2 / edge.information.topLeftCorner<2, 2>().inverse().trace();
    const Eigen::Matrix2d Ri = rotation(gi.angle());
    sum +=
        kappa * (rotation(gj.angle()) - Ri * rotation(edge.measurement.angle()))
                    .squaredNorm() +
        tau * (gj.translation() - gi.translation() -
               Ri * edge.measurement.translation())
                  .squaredNorm();
  }
  return sum;
}

// The chordal solve from the chordal start, checked (and certified the
// global optimum) and returned.
PlanarSolveReport SolveChordal(const PoseGraph2D& graph) {
  SolveOptions options;
  options.objective = Objective::kChordal;
  options.max_iterations = 500;
  options.certify = true;
  PlanarSolveReport report;
  const Status status = SolvePlanar(graph, options, &report);
  EXPECT_TRUE(status.ok()) << status.message();
  EXPECT_TRUE(report.usable) << report.message;
  EXPECT_TRUE(report.certificate && report.certificate->certified)
      << graph.source() << ": not certified";
  EXPECT_NEAR(IndependentPlanarChordal(graph, report.poses),
              report.chordal_final, 1e-9 * report.chordal_final);
  return report;
}

class PlanarSeSyncOptimum : public ::testing::TestWithParam<PublishedOptimum> {
};

TEST_P(PlanarSeSyncOptimum, ChordalObjectiveReachesIt) {
  PoseGraph2D graph;
  G2oReadReport read;
  if (!ReadShared(GetParam().file, &graph, &read))
    GTEST_SKIP() << GetParam().file << " not found in "
                 << LIEGRAPH_DATASETS_DIR;
  EXPECT_EQ(graph.num_edges(), GetParam().edges);
  EXPECT_EQ(graph.implied_vertices() > 0, GetParam().edge_only);
  const PlanarSolveReport report = SolveChordal(graph);
  const double f = GetParam().optimum;
  EXPECT_NEAR(report.chordal_final, f, 1e-6 * f)
      << "SE-Sync objective " << report.chordal_final << " after "
      << report.iterations << " iterations";
}

INSTANTIATE_TEST_SUITE_P(
    PublicGraphs, PlanarSeSyncOptimum,
    ::testing::Values(PublishedOptimum{"intel.g2o", 2512, false, 52.34823},
                      PublishedOptimum{"MIT.g2o", 827, false, 61.15412},
                      PublishedOptimum{"CSAIL.g2o", 1172, true, 31.70372},
                      PublishedOptimum{"manhattan.g2o", 5453, true, 6431.391},
                      PublishedOptimum{"city10000.g2o", 20687, false,
                                       638.6246}),
    [](const auto& info) {
      return info.param.file.substr(0, info.param.file.find('.'));
    });

// kitti_00's recorded f* is 125.6982, but liegraph's chordal solve ends at
// 125.693515, 3.7e-5 relative BELOW it: an independent numpy evaluation of
// the formula at liegraph's solution gives the same 125.693515 (and so does
// IndependentPlanarChordal here), and the certificate proves it the global
// optimum. The recorded value is that of the file as SE-Sync's reader sees
// it (Kitti00RecordedOptimumCountsTwoEdgesTwice); this test pins what the
// file as written reaches.
TEST(PlanarPublicGraphs, Kitti00ChordalGetsNoHigherThanThePublishedOptimum) {
  PoseGraph2D graph;
  G2oReadReport read;
  if (!ReadShared("kitti_00.g2o", &graph, &read))
    GTEST_SKIP() << "kitti_00.g2o not found in " << LIEGRAPH_DATASETS_DIR;
  EXPECT_EQ(graph.num_edges(), 4677);
  EXPECT_GT(graph.implied_vertices(), 0);
  EXPECT_EQ(read.implied_vertices, graph.implied_vertices());
  const PlanarSolveReport report = SolveChordal(graph);
  EXPECT_LE(report.chordal_final, 125.6982 * (1 + 1e-6));
  EXPECT_NEAR(report.chordal_final, 125.693515, 1e-6 * 125.693515);
}

// kitti_00.g2o has two blank lines, each after an EDGE_SE2 line. SE-Sync's
// reader keeps the previous line's tag and numbers when a line yields none,
// so it counts each of those two edges twice. With them doubled, liegraph's
// certified optimum is the recorded f*, to its 7 figures.
TEST(PlanarPublicGraphs, Kitti00RecordedOptimumCountsTwoEdgesTwice) {
  std::ifstream file(SharedPath("kitti_00.g2o"));
  if (!file)
    GTEST_SKIP() << "kitti_00.g2o not found in " << LIEGRAPH_DATASETS_DIR;
  std::string text, line, previous;
  int doubled = 0;
  while (std::getline(file, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      ASSERT_EQ(previous.rfind("EDGE_SE2 ", 0), 0u) << previous;
      line = previous;  // what SE-Sync reads in its place
      ++doubled;
    }
    text += line + "\n";
    previous = line;
  }
  EXPECT_EQ(doubled, 2);
  std::istringstream in(text);
  PoseGraph2D graph;
  const Status parsed = ParseG2o(in, "kitti_00 as SE-Sync reads it", &graph);
  ASSERT_TRUE(parsed.ok()) << parsed.message();
  EXPECT_EQ(graph.num_edges(), 4677 + 2);
  const PlanarSolveReport report = SolveChordal(graph);
  EXPECT_NEAR(report.chordal_final, 125.6982, 5e-7 * 125.6982);
}

TEST(PlanarPublicGraphs, Kitti00DefaultObjectiveLowersTheG2oChi2) {
  PoseGraph2D graph;
  G2oReadReport read;
  if (!ReadShared("kitti_00.g2o", &graph, &read))
    GTEST_SKIP() << "kitti_00.g2o not found in " << LIEGRAPH_DATASETS_DIR;
  PlanarSolveReport report;
  const Status status = SolvePlanar(graph, SolveOptions(), &report);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_TRUE(report.usable) << report.message;
  EXPECT_TRUE(std::isfinite(report.g2o_chi2_final));
  EXPECT_LT(report.g2o_chi2_final, report.g2o_chi2_initial);
  EXPECT_NEAR(report.g2o_chi2_final, G2oChi2(graph, report.poses),
              1e-9 * report.g2o_chi2_final);
}

}  // namespace
}  // namespace liegraph
