#pragma once
/// \file ipopt_solver.hpp
/// Ipopt as a back end for any Nlp. Ipopt 3.11 with MUMPS is not thread-safe: every solve in
/// the process is serialised by one mutex. Ipopt's headers stay out of this one.

#include <string>
#include <utility>
#include <vector>

#include "cliffhop/hop/nlp.hpp"

namespace cliffhop::hop {

/// Settings of an Ipopt solve.
struct IpoptSettings {
  double tolerance{1e-8};             ///< Ipopt's tol (scaled NLP error)
  double constraint_tolerance{1e-9};  ///< constr_viol_tol (absolute, nondimensional units)
  int max_iterations{300};
  double max_time_s{10.0};   ///< wall-clock limit [s]
  bool exact_hessian{true};  ///< false: limited-memory quasi-Newton
  bool warm_start{false};    ///< start from a good guess: small initial barrier
  double mu_init{0.1};       ///< initial barrier parameter (used when warm_start)
  /// Iterative refinement steps of every linear solve even when its residual is already small
  /// (Ipopt's min_refinement_steps; Ipopt's default 1 costs one more MUMPS back-solve per
  /// iteration). Steps whose residual is too large are refined either way.
  int min_refinement_steps{0};
  int print_level{0};  ///< 0 silent ... 12 verbose
  /// Further Ipopt options by name, e.g. {"mu_strategy", "adaptive"}; the value is converted to
  /// the option's registered type. An unknown name or a bad value fails the solve with a message.
  std::vector<std::pair<std::string, std::string>> options{};
};

/// Solve \p nlp with Ipopt. Never throws for a failed solve: the status says how it ended.
[[nodiscard]] NlpResult solveWithIpopt(const Nlp& nlp, const IpoptSettings& settings = {});

}  // namespace cliffhop::hop
