// Wrong loop closures added to a graph, as robust-SLAM benchmarks make them
// (Sünderhauf and Protzel's Vertigo suite has the four policies), and a
// graph's information misstated by a factor.
//
//   random          between two random vertices, a random relative pose (a
//                   uniform rotation, a translation uniform in a cube whose
//                   side is the diagonal of the vertices' bounding box)
//   local           between vertices at most `neighborhood` apart in the
//                   sequence, the true relative pose moved by an offset
//   random_grouped  groups of `group_size` consecutive closures
//                   (a+m → b+m) between two random stretches, all of them
//                   closing stretch b onto stretch a moved by the same
//                   offset: they agree with each other and with the odometry
//                   (perceptual aliasing)
//   local_grouped   the same with the stretches at most `neighborhood` apart
//
// "True" is the `reference` poses (the ground truth of a generated graph, the
// solution of a clean file) or, without them, the graph's own vertices. The
// offset Δ has a translation of `offset_translation` in a uniform direction
// and a rotation of `offset_rotation` about a uniform axis; a closure a+m →
// b+m of a group measures X_{a+m}⁻¹ X_a Δ X_a⁻¹ X_{b+m}, a lone local one
// i → j (the group of one) Δ X_i⁻¹ X_j. Every added closure carries the
// information of the graph's edge of median trace, and those of the offset
// policies a noise drawn from it (g2o's error convention: [t; vec(q)], or [x,
// y, θ]). A closure never joins consecutive ids (that would be odometry, which
// GNC trusts).
#ifndef LIEGRAPH_DATASETS_OUTLIERS_H_
#define LIEGRAPH_DATASETS_OUTLIERS_H_

#include <array>
#include <cstdint>
#include <vector>

#include "liegraph/core/enum_names.h"
#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"

namespace liegraph {

enum class OutlierPolicy { kRandom, kLocal, kRandomGrouped, kLocalGrouped };

template <>
struct EnumNames<OutlierPolicy> {
  static constexpr std::array<EnumName<OutlierPolicy>, 4> kTable{{
      {OutlierPolicy::kRandom, "random"},
      {OutlierPolicy::kLocal, "local"},
      {OutlierPolicy::kRandomGrouped, "random_grouped"},
      {OutlierPolicy::kLocalGrouped, "local_grouped"},
  }};
};

struct OutlierOptions {
  int count = 0;  // wrong closures added (grouped: in groups, the last shorter)
  OutlierPolicy policy = OutlierPolicy::kRandom;
  int group_size = 10;    // grouped policies, ≥ 1
  int neighborhood = 20;  // local policies: |seq(i) − seq(j)| ≤ this, ≥ 2
  double offset_translation = 3.0;  // m, ≥ 0 (local and grouped policies)
  double offset_rotation = 0.35;    // rad (20°), in [0, π]
  uint64_t seed = 1;
};

// `graph` with the wrong closures appended; *is_outlier marks them (per
// edge of *out). `reference` (empty: graph.poses()) holds a pose per vertex.
// Reproducible from options.seed; the random policy gives the same graph,
// bit for bit, as the earlier AddOutliers(graph, count, seed).
Status AddOutliers(const PoseGraph& graph, const OutlierOptions& options,
                   const std::vector<SE3d>& reference, PoseGraph* out,
                   std::vector<bool>* is_outlier);
Status AddOutliers(const PoseGraph2D& graph, const OutlierOptions& options,
                   const std::vector<SE2d>& reference, PoseGraph2D* out,
                   std::vector<bool>* is_outlier);
// The random policy, from the graph's own poses.
Status AddOutliers(const PoseGraph& graph, int count, uint64_t seed,
                   PoseGraph* out, std::vector<bool>* is_outlier);
Status AddOutliers(const PoseGraph2D& graph, int count, uint64_t seed,
                   PoseGraph2D* out, std::vector<bool>* is_outlier);

// Every edge's information multiplied by `factor` (> 0): a front-end that
// misstates its noise by √factor in σ. Invalid argument otherwise.
Status ScaleInformation(const PoseGraph& graph, double factor, PoseGraph* out);
Status ScaleInformation(const PoseGraph2D& graph, double factor,
                        PoseGraph2D* out);

}  // namespace liegraph

#endif  // LIEGRAPH_DATASETS_OUTLIERS_H_
