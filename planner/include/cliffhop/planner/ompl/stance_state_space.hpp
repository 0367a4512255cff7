#pragma once
/// \file stance_state_space.hpp
/// The formation's configuration as an OMPL state space: a state is a stance, the grip site
/// of each robot (discrete), so OMPL's planners, validity checkers, objectives and benchmark
/// run on the climb. The metric is the sum over the robots of the distance between their
/// centres [m]; interpolation jumps (a robot is on one site or the other).

#include <array>
#include <cstdint>
#include <memory>
#include <span>

#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateSpace.h>

#include "cliffhop/planner/climb_problem.hpp"

namespace cliffhop::planner::ompl_climb {

/// Stances of one climb's formation.
class StanceStateSpace final : public ompl::base::StateSpace {
 public:
  /// A stance: site of robot r in sites[r] (robots() of them used).
  class StateType final : public ompl::base::State {
   public:
    std::array<std::uint32_t, kMaxStanceRobots> sites{};
    /// Set by the hop propagator when the hop that led here may not be made: never valid.
    bool refused{false};
  };

  explicit StanceStateSpace(std::shared_ptr<const ClimbProblem> problem);

  [[nodiscard]] const ClimbProblem& problem() const { return *problem_; }
  [[nodiscard]] int robots() const { return problem_->robots(); }
  /// The sites of \p state as a span of robots() entries.
  [[nodiscard]] std::span<const std::uint32_t> stance(const ompl::base::State* state) const;
  /// Write \p sites (robots() entries) into \p state.
  void set(ompl::base::State* state, std::span<const std::uint32_t> sites) const;

  [[nodiscard]] bool isDiscrete() const override { return true; }
  [[nodiscard]] unsigned int getDimension() const override;
  [[nodiscard]] double getMaximumExtent() const override;
  [[nodiscard]] double getMeasure() const override;
  void enforceBounds(ompl::base::State* state) const override;
  [[nodiscard]] bool satisfiesBounds(const ompl::base::State* state) const override;
  void copyState(ompl::base::State* destination, const ompl::base::State* source) const override;
  [[nodiscard]] unsigned int getSerializationLength() const override;
  void serialize(void* serialization, const ompl::base::State* state) const override;
  void deserialize(ompl::base::State* state, const void* serialization) const override;
  [[nodiscard]] double distance(const ompl::base::State* a,
                                const ompl::base::State* b) const override;
  [[nodiscard]] bool equalStates(const ompl::base::State* a,
                                 const ompl::base::State* b) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  [[nodiscard]] ompl::base::StateSamplerPtr allocDefaultStateSampler() const override;
  [[nodiscard]] ompl::base::State* allocState() const override;
  void freeState(ompl::base::State* state) const override;
  void printState(const ompl::base::State* state, std::ostream& out) const override;
  /// The default projection: the formation's mean centre (x, z) along the wall [m], for
  /// KPIECE1, EST and PDST.
  void registerProjections() override;

 private:
  std::shared_ptr<const ClimbProblem> problem_;
  double extent_{1.0};
};

/// Samples stances near the formation's shape: the start's layout moved to a random place on
/// the wall (or near a given stance), each robot on the usable site nearest its point.
class StanceSampler final : public ompl::base::StateSampler {
 public:
  explicit StanceSampler(const StanceStateSpace* space);
  void sampleUniform(ompl::base::State* state) override;
  void sampleUniformNear(ompl::base::State* state, const ompl::base::State* near,
                         double distance) override;
  void sampleGaussian(ompl::base::State* state, const ompl::base::State* mean,
                      double std_dev) override;
  /// The start's layout with its lowest site at height \p z [m] and its mean along the wall
  /// at \p x [m], snapped to usable sites.
  void layoutAt(double x, double z, ompl::base::State* state);

 private:
  const StanceStateSpace* space_;
  std::vector<Eigen::Vector3d> offsets_;  // start site positions less their mean
  double x_min_{0.0}, x_max_{0.0}, z_min_{0.0}, z_max_{0.0};
};

/// The formation's mean site position along the wall (x, z) [m].
class StanceProjection final : public ompl::base::ProjectionEvaluator {
 public:
  explicit StanceProjection(const StanceStateSpace* space);
  [[nodiscard]] unsigned int getDimension() const override { return 2; }
  void defaultCellSizes() override;
  void project(const ompl::base::State* state,
               Eigen::Ref<Eigen::VectorXd> projection) const override;

 private:
  const StanceStateSpace* space_;
};

}  // namespace cliffhop::planner::ompl_climb
