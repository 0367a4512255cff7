#pragma once
/// \file grip_site.hpp
/// Candidate grip sites: points of the terrain surface where a robot may grip, each with its
/// outward normal, slope, micro-roughness class and what a grip there holds.
///
/// Rating. `rateGrip` (microspine_model.hpp) costs about 0.2 s a site at full settings, far
/// too slow for the hundreds of thousands of sites of a 300 m cliff. It depends only on the
/// micro-roughness (the W-M surface), the spine skin and the rating options, not on where the
/// site is nor on the macro slope: a robot presses its skin onto the local surface and drags
/// its spines down that surface, so the micro-profile its spines see is the same on a slab as
/// on an overhang. So each region class (a WmParams) is rated once, and a site takes its
/// class's rating; what the macro geometry changes is the direction of the load, which each
/// site applies through `capacityAlong` in its own frame (normal and down-slope tangent).
/// On an overhang the robot's weight pulls the spines off the rock (pull-off: 10 % of shear
/// by default), so overhangs come out weak; smooth slabs come out unusable through their
/// class (no spine engages).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/core/fields.hpp"
#include "cliffhop/terrain/microspine_model.hpp"
#include "cliffhop/terrain/microspine_params.hpp"
#include "cliffhop/terrain/wm_surface.hpp"

namespace cliffhop::terrain {

/// How grip sites are placed and rated.
struct SiteParams {
  double spacing{0.3};             ///< distance between neighbouring sites [m]
  double footprint{0.3};           ///< side of the patch the site normal is fitted over [m]
  double min_holding_force{15.0};  ///< least design capacity of a usable site [N]
  int rating_spines{0};            ///< spines simulated per class rating; 0: the skin's count
  int rating_resamples{1000};      ///< bootstrap grips per class rating
  int rating_seed{1};              ///< seed of the class ratings
  double normal_radius{0.3};       ///< radius of the neighbourhood of a scanned site's PCA [m]

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.number("spacing_m", s.spacing, Bounds::closed(0.01, 100.0), "m",
             "distance between neighbouring grip sites (about a robot diameter)");
    v.number("footprint_m", s.footprint, Bounds::closed(0.0, 100.0), "m",
             "side of the patch a site's normal is fitted over (a robot diameter)");
    v.number("min_holding_force_n", s.min_holding_force, Bounds::nonNegative(), "N",
             "least design capacity, in shear and against the robot's weight, of a usable site "
             "(default: 1.35 x the 11.1 N weight of a 3 kg robot on Mars)");
    v.integer("rating_spines", s.rating_spines, IntBounds{0, 100000},
              "spine drags simulated per region-class rating; 0 for the skin's spine count");
    v.integer("rating_resamples", s.rating_resamples, IntBounds{1, 1000000},
              "bootstrap grips resampled per region-class rating");
    v.integer("rating_seed", s.rating_seed, IntBounds{0, 2147483647},
              "seed of the region-class ratings");
    v.number("normal_radius_m", s.normal_radius, Bounds::closed(0.001, 100.0), "m",
             "radius of the neighbourhood whose points fit a scanned site's normal (PCA)");
  }

  /// Checks the declared ranges; throws InputError naming the key.
  void validate() const;
};

/// A micro-roughness class: the W-M surface of a region of the terrain and its grip rating.
struct RegionClass {
  std::string name;     ///< short name ("rock", "slab", ...)
  WmParams micro{};     ///< the micro-roughness (eqs. 6-7)
  GripRating rating{};  ///< what a grip on it holds (filled by \ref rateRegionClasses)
};

/// Rates every class of \p classes once with `rateGrip` (the site at the surface's origin).
void rateRegionClasses(std::vector<RegionClass>& classes, const MicrospineParams& spines,
                       const SiteParams& params);

/// One candidate grip site.
struct GripSite {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};  ///< point on the surface, frame W [m]
  Eigen::Vector3d normal{Eigen::Vector3d::UnitY()};   ///< outward unit normal, frame W [-]
  double slope{0.5 * kPi};     ///< angle of the normal from straight up: 0 floor, pi/2 wall [rad]
  std::uint16_t region{0};     ///< index of the site's RegionClass
  bool usable{false};          ///< shear and weight capacities both >= min_holding_force
  double engaged_mean{0.0};    ///< expected engaged spines of the robot's skin [-]
  double force_mean{0.0};      ///< mean holding force of a grip, shear down the slope [N]
  double force_std{0.0};       ///< its standard deviation [N]
  double force_p05{0.0};       ///< its 5th percentile [N]
  double shear_capacity{0.0};  ///< design capacity down the local slope [N]
  double pull_off_capacity{0.0};  ///< design capacity out of the rock, along the normal [N]
  double weight_capacity{
      0.0};  ///< capacity against a load straight down (-z), +inf if borne by the rock [N]
};

/// The site's frame in W: columns are the local x (along the surface, horizontal), the
/// outward normal (local y) and the up-slope tangent (local z): the wall frame of the site.
[[nodiscard]] Eigen::Matrix3d siteFrame(const Eigen::Vector3d& normal);

/// A site at \p position with outward \p normal in region \p region of \p classes, its
/// statistics taken from the class rating and its weight capacity from the local frame.
[[nodiscard]] GripSite makeSite(const Eigen::Vector3d& position, const Eigen::Vector3d& normal,
                                std::uint16_t region, const std::vector<RegionClass>& classes,
                                const SiteParams& params);

/// Indices of \p points spread one per cube of side \p spacing (cubes aligned to the
/// origin of W): in each cube that holds points, the one nearest the cube's centre (ties to
/// the lower index). Ordered by cube (z, then y, then x), so deterministic.
[[nodiscard]] std::vector<std::size_t> spreadSites(std::span<const Eigen::Vector3d> points,
                                                   double spacing);

/// Largest load along the unit direction \p direction_W (the force on the rock, frame W) that
/// a grip at \p site holds [N]: `capacityAlong` in the site's frame.
[[nodiscard]] double siteCapacityAlong(const GripSite& site, const GripRating& rating,
                                       const Eigen::Vector3d& direction_W);

}  // namespace cliffhop::terrain
