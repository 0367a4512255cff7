#pragma once
/// \file start_stance.hpp
/// Where the formation starts. The scenario's layout (formation.positions_m, or the grid fitted
/// to the tethers) says where each robot would like to grip; the rock decides where it can. The
/// planner looks for a valid stance (usable sites, no overlap, tethers within their stops,
/// equilibrium with every anchor holding) with the layout moved as a whole: within a radius of
/// where it was put, or anywhere along the foot of the cliff.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/planner/scenario.hpp"
#include "cliffhop/planner/site_source.hpp"
#include "cliffhop/planner/stance_checker.hpp"

namespace cliffhop::planner {

/// How a start stance is looked for.
struct StartSearch {
  double site_radius_m{0.35};  ///< how far from its place in the layout a robot may grip [m]
  /// How far the layout may move from where the scenario puts it [m]; 0: anywhere along the
  /// foot of the cliff (the lowest shift_band_m of its sites, nearest the layout's x first).
  double shift_max_m{0.0};
  double shift_step_m{0.25};  ///< spacing of the moves tried [m]
  double shift_band_m{5.0};   ///< height of the foot searched when shift_max_m is 0 [m]
  /// Moves of the layout to stay away from, frame W [m]: the places of starts already tried, so
  /// that the next start is elsewhere. A move within avoid_radius_m of one of them (in x and
  /// z) is not tried.
  std::vector<Eigen::Vector3d> avoid_W{};
  double avoid_radius_m{3.0};  ///< [m]
  StanceOptions stance{};
};

/// The start found, or why there is none.
struct StartStance {
  std::vector<std::uint32_t> sites;  ///< the site of each robot; empty when none was found
  /// How far the layout was moved to find it, frame W [m] (zero when the layout stands).
  Eigen::Vector3d shift_W{Eigen::Vector3d::Zero()};
  std::size_t tried{0};  ///< layouts tried
  /// When none: what stops the layout where the scenario puts it, and the commonest failure of
  /// the moves tried.
  std::string reason;
  StanceVerdict verdict{};  ///< of the stance found (equilibrium margin)
  [[nodiscard]] bool found() const { return !sites.empty(); }
};

/// A point of the wall as its (x, z) [m], for messages: "(1.5, 0)".
[[nodiscard]] std::string wallPointText(const Eigen::Vector3d& p);

/// The usable site nearest each robot's position in the layout moved by \p shift_W, along the
/// wall (within \p radius [m] in x and z, wherever the rock lies in y). Empty, with \p why set,
/// when a robot has none.
[[nodiscard]] std::vector<std::uint32_t> layoutStance(const Scenario& scenario,
                                                      const SiteSource& sites, double radius,
                                                      std::string& why,
                                                      const Eigen::Vector3d& shift_W = {0, 0, 0});

/// The start stance of \p scenario's formation on \p sites: the layout where it stands if that
/// is a valid stance, else the valid stance of the layout moved least (along the foot: lowest
/// first, then nearest in x). A stance whose tethers can all be slack is taken before one with
/// a tether taut (a robot on a taut tether is pulled as it takes off, and the planner's hops
/// model no tether pull). Throws InputError for options out of range.
[[nodiscard]] StartStance findStartStance(const Scenario& scenario, const SiteSource& sites,
                                          const StartSearch& search = {});

}  // namespace cliffhop::planner
