#include "cliffhop/terrain/wm_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/random.hpp"

namespace cliffhop::terrain {
namespace {

/// Collects the keys a describe() declares.
struct KeyCollector {
  std::vector<std::string> keys;
  template <class... A>
  void number(std::string_view k, A&&...) {
    keys.emplace_back(k);
  }
  template <class... A>
  void integer(std::string_view k, A&&...) {
    keys.emplace_back(k);
  }
};

std::string keyOfError(const WmParams& p) {
  try {
    p.validate();
  } catch (const InputError& e) {
    return e.key();
  }
  return "(no error)";
}

/// Least-squares slope of y on x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(x.size());
  my /= static_cast<double>(y.size());
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxy / sxx;
}

TEST(WmParams, DescribeListsTheKeysWithUnits) {
  WmParams p;
  KeyCollector c;
  WmParams::describe(p, c);
  EXPECT_EQ(c.keys, (std::vector<std::string>{"fractal_dimension", "roughness_m", "sample_length_m",
                                              "gamma", "ridges", "smallest_wavelength_m", "seed"}));
  EXPECT_NO_THROW(p.validate());
}

TEST(WmParams, BadValuesThrowNamingTheKey) {
  WmParams p;
  p.fractal_dimension = 3.0;
  EXPECT_EQ(keyOfError(p), "fractal_dimension");
  p = {};
  p.fractal_dimension = 2.0;
  EXPECT_EQ(keyOfError(p), "fractal_dimension");
  p = {};
  p.gamma = 1.0;
  EXPECT_EQ(keyOfError(p), "gamma");
  p = {};
  p.roughness = -1e-6;
  EXPECT_EQ(keyOfError(p), "roughness_m");
  p = {};
  p.sample_length = std::nan("");
  EXPECT_EQ(keyOfError(p), "sample_length_m");
  p = {};
  p.ridges = 0;
  EXPECT_EQ(keyOfError(p), "ridges");
  p = {};
  p.seed = -1;
  EXPECT_EQ(keyOfError(p), "seed");
  p = {};
  p.smallest_wavelength = p.sample_length;
  EXPECT_EQ(keyOfError(p), "smallest_wavelength_m");
  p = {};
  p.gamma = 1.0001;  // 85 000 levels x 10 ridges: far too many terms
  EXPECT_EQ(keyOfError(p), "smallest_wavelength_m");
  p = {};
  p.gamma = 0.5;
  EXPECT_THROW((void)WmSurface(p), InputError);
}

TEST(WmParams, LevelsAndAmplitudeFollowEq7) {
  WmParams p;
  p.gamma = 1.5;
  p.sample_length = 1e-2;
  p.smallest_wavelength = 1e-2 / std::pow(1.5, 10);  // exactly 10 levels above L_s
  EXPECT_EQ(p.maxLevel(), 10);
  EXPECT_EQ(p.termCount(), 110u);
  p.smallest_wavelength *= 1.01;
  EXPECT_EQ(p.maxLevel(), 9);
  const WmParams d;  // defaults: L/L_s = 5000, log(5000)/log(1.5) = 21.006
  EXPECT_EQ(d.maxLevel(), 21);
  EXPECT_NEAR(
      d.amplitudeConstant(),
      d.sample_length * std::sqrt(d.roughness / d.sample_length) * std::sqrt(std::log(1.5) / 10.0),
      1e-18);
  EXPECT_EQ(WmSurface(d).termCount(), 220u);
}

TEST(WmSurface, HeightIsZeroAtTheOriginAndScalesWithG) {
  WmParams p;
  const WmSurface a(p);
  EXPECT_NEAR(a.height(0.0, 0.0), 0.0, 1e-18);
  // Eq. 7: z is proportional to G^(D_s - 2) for fixed phases.
  for (double d : {2.3, 2.5, 2.7}) {
    p.fractal_dimension = d;
    p.roughness = 1e-6;
    const WmSurface s1(p);
    p.roughness = 4e-6;
    const WmSurface s4(p);
    for (double x : {1e-4, 2.5e-3, -7e-3}) {
      const double y = 0.37 * x + 1e-4;
      EXPECT_NEAR(s4.height(x, y) / s1.height(x, y), std::pow(4.0, d - 2.0), 1e-9) << d;
    }
  }
}

TEST(WmSurface, SameSeedSameSurfaceOtherSeedOther) {
  WmParams p;
  p.seed = 7;
  const WmSurface a(p), b(p);
  p.seed = 8;
  const WmSurface c(p);
  int differ = 0;
  for (int i = 0; i < 50; ++i) {
    const double x = 1e-4 * i, y = 3e-5 * i * i - 1e-3;
    EXPECT_EQ(a.height(x, y), b.height(x, y));  // bit for bit
    if (std::abs(a.height(x, y) - c.height(x, y)) > 1e-9) ++differ;
  }
  EXPECT_GE(differ, 45);
}

TEST(WmSurface, GradientMatchesFiniteDifferences) {
  const WmParams p;
  const WmSurface s(p);
  const double h = p.smallest_wavelength * 1e-4;  // phase step 2 pi 1e-4 at the finest term
  for (int i = 0; i < 20; ++i) {
    const double x = 1.3e-4 * i - 1e-3, y = 2.9e-4 * i + 5e-5;
    const Eigen::Vector2d g = s.gradient(x, y);
    const double fx = (s.height(x + h, y) - s.height(x - h, y)) / (2 * h);
    const double fy = (s.height(x, y + h) - s.height(x, y - h)) / (2 * h);
    // central differences err by h^2 z'''/6 ~ 1e-8 g here; round-off by 1e-16 z / h ~ 1e-9.
    EXPECT_NEAR(g.x(), fx, 1e-6 * (1.0 + g.norm()));
    EXPECT_NEAR(g.y(), fy, 1e-6 * (1.0 + g.norm()));
    EXPECT_NEAR(s.surfaceAngle(x, y), std::atan(g.norm()), 1e-15);
    EXPECT_NEAR(s.normal(x, y).dot(Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized()), 1.0, 1e-12);
  }
}

TEST(WmSurface, ProfilesMatchPointwiseEvaluation) {
  const WmParams p;
  const WmSurface s(p);
  const Eigen::Vector2d o(1.234e-3, -2.5e-3);
  const double dir = -0.5 * kPi + 0.2, ds = 0.37e-6;
  const std::size_t n = 300;  // several table blocks
  const std::vector<double> z = s.profile(o, dir, ds, n);
  const std::vector<ProfileSample> zd = s.profileWithDerivatives(o, dir, ds, n);
  const Eigen::Vector2d u(std::cos(dir), std::sin(dir));
  ASSERT_EQ(z.size(), n);
  const double hs = 1e-4 * p.smallest_wavelength;
  for (std::size_t i = 0; i < n; i += 7) {
    const Eigen::Vector2d q = o + static_cast<double>(i) * ds * u;
    Eigen::Vector2d g;
    const double zi = s.heightAndGradient(q.x(), q.y(), g);
    EXPECT_NEAR(z[i], zi, 1e-12 * (1.0 + std::abs(zi)) + 1e-15);
    EXPECT_NEAR(zd[i].z, zi, 1e-15);
    EXPECT_NEAR(zd[i].dz, g.dot(u), 1e-9 * (1.0 + g.norm()));
    const Eigen::Vector2d qp = q + hs * u, qm = q - hs * u;
    const double fd2 = (s.height(qp.x(), qp.y()) - 2 * zi + s.height(qm.x(), qm.y())) / (hs * hs);
    EXPECT_NEAR(zd[i].d2z, fd2, 1e-3 * std::abs(zd[i].d2z) + 1e3);
  }
}

TEST(WmSurface, RmsSlopeMatchesTheSpectrum) {
  // Ergodic check of amplitudes and wavenumbers: over many points, <(dz/dx)^2> equals the sum of
  // A^2 kx^2 / 2 over the terms, which for this spectrum is close to the closed form
  // pi^2 ln(gamma) (G/L_s)^(2 D - 4) / (1 - gamma^(4 - 2 D)) quoted in the docs.
  WmParams p;
  p.seed = 3;
  const WmSurface s(p);
  Xoshiro256StarStar rng(11);
  double sum = 0.0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double x = p.sample_length * uniform01Fine(rng());
    const double y = p.sample_length * uniform01Fine(rng());
    sum += std::pow(s.gradient(x, y).x(), 2);
  }
  const double d = p.fractal_dimension, g = p.gamma;
  const double closed = kPi * kPi * std::log(g) *
                        std::pow(p.roughness / p.smallest_wavelength, 2 * d - 4) /
                        (1.0 - std::pow(g, 4 - 2 * d));
  // The closed form replaces the finite geometric sum by its limit and sum cos^2 by M/2.
  EXPECT_NEAR(sum / n, closed, 0.15 * closed);
}

class StructureFunction : public ::testing::TestWithParam<double> {};

TEST_P(StructureFunction, GrowsAsTauToTwoH) {
  // S(tau) = <(z(x + tau) - z(x))^2> over random points and directions of several surfaces,
  // fitted on log-log over tau in [10 L_s, L/100] (the resolved band; the expected S of this
  // spectrum has slope within 0.015 of 2H there).
  const double d = GetParam();
  WmParams p;
  p.fractal_dimension = d;
  p.sample_length = 1e-2;
  p.smallest_wavelength = 1e-7;
  const int n_tau = 12, n_seeds = 10, n_pairs = 96;
  std::vector<double> log_tau(n_tau), log_s(n_tau, 0.0), sum(n_tau, 0.0);
  for (int k = 0; k < n_tau; ++k) log_tau[k] = std::log(1e-6) + k * std::log(100.0) / (n_tau - 1);
  Xoshiro256StarStar rng(2024);
  for (int seed = 0; seed < n_seeds; ++seed) {
    p.seed = seed;
    const WmSurface s(p);
    for (int j = 0; j < n_pairs; ++j) {
      const double x = p.sample_length * uniform01Fine(rng());
      const double y = p.sample_length * uniform01Fine(rng());
      const double a = 2.0 * kPi * uniform01Fine(rng());
      const double z0 = s.height(x, y);
      for (int k = 0; k < n_tau; ++k) {
        const double t = std::exp(log_tau[k]);
        const double dz = s.height(x + t * std::cos(a), y + t * std::sin(a)) - z0;
        sum[k] += dz * dz;
      }
    }
  }
  for (int k = 0; k < n_tau; ++k) log_s[k] = std::log(sum[k]);
  const double fitted = slope(log_tau, log_s);
  const double two_h = 2.0 * (3.0 - d);
  RecordProperty("fitted_2H", std::to_string(fitted));
  std::printf("[ hurst    ] D_s = %.1f: fitted 2H = %.4f, expected %.4f\n", d, fitted, two_h);
  EXPECT_NEAR(fitted, two_h, 0.05) << "D_s = " << d;
}

INSTANTIATE_TEST_SUITE_P(RockDimensions, StructureFunction, ::testing::Values(2.3, 2.5, 2.7));

}  // namespace
}  // namespace cliffhop::terrain
