#pragma once
/// \file ode_state.hpp
/// What the integrators accept as the state of an ordinary differential equation: a column
/// vector of doubles, fixed-size (`Eigen::Matrix<double, N, 1>`, no heap allocation) or
/// dynamic (`Eigen::VectorXd`, sized once per solve).

#include <concepts>

#include <Eigen/Core>

namespace cliffhop::dynamics {

/// A plain Eigen column vector of doubles, fixed-size or dynamic.
template <class T>
concept OdeState = std::derived_from<T, Eigen::MatrixBase<T>> && T::ColsAtCompileTime == 1 &&
                   std::same_as<typename T::Scalar, double>;

/// A right-hand side x' = f(t, x) for \p State: `rhs(t, x, dxdt)` writes f(t, x) into `dxdt`
/// (already sized like `x`; it must not alias `x`).
template <class F, class State>
concept OdeRhs = OdeState<State> && std::invocable<F&, double, const State&, State&>;

}  // namespace cliffhop::dynamics
