#pragma once
/// \file nlp.hpp
/// A sparse nonlinear program, independent of any solver (the formulation/back-end split of
/// ifopt): minimise f(x) subject to gl <= g(x) <= gu and xl <= x <= xu, with exact sparse
/// first and second derivatives. Back ends (Ipopt in ipopt_solver.hpp) see only this.

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace cliffhop::hop {

/// A (row, column) position in a sparse matrix.
using SparsityEntry = std::pair<int, int>;

/// A nonlinear program with sparse derivatives.
///
/// Jacobian and Hessian values are emitted in the order of their structure; an entry may be
/// listed more than once (its values are summed), which lets a formulation add the
/// contributions of its constraint blocks without merging them itself.
class Nlp {
 public:
  virtual ~Nlp() = default;

  [[nodiscard]] virtual int numVariables() const = 0;
  [[nodiscard]] virtual int numConstraints() const = 0;
  /// Variable bounds \p xl, \p xu and constraint bounds \p gl, \p gu (+-1e20 for none).
  virtual void bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl,
                      Eigen::VectorXd& gu) const = 0;
  [[nodiscard]] virtual Eigen::VectorXd initialGuess() const = 0;

  [[nodiscard]] virtual double objective(const Eigen::VectorXd& x) const = 0;
  virtual void objectiveGradient(const Eigen::VectorXd& x, Eigen::VectorXd& grad) const = 0;
  virtual void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const = 0;

  /// Positions of the Jacobian entries of g (duplicates allowed: summed).
  [[nodiscard]] virtual std::vector<SparsityEntry> jacobianStructure() const = 0;
  /// Values in the order of jacobianStructure().
  virtual void jacobianValues(const Eigen::VectorXd& x, Eigen::VectorXd& values) const = 0;
  /// Positions of the lower-triangle (row >= col) entries of the Hessian of the Lagrangian.
  [[nodiscard]] virtual std::vector<SparsityEntry> hessianStructure() const = 0;
  /// Values of the Hessian of obj_factor f + lambda' g, in the order of hessianStructure().
  virtual void hessianValues(const Eigen::VectorXd& x, double obj_factor,
                             const Eigen::VectorXd& lambda, Eigen::VectorXd& values) const = 0;
};

/// How a solve ended.
enum class NlpStatus {
  kSolved,            ///< converged to the requested tolerance
  kSolvedAcceptable,  ///< converged to the acceptable tolerance
  kInfeasible,        ///< the solver found the constraints locally infeasible
  kIterationLimit,    ///< stopped at the iteration or time limit
  kFailed,            ///< any other failure (numerical trouble, invalid derivatives)
};

/// Text for a status.
[[nodiscard]] const char* toString(NlpStatus s);

/// The outcome of a solve.
struct NlpResult {
  NlpStatus status{NlpStatus::kFailed};
  Eigen::VectorXd x;                 ///< final iterate
  double objective{0.0};             ///< f at x
  double constraint_violation{0.0};  ///< largest bound or constraint violation at x
  int iterations{0};
  double solve_time_s{0.0};  ///< wall-clock time of the solve [s]
  std::string message;       ///< the solver's own word for how it ended
};

}  // namespace cliffhop::hop
