#include "cliffhop/core/enclosing_ball.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace cliffhop {
namespace {

TEST(EnclosingBall, TwoPointsMeetAtTheirMidpoint) {
  const std::vector<Eigen::Vector3d> p{{0, 0, 0}, {2, 0, 0}};
  const Ball b = enclosingBall(p);
  EXPECT_NEAR(b.radius, 1.0, 1e-12);
  EXPECT_NEAR((b.centre - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
}

TEST(EnclosingBall, RegularTetrahedronIsItsCircumsphere) {
  // Edge sqrt(8): circumradius edge sqrt(3/8) = sqrt(3), centre the origin.
  const std::vector<Eigen::Vector3d> p{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  const Ball b = enclosingBall(p);
  EXPECT_NEAR(b.radius, std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(b.centre.norm(), 0.0, 1e-12);
}

TEST(EnclosingBall, ObtuseTriangleIsSpannedByItsLongestSide) {
  // The circumcircle of an obtuse triangle is larger than the ball on its longest side.
  const std::vector<Eigen::Vector3d> p{{-1, 0, 0}, {1, 0, 0}, {0, 0.2, 0}};
  EXPECT_NEAR(enclosingBall(p).radius, 1.0, 1e-12);
}

// Badoiu-Clarkson: walk the centre a shrinking step towards the farthest point. Any centre's
// farthest distance bounds the smallest radius from above.
double farthestFrom(const Eigen::Vector3d& c, const std::vector<Eigen::Vector3d>& p) {
  double r = 0.0;
  for (const auto& q : p) r = std::max(r, (q - c).norm());
  return r;
}

TEST(EnclosingBall, RandomSetsHoldEveryPointAndNoCentreDoesBetter) {
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Eigen::Vector3d> p;
    const int n = 1 + trial % 9;
    for (int i = 0; i < n; ++i) p.emplace_back(gauss(rng), gauss(rng), 0.3 * gauss(rng));
    const Ball b = enclosingBall(p);
    double half_diameter = 0.0;
    for (const auto& a : p) {
      EXPECT_LE((a - b.centre).norm(), b.radius + 1e-9);
      for (const auto& q : p) half_diameter = std::max(half_diameter, 0.5 * (a - q).norm());
    }
    EXPECT_GE(b.radius, half_diameter - 1e-12);
    // Every other centre, at the iterates of Badoiu-Clarkson and at random nudges, reaches
    // its farthest point no nearer.
    Eigen::Vector3d c = p.front();
    for (int k = 1; k <= 2000; ++k) {
      Eigen::Vector3d far = p.front();
      for (const auto& q : p) {
        if ((q - c).norm() > (far - c).norm()) far = q;
      }
      c += (far - c) / (k + 1.0);
      EXPECT_GE(farthestFrom(c, p), b.radius - 1e-9);
    }
    EXPECT_NEAR(farthestFrom(c, p), b.radius, 0.05 * b.radius + 1e-9);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d nudge(gauss(rng), gauss(rng), gauss(rng));
      EXPECT_GE(farthestFrom(b.centre + 1e-3 * nudge, p), b.radius - 1e-12);
    }
  }
}

}  // namespace
}  // namespace cliffhop
