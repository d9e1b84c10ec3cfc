// Groups of held-out edges that agree with each other at the current
// solution: the candidates of GNC's group readmission (internal/gnc.h,
// GncSchedule::consistent_groups).
//
// TLS from a start that drifted (the trusted tree composes the odometry, so
// its error grows along the trajectory) can reject, as one, the cluster of
// right loop closures that closes the largest loop: each of them alone would
// bend the whole trajectory, so none passes the single-edge readmission, and
// without them the solution keeps the drift that made them misfit. On
// parking-garage with 80 % wrong closures added (seed 3) this rejected the
// 139 closures between its first 40 poses and its last 40 and left the
// answer 0.67 m from the outlier-free one; on torus3D with 70 % (seed 1), 4
// closures between the start and the end, and a wrong one was kept instead.
//
// Right closures between the same two stretches of the trajectory agree
// with each other whatever the drift between the stretches, which random
// wrong closures do not (the pairwise consistency of Mangelson et al.'s PCM,
// with the odometry replaced by the solution's own relative poses, which are
// accurate within a stretch). Two held-out edges e = (i → j, Z_e) and
// f = (k → l, Z_f), oriented so that k is near i and l near j (vertex
// indices at most `window` apart; f reversed if that is how they match),
// agree when the cycle j → l → k → i → j closes:
//
//   C = (T_j⁻¹ T_l) Z_f⁻¹ (T_k⁻¹ T_i) Z_e ≈ I,   ½ Log(C)ᵀ Ω_e Log(C) ≤ bound,
//
// Log(C) being, like e's residual, in j's frame (Ω_e over [v; ω], as the
// se3log objective weighs it), and carrying the noise of both edges (hence
// ½, for two edges of similar information). The bound GNC uses, 4 c̄², is
// loose enough for what this leaves out: f's noise seen in j's frame (its
// rotation's lever arm) and the error of the solution's relative poses
// within a stretch. The groups are the connected components of "agree" with
// at least two edges.
//
// "Near" is by vertex index, the order of the vertices in the file: in the
// files this is for (a trajectory with its loop closures) that is the order
// along the trajectory. Where it is not, fewer edges meet and fewer groups
// form; nothing else changes.
#ifndef LIEGRAPH_SOLVER_INTERNAL_CONSISTENT_GROUPS_H_
#define LIEGRAPH_SOLVER_INTERNAL_CONSISTENT_GROUPS_H_

#include <vector>

#include "liegraph/core/pose_graph.h"

namespace liegraph {
namespace internal {

// Vertex indices within this many of each other count as the same stretch.
constexpr int kConsistencyWindow = 10;

// The groups of the untrusted edges whose `weights` are below ½, at
// `poses` (by vertex index), largest first (ties: the lowest edge index
// first), each sorted by edge index; `bound` is on ½ Log(C)ᵀ Ω_e Log(C).
template <typename Group>
std::vector<std::vector<int>> ConsistentHeldOutGroups(
    const BasicPoseGraph<Group>& graph, const std::vector<Group>& poses,
    const std::vector<double>& weights, const std::vector<char>& trusted,
    double bound, int window = kConsistencyWindow);
// The same of the untrusted edges whose weights are at least ½ (the kept
// ones): the candidates of the group test (internal/gnc.h, GroupTest).
template <typename Group>
std::vector<std::vector<int>> ConsistentKeptGroups(
    const BasicPoseGraph<Group>& graph, const std::vector<Group>& poses,
    const std::vector<double>& weights, const std::vector<char>& trusted,
    double bound, int window = kConsistencyWindow);

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_CONSISTENT_GROUPS_H_
