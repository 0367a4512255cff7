#pragma once
/// \file climb_goal.hpp
/// Where a climb ends: every robot a height above the start, or every robot's grip within a
/// radius of a place on the wall (a science target: a seep, a layer), reached by climbing,
/// traversing or descending.

#include <optional>
#include <string>

#include <Eigen/Core>

namespace cliffhop::planner {

/// The goal of a climb.
struct ClimbGoal {
  /// Height every robot must reach above the start's lowest site [m] (a goal without a place).
  double height_m{10.0};
  /// The place, frame W (x along the wall, z up) [m]; none: the goal is the height.
  std::optional<Eigen::Vector2d> place_xz_m{};
  /// How near the place, along the wall, every robot must grip [m]: large enough for the
  /// formation (the default 4-robot layout spans 1.5 m).
  double radius_m{2.0};

  [[nodiscard]] static ClimbGoal ofHeight(double height_m) { return {height_m, {}, 2.0}; }
  [[nodiscard]] static ClimbGoal ofPlace(double x_m, double z_m, double radius_m) {
    return {0.0, Eigen::Vector2d(x_m, z_m), radius_m};
  }
  [[nodiscard]] bool isPlace() const { return place_xz_m.has_value(); }
  /// Distance along the wall (in x and z) from \p p_W to the place's disc, 0 inside [m].
  [[nodiscard]] double fromPlace(const Eigen::Vector3d& p_W) const;
  /// "10 m up" or "the place (3, 20) within 2 m", for messages.
  [[nodiscard]] std::string text() const;
  /// InputError naming `plan.goal_height_m`, `plan.goal_x_m` or `plan.goal_radius_m`.
  void validate() const;
};

}  // namespace cliffhop::planner
