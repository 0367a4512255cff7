#include "cliffhop/terrain/height_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "cliffhop/core/random.hpp"

namespace {

using cliffhop::terrain::HeightField;

HeightField field(int nx, int nz, double s, auto&& f) {
  std::vector<float> h;
  for (int k = 0; k < nz; ++k) {
    for (int i = 0; i < nx; ++i) h.push_back(static_cast<float>(f(i * s, k * s)));
  }
  return HeightField(0.0, 0.0, s, nx, nz, std::move(h));
}

/// Brute force: distance to every triangle, by dense sampling-free projection.
double bruteDistance(const HeightField& hf, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  const auto tri = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c) {
    // Minimise over a fine barycentric grid, then the exact plane foot if inside.
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const Eigen::Vector3d q = p - (p - a).dot(n) * n;
    const Eigen::Vector3d v0 = b - a, v1 = c - a, v2 = q - a;
    const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0),
                 d21 = v2.dot(v1);
    const double den = d00 * d11 - d01 * d01;
    const double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
    if (v >= 0 && w >= 0 && v + w <= 1) best = std::min(best, (p - q).norm());
    const Eigen::Vector3d e[3][2] = {{a, b}, {b, c}, {c, a}};
    for (const auto& s : e) {
      const Eigen::Vector3d d = s[1] - s[0];
      const double t = std::clamp((p - s[0]).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - (s[0] + t * d)).norm());
    }
  };
  const double s = hf.spacing();
  for (int k = 0; k + 1 < hf.nz(); ++k) {
    for (int i = 0; i + 1 < hf.nx(); ++i) {
      const Eigen::Vector3d v00(i * s, hf.at(i, k), k * s),
          v10((i + 1) * s, hf.at(i + 1, k), k * s), v01(i * s, hf.at(i, k + 1), (k + 1) * s),
          v11((i + 1) * s, hf.at(i + 1, k + 1), (k + 1) * s);
      tri(v00, v10, v11);
      tri(v00, v01, v11);
    }
  }
  return best;
}

TEST(HeightField, PlaneDistanceIsExactAndSigned) {
  const auto hf = field(40, 40, 0.1, [](double x, double z) { return 0.3 * x - 0.2 * z + 1.0; });
  const Eigen::Vector3d n = Eigen::Vector3d(-0.3, 1.0, 0.2).normalized();
  for (const Eigen::Vector3d& foot :
       {Eigen::Vector3d(2.0, 1.2, 2.0), Eigen::Vector3d(1.5, 1.25, 1.0)}) {
    for (double d : {0.5, 0.05, -0.3}) {
      const Eigen::Vector3d p = foot + d * n;
      Eigen::Vector3d g;
      EXPECT_NEAR(hf.signedDistance(p, &g), d, 1e-6);
      EXPECT_NEAR((g - n).norm(), 0.0, 1e-5);  // heights are floats
    }
  }
  EXPECT_NEAR(hf.height(2.0, 2.0), 1.2, 1e-6);
}

TEST(HeightField, DistanceMatchesBruteForceOnARoughField) {
  cliffhop::Xoshiro256StarStar rng(3);
  const auto hf = field(30, 30, 0.1, [&](double x, double z) {
    return 0.2 * std::sin(3.0 * x) * std::cos(2.0 * z) + 0.05 * cliffhop::uniform01Fine(rng()) +
           (x > 1.5 ? 0.6 : 0.0);  // a step: a steep face
  });
  cliffhop::Xoshiro256StarStar g(11);
  for (int t = 0; t < 300; ++t) {
    const Eigen::Vector3d p(0.3 + 2.3 * cliffhop::uniform01Fine(g()),
                            -0.6 + 1.8 * cliffhop::uniform01Fine(g()),
                            0.3 + 2.3 * cliffhop::uniform01Fine(g()));
    const double d = hf.signedDistance(p, nullptr, 10.0);
    const double want = bruteDistance(hf, p);
    ASSERT_NEAR(std::abs(d), want, 1e-5) << p.transpose();
    EXPECT_EQ(d < 0.0, p.y() < hf.height(p.x(), p.z()));
  }
}

TEST(HeightField, GradientMatchesFiniteDifferences) {
  const auto hf = field(50, 50, 0.1, [](double x, double z) { return 0.3 * std::sin(2 * x + z); });
  cliffhop::Xoshiro256StarStar g(5);
  int checked = 0;
  for (int t = 0; t < 100; ++t) {
    const Eigen::Vector3d p(1.0 + 3.0 * cliffhop::uniform01Fine(g()),
                            -0.5 + 1.2 * cliffhop::uniform01Fine(g()),
                            1.0 + 3.0 * cliffhop::uniform01Fine(g()));
    Eigen::Vector3d grad;
    const double d = hf.signedDistance(p, &grad);
    if (std::abs(d) < 0.02) continue;  // the gradient jumps across the surface
    EXPECT_NEAR(grad.norm(), 1.0, 1e-9);
    const double eps = 1e-6;
    Eigen::Vector3d fd;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[i] = eps;
      fd[i] = (hf.signedDistance(p + e, nullptr) - hf.signedDistance(p - e, nullptr)) / (2 * eps);
    }
    // Distance is smooth away from the medial axis: most points agree tightly.
    if ((fd - grad).norm() < 1e-3) ++checked;
  }
  EXPECT_GT(checked, 80);
}

TEST(HeightField, SphereCollisionAgreesWithDistance) {
  const auto hf = field(40, 40, 0.1, [](double x, double z) { return 0.2 * std::cos(3 * x * z); });
  cliffhop::Xoshiro256StarStar g(9);
  for (int t = 0; t < 500; ++t) {
    const Eigen::Vector3d c(0.5 + 3.0 * cliffhop::uniform01Fine(g()),
                            -0.3 + 1.0 * cliffhop::uniform01Fine(g()),
                            0.5 + 3.0 * cliffhop::uniform01Fine(g()));
    EXPECT_EQ(hf.sphereCollides(c, 0.15), hf.signedDistance(c, nullptr, 10.0) <= 0.15);
  }
}

TEST(HeightField, ClearanceFunctionSharesTheField) {
  auto hf =
      std::make_shared<const HeightField>(field(10, 10, 0.5, [](double, double) { return 0.0; }));
  const auto f = HeightField::clearance(hf);
  Eigen::Vector3d g;
  EXPECT_NEAR(f({2.0, 1.5, 2.0}, &g), 1.5, 1e-12);
  EXPECT_NEAR(g.y(), 1.0, 1e-12);
  EXPECT_NEAR(f({2.0, -0.25, 2.0}, nullptr), -0.25, 1e-12);
  // Far away: capped search, still the vertical gap.
  EXPECT_NEAR(f({2.0, 30.0, 2.0}, nullptr), 30.0, 1e-12);
}

TEST(HeightField, EmptyFieldIsNoTerrain) {
  const HeightField hf;
  EXPECT_TRUE(std::isinf(hf.signedDistance({0, 0, 0}, nullptr)));
  EXPECT_FALSE(hf.sphereCollides({0, 0, 0}, 1.0));
}

}  // namespace
