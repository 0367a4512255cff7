#pragma once
/// \file cliff.hpp
/// Generated cliffs at the metre scale: a wall in frame W (x along the wall in [0, width],
/// z up in [0, height], y out of the wall, rock where y < h(x, z)) with a low-frequency W-M
/// macro relief and features that force decisions: ledges (a shelf over an overhanging
/// underside), overhangs (a band leaning out beyond vertical), smooth slabs (no micro-
/// roughness, damped relief), cracks (narrow grooves of rough rock) and patches of differing
/// micro-roughness (Voronoi regions of the classes rock, rough, fine). Each region class
/// carries its own WmParams for the grip rating. Deterministic for a seed. docs/terrain.md.

#include <functional>

#include "cliffhop/core/fields.hpp"
#include "cliffhop/core/progress.hpp"
#include "cliffhop/terrain/grip_site.hpp"
#include "cliffhop/terrain/microspine_params.hpp"
#include "cliffhop/terrain/terrain.hpp"
#include "cliffhop/terrain/wm_surface.hpp"

namespace cliffhop::terrain {

/// Region classes of a generated cliff, in the order of CliffParams' micro sections.
enum CliffClass : std::uint16_t { kClassRock = 0, kClassRough = 1, kClassFine = 2, kClassSlab = 3 };

/// Default W-M micro-roughness with fractal roughness \p g and phase seed \p seed.
[[nodiscard]] inline WmParams microRoughness(double g, int seed) {
  WmParams w;
  w.roughness = g;
  w.seed = seed;
  return w;
}

/// Parameters of a generated cliff.
struct CliffParams {
  double width_m{20.0};              ///< extent along the wall (x) [m]
  double height_m{300.0};            ///< extent up the wall (z) [m]
  double resolution_m{0.1};          ///< voxel size and height-field spacing [m]
  int seed{1};                       ///< seed of the relief and the features
  double slope_deg{90.0};            ///< mean wall angle from horizontal; > 90 overhangs [deg]
  double relief_m{0.4};              ///< RMS of the macro relief [m]
  double relief_wavelength_m{40.0};  ///< longest wavelength of the macro relief [m]
  double ledges_per_1000m2{2.0};     ///< ledges per 1000 m^2 of wall [-]
  double overhangs_per_1000m2{0.5};  ///< overhanging bands per 1000 m^2 [-]
  double slabs_per_1000m2{1.0};      ///< smooth slabs per 1000 m^2 [-]
  double cracks_per_1000m2{1.0};     ///< cracks per 1000 m^2 [-]
  double region_size_m{12.0};        ///< mean size of a micro-roughness patch [m]
  double rough_fraction{0.2};        ///< fraction of patches of the rough class [-]
  double fine_fraction{0.25};        ///< fraction of patches of the fine (weak) class [-]
  WmParams rock{microRoughness(2e-6, 1)};    ///< ordinary rock
  WmParams rough{microRoughness(5e-6, 2)};   ///< rough rock, also the walls of cracks
  WmParams fine{microRoughness(1.5e-6, 3)};  ///< fine-grained rock: few spines engage
  WmParams slab{microRoughness(3e-7, 4)};    ///< polished slab: no spine engages
  SiteParams sites{};                        ///< grip-site placement and rating

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.number("width_m", s.width_m, Bounds::closed(0.5, 10000.0), "m", "extent along the wall (x)");
    v.number("height_m", s.height_m, Bounds::closed(0.5, 10000.0), "m", "extent up the wall (z)");
    v.number("resolution_m", s.resolution_m, Bounds::openClosed(0.0, 10.0), "m",
             "voxel size of the octree and spacing of the height field");
    v.integer("seed", s.seed, IntBounds{0, 2147483647}, "seed of the relief and the features");
    v.number("slope_deg", s.slope_deg, Bounds::closed(30.0, 150.0), "deg",
             "mean wall angle from horizontal: 90 vertical, < 90 leaning back, > 90 overhanging");
    v.number("relief_m", s.relief_m, Bounds::closed(0.0, 100.0), "m",
             "RMS height of the macro relief (a low-frequency W-M surface)");
    v.number("relief_wavelength_m", s.relief_wavelength_m, Bounds::closed(0.1, 10000.0), "m",
             "longest wavelength of the macro relief");
    v.number("ledges_per_1000m2", s.ledges_per_1000m2, Bounds::closed(0.0, 1000.0), "-",
             "ledges (a shelf over an overhanging underside) per 1000 m^2 of wall");
    v.number("overhangs_per_1000m2", s.overhangs_per_1000m2, Bounds::closed(0.0, 1000.0), "-",
             "bands leaning out 10-40 deg beyond vertical, per 1000 m^2");
    v.number("slabs_per_1000m2", s.slabs_per_1000m2, Bounds::closed(0.0, 1000.0), "-",
             "smooth slabs (polished micro-roughness, damped relief) per 1000 m^2");
    v.number("cracks_per_1000m2", s.cracks_per_1000m2, Bounds::closed(0.0, 1000.0), "-",
             "cracks (narrow grooves of rough rock) per 1000 m^2");
    v.number("region_size_m", s.region_size_m, Bounds::closed(0.1, 10000.0), "m",
             "mean size of a patch of one micro-roughness class");
    v.number("rough_fraction", s.rough_fraction, Bounds::closed(0.0, 1.0), "-",
             "fraction of patches of rough rock");
    v.number("fine_fraction", s.fine_fraction, Bounds::closed(0.0, 1.0), "-",
             "fraction of patches of fine-grained (weak) rock");
    v.section("rock", s.rock, "micro-roughness of ordinary rock");
    v.section("rough", s.rough, "micro-roughness of rough rock and of the walls of cracks");
    v.section("fine", s.fine, "micro-roughness of fine-grained rock");
    v.section("slab", s.slab, "micro-roughness of smooth slabs");
    v.section("sites", s.sites, "placement and rating of grip sites");
  }

  /// Declared ranges, rough + fine fractions <= 1, and a size the octree and memory can hold
  /// (at most 1e7 surface columns; coordinates within the octree's 32768 voxels). Throws
  /// InputError naming the key.
  void validate() const;
};

/// Generates the cliff of \p params; grip sites are rated for the skin \p spines.
[[nodiscard]] Terrain generateCliff(const CliffParams& params, const MicrospineParams& spines = {},
                                    const ProgressFn& progress = {});

}  // namespace cliffhop::terrain
