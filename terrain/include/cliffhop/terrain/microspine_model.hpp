#pragma once
/// \file microspine_model.hpp
/// Spine–asperity engagement on a W-M rock surface (paper Sec. III-C, IV; eqs. 2–4, 8) in the
/// manner of Asbeck et al.'s Spinybot model, and the Monte-Carlo rating of a grip by a robot's
/// whole spine skin. docs/microspines.md derives every rule used here.
///
/// Frames. The wall frame has x along the wall (horizontal), z up and y out of the wall. The
/// W-M surface's mean-plane coordinates (u, v) are the wall's (x, z) and its height is the
/// wall's y, so "down the wall" is the surface direction -v (angle -pi/2), the default drag.

#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/terrain/microspine_params.hpp"
#include "cliffhop/terrain/wm_surface.hpp"

namespace cliffhop::terrain {

/// Eq. 2: the smallest surface angle a spine holds on, theta_min = theta_load + acot(mu)
/// [rad]. The surface angle is that of the asperity's normal to the wall normal, tilted to
/// face the approaching spine.
[[nodiscard]] double minimumSurfaceAngle(double loading_angle_rad, double friction);

/// Eq. 4: 1/R = 1/r_s + 1/r_a. An infinite \p asperity_radius (a flat or concave seat) gives
/// R = r_s.
[[nodiscard]] double effectiveRadius(double tip_radius, double asperity_radius);

/// Eq. 3 in its Hertz form: the load at which the largest tensile stress at the contact edge,
/// (1 - 2 nu) p0 / 3, reaches sigma_max: f_max = (9/2) (pi sigma_max / (1 - 2 nu))^3 R^2 / E*^2
/// [N].
[[nodiscard]] double hertzMaxLoad(const SpineMaterial& material, double effective_radius);

/// Holding force of one engaged spine: the Hertz limit of eq. 3 capped at the top of the skin's
/// capacity interval (paper: 2 N; the spine's shaft and suspension, not the contact, limit it
/// there). Not raised to the bottom of the interval: a weak contact holds what Hertz says.
[[nodiscard]] double spineHoldingForce(const MicrospineParams& params, double tip_radius,
                                       double asperity_radius);

/// One spine as it is dragged.
struct SpineGeometry {
  double tip_radius{18.5e-6};                   ///< r_s [m]
  double min_surface_angle{83.69 * kDegToRad};  ///< theta_min (eq. 2; 5 deg, mu 0.2) [rad]
  double approach_angle{55.0 * kDegToRad};      ///< shaft angle to the wall theta_a [rad]
};

/// How finely and how far a spine is dragged.
struct DragOptions {
  double drag_length{3e-3};     ///< longest drag before the spine counts as not engaged [m]
  double spacing{0.0};          ///< profile sample spacing [m]; 0: min(r_s/16, L_s/4)
  double shaft_window{150e-6};  ///< length behind the tip checked for the shaft's shadow [m]

  /// Throws InputError naming the key.
  void validate() const;
};

/// Where and how one spine engaged.
struct SpineEngagement {
  bool engaged{false};
  double drag_distance{std::numeric_limits<double>::infinity()};  ///< drag to engagement [m]
  double surface_angle{0.0};     ///< surface angle at the contact [rad]
  double asperity_radius{0.0};   ///< r_a [m]; +inf for a flat or concave seat
  double effective_radius{0.0};  ///< R of eq. 4 [m]
  double hertz_load{0.0};        ///< f_max of eq. 3 [N]
  double holding_force{0.0};     ///< \ref spineHoldingForce [N]
};

/// Drags one spine from \p start along the direction of \p basis and returns the first point
/// where it engages: the surface angle there reaches theta_min, the asperity's radius of
/// curvature is at least r_s (or the seat is concave with a radius of at least r_s, so the tip
/// fits), the tip touching there does not cut the profile (rolling-disk access) and the shaft,
/// at the approach angle behind the tip, clears the profile behind it.
[[nodiscard]] SpineEngagement dragSpine(const WmSurface& surface, const WmProfileBasis& basis,
                                        const Eigen::Vector2d& start, const SpineGeometry& spine,
                                        const MicrospineParams& params,
                                        const DragOptions& options = {});
/// The same, building the profile basis for \p direction_rad at the default spacing.
[[nodiscard]] SpineEngagement dragSpine(const WmSurface& surface, const Eigen::Vector2d& start,
                                        double direction_rad, const SpineGeometry& spine,
                                        const MicrospineParams& params,
                                        const DragOptions& options = {});

/// How the engaged spines of one grip share its load.
enum class LoadSharing {
  ideal,  ///< each spine loaded to its own limit: grip = sum of spine forces (paper, eq. 8)
  equal,  ///< stiff equal sharing: the weakest spines fail first (Daniels fibre bundle)
};

/// Options of \ref rateGrip.
struct RatingOptions {
  int simulated_spines{0};            ///< spine drags simulated; 0: the skin's count
  int resamples{1000};                ///< bootstrap grips resampled from the simulated spines
  double patch_size{0.02};            ///< side of the square of drag starts around the site [m]
  double drag_direction{-0.5 * kPi};  ///< drag direction in surface coordinates [rad]
  std::uint64_t seed{1};              ///< seed of the drag starts, friction and approach angles
  LoadSharing sharing{LoadSharing::ideal};
  DragOptions drag{};

  /// Throws InputError naming the key.
  void validate() const;
};

/// What a robot's spine skin can hold at one grip site.
struct GripRating {
  int spines{0};                   ///< spines on the skin (MicrospineParams::count)
  int simulated{0};                ///< spine drags simulated
  double engaged_fraction{0.0};    ///< fraction of dragged spines that engaged
  double engaged_mean{0.0};        ///< expected engaged spines per grip
  double engaged_std{0.0};         ///< their standard deviation over grips
  double engaged_p05{0.0};         ///< 5th percentile of engaged spines over grips
  double spine_force_mean{0.0};    ///< mean holding force of an engaged spine [N]
  double drag_distance_mean{0.0};  ///< mean drag to engagement of engaged spines [m]
  double force_mean{0.0};          ///< mean holding force of a grip (shear, down) [N]
  double force_std{0.0};           ///< its standard deviation [N]
  double force_p05{0.0};           ///< its 5th percentile [N]
  double shear_capacity{0.0};      ///< design shear capacity down the wall: force_p05 [N]
  double pull_off_capacity{0.0};   ///< capacity out of the wall: pull_off_fraction x shear [N]
  double friction{0.15};           ///< mu of the lateral cone: the friction interval's lower end
};

/// Monte-Carlo rating of a grip at \p site (surface coordinates, the centre of the patch of
/// drag starts): simulated spines have tip radii spread evenly over the tip-radius interval,
/// uniform random drag starts over the patch, theta_load at its nominal value, friction and
/// approach angle uniform over their intervals; grips of `count` spines are then resampled
/// from them. Deterministic for a seed.
[[nodiscard]] GripRating rateGrip(const WmSurface& surface, const MicrospineParams& params,
                                  const Eigen::Vector2d& site, const RatingOptions& options = {});

/// Largest magnitude of a load along the unit direction \p direction (wall frame: the force
/// the robot puts on the wall through its spines) that the grip holds [N]; +inf for a pure
/// push into the wall. Spines are hooks: the load's component along the wall must point within
/// the friction cone (half-angle atan(friction)) about the drag direction (down), and shear
/// and pull-off combine linearly, F_down / shear + F_out / pull_off <= 1. A push into the wall
/// is borne by the rock and adds nothing (conservative).
[[nodiscard]] double capacityAlong(const GripRating& rating, const Eigen::Vector3d& direction);

/// Whether the grip holds the load \p force (wall frame, the force on the wall) [N].
[[nodiscard]] bool holds(const GripRating& rating, const Eigen::Vector3d& force);

}  // namespace cliffhop::terrain
