// Outlier-robust solving by graduated non-convexity (GNC; Yang, Antonante,
// Tzoumas, Carlone, "Graduated Non-Convexity for Robust Spatial Perception",
// RA-L 2020): a sequence of weighted least-squares solves, warm-started from
// each other, with one weight per edge updated in closed form from its
// residual between them while the surrogate of the robust cost is tightened
// (μ). Truncated least squares (TLS) ends with binary weights: an edge is an
// inlier or an outlier, and a readmission step lets back in the held-out
// edges, alone or in groups that agree, whose inclusion lowers the
// truncated cost, and holds out the kept ones whose removal does
// (internal/gnc.h).
// Geman–McClure (GM) ends with the GM cost itself.
//
// The inlier threshold c̄² is the χ² quantile of the squared whitened
// residual ‖r_e‖² (6 degrees of freedom for a 3-D edge) at the probability
// SolveOptions::inlier_threshold (0.9999, the default: c̄² = 27.86): an inlier's
// residual is below it 9999 times in 10000 when the information matrices
// are right.
#ifndef LIEGRAPH_SOLVER_ROBUST_H_
#define LIEGRAPH_SOLVER_ROBUST_H_

#include <array>

#include "liegraph/core/enum_names.h"

namespace liegraph {

enum class Robust { kNone, kGncTls, kGncGm };
// Which edges GNC holds as known inliers (weight 1 throughout).
enum class TrustedEdges {
  kOdometry,  // between consecutive ids (|from − to| = 1)
  kNone,
};

// Where GNC starts:
enum class GncStart {
  // For 3-D graphs kTrustedTree when it can run (robust on, init not
  // file, and the trusted edges reach every vertex of each connected
  // component); otherwise, and for planar graphs, kChordal with the
  // chordal initialisation, kLeastSquares with another. On the 3-D public
  // graphs the trusted tree is the start that loose information does not
  // mislead: with 50 % wrong closures added, the robust chordal start ends
  // 0.7 m off on sphere2500 and 42 m off on parking-garage, the trusted
  // tree at the outlier-free solve on both and on torus3D. The planar
  // public graphs drift far along their odometry: from the tree, the right
  // closures of clean MIT and kitti_00 files (13 and 15) are rejected at
  // the start and never return, and their χ² goes from 41 to 2.6e9 and
  // from 98 to 2.1e6; the chordal start keeps every one. On generated
  // graphs, whose information is right, the chordal start is a little
  // better (bench/robust.md).
  kAuto,
  // GNC on the chordal initialisation's two linear stages, whose schedule
  // classifies the edges; the nonlinear solves go on from its end, from
  // that robust start and its weights.
  kChordal,
  // The published form: a least-squares solve of every edge, then the
  // whole schedule on the nonlinear problem. Wrong edges pull that start.
  kLeastSquares,
  // GNC on one linear system for rotations and translations together (the
  // chordal relaxation of [R | t], ChordalOptions::joint), so that an edge
  // is judged on both parts of its measurement at once.
  kJointChordal,
  // Poses composed along a spanning tree of the trusted edges only (the
  // odometry chain), in place of --init; every other edge whose residual
  // there is above the threshold starts as an outlier, and GNC goes on
  // from a solve without them. Needs trusted edges that reach every vertex.
  kTrustedTree,
};

// What the inlier threshold is measured against:
enum class InlierScale {
  // The edges' information as given: c̄² on the whitened residual.
  kInformation,
  // The information's scale estimated from the data, at the classified
  // start's first solve and after each GNC run: the threshold becomes
  // c̄² · min(1, margin · s²), where s² is the median squared whitened
  // residual of the untrusted edges GNC kept over the median of its χ²
  // distribution (about ½ at a solution when the information is right: the
  // poses absorb part of the noise); GNC runs again from its solution with
  // that threshold, until the estimate stops falling by half (at most 3
  // more runs). Public graphs' information is often far looser
  // than their residuals (parking-garage's claims σ = 1 m where the solved
  // residuals are about 1000× smaller), and a wrong closure a few metres
  // off is then a statistical inlier. The margin (100: 10× in the residual)
  // allows for the heavy tails of real data (parking-garage's largest right
  // closure has 218× the median squared residual; a χ²₆ sample of that size,
  // about 5×), and with it no threshold is raised and none of the generated
  // graphs, whose information is right, moves.
  kEstimated,
};

template <>
struct EnumNames<InlierScale> {
  static constexpr std::array<EnumName<InlierScale>, 2> kTable{{
      {InlierScale::kInformation, "information"},
      {InlierScale::kEstimated, "estimated"},
  }};
};

template <>
struct EnumNames<GncStart> {
  static constexpr std::array<EnumName<GncStart>, 5> kTable{{
      {GncStart::kAuto, "auto"},
      {GncStart::kChordal, "chordal"},
      {GncStart::kLeastSquares, "least_squares"},
      {GncStart::kJointChordal, "joint_chordal"},
      {GncStart::kTrustedTree, "trusted_tree"},
  }};
};

template <>
struct EnumNames<Robust> {
  static constexpr std::array<EnumName<Robust>, 3> kTable{{
      {Robust::kNone, "none"},
      {Robust::kGncTls, "gnc_tls"},
      {Robust::kGncGm, "gnc_gm"},
  }};
};
template <>
struct EnumNames<TrustedEdges> {
  static constexpr std::array<EnumName<TrustedEdges>, 2> kTable{{
      {TrustedEdges::kOdometry, "odometry"},
      {TrustedEdges::kNone, "none"},
  }};
};

// The x with P(X ≤ x) = probability for X ~ χ² with `dof` degrees of
// freedom (probability in (0, 1), dof ≥ 1); accurate to 1e-12 relative.
double ChiSquareQuantile(double probability, int dof);

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_ROBUST_H_
