// liegraph.so3, se3, so2, se2 (each function takes one element or an (N, …)
// array of them and loops in C++, without the GIL) and the SE3 type.
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <sstream>
#include <system_error>
#include <thread>
#include <vector>

#include "liegraph/manifold/se2.h"
#include "liegraph/manifold/se3.h"
#include "liegraph/manifold/so2.h"
#include "liegraph/manifold/so3.h"
#include "liegraph/python/bindings.h"

namespace liegraph {
namespace python {
namespace {

// numpy's C order: matrices row-major; vectors (and 1×1) are contiguous
// either way, and Eigen wants them column-major.
template <int Rows, int Cols>
using RowMajor = Eigen::Matrix<double, Rows, Cols,
                               (Cols == 1 ? Eigen::ColMajor : Eigen::RowMajor)>;

// The shape of one Rows×Cols element in numpy: () for a scalar, (Rows,)
// for a vector, (Rows, Cols) for a matrix.
std::vector<py::ssize_t> ItemShape(int rows, int cols) {
  if (rows == 1 && cols == 1) return {};
  if (cols == 1) return {rows};
  return {rows, cols};
}

// Threads the vectorised functions use: 0 means one per hardware thread.
std::atomic<int> vectorized_threads{0};

// Below this many elements per thread, starting a thread costs more than it
// saves.
constexpr py::ssize_t kElementsPerThread = 1 << 14;

// Runs body(begin, end) over [0, count) in contiguous chunks, one per
// thread, on up to vectorized_threads threads.
template <typename Body>
void ParallelFor(py::ssize_t count, const Body& body) {
  const int hardware = static_cast<int>(std::thread::hardware_concurrency());
  const int setting = vectorized_threads.load();
  const int wanted = setting > 0 ? setting : std::max(hardware, 1);
  const py::ssize_t threads = std::max<py::ssize_t>(
      1, std::min<py::ssize_t>(wanted, count / kElementsPerThread));
  if (threads == 1) {
    body(0, count);
    return;
  }
  std::vector<std::thread> pool;
  const py::ssize_t chunk = (count + threads - 1) / threads;
  py::ssize_t t = 1;
  try {
    for (; t < threads; ++t)
      pool.emplace_back(body, t * chunk, std::min(count, (t + 1) * chunk));
  } catch (const std::system_error&) {  // no more threads: do the rest here
    body(t * chunk, count);
  }
  body(0, std::min(count, chunk));
  for (std::thread& thread : pool) thread.join();
}

// Applies f to every element of `x` (an element or an (N, …) array of
// In×InC elements) and returns the Out×OutC results with the same batch
// dimension.
template <int In, int InC, int Out, int OutC, typename F>
py::array Vectorized(py::handle x, const char* function, const char* argument,
                     F f) {
  const py::array_t<double> input = ReadDoubles(x, function, argument);
  bool single = true;
  const py::ssize_t count =
      CheckItemShape(input, ItemShape(In, InC), function, argument, &single);
  std::vector<py::ssize_t> shape = ItemShape(Out, OutC);
  if (!single) shape.insert(shape.begin(), count);
  py::array_t<double> output(shape);
  const double* in = input.data();
  double* out = output.mutable_data();
  {
    py::gil_scoped_release release;
    ParallelFor(count, [&](py::ssize_t begin, py::ssize_t end) {
      for (py::ssize_t k = begin; k < end; ++k) {
        const Eigen::Map<const RowMajor<In, InC>> element(in + k * In * InC);
        double* result = out + k * Out * OutC;
        // Not-a-number in, not-a-number out (the maps would return some
        // finite value for it).
        if (element.allFinite())
          Eigen::Map<RowMajor<Out, OutC>>{result} = f(element);
        else
          Eigen::Map<RowMajor<Out, OutC>>{result}.setConstant(
              std::numeric_limits<double>::quiet_NaN());
      }
    });
  }
  return output;
}

// The pose of a 4×4 matrix (its rotation block read through its quaternion).
template <typename M>
SE3d PoseOfMatrix(const M& matrix) {
  return SE3d::FromMatrix(Matrix4<double>(matrix));
}

// Checks that `m` is a rigid motion: RᵀR = I and det R = 1 to 1e-6, last
// row [0 0 0 1] (ValueError otherwise).
void CheckRigidMotion(const Eigen::Matrix4d& m, const char* function) {
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double orthogonality =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  const double bottom_error =
      (m.bottomRows<1>() - Eigen::RowVector4d(0, 0, 0, 1)).norm();
  const bool bottom = bottom_error <= 1e-12;
  if (!m.allFinite() || !(orthogonality <= 1e-6) || !(R.determinant() > 0) ||
      !bottom) {
    std::ostringstream message;
    message << function
            << ": the matrix is not a rigid motion [R t; 0 0 0 1] (|R^T R - "
               "I| = "
            << orthogonality << ", det R = " << R.determinant()
            << ", |last row - [0 0 0 1]| = " << bottom_error << ")";
    throw py::value_error(message.str());
  }
}

Eigen::Matrix4d ReadMatrix4(py::handle x, const char* function,
                            const char* argument) {
  const py::array_t<double> a = ReadDoubles(x, function, argument);
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw py::value_error(std::string(function) + ": " + argument +
                          " must have shape (4, 4)");
  Eigen::Matrix4d m = Eigen::Map<const RowMajor<4, 4>>(a.data());
  CheckRigidMotion(m, function);
  return m;
}

SE3d ReadPose7(py::handle x, const char* function, const char* argument) {
  const py::array_t<double> a = ReadDoubles(x, function, argument);
  if (a.ndim() != 1 || a.shape(0) != 7)
    throw py::value_error(
        std::string(function) + ": " + argument +
        " must have shape (4, 4) or (7,): [tx ty tz qx qy qz qw] (got " +
        ShapeText(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()),
                  false) +
        ")");
  const Eigen::Map<const Eigen::Matrix<double, 7, 1>> p(a.data());
  if (!p.allFinite() || !(p.tail<4>().norm() >= 1e-12))
    throw py::value_error(std::string(function) + ": " + argument +
                          " must be finite with a quaternion of norm >= "
                          "1e-12");
  return SE3d::FromArray(a.data());
}

template <int Rows, int Cols>
py::array ToArray(const Eigen::Matrix<double, Rows, Cols>& m) {
  py::array_t<double> out(ItemShape(Rows, Cols));
  Eigen::Map<RowMajor<Rows, Cols>>{out.mutable_data()} = m;
  return out;
}

Eigen::Matrix<double, 7, 1> PoseArray(const SE3d& g) {
  Eigen::Matrix<double, 7, 1> p;
  g.ToArray(p.data());
  return p;
}

void BindSo3(py::module_& m) {
  py::module_ so3 = m.def_submodule(
      "so3",
      "SO(3) in exponential coordinates (rotation vectors w, angle |w|). "
      "Every function takes one element or an (N, ...) array of them.");
  so3.def(
      "exp",
      [](const py::object& w) {
        return Vectorized<3, 1, 3, 3>(
            w, "so3.exp", "w", [](const auto& v) { return so3::Exp(v); });
      },
      py::arg("w"),
      "Rodrigues: the rotation matrix Exp(w), (3,) -> (3, 3) or (N, 3) -> "
      "(N, 3, 3); series near |w| = 0.");
  so3.def(
      "exp_quaternion",
      [](const py::object& w) {
        return Vectorized<3, 1, 4, 1>(
            w, "so3.exp_quaternion", "w",
            [](const auto& v) { return so3::ExpQuaternion(v).coeffs(); });
      },
      py::arg("w"),
      "Exp(w) as the unit quaternion [qx qy qz qw] = [sin(|w|/2) w/|w|, "
      "cos(|w|/2)], (3,) -> (4,) or (N, 3) -> (N, 4).");
  so3.def(
      "log",
      [](const py::object& R) {
        return Vectorized<3, 3, 3, 1>(
            R, "so3.log", "R", [](const auto& r) { return so3::Log(r); });
      },
      py::arg("R"),
      "The principal rotation vector of R (angle in [0, pi]), (3, 3) -> (3,) "
      "or (N, 3, 3) -> (N, 3); R is read through its quaternion, so a matrix "
      "that is not quite a rotation is projected.");
  so3.def(
      "hat",
      [](const py::object& w) {
        return Vectorized<3, 1, 3, 3>(
            w, "so3.hat", "w", [](const auto& v) { return so3::Hat(v); });
      },
      py::arg("w"), "The skew-symmetric matrix of w: hat(w) @ x = w x x.");
  so3.def(
      "vee",
      [](const py::object& W) {
        return Vectorized<3, 3, 3, 1>(
            W, "so3.vee", "W", [](const auto& v) { return so3::Vee(v); });
      },
      py::arg("W"), "The vector of a skew-symmetric matrix (inverse of hat).");
  so3.def(
      "right_jacobian",
      [](const py::object& w) {
        return Vectorized<3, 1, 3, 3>(
            w, "so3.right_jacobian", "w",
            [](const auto& v) { return so3::RightJacobian(v); });
      },
      py::arg("w"), "Jr(w): Exp(w + d) ~ Exp(w) Exp(Jr(w) d).");
  so3.def(
      "left_jacobian",
      [](const py::object& w) {
        return Vectorized<3, 1, 3, 3>(
            w, "so3.left_jacobian", "w",
            [](const auto& v) { return so3::LeftJacobian(v); });
      },
      py::arg("w"), "Jl(w) = Jr(-w): Exp(w + d) ~ Exp(Jl(w) d) Exp(w).");
  so3.def(
      "right_jacobian_inverse",
      [](const py::object& w) {
        return Vectorized<3, 1, 3, 3>(
            w, "so3.right_jacobian_inverse", "w",
            [](const auto& v) { return so3::RightJacobianInverse(v); });
      },
      py::arg("w"), "Jr(w)^-1 (finite for |w| < 2 pi).");
  so3.def(
      "left_jacobian_inverse",
      [](const py::object& w) {
        return Vectorized<3, 1, 3, 3>(
            w, "so3.left_jacobian_inverse", "w",
            [](const auto& v) { return so3::LeftJacobianInverse(v); });
      },
      py::arg("w"), "Jl(w)^-1 (finite for |w| < 2 pi).");
  so3.def(
      "to_quaternion",
      [](const py::object& R) {
        return Vectorized<3, 3, 4, 1>(
            R, "so3.to_quaternion", "R", [](const auto& r) {
              return so3::CanonicalQuaternion(so3::QuaternionFromMatrix(r))
                  .coeffs();
            });
      },
      py::arg("R"), "The unit quaternion [qx qy qz qw] of R, with qw >= 0.");
  so3.def(
      "from_quaternion",
      [](const py::object& q) {
        return Vectorized<4, 1, 3, 3>(
            q, "so3.from_quaternion", "q", [](const auto& c) {
              return so3::MatrixFromQuaternion(
                  Eigen::Quaterniond(c(3), c(0), c(1), c(2)));
            });
      },
      py::arg("q"),
      "The rotation matrix of q = [qx qy qz qw] (normalised first; zero reads "
      "as the identity).");
}

void BindSe3(py::module_& m) {
  py::module_ se3 = m.def_submodule(
      "se3",
      "SE(3) in exponential coordinates: twists xi = [v; w] (6,), poses as "
      "4x4 matrices [R t; 0 0 0 1] or [tx ty tz qx qy qz qw]. Every function "
      "takes one element or an (N, ...) array of them.");
  se3.def(
      "exp",
      [](const py::object& xi) {
        return Vectorized<6, 1, 4, 4>(xi, "se3.exp", "xi", [](const auto& v) {
          return se3::Exp(v).Matrix();
        });
      },
      py::arg("xi"), "The rigid motion Exp(xi) as a 4x4 matrix.");
  se3.def(
      "log",
      [](const py::object& T) {
        return Vectorized<4, 4, 6, 1>(T, "se3.log", "T", [](const auto& t) {
          return se3::Log(PoseOfMatrix(t));
        });
      },
      py::arg("T"), "The twist [v; w] of the 4x4 rigid motion T (|w| <= pi).");
  se3.def(
      "hat",
      [](const py::object& xi) {
        return Vectorized<6, 1, 4, 4>(
            xi, "se3.hat", "xi", [](const auto& v) { return se3::Hat(v); });
      },
      py::arg("xi"), "The 4x4 matrix [hat(w) v; 0 0] of xi = [v; w].");
  se3.def(
      "vee",
      [](const py::object& X) {
        return Vectorized<4, 4, 6, 1>(
            X, "se3.vee", "X", [](const auto& v) { return se3::Vee(v); });
      },
      py::arg("X"), "The twist of a 4x4 se(3) matrix (inverse of hat).");
  se3.def(
      "adjoint",
      [](const py::object& T) {
        return Vectorized<4, 4, 6, 6>(T, "se3.adjoint", "T", [](const auto& t) {
          return se3::Adjoint(PoseOfMatrix(t));
        });
      },
      py::arg("T"),
      "Ad_T on [v; w]: T Exp(xi) T^-1 = Exp(Ad_T xi); also the change of "
      "frame of a twist.");
  se3.def(
      "small_adjoint",
      [](const py::object& xi) {
        return Vectorized<6, 1, 6, 6>(
            xi, "se3.small_adjoint", "xi",
            [](const auto& v) { return se3::SmallAdjoint(v); });
      },
      py::arg("xi"), "ad_xi = [hat(w) hat(v); 0 hat(w)], the Lie bracket.");
  se3.def(
      "right_jacobian",
      [](const py::object& xi) {
        return Vectorized<6, 1, 6, 6>(
            xi, "se3.right_jacobian", "xi",
            [](const auto& v) { return se3::RightJacobian(v); });
      },
      py::arg("xi"), "Jr(xi): Exp(xi + d) ~ Exp(xi) Exp(Jr(xi) d).");
  se3.def(
      "left_jacobian",
      [](const py::object& xi) {
        return Vectorized<6, 1, 6, 6>(
            xi, "se3.left_jacobian", "xi",
            [](const auto& v) { return se3::LeftJacobian(v); });
      },
      py::arg("xi"), "Jl(xi): Exp(xi + d) ~ Exp(Jl(xi) d) Exp(xi).");
  se3.def(
      "right_jacobian_inverse",
      [](const py::object& xi) {
        return Vectorized<6, 1, 6, 6>(
            xi, "se3.right_jacobian_inverse", "xi",
            [](const auto& v) { return se3::RightJacobianInverse(v); });
      },
      py::arg("xi"), "Jr(xi)^-1.");
  se3.def(
      "left_jacobian_inverse",
      [](const py::object& xi) {
        return Vectorized<6, 1, 6, 6>(
            xi, "se3.left_jacobian_inverse", "xi",
            [](const auto& v) { return se3::LeftJacobianInverse(v); });
      },
      py::arg("xi"), "Jl(xi)^-1.");
  se3.def(
      "to_pose",
      [](const py::object& T) {
        return Vectorized<4, 4, 7, 1>(T, "se3.to_pose", "T", [](const auto& t) {
          return PoseArray(PoseOfMatrix(t));
        });
      },
      py::arg("T"), "[tx ty tz qx qy qz qw] (qw >= 0) of the 4x4 matrix T.");
  se3.def(
      "from_pose",
      [](const py::object& p) {
        return Vectorized<7, 1, 4, 4>(
            p, "se3.from_pose", "pose", [](const auto& a) {
              const Eigen::Matrix<double, 7, 1> c = a;
              return SE3d::FromArray(c.data()).Matrix();
            });
      },
      py::arg("pose"), "The 4x4 matrix of [tx ty tz qx qy qz qw].");
}

void BindPlanar(py::module_& m) {
  py::module_ so2 = m.def_submodule(
      "so2",
      "SO(2): angles theta (a scalar or an (N,) array) and 2x2 matrices.");
  so2.def(
      "exp",
      [](const py::object& theta) {
        return Vectorized<1, 1, 2, 2>(
            theta, "so2.exp", "theta",
            [](const auto& t) { return so2::Exp(t(0)); });
      },
      py::arg("theta"), "The rotation matrix R(theta).");
  so2.def(
      "log",
      [](const py::object& R) {
        return Vectorized<2, 2, 1, 1>(R, "so2.log", "R", [](const auto& r) {
          return Eigen::Matrix<double, 1, 1>(so2::Log(r));
        });
      },
      py::arg("R"), "The angle of R in (-pi, pi].");
  py::module_ se2 = m.def_submodule(
      "se2",
      "SE(2): twists [vx vy w] (3,), poses as 3x3 matrices or [x y theta]. "
      "Every function takes one element or an (N, ...) array of them.");
  se2.def(
      "exp",
      [](const py::object& xi) {
        return Vectorized<3, 1, 3, 3>(xi, "se2.exp", "xi", [](const auto& v) {
          return se2::Exp(v).Matrix();
        });
      },
      py::arg("xi"), "The planar rigid motion Exp(xi) as a 3x3 matrix.");
  se2.def(
      "log",
      [](const py::object& T) {
        return Vectorized<3, 3, 3, 1>(T, "se2.log", "T", [](const auto& t) {
          return se2::Log(SE2d::FromMatrix(Eigen::Matrix3d(t)));
        });
      },
      py::arg("T"), "The twist [vx vy w] of the 3x3 rigid motion T.");
  se2.def(
      "adjoint",
      [](const py::object& T) {
        return Vectorized<3, 3, 3, 3>(T, "se2.adjoint", "T", [](const auto& t) {
          return se2::Adjoint(SE2d::FromMatrix(Eigen::Matrix3d(t)));
        });
      },
      py::arg("T"), "Ad_T on [v; w].");
  se2.def(
      "right_jacobian",
      [](const py::object& xi) {
        return Vectorized<3, 1, 3, 3>(
            xi, "se2.right_jacobian", "xi",
            [](const auto& v) { return se2::RightJacobian(v); });
      },
      py::arg("xi"), "Jr(xi).");
  se2.def(
      "left_jacobian",
      [](const py::object& xi) {
        return Vectorized<3, 1, 3, 3>(
            xi, "se2.left_jacobian", "xi",
            [](const auto& v) { return se2::LeftJacobian(v); });
      },
      py::arg("xi"), "Jl(xi).");
}

void BindSe3Type(py::module_& m) {
  py::class_<SE3d>(m, "SE3",
                   "A rigid motion g = (R, t) of 3-D space (R kept as a unit "
                   "quaternion). g * h composes, g.act(points) moves points.")
      .def(py::init<>(), "The identity.")
      .def(py::init([](const py::object& x) {
             const py::array a = ReadDoubles(x, "SE3", "x");
             if (a.ndim() == 2)
               return SE3d::FromMatrix(ReadMatrix4(a, "SE3", "x"));
             return ReadPose7(a, "SE3", "x");
           }),
           py::arg("x"),
           "From a 4x4 matrix [R t; 0 0 0 1] or [tx ty tz qx qy qz qw].")
      .def_static(
          "exp",
          [](const py::object& xi) {
            const py::array_t<double> a = ReadDoubles(xi, "SE3.exp", "xi");
            if (a.ndim() != 1 || a.shape(0) != 6)
              throw py::value_error("SE3.exp: xi must have shape (6,)");
            return se3::Exp(Eigen::Map<const Vector6<double>>(a.data()));
          },
          py::arg("xi"), "Exp([v; w]).")
      .def(
          "log", [](const SE3d& g) { return ToArray(se3::Log(g)); },
          "The twist [v; w] with g = Exp(xi).")
      .def("inverse", &SE3d::Inverse, "g^-1 = (R^T, -R^T t).")
      .def("__mul__", [](const SE3d& g, const SE3d& h) { return g * h; })
      .def(
          "act",
          [](const SE3d& g, const py::object& points) {
            return Vectorized<3, 1, 3, 1>(
                points, "SE3.act", "points", [&g](const auto& p) {
                  return g.TransformPoint(Eigen::Vector3d(p));
                });
          },
          py::arg("points"), "R p + t for a point (3,) or points (N, 3).")
      .def(
          "matrix", [](const SE3d& g) { return ToArray(g.Matrix()); },
          "The 4x4 matrix [R t; 0 0 0 1].")
      .def(
          "pose", [](const SE3d& g) { return ToArray(PoseArray(g)); },
          "[tx ty tz qx qy qz qw] (qw >= 0).")
      .def(
          "rotation", [](const SE3d& g) { return ToArray(g.RotationMatrix()); },
          "R (3, 3).")
      .def(
          "translation",
          [](const SE3d& g) {
            return ToArray(Eigen::Vector3d(g.translation()));
          },
          "t (3,).")
      .def(
          "quaternion",
          [](const SE3d& g) {
            return ToArray(Eigen::Vector4d(g.rotation().coeffs()));
          },
          "[qx qy qz qw] (qw >= 0).")
      .def(
          "adjoint", [](const SE3d& g) { return ToArray(se3::Adjoint(g)); },
          "Ad_g (6, 6) on [v; w].")
      .def("__repr__",
           [](const SE3d& g) {
             const Eigen::Matrix<double, 7, 1> p = PoseArray(g);
             std::ostringstream text;
             text.precision(17);
             text << "SE3([";
             for (int k = 0; k < 7; ++k) text << (k ? ", " : "") << p(k);
             text << "])";
             return text.str();
           })
      .def(py::pickle(
          [](const SE3d& g) { return py::make_tuple(ToArray(PoseArray(g))); },
          [](const py::tuple& state) {
            return ReadPose7(state[0], "SE3", "state");
          }));
}

}  // namespace

void BindLie(py::module_& m) {
  m.def(
      "set_num_threads",
      [](int threads) {
        if (threads < 0)
          ThrowIfError(InvalidArgumentError(
              "set_num_threads: threads must be >= 0 (got " +
              std::to_string(threads) + ")"));
        vectorized_threads = threads;
      },
      py::arg("threads"),
      "Threads the vectorised Lie functions (so3.exp, ...) split large "
      "batches over (from 16384 elements per thread); 0, the default: one per "
      "hardware thread. solve() has its own num_threads.");
  m.def(
      "get_num_threads", [] { return vectorized_threads.load(); },
      "The setting of set_num_threads (0: one per hardware thread).");
  BindSo3(m);
  BindSe3(m);
  BindPlanar(m);
  BindSe3Type(m);
}

}  // namespace python
}  // namespace liegraph
