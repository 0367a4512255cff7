#pragma once
/// \file hop_cost_model.hpp
/// A fast cost model of hops for the search: least propellant and flight time over a grid of
/// (rise, distance across, take-off mass), each entry an optimised hop (NLopt shooting, which
/// agrees with Ipopt's collocation within 0.002 %; for the level, sideways and downward hops
/// that cannot land slowly enough on a coast, shooting with a final braking burn), interpolated
/// in between. The search costs
/// thousands of candidate hops per second from it; the final plan's hops are solved exactly.

#include <optional>
#include <vector>

#include "cliffhop/dynamics/gravity.hpp"
#include "cliffhop/dynamics/robot_params.hpp"
#include "cliffhop/hop/hop_request.hpp"

namespace cliffhop::planner {

/// Extent and resolution of the table.
struct HopTableGrid {
  double rise_min{-0.5};     ///< lowest rise [m]
  double rise_max{3.0};      ///< highest rise [m]
  double rise_step{0.25};    ///< spacing in rise [m]
  double across_max{2.5};    ///< largest distance across [m]
  double across_step{0.25};  ///< spacing across [m]
  int mass_levels{3};        ///< take-off masses from the dry mass (plus 2 %) to the full mass
};

/// Cost of one hop.
struct HopCost {
  double propellant{0.0};   ///< [kg]
  double flight_time{0.0};  ///< [s]
};

/// The table and its interpolation.
class HopCostModel {
 public:
  /// Build the table for \p robot in \p gravity under \p limits (every entry one optimised hop
  /// on a flat vertical wall).
  HopCostModel(const dynamics::RobotParams& robot, const dynamics::GravityField& gravity,
               const hop::HopLimits& limits, const HopTableGrid& grid = {});

  /// Cost of a hop of \p rise [m] and \p across [m] (distance along the wall, >= 0) at take-off
  /// mass \p mass [kg]; nothing when outside the table or when a corner of its cell is not a
  /// feasible hop.
  [[nodiscard]] std::optional<HopCost> cost(double rise, double across, double mass) const;

  /// Least propellant per metre of rise over the table at \p mass [kg/m]: an admissible
  /// heuristic for the propellant still needed to climb a height.
  [[nodiscard]] double leastPropellantPerMetre(double mass) const;
  /// Least time per metre of rise for one robot's hop [s/m].
  [[nodiscard]] double leastTimePerMetre() const { return least_time_per_metre_; }

  [[nodiscard]] const HopTableGrid& grid() const { return grid_; }
  /// Entries that are feasible hops / all entries.
  [[nodiscard]] int feasibleEntries() const;
  [[nodiscard]] int entries() const { return static_cast<int>(table_.size()); }

 private:
  [[nodiscard]] const std::optional<HopCost>& at(int i, int j, int k) const;

  HopTableGrid grid_;
  int n_rise_{0}, n_across_{0};
  std::vector<double> masses_;
  std::vector<std::optional<HopCost>> table_;
  std::vector<double> least_per_metre_;  // per mass level
  double least_time_per_metre_{0.0};
};

}  // namespace cliffhop::planner
