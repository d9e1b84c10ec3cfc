// Prints, as JSON, the C++ core's values of each function the Python module
// binds at fixed points (random ones and the singular ones: θ = 0, tiny,
// π − ε, π), computed here through the C++ headers alone, for
// test_lie.py to compare with the module's results.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "liegraph/manifold/se2.h"
#include "liegraph/manifold/se3.h"
#include "liegraph/manifold/so2.h"
#include "liegraph/manifold/so3.h"

namespace {

using liegraph::SE2d;
using liegraph::SE3d;
namespace so3 = liegraph::so3;
namespace se3 = liegraph::se3;
namespace so2 = liegraph::so2;
namespace se2 = liegraph::se2;

bool first_entry = true;

// Writes `m` row by row (numpy's C order).
template <typename M>
std::string Numbers(const M& m) {
  std::string text = "[";
  char buffer[32];
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) {
      std::snprintf(buffer, sizeof(buffer), "%.17g", m(r, c));
      text += (r || c ? ", " : "") + std::string(buffer);
    }
  return text + "]";
}

template <typename In, typename Out>
void Entry(const char* function, const In& in, const Out& out) {
  std::printf("%s\n  [\"%s\", %s, %s]", first_entry ? "" : ",", function,
              Numbers(in).c_str(), Numbers(out).c_str());
  first_entry = false;
}

// Rotation vectors at the singular angles and at random.
std::vector<Eigen::Vector3d> RotationVectors() {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  std::vector<Eigen::Vector3d> w = {
      Eigen::Vector3d::Zero(), 1e-12 * axis, 1e-7 * axis,
      (M_PI - 1e-6) * axis,    M_PI * axis,  M_PI * Eigen::Vector3d::UnitZ()};
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  for (int k = 0; k < 6; ++k)
    w.emplace_back(uniform(random), uniform(random), uniform(random));
  return w;
}

}  // namespace

int main() {
  std::printf("[");
  std::mt19937 random(11);
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  for (const Eigen::Vector3d& w : RotationVectors()) {
    const Eigen::Matrix3d R = so3::Exp(w);
    Entry("so3.exp", w, R);
    Entry("so3.log", R, so3::Log(R));
    Entry("so3.exp_quaternion", w, so3::ExpQuaternion(w).coeffs());
    Entry("so3.hat", w, so3::Hat(w));
    Entry("so3.vee", so3::Hat(w), so3::Vee(so3::Hat(w)));
    const Eigen::Vector4d q(0.3 * w(0), -0.2, w(2), 0.9);  // not unit
    Entry(
        "so3.from_quaternion", q,
        so3::MatrixFromQuaternion(Eigen::Quaterniond(q(3), q(0), q(1), q(2))));
    Entry("so3.right_jacobian", w, so3::RightJacobian(w));
    Entry("so3.left_jacobian", w, so3::LeftJacobian(w));
    Entry("so3.right_jacobian_inverse", w, so3::RightJacobianInverse(w));
    Entry("so3.left_jacobian_inverse", w, so3::LeftJacobianInverse(w));
    Entry("so3.to_quaternion", R,
          so3::CanonicalQuaternion(so3::QuaternionFromMatrix(R)).coeffs());
    liegraph::Vector6<double> xi;
    xi << uniform(random), uniform(random), uniform(random), w;
    // Through its matrix, as Python passes it.
    const Eigen::Matrix4d T = se3::Exp(xi).Matrix();
    const SE3d g = SE3d::FromMatrix(T);
    Entry("se3.exp", xi, T);
    Entry("se3.log", T, se3::Log(g));
    Entry("se3.hat", xi, se3::Hat(xi));
    Entry("se3.vee", se3::Hat(xi), se3::Vee(se3::Hat(xi)));
    Eigen::Matrix<double, 7, 1> pose;
    g.ToArray(pose.data());
    Entry("se3.to_pose", T, pose);
    Entry("se3.from_pose", pose, SE3d::FromArray(pose.data()).Matrix());
    Entry("se3.adjoint", T, se3::Adjoint(g));
    Entry("se3.small_adjoint", xi, se3::SmallAdjoint(xi));
    Entry("se3.right_jacobian", xi, se3::RightJacobian(xi));
    Entry("se3.left_jacobian", xi, se3::LeftJacobian(xi));
    Entry("se3.right_jacobian_inverse", xi, se3::RightJacobianInverse(xi));
    Entry("se3.left_jacobian_inverse", xi, se3::LeftJacobianInverse(xi));
    const Eigen::Vector3d xi2(xi(0), xi(1), w(2));
    const Eigen::Matrix3d H = se2::Exp(xi2).Matrix();
    Entry("se2.exp", xi2, H);
    Entry("se2.log", H, se2::Log(SE2d::FromMatrix(H)));
    Entry("se2.adjoint", H, se2::Adjoint(SE2d::FromMatrix(H)));
    Entry("so2.log", so2::Exp(w(2)),
          Eigen::Matrix<double, 1, 1>(so2::Log(so2::Exp(w(2)))));
    Entry("se2.right_jacobian", xi2, se2::RightJacobian(xi2));
    Entry("se2.left_jacobian", xi2, se2::LeftJacobian(xi2));
    Entry("so2.exp", Eigen::Matrix<double, 1, 1>(w(2)), so2::Exp(w(2)));
  }
  std::printf("\n]\n");
  return 0;
}
