// Newton's method with Levenberg–Marquardt damping on a manifold, for the
// SE-Sync objective: at rank d (chordal_newton.cc, on SO(3)) and at the
// staircase's ranks r > d (staircase.cc, on Stiefel blocks). The caller
// gives f, the gradient and the (possibly indefinite) Hessian of f ∘ Retract
// at 0 with a fixed sparsity pattern, and the retraction; each step is one
// CHOLMOD factorisation of H + μ s I (s the Hessian's mean diagonal entry),
// μ updated from the gain ratio by Nielsen's rule. Near the optimum μ falls
// geometrically and the steps become Newton's; where the quadratic model is
// poor (nearly flat directions, as parking-garage's edges of rotation
// weight 1e-9 make), or H is indefinite (a lifted saddle), μ holds the steps
// short instead of letting a pure Newton step explode and be rejected.
#ifndef LIEGRAPH_SOLVER_INTERNAL_DAMPED_NEWTON_H_
#define LIEGRAPH_SOLVER_INTERNAL_DAMPED_NEWTON_H_

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "liegraph/solver/chordal_newton.h"

namespace liegraph {
namespace internal {

// μ of H + μ s I: where it starts, and its floor and ceiling.
inline constexpr double kInitialNewtonDamping = 1e-8;
inline constexpr double kMinNewtonDamping = 1e-14;
inline constexpr double kMaxNewtonDamping = 1e12;

inline double SecondsSince(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since)
      .count();
}

// Minimises from *state. objective(state) → f; assemble(state, &g, &H);
// retract(state, step) → the moved state. Fills *summary (iteration 0 the
// start); its seconds are counted from `start`.
template <typename State, typename Objective, typename Assemble,
          typename Retract>
void RunDampedNewton(const ChordalNewtonOptions& options, Objective objective,
                     Assemble assemble, Retract retract,
                     std::chrono::steady_clock::time_point start, State* state,
                     ChordalNewtonSummary* summary) {
  using Sparse = Eigen::SparseMatrix<double>;
  double f = objective(*state);
  summary->initial_objective = f;
  Eigen::VectorXd g;
  Sparse H;
  assemble(*state, &g, &H);
  const Eigen::Index unknowns = g.size();
  auto report = [&](int iteration, double step_norm, double damping,
                    bool accepted) {
    ChordalNewtonIteration it;
    it.iteration = iteration;
    it.objective = f;
    it.gradient_max_norm = unknowns > 0 ? g.lpNorm<Eigen::Infinity>() : 0;
    it.step_norm = step_norm;
    it.damping = damping;
    it.accepted = accepted;
    it.cumulative_seconds = SecondsSince(start);
    summary->iterations.push_back(it);
    if (options.on_iteration) options.on_iteration(it);
  };
  report(0, 0, 0, true);
  Eigen::CholmodSupernodalLLT<Sparse, Eigen::Lower> factor;
  factor.cholmod().print = 0;  // an indefinite H is an answer, not a warning
  Sparse identity(unknowns, unknowns);
  identity.setIdentity();
  if (unknowns > 0) factor.analyzePattern(H + identity);
  double mu = kInitialNewtonDamping;
  double growth = 2;
  summary->termination = "NO_CONVERGENCE";
  summary->message = "maximum number of iterations reached";
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    if (unknowns == 0 ||
        g.lpNorm<Eigen::Infinity>() <= options.gradient_tolerance) {
      summary->termination = "CONVERGENCE";
      summary->message = "gradient tolerance reached";
      break;
    }
    // The damping grew past its ceiling while H factored: steps damped to a
    // tiny multiple of the gradient no longer lower f by more than its
    // rounding (a noise-free graph at f ≈ 1e-24, whose gradient is rounding
    // too), so there is nothing left to gain.
    if (mu > kMaxNewtonDamping) {
      summary->termination = "CONVERGENCE";
      summary->message = "no damped step lowers f beyond its rounding";
      break;
    }
    const double scale = std::max(H.diagonal().cwiseAbs().mean(), 1e-300);
    const auto linear_start = std::chrono::steady_clock::now();
    bool factored = false;
    while (!factored && mu <= kMaxNewtonDamping) {
      factor.factorize(H + (mu * scale) * identity);
      factored = factor.info() == Eigen::Success;
      if (!factored) mu *= 10;
    }
    if (!factored) {
      summary->termination = "FAILURE";
      summary->message = "no damping makes the Hessian positive definite";
      break;
    }
    const Eigen::VectorXd step = -factor.solve(g);
    summary->linear_solver_seconds += SecondsSince(linear_start);
    const double predicted = -(g.dot(step) + 0.5 * step.dot(H * step));
    State trial = retract(*state, step);
    const double f_trial = objective(trial);
    if (std::isfinite(f_trial) && f_trial < f) {
      const double decrease = f - f_trial;
      const double rho = predicted > 0 ? decrease / predicted : 1;
      *state = std::move(trial);
      f = f_trial;
      assemble(*state, &g, &H);
      mu = std::max(kMinNewtonDamping,
                    mu * std::max(1.0 / 3, 1 - std::pow(2 * rho - 1, 3)));
      growth = 2;
      report(iteration, step.norm(), mu, true);
      if (decrease <= options.function_tolerance * f) {
        summary->termination = "CONVERGENCE";
        summary->message = "function tolerance reached";
        break;
      }
    } else {
      report(iteration, step.norm(), mu, false);
      // Nothing left that rounding lets a step gain.
      if (predicted <= options.function_tolerance * f) {
        summary->termination = "CONVERGENCE";
        summary->message = "function tolerance reached (step rejected)";
        break;
      }
      mu *= growth;
      growth *= 2;
    }
    if (IsCancelled(options.cancel)) {
      summary->termination = "INTERRUPTED";
      summary->message = "stopped at the current iterate on request";
      break;
    }
  }
  summary->final_objective = f;
  summary->seconds = SecondsSince(start);
}

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_DAMPED_NEWTON_H_
