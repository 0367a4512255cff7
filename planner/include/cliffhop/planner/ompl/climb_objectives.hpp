#pragma once
/// \file climb_objectives.hpp
/// What a climb minimises, as OMPL optimization objectives over stances: the propellant of
/// the hops [kg], their flight time [s], or their risk (the sum over hops of -log of the
/// probability that the landing grip holds [-]), each costed by the hop table, and weighted
/// mixtures of them (OMPL's MultiOptimizationObjective). Every objective carries the climb's
/// admissible cost-to-go (least cost per metre times the distance every robot has to go).

#include <ompl/base/OptimizationObjective.h>

#include "cliffhop/planner/ompl/stance_state_space.hpp"

namespace cliffhop::planner::ompl_climb {

/// One term of the objective.
enum class ClimbCost { kPropellant, kTime, kRisk };

/// The cost of the hops between stances, by one term.
class HopObjective final : public ompl::base::OptimizationObjective {
 public:
  HopObjective(const ompl::base::SpaceInformationPtr& si, ClimbCost term);
  /// Standing costs nothing.
  [[nodiscard]] ompl::base::Cost stateCost(const ompl::base::State* s) const override;
  /// The term's cost of the hop(s) from \p s1 to \p s2; infinite when it is not a hop.
  [[nodiscard]] ompl::base::Cost motionCost(const ompl::base::State* s1,
                                            const ompl::base::State* s2) const override;
  /// A lower bound: the least cost per metre of this term times the progress [term's unit].
  [[nodiscard]] ompl::base::Cost motionCostHeuristic(const ompl::base::State* s1,
                                                     const ompl::base::State* s2) const override;
  [[nodiscard]] ClimbCost term() const { return term_; }

 private:
  const StanceStateSpace* space_;
  ClimbCost term_;
};

/// The objective of \p weights: one HopObjective when a single weight is non-zero (scaled by
/// it), otherwise a MultiOptimizationObjective of the weighted terms; with the climb's
/// cost-to-go heuristic set.
[[nodiscard]] ompl::base::OptimizationObjectivePtr makeClimbObjective(
    const ompl::base::SpaceInformationPtr& si, const SearchObjective& weights);

/// The weights of \p objective when it was made by makeClimbObjective (or is a HopObjective);
/// nothing otherwise.
[[nodiscard]] std::optional<SearchObjective> weightsOf(
    const ompl::base::OptimizationObjective& objective);

}  // namespace cliffhop::planner::ompl_climb
