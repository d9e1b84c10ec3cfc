// Tests of datasets/outliers.h: the four Vertigo policies put their wrong
// closures where the policy says (ids apart, within the neighbourhood,
// groups of consecutive pairs) and grouped closures agree with each other:
// every member of a group closes its stretch onto the other moved by one and
// the same offset, of the size asked, measured from the reference poses. The
// random policy is the earlier protocol, and ScaleInformation scales every
// information matrix.
#include "liegraph/datasets/outliers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <vector>

#include "liegraph/datasets/generate.h"
#include "liegraph/manifold/se2.h"
#include "liegraph/manifold/se3.h"

namespace liegraph {
namespace {

// A generated sphere and its truth, whose information is made so tight
// (σ = 1e-9) that the wrong closures' drawn noise is below the checks.
struct Sphere {
  PoseGraph graph;
  std::vector<SE3d> truth;
};
Sphere TightSphere() {
  GenerateOptions options;
  options.shape = GeneratorShape::kSphere;
  options.rings = 10;
  options.per_ring = 12;
  options.translation_sigma = 1e-9;
  options.rotation_sigma = 1e-9;
  GeneratedGraph generated;
  EXPECT_TRUE(Generate(options, &generated).ok());
  return {generated.graph, generated.ground_truth.poses()};
}

OutlierOptions Policy(OutlierPolicy policy, int count) {
  OutlierOptions options;
  options.policy = policy;
  options.count = count;
  options.offset_translation = 2.5;
  options.offset_rotation = 0.4;
  options.seed = 5;
  return options;
}

TEST(OutlierPolicies, RandomIsTheEarlierProtocol) {
  const Sphere sphere = TightSphere();
  PoseGraph a, b;
  std::vector<bool> flags_a, flags_b;
  ASSERT_TRUE(AddOutliers(sphere.graph, 30, 5, &a, &flags_a).ok());
  ASSERT_TRUE(AddOutliers(sphere.graph, Policy(OutlierPolicy::kRandom, 30), {},
                          &b, &flags_b)
                  .ok());
  ASSERT_EQ(a.num_edges(), b.num_edges());
  EXPECT_EQ(flags_a, flags_b);
  for (int e = 0; e < a.num_edges(); ++e) {
    EXPECT_EQ(a.edges()[e].from, b.edges()[e].from);
    EXPECT_EQ(a.edges()[e].to, b.edges()[e].to);
    EXPECT_EQ(a.edges()[e].measurement.translation(),
              b.edges()[e].measurement.translation());
  }
}

TEST(OutlierPolicies, LocalClosuresStayWithinTheNeighbourhood) {
  const Sphere sphere = TightSphere();
  OutlierOptions options = Policy(OutlierPolicy::kLocal, 40);
  options.neighborhood = 7;
  PoseGraph out;
  std::vector<bool> outlier;
  ASSERT_TRUE(
      AddOutliers(sphere.graph, options, sphere.truth, &out, &outlier).ok());
  ASSERT_EQ(out.num_edges(), sphere.graph.num_edges() + 40);
  for (int e = sphere.graph.num_edges(); e < out.num_edges(); ++e) {
    ASSERT_TRUE(outlier[e]);
    const auto& edge = out.edges()[e];
    const int64_t gap = std::abs(edge.to - edge.from);
    EXPECT_GE(gap, 2);
    EXPECT_LE(gap, 7);
    // Δ · X_i⁻¹ X_j: the offset's size.
    const int i = out.IndexOf(edge.from), j = out.IndexOf(edge.to);
    const SE3d offset = edge.measurement *
                        (sphere.truth[i].Inverse() * sphere.truth[j]).Inverse();
    EXPECT_NEAR(offset.translation().norm(), 2.5, 1e-6);
    EXPECT_NEAR(so3::LogQuaternion(offset.rotation()).norm(), 0.4, 1e-6);
  }
}

// Members of a group: pairs (a+m, b+m); each one's measurement closes b+m
// onto a+m through one world motion W = X_{a+m} Z X_{b+m}⁻¹, which is the
// same for every member, and X_a⁻¹ W X_a is the offset of the size asked.
TEST(OutlierPolicies, GroupedClosuresAgreeWithEachOther) {
  const Sphere sphere = TightSphere();
  for (const OutlierPolicy policy :
       {OutlierPolicy::kRandomGrouped, OutlierPolicy::kLocalGrouped}) {
    SCOPED_TRACE(NameOf(policy));
    OutlierOptions options = Policy(policy, 23);  // groups of 10, 10 and 3
    options.neighborhood = 30;
    PoseGraph out;
    std::vector<bool> outlier;
    ASSERT_TRUE(
        AddOutliers(sphere.graph, options, sphere.truth, &out, &outlier).ok());
    ASSERT_EQ(out.num_edges(), sphere.graph.num_edges() + 23);
    const int first = sphere.graph.num_edges();
    for (int group = 0; group < 3; ++group) {
      const int start = first + 10 * group;
      const int members = group < 2 ? 10 : 3;
      const auto& head = out.edges()[start];
      const int a = out.IndexOf(head.from), b = out.IndexOf(head.to);
      if (policy == OutlierPolicy::kLocalGrouped) {
        EXPECT_LE(std::abs(head.to - head.from), 30);
      }
      const SE3d world =
          sphere.truth[a] * head.measurement * sphere.truth[b].Inverse();
      const SE3d offset = sphere.truth[a].Inverse() * world * sphere.truth[a];
      EXPECT_NEAR(offset.translation().norm(), 2.5, 1e-6);
      EXPECT_NEAR(so3::LogQuaternion(offset.rotation()).norm(), 0.4, 1e-6);
      for (int m = 1; m < members; ++m) {
        const auto& edge = out.edges()[start + m];
        EXPECT_EQ(edge.from, head.from + m);
        EXPECT_EQ(edge.to, head.to + m);
        EXPECT_GE(std::abs(edge.to - edge.from), 2);
        const SE3d same = sphere.truth[out.IndexOf(edge.from)] *
                          edge.measurement *
                          sphere.truth[out.IndexOf(edge.to)].Inverse();
        EXPECT_LT((same.translation() - world.translation()).norm(), 1e-6);
        EXPECT_LT(
            so3::LogQuaternion(same.rotation().inverse() * world.rotation())
                .norm(),
            1e-6);
      }
    }
  }
}

TEST(OutlierPolicies, PlanarGroupsAgreeToo) {
  GenerateOptions generate;
  generate.shape = GeneratorShape::kManhattan;
  generate.poses = 200;
  generate.translation_sigma = 1e-9;
  generate.rotation_sigma = 1e-9;
  GeneratedGraph2D generated;
  ASSERT_TRUE(GeneratePlanar(generate, &generated).ok());
  const std::vector<SE2d> truth = generated.ground_truth.poses();
  PoseGraph2D out;
  std::vector<bool> outlier;
  ASSERT_TRUE(AddOutliers(generated.graph,
                          Policy(OutlierPolicy::kRandomGrouped, 10), truth,
                          &out, &outlier)
                  .ok());
  const int start = generated.graph.num_edges();
  const auto world = [&](int e) {
    const auto& edge = out.edges()[e];
    return truth[out.IndexOf(edge.from)] * edge.measurement *
           truth[out.IndexOf(edge.to)].Inverse();
  };
  const auto& head = out.edges()[start];
  const SE2d offset = truth[out.IndexOf(head.from)].Inverse() * world(start) *
                      truth[out.IndexOf(head.from)];
  EXPECT_NEAR(offset.translation().norm(), 2.5, 1e-6);
  EXPECT_NEAR(std::abs(offset.angle()), 0.4, 1e-6);
  for (int m = 1; m < 10; ++m) {
    EXPECT_LT(
        (world(start + m).translation() - world(start).translation()).norm(),
        1e-6);
    EXPECT_NEAR(world(start + m).angle(), world(start).angle(), 1e-6);
  }
}

TEST(OutlierPolicies, AreReproducibleAndCarryATypicalInformation) {
  const Sphere sphere = TightSphere();
  const OutlierOptions options = Policy(OutlierPolicy::kLocalGrouped, 12);
  PoseGraph a, b, c;
  ASSERT_TRUE(
      AddOutliers(sphere.graph, options, sphere.truth, &a, nullptr).ok());
  ASSERT_TRUE(
      AddOutliers(sphere.graph, options, sphere.truth, &b, nullptr).ok());
  OutlierOptions other = options;
  other.seed = 6;
  ASSERT_TRUE(AddOutliers(sphere.graph, other, sphere.truth, &c, nullptr).ok());
  const int last = a.num_edges() - 1;
  EXPECT_EQ(a.edges()[last].measurement.translation(),
            b.edges()[last].measurement.translation());
  EXPECT_NE(a.edges()[last].measurement.translation(),
            c.edges()[last].measurement.translation());
  EXPECT_EQ(a.edges()[last].information, sphere.graph.edges()[0].information);
}

TEST(OutlierPolicies, RefuseWhatTheyCannotDo) {
  const Sphere sphere = TightSphere();
  PoseGraph out;
  OutlierOptions options = Policy(OutlierPolicy::kRandomGrouped, 5);
  options.group_size = 0;
  EXPECT_EQ(AddOutliers(sphere.graph, options, {}, &out, nullptr).message(),
            "outlier group_size must be >= 1 (got 0)");
  options = Policy(OutlierPolicy::kLocal, 5);
  options.neighborhood = 1;
  EXPECT_EQ(AddOutliers(sphere.graph, options, {}, &out, nullptr).message(),
            "outlier neighborhood must be >= 2 (got 1)");
  options = Policy(OutlierPolicy::kLocal, 5);
  options.offset_rotation = 4;
  EXPECT_EQ(AddOutliers(sphere.graph, options, {}, &out, nullptr).message(),
            "outlier offset_rotation must be in [0, pi]");
  options.offset_rotation = 0.1;
  options.offset_translation = -1;
  EXPECT_EQ(AddOutliers(sphere.graph, options, {}, &out, nullptr).message(),
            "outlier offset_translation must be finite and >= 0");
  options.offset_translation = 1;
  EXPECT_EQ(
      AddOutliers(sphere.graph, options, {SE3d()}, &out, nullptr).message(),
      "add_outliers: 1 reference poses for a graph of 120 vertices");
  options = Policy(OutlierPolicy::kRandomGrouped, 5);
  options.group_size = 119;
  EXPECT_EQ(AddOutliers(sphere.graph, options, {}, &out, nullptr).message(),
            "add_outliers: a group of 119 closures needs at least 121 "
            "vertices");
}

TEST(ScaleInformation, MultipliesEveryInformationAndRefusesNonPositive) {
  const Sphere sphere = TightSphere();
  PoseGraph scaled;
  ASSERT_TRUE(ScaleInformation(sphere.graph, 0.01, &scaled).ok());
  ASSERT_EQ(scaled.num_edges(), sphere.graph.num_edges());
  for (int e = 0; e < scaled.num_edges(); ++e) {
    EXPECT_EQ(scaled.edges()[e].information,
              0.01 * sphere.graph.edges()[e].information);
    EXPECT_EQ(scaled.edges()[e].measurement.translation(),
              sphere.graph.edges()[e].measurement.translation());
  }
  EXPECT_EQ(scaled.fixed(), sphere.graph.fixed());
  EXPECT_EQ(ScaleInformation(sphere.graph, 0, &scaled).message(),
            "information scale must be finite and > 0 (got 0.000000)");
}

}  // namespace
}  // namespace liegraph
