// The Stiefel manifold St(d, r) = {Y ∈ R^{r×d} : YᵀY = I} (d = 2 or 3,
// r ≥ d): the lifted rotations of SE-Sync's Riemannian staircase
// (solver/staircase.h). At r = d it is O(d), whose component of Y is SO(d).
//
// Storage: Y column-major, r·d numbers. Tangent space at Y:
//   ξ = Y Ω + Y⊥ K,  Ω skew d×d, K (r − d)×d,
// coordinates [ω; vec(K)] with Ω = [ω]× in 3-D (the so(3) hat) and
// Ω = [[0, −ω], [ω, 0]] in 2-D, K column-major; Y⊥ is the orthonormal
// complement of Y's columns that a Householder QR of Y gives (a function of
// Y alone, so that Plus, Minus and both Jacobians at Y use one basis).
//
// Retraction (polar, second order): Plus(Y, δ) = (Y + ξ)(I + ξᵀξ)^{-1/2}.
// Its exact inverse: for Z on the manifold, Y + ξ = Z P with P symmetric
// positive definite and Yᵀξ skew, i.e. P solves the Lyapunov equation
// A P + P Aᵀ = 2I, A = YᵀZ (docs/math.md §15). Minus(Z, Y) reads ξ = ZP − Y's
// coordinates. Near Y every Z has one such P.
#ifndef LIEGRAPH_MANIFOLD_STIEFEL_H_
#define LIEGRAPH_MANIFOLD_STIEFEL_H_

#include <ceres/manifold.h>

#include <Eigen/Core>

namespace liegraph {
namespace stiefel {

// d(d − 1)/2 + (r − d) d.
int TangentSize(int d, int r);

// The tangent basis at Y (r×d, orthonormal columns): column k is ∂vec(ξ)/∂δ_k,
// r·d × TangentSize(d, r), also ∂vec(Plus(Y, δ))/∂δ at δ = 0.
Eigen::MatrixXd TangentBasis(const Eigen::MatrixXd& Y);

// The tangent vector ξ of coordinates δ at Y (r×d).
Eigen::MatrixXd TangentVector(const Eigen::MatrixXd& Y,
                              const Eigen::VectorXd& delta);

// (Y + ξ)(I + ξᵀξ)^{-1/2}, ξ = TangentVector(Y, delta).
Eigen::MatrixXd Retract(const Eigen::MatrixXd& Y, const Eigen::VectorXd& delta);

// The coordinates δ with Retract(Y, δ) = Z (Z on the manifold, near Y);
// for Z off it, those of ZP − Y with P from the same Lyapunov equation.
// False if the equation has no solution (Z orthogonal to Y's columns) or
// its P is not positive definite (no tangent vector retracts to Z, as for
// Z = −Y).
bool InverseRetract(const Eigen::MatrixXd& Y, const Eigen::MatrixXd& Z,
                    Eigen::VectorXd* delta);

// The nearest point of St(d, r) to A (r×d, full column rank): the polar
// factor A (AᵀA)^{-1/2}.
Eigen::MatrixXd Project(const Eigen::MatrixXd& A);

}  // namespace stiefel

// St(d, r) as a ceres::Manifold with the polar retraction above and analytic
// Jacobians: PlusJacobian is TangentBasis; MinusJacobian, ∂Minus(Z, Y)/∂Z at
// Z = Y, is ξ ↦ [vee(skew(Yᵀ dZ)); vec(Y⊥ᵀ dZ)] (row-major, as Ceres
// stores Jacobians).
class StiefelManifold final : public ceres::Manifold {
 public:
  // d ∈ {2, 3}, r ≥ d.
  StiefelManifold(int d, int r);
  int AmbientSize() const override { return d_ * r_; }
  int TangentSize() const override { return stiefel::TangentSize(d_, r_); }
  bool Plus(const double* x, const double* delta,
            double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x,
             double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

 private:
  int d_;
  int r_;
};

}  // namespace liegraph

#endif  // LIEGRAPH_MANIFOLD_STIEFEL_H_
