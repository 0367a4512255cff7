#pragma once
/// \file enclosing_ball.hpp
/// The smallest ball enclosing a few points in 3-D (exact). Tethers that all meet at a free,
/// massless hub can all be slack at once exactly when the robots they tie fit in a ball of the
/// tethers' rest length: the hub at its centre reaches every robot.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>

#include <Eigen/Dense>

namespace cliffhop {

/// A ball: centre [m] and radius [m].
struct Ball {
  Eigen::Vector3d centre{Eigen::Vector3d::Zero()};
  double radius{0.0};
};

namespace detail {

// The smallest ball with every one of \p support (1 to 4 points) on its surface; nothing when
// the points are degenerate (collinear three, coplanar four).
inline std::optional<Ball> ballThrough(std::span<const Eigen::Vector3d> support) {
  const Eigen::Vector3d& a = support[0];
  if (support.size() == 1) return Ball{a, 0.0};
  if (support.size() == 2) return Ball{0.5 * (a + support[1]), 0.5 * (support[1] - a).norm()};
  // Centre a + sum_k l_k (p_k - a) in the span of the differences, equidistant from all:
  // 2 (p_j - a).(c - a) = |p_j - a|^2 for every j.
  const int m = static_cast<int>(support.size()) - 1;
  Eigen::Matrix<double, 3, Eigen::Dynamic> d(3, m);
  for (int k = 0; k < m; ++k) d.col(k) = support[static_cast<std::size_t>(k + 1)] - a;
  const Eigen::MatrixXd gram = 2.0 * d.transpose() * d;
  const Eigen::VectorXd rhs = d.colwise().squaredNorm().transpose();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(gram);
  if (lu.rank() < m) return std::nullopt;
  const Eigen::Vector3d c = a + d * lu.solve(rhs);
  return Ball{c, (c - a).norm()};
}

}  // namespace detail

/// The smallest ball holding every point of \p points [m] (at most a dozen or so: it tries
/// every support set of up to four points, O(n^5)). Radius 0 for one point; an empty set gives
/// radius 0 at the origin.
[[nodiscard]] inline Ball enclosingBall(std::span<const Eigen::Vector3d> points) {
  const std::size_t n = points.size();
  if (n == 0) return {};
  constexpr double kSlack = 1e-9;  // [m] rounding of "on or inside"
  auto holdsAll = [&](const Ball& b) {
    return std::all_of(points.begin(), points.end(), [&](const Eigen::Vector3d& p) {
      return (p - b.centre).norm() <= b.radius + kSlack * (1.0 + b.radius);
    });
  };
  Ball best{points[0], std::numeric_limits<double>::infinity()};
  Eigen::Vector3d support[4];
  auto consider = [&](std::size_t k) {
    const std::optional<Ball> b = detail::ballThrough(std::span<const Eigen::Vector3d>(support, k));
    if (b && b->radius < best.radius && holdsAll(*b)) best = *b;
  };
  for (std::size_t i = 0; i < n; ++i) {
    support[0] = points[i];
    consider(1);
    for (std::size_t j = i + 1; j < n; ++j) {
      support[1] = points[j];
      consider(2);
      for (std::size_t k = j + 1; k < n; ++k) {
        support[2] = points[k];
        consider(3);
        for (std::size_t l = k + 1; l < n; ++l) {
          support[3] = points[l];
          consider(4);
        }
      }
    }
  }
  return best;
}

}  // namespace cliffhop
