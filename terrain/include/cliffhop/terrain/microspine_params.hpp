#pragma once
/// \file microspine_params.hpp
/// Parameters of a robot's microspine skin (paper Sec. III-C and IV; eqs. 2–4, 8) and of the
/// hook material that sets a spine's holding force (Hertz form of eq. 3, see
/// docs/microspines.md).

#include <span>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/fields.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/core/interval.hpp"

namespace cliffhop::terrain {

/// Material constants of the hook-on-rock contact (eq. 3 in its Hertz form).
struct SpineMaterial {
  double tensile_strength{2.2e9};  ///< largest tensile stress the hook tip bears, sigma_max [Pa]
  double poisson_ratio{0.28};      ///< Poisson's ratio nu of the contact (eq. 3's "1 - 2 nu")
  double contact_modulus{43e9};    ///< combined contact modulus E*, steel on rock [Pa]

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.number("tensile_strength_pa", s.tensile_strength, Bounds::positive(), "Pa",
             "largest tensile stress the hardened-steel hook tip bears (sigma_max)");
    v.number("poisson_ratio", s.poisson_ratio, Bounds::open(0.0, 0.5), "-",
             "Poisson's ratio of the contact; the (1 - 2 nu) of eq. 3");
    v.number("contact_modulus_pa", s.contact_modulus, Bounds::positive(), "Pa",
             "combined contact modulus E* of steel on rock (1/E* = sum (1 - nu^2)/E)");
  }
};

/// A robot's microspine skin: spines of a spread of tip radii over the whole sphere.
struct MicrospineParams {
  int count{120};                           ///< spines on the skin that face the wall at a grip
  Interval tip_radius{12e-6, 25e-6};        ///< spine tip radius r_s, uniform over the skin [m]
  Interval shaft_diameter{200e-6, 300e-6};  ///< spine shaft diameter [m]
  Interval loading_angle_deg{3.5, 8.0};     ///< angle of the load to the wall, theta_load [deg]
  double loading_angle_nominal_deg{5.0};    ///< theta_load used for theta_min (eq. 2) [deg]
  Interval friction{0.15, 0.25};            ///< steel-tip-on-rock friction coefficient mu [-]
  Interval approach_angle_deg{45.0, 65.0};  ///< angle at which spines meet the rock [deg]
  Interval capacity{1.0, 2.0};              ///< holding force of one engaged spine [N]
  double capacity_mean{1.5};                ///< mean holding force of one engaged spine (eq. 8) [N]
  double pull_off_fraction{0.1};    ///< pull-off (normal) capacity as a fraction of shear [-]
  double touchdown_speed_max{1.0};  ///< fastest touchdown the spines survive [m/s]
  SpineMaterial material{};         ///< hook material (eq. 3)

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.integer("count", s.count, IntBounds{1, 100000},
              "spines on the skin that face the wall at a grip");
    v.interval("tip_radius_m", s.tip_radius, Bounds::positive(), "m",
               "spine tip radius r_s, spread uniformly over the skin (paper: 12-25 um)");
    v.interval("shaft_diameter_m", s.shaft_diameter, Bounds::positive(), "m",
               "spine shaft diameter (paper: 200-300 um)");
    v.interval("loading_angle_deg", s.loading_angle_deg, Bounds::open(0.0, 90.0), "deg",
               "angle of the spine load to the wall, theta_load (paper: 3.5-8 deg)");
    v.number("loading_angle_nominal_deg", s.loading_angle_nominal_deg, Bounds::open(0.0, 90.0),
             "deg", "theta_load used in theta_min = theta_load + acot(mu), eq. 2 (paper: 5 deg)");
    v.interval("friction", s.friction, Bounds::openClosed(0.0, 1.0), "-",
               "steel tip on rock friction coefficient mu (paper: 0.15-0.25)");
    v.interval("approach_angle_deg", s.approach_angle_deg, Bounds::open(0.0, 90.0), "deg",
               "angle at which spines meet the rock (paper: 45-65 deg)");
    v.interval("capacity_n", s.capacity, Bounds::positive(), "N",
               "holding force of one engaged spine (paper: 1-2 N)");
    v.number("capacity_mean_n", s.capacity_mean, Bounds::positive(), "N",
             "mean holding force of one engaged spine, eq. 8 (paper: 1.5 N)");
    v.number("pull_off_fraction", s.pull_off_fraction, Bounds::closed(0.0, 1.0), "-",
             "capacity against pull-off (out of the wall) as a fraction of the shear capacity");
    v.number("touchdown_speed_max_m_s", s.touchdown_speed_max, Bounds::positive(), "m/s",
             "fastest touchdown the spines survive");
    v.section("material", s.material, "hook-on-rock contact constants of eq. 3");
  }

  /// Cross-field checks; throws InputError naming the field.
  void validate() const {
    if (!capacity.contains(capacity_mean)) {
      throw InputError("must lie within capacity_n [" + formatNumber(capacity.lo) + ", " +
                           formatNumber(capacity.hi) + "] N, got " + formatNumber(capacity_mean),
                       "capacity_mean_n");
    }
    if (!loading_angle_deg.contains(loading_angle_nominal_deg)) {
      throw InputError(
          "must lie within loading_angle_deg, got " + formatNumber(loading_angle_nominal_deg),
          "loading_angle_nominal_deg");
    }
  }
};

}  // namespace cliffhop::terrain
