#pragma once
/// \file body.hpp
/// Celestial bodies: surface gravity, gravitational parameter and radius, and which gravity
/// model a hop uses there. Uniform gravity suits hops of metres on planets; on small bodies
/// (Phobos) a hop of kilometres is not a parabola and one above escape speed never returns,
/// so they default to inverse-square gravity.

#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "cliffhop/core/fields.hpp"

namespace cliffhop::dynamics {

/// How gravity is modelled near the surface.
enum class GravityModel {
  kUniform,        ///< constant vector -g z (flat-ground approximation)
  kInverseSquare,  ///< point mass GM at depth R below the starting surface point
};

inline constexpr Choice<GravityModel> kGravityModelNames[] = {
    {"uniform", GravityModel::kUniform},
    {"inverse_square", GravityModel::kInverseSquare},
};

/// A celestial body.
struct Body {
  std::string name{"mars"};                            ///< lower-case name, e.g. "mars"
  double surface_gravity{3.71};                        ///< surface gravity g [m/s^2]
  double gm{4.282837e13};                              ///< gravitational parameter GM [m^3/s^2]
  double mean_radius{3396.2e3};                        ///< radius R [m] (see mean_radius_m)
  GravityModel gravity_model{GravityModel::kUniform};  ///< model used for hops

  /// Escape speed from the surface, sqrt(2 GM / R) [m/s].
  [[nodiscard]] double escapeSpeed() const { return std::sqrt(2.0 * gm / mean_radius); }

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.text("name", s.name,
           "body name; a known one (mars, moon, ceres, phobos, earth) sets the "
           "defaults of the fields below");
    v.number("surface_gravity_m_s2", s.surface_gravity, Bounds::positive(), "m/s^2",
             "surface gravity g used by the uniform model and by the paper's statics");
    v.number("gm_m3_s2", s.gm, Bounds::positive(), "m^3/s^2",
             "gravitational parameter GM used by the inverse-square model");
    v.number("mean_radius_m", s.mean_radius, Bounds::positive(), "m",
             "radius R, the depth of the inverse-square model's point mass: the mean radius, "
             "but Mars's equatorial one, where its surface gravity 3.71 is given");
    v.choice("gravity_model", s.gravity_model,
             std::span<const Choice<GravityModel>>(kGravityModelNames),
             "gravity during a hop: uniform or inverse_square");
  }
};

/// The bodies cliffhop knows: Mars, Moon, Ceres, Phobos, Earth (values and their sources in
/// docs/physics.md and body.cpp; for each, surface_gravity is GM/R^2).
[[nodiscard]] std::span<const Body> knownBodies();

/// The known body called \p name (case-insensitive), if any.
[[nodiscard]] std::optional<Body> findBody(std::string_view name);

/// Comma-separated names of the known bodies, for messages.
[[nodiscard]] std::string knownBodyNames();

}  // namespace cliffhop::dynamics
