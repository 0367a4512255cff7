#include "cliffhop/terrain/microspine_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cliffhop/core/constants.hpp"

namespace cliffhop::terrain {
namespace {

constexpr double kDown = -0.5 * kPi;  // drag direction down the wall, surface coordinates

/// Options that keep a rating quick: 60 simulated spines dragged 3 mm.
RatingOptions quick(std::uint64_t seed = 1) {
  RatingOptions o;
  o.simulated_spines = 60;
  o.resamples = 400;
  o.seed = seed;
  return o;
}

GripRating rate(double roughness, double dimension = 2.5, MicrospineParams mp = {},
                RatingOptions o = quick()) {
  WmParams p;
  p.roughness = roughness;
  p.fractal_dimension = dimension;
  return rateGrip(WmSurface(p), mp, {0.0, 0.0}, o);
}

template <class F>
std::string keyOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.key();
  }
  return "(no error)";
}

TEST(MicrospineModel, MinimumSurfaceAngleIsEq2) {
  // Paper: theta_load = 5 deg gives 86.5 deg at mu = 0.15 and 81 deg at mu = 0.25.
  const double load = 5.0 * kDegToRad;
  EXPECT_NEAR(minimumSurfaceAngle(load, 0.15) / kDegToRad, 86.5, 0.05);
  EXPECT_NEAR(minimumSurfaceAngle(load, 0.25) / kDegToRad, 81.0, 0.05);
  EXPECT_NEAR(minimumSurfaceAngle(load, 0.15) / kDegToRad, 5.0 + 90.0 - std::atan(0.15) / kDegToRad,
              1e-12);
  // Frictionless hooks need a face square to the load.
  EXPECT_NEAR(minimumSurfaceAngle(load, 1e-12), load + 0.5 * kPi, 1e-9);
}

TEST(MicrospineModel, EffectiveRadiusIsEq4) {
  EXPECT_DOUBLE_EQ(effectiveRadius(20e-6, 20e-6), 10e-6);
  EXPECT_NEAR(effectiveRadius(12e-6, 24e-6), 8e-6, 1e-18);
  EXPECT_DOUBLE_EQ(effectiveRadius(15e-6, std::numeric_limits<double>::infinity()), 15e-6);
}

TEST(MicrospineModel, HertzLoadReachesSigmaMaxAtTheContactEdge) {
  // Physics against physics: at f_max the Hertz peak pressure p0 = (6 F E*^2 / (pi^3 R^2))^(1/3)
  // puts a radial tensile stress (1 - 2 nu) p0 / 3 at the contact edge equal to sigma_max.
  SpineMaterial m;
  for (double r : {6e-6, 10e-6, 25e-6}) {
    const double f = hertzMaxLoad(m, r);
    const double e = m.contact_modulus;
    const double p0 = std::cbrt(6.0 * f * e * e / (kPi * kPi * kPi * r * r));
    EXPECT_NEAR((1.0 - 2.0 * m.poisson_ratio) * p0 / 3.0, m.tensile_strength, 1e-6 * 2.2e9);
  }
}

TEST(MicrospineModel, HertzLoadAtTheNotesConstants) {
  // The notes: sigma_max 2-2.5 GPa, nu 0.25-0.3, E* 43 GPa, R 10 um give "about 1.4 N". The cube
  // of sigma/(1 - 2 nu) makes that range wide: its corners are 0.48 N and 1.84 N, and 1.4 N is
  // met at sigma = 2.3 GPa, nu = 0.3 (1.435 N by hand: 4.5 (pi 2.3e9/0.4)^3 1e-10 / 43e9^2).
  const double r = 10e-6;
  EXPECT_NEAR(hertzMaxLoad({2.3e9, 0.30, 43e9}, r), 1.435, 0.005);
  EXPECT_NEAR(hertzMaxLoad({2.0e9, 0.25, 43e9}, r), 0.483, 0.005);
  EXPECT_NEAR(hertzMaxLoad({2.5e9, 0.30, 43e9}, r), 1.842, 0.005);
  // The skin's default material (2.2 GPa, 0.28): 0.943 N at 10 um, 1.5 N (eq. 8) at 12.6 um.
  EXPECT_NEAR(hertzMaxLoad(SpineMaterial{}, r), 0.943, 0.005);
  EXPECT_NEAR(hertzMaxLoad(SpineMaterial{}, 12.61e-6), 1.5, 0.005);
}

TEST(MicrospineModel, HertzLoadScalesAsRSquaredAndCapsAtCapacity) {
  const SpineMaterial m;
  EXPECT_NEAR(hertzMaxLoad(m, 20e-6) / hertzMaxLoad(m, 10e-6), 4.0, 1e-12);
  EXPECT_NEAR(hertzMaxLoad(m, 3e-6) / hertzMaxLoad(m, 12e-6), 1.0 / 16.0, 1e-12);
  const MicrospineParams p;
  // Tip 12 um on a 12 um asperity: R = 6 um, 0.34 N, below the interval: kept as Hertz says.
  EXPECT_NEAR(spineHoldingForce(p, 12e-6, 12e-6), hertzMaxLoad(m, 6e-6), 1e-12);
  EXPECT_LT(spineHoldingForce(p, 12e-6, 12e-6), p.capacity.lo);
  // Tip 25 um on a flat seat: Hertz gives 5.9 N, capped at the top of the interval (2 N).
  EXPECT_GT(hertzMaxLoad(m, 25e-6), 5.0);
  EXPECT_DOUBLE_EQ(spineHoldingForce(p, 25e-6, std::numeric_limits<double>::infinity()),
                   p.capacity.hi);
}

TEST(MicrospineModel, EngagedSpineSitsOnASteepLargeEnoughAsperity) {
  const WmParams wp;  // default rock
  const WmSurface s(wp);
  const MicrospineParams mp;
  SpineGeometry g;
  g.tip_radius = 15e-6;
  g.min_surface_angle = minimumSurfaceAngle(5.0 * kDegToRad, 0.2);
  g.approach_angle = 55.0 * kDegToRad;
  DragOptions d;
  int engaged = 0;
  for (int k = 0; k < 12; ++k) {
    const Eigen::Vector2d start(1e-3 * k, 2e-3 * k);
    const SpineEngagement e = dragSpine(s, start, kDown, g, mp, d);
    if (!e.engaged) {
      EXPECT_EQ(e.holding_force, 0.0);
      continue;
    }
    ++engaged;
    EXPECT_GE(e.surface_angle, g.min_surface_angle);
    EXPECT_GE(e.asperity_radius, g.tip_radius);
    EXPECT_LE(e.drag_distance, d.drag_length);
    EXPECT_GE(e.drag_distance, 0.0);
    // The slope of the profile where it engaged is the reported surface angle.
    const Eigen::Vector2d at = start + e.drag_distance * Eigen::Vector2d(0.0, -1.0);
    EXPECT_NEAR(std::atan(-s.gradient(at.x(), at.y()).y()), e.surface_angle, 1e-9);
    EXPECT_NEAR(e.holding_force, spineHoldingForce(mp, g.tip_radius, e.asperity_radius), 1e-12);
    EXPECT_GT(e.holding_force, 0.0);
  }
  EXPECT_GT(engaged, 0);
}

TEST(MicrospineModel, SmoothSurfacesHoldNothing) {
  // G = 1e-8 m: RMS slope about 0.25 at the finest scale, nowhere near 81 degrees.
  const GripRating g = rate(1e-8);
  EXPECT_EQ(g.engaged_fraction, 0.0);
  EXPECT_EQ(g.force_mean, 0.0);
  EXPECT_EQ(g.shear_capacity, 0.0);
  EXPECT_FALSE(holds(g, Eigen::Vector3d(0.0, 0.0, -1.0)));
}

TEST(MicrospineModel, EngagementGrowsWithRoughness) {
  double last = -1.0;
  for (double roughness : {3e-7, 1e-6, 2e-6, 5e-6}) {
    const GripRating g = rate(roughness);
    std::printf(
        "[ grip     ] G = %.0e m: engaged %.3f of spines, %.1f of %d, grip %.1f N (p05 %.1f N)\n",
        roughness, g.engaged_fraction, g.engaged_mean, g.spines, g.force_mean, g.force_p05);
    EXPECT_GE(g.engaged_fraction, last) << roughness;
    if (last > 0.0) {
      EXPECT_GT(g.engaged_fraction, last) << roughness;
    }
    last = g.engaged_fraction;
  }
  EXPECT_GT(last, 0.8);  // G = 5 um: nearly every spine finds a hold within 3 mm
}

TEST(MicrospineModel, FractalDimensionActsThroughGOverLambda) {
  // In the W-M form of eq. 7 the amplitude at wavelength lambda goes as G^(D-2) lambda^(3-D): at
  // the 10-100 um scales that spines use (above G = 2 um) a larger D_s is smoother, not rougher.
  const GripRating low = rate(2e-6, 2.3);
  const GripRating mid = rate(2e-6, 2.5);
  const GripRating high = rate(2e-6, 2.7);
  EXPECT_GT(low.engaged_fraction, mid.engaged_fraction);
  EXPECT_GT(mid.engaged_fraction, high.engaged_fraction);
}

TEST(MicrospineModel, SmallerTipsEngageMoreButHoldLess) {
  MicrospineParams small, large;
  small.tip_radius = {12e-6, 12e-6};
  large.tip_radius = {25e-6, 25e-6};
  const GripRating gs = rate(2e-6, 2.5, small);
  const GripRating gl = rate(2e-6, 2.5, large);
  std::printf("[ tips     ] 12 um: engaged %.3f, %.2f N each; 25 um: engaged %.3f, %.2f N each\n",
              gs.engaged_fraction, gs.spine_force_mean, gl.engaged_fraction, gl.spine_force_mean);
  EXPECT_GT(gs.engaged_fraction, gl.engaged_fraction);
  EXPECT_LT(gs.spine_force_mean, gl.spine_force_mean);
  // Smaller tips find holds sooner.
  EXPECT_LT(gs.drag_distance_mean, gl.drag_distance_mean);
}

TEST(MicrospineModel, RatingIsDeterministicForASeed) {
  const GripRating a = rate(2e-6), b = rate(2e-6);
  EXPECT_EQ(a.engaged_fraction, b.engaged_fraction);
  EXPECT_EQ(a.force_mean, b.force_mean);
  EXPECT_EQ(a.force_std, b.force_std);
  EXPECT_EQ(a.force_p05, b.force_p05);
  EXPECT_EQ(a.drag_distance_mean, b.drag_distance_mean);
  const GripRating c = rate(2e-6, 2.5, {}, quick(2));
  EXPECT_NE(a.force_mean, c.force_mean);
}

TEST(MicrospineModel, RatingStatisticsAreConsistent) {
  MicrospineParams mp;
  RatingOptions o = quick();
  const GripRating g = rate(2e-6, 2.5, mp, o);
  EXPECT_EQ(g.spines, mp.count);
  EXPECT_EQ(g.simulated, 60);
  // Resampled grips of `count` spines: the mean engaged count is count x fraction.
  EXPECT_NEAR(g.engaged_mean, g.engaged_fraction * mp.count, 0.05 * mp.count);
  EXPECT_NEAR(g.force_mean, g.engaged_mean * g.spine_force_mean, 0.05 * g.force_mean);
  EXPECT_LT(g.force_p05, g.force_mean);
  EXPECT_GT(g.force_std, 0.0);
  EXPECT_LE(g.spine_force_mean, mp.capacity.hi);
  EXPECT_DOUBLE_EQ(g.shear_capacity, g.force_p05);
  EXPECT_DOUBLE_EQ(g.pull_off_capacity, mp.pull_off_fraction * g.shear_capacity);
  // Stiff equal sharing (weakest spines fail first) never holds more than ideal sharing.
  o.sharing = LoadSharing::equal;
  const GripRating e = rate(2e-6, 2.5, mp, o);
  EXPECT_LE(e.force_mean, g.force_mean);
  EXPECT_GE(e.force_mean, 0.5 * g.force_mean);
  EXPECT_EQ(e.engaged_mean, g.engaged_mean);
}

TEST(MicrospineModel, CapacityIsAHookWithPullOff) {
  GripRating g;
  g.shear_capacity = 60.0;
  g.pull_off_capacity = 6.0;
  g.friction = 0.15;
  // Straight down the wall (wall frame: x along, z up, y out of the wall).
  EXPECT_NEAR(capacityAlong(g, {0.0, 0.0, -1.0}), 60.0, 1e-12);
  EXPECT_TRUE(holds(g, {0.0, 0.0, -59.0}));
  EXPECT_FALSE(holds(g, {0.0, 0.0, -61.0}));
  // Straight out of the wall, and the linear interaction of the two.
  EXPECT_NEAR(capacityAlong(g, {0.0, 1.0, 0.0}), 6.0, 1e-12);
  const double c = std::cos(0.1), s = std::sin(0.1);
  EXPECT_NEAR(capacityAlong(g, {0.0, s, -c}), 1.0 / (c / 60.0 + s / 6.0), 1e-9);
  // Pushing into the wall is borne by the rock; pushing up the wall is not held by hooks.
  EXPECT_TRUE(holds(g, {0.0, -1000.0, 0.0}));
  EXPECT_FALSE(holds(g, {0.0, 0.0, 1.0}));
  // Sideways within the friction cone about "down" holds; beyond it does not.
  EXPECT_TRUE(holds(g, {0.1, 0.0, -1.0}));
  EXPECT_FALSE(holds(g, {0.2, 0.0, -1.0}));
  EXPECT_TRUE(holds(g, Eigen::Vector3d::Zero()));
}

TEST(MicrospineModel, BadParametersThrowNamingTheKey) {
  const WmSurface s{WmParams{}};
  MicrospineParams mp;
  mp.tip_radius = {25e-6, 12e-6};
  EXPECT_EQ(keyOf([&] { (void)rateGrip(s, mp, {0, 0}, quick()); }), "tip_radius_m");
  mp = {};
  mp.material.poisson_ratio = 0.5;
  EXPECT_EQ(keyOf([&] { (void)rateGrip(s, mp, {0, 0}, quick()); }), "material.poisson_ratio");
  mp = {};
  mp.capacity_mean = 3.0;
  EXPECT_EQ(keyOf([&] { (void)rateGrip(s, mp, {0, 0}, quick()); }), "capacity_mean_n");
  RatingOptions o = quick();
  o.drag.drag_length = -1.0;
  EXPECT_EQ(keyOf([&] { (void)rateGrip(s, {}, {0, 0}, o); }), "drag.drag_length_m");
  o = quick();
  o.resamples = 0;
  EXPECT_EQ(keyOf([&] { (void)rateGrip(s, {}, {0, 0}, o); }), "resamples");
  SpineGeometry g;
  g.tip_radius = 0.0;
  EXPECT_EQ(keyOf([&] { (void)dragSpine(s, {0, 0}, kDown, g, {}); }), "tip_radius_m");
}

}  // namespace
}  // namespace cliffhop::terrain
