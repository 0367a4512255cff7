#pragma once
/// \file formation_params.hpp
/// The formation: how many robots climb together and where they start. Frame W of the wall:
/// x along the wall, z up, y out of the wall (the wall's surface is near y = 0).

#include <vector>

#include <Eigen/Core>

#include "cliffhop/core/fields.hpp"
#include "cliffhop/formation/tether_params.hpp"

namespace cliffhop::formation {

/// A formation of robots on the wall.
struct FormationParams {
  int robots{4};  ///< number of robots, 2 to 8
  /// Initial robot positions in the wall frame [m]; empty means the grid of \ref layoutFor,
  /// fitted to the tethers. The paper's 4 robots start at (1.5,0,1.5), (1.5,0,0), (0,0,1.5),
  /// (0,0,0).
  std::vector<Eigen::Vector3d> positions{};

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.integer("robots", s.robots, IntBounds{2, 8}, "number of robots in the formation (2-8)");
    v.points("positions_m", s.positions, "m",
             "initial robot positions (x along the wall, y out of it, z up); omit for a "
             "two-row grid, 1.5 m apart or closer where the tethers are shorter, numbered so "
             "that tied robots are neighbours");
  }

  /// Two rows 1.5 m apart in z, columns 1.5 m apart in x, numbered as the paper numbers its
  /// four robots: 1 top right, 2 below it, 3 top of the next column to the left, ...
  [[nodiscard]] static std::vector<Eigen::Vector3d> defaultPositions(int robots);

  /// The grid of \ref defaultPositions fitted to \p tethers, so that every tether starts
  /// slack (a hop starts with no tether pulling the robot off its course): robots numbered
  /// onto the grid's places so that the longest tether spans the least (the paper's numbering
  /// when no other is shorter: a chain or a ring snakes along the two rows), and the spacing
  /// shrunk below 1.5 m until that tether is 90 % of its rest length, but never below twice
  /// \p diameter.
  [[nodiscard]] static std::vector<Eigen::Vector3d> layoutFor(int robots,
                                                              const TetherParams& tethers,
                                                              double diameter);

  /// Fill \ref positions from \ref layoutFor when empty; check the count and that no two
  /// robots overlap (their centres closer than \p diameter). Throws InputError.
  void resolve(double diameter, const TetherParams& tethers);
};

}  // namespace cliffhop::formation
