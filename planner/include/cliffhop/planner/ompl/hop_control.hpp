#pragma once
/// \file hop_control.hpp
/// Hops as OMPL controls, so that OMPL's control planners (RRT, KPIECE1, SST, EST, PDST)
/// run on the stance graph: a control names a robot and the site it hops to; the propagator
/// performs the hop (one propagation step is one hop); the sampler offers, for a given stance,
/// hop_at_once robots allowed to move and one candidate landing site for each.

#include <cstdint>

#include <ompl/control/ControlSampler.h>
#include <ompl/control/ControlSpace.h>
#include <ompl/control/StatePropagator.h>

#include "cliffhop/planner/ompl/stance_state_space.hpp"

namespace cliffhop::planner::ompl_climb {

/// Hops of hop_at_once robots together: (robot, landing site) pairs; none is the null
/// control (stay).
class HopControlSpace final : public ompl::control::ControlSpace {
 public:
  class ControlType final : public ompl::control::Control {
   public:
    int count{0};                                         ///< robots hopping
    std::array<int, kMaxStanceRobots> robots{};           ///< 0-based
    std::array<std::uint32_t, kMaxStanceRobots> sites{};  ///< where each lands
  };

  explicit HopControlSpace(const std::shared_ptr<StanceStateSpace>& space);

  [[nodiscard]] unsigned int getDimension() const override { return 2; }
  [[nodiscard]] ompl::control::Control* allocControl() const override;
  void freeControl(ompl::control::Control* control) const override;
  void copyControl(ompl::control::Control* destination,
                   const ompl::control::Control* source) const override;
  [[nodiscard]] bool equalControls(const ompl::control::Control* a,
                                   const ompl::control::Control* b) const override;
  void nullControl(ompl::control::Control* control) const override;
  [[nodiscard]] ompl::control::ControlSamplerPtr allocDefaultControlSampler() const override;
  void printControl(const ompl::control::Control* control, std::ostream& out) const override;
  [[nodiscard]] unsigned int getSerializationLength() const override;
  void serialize(void* serialization, const ompl::control::Control* control) const override;
  void deserialize(ompl::control::Control* control, const void* serialization) const override;

  [[nodiscard]] const StanceStateSpace& stances() const { return *stances_; }

 private:
  const StanceStateSpace* stances_;
};

/// Offers a random allowed move from a stance: hop_at_once distinct movers
/// (ClimbProblem::movers) and, for each, one of its candidate sites
/// (ClimbProblem::candidates), uniformly.
class HopControlSampler final : public ompl::control::ControlSampler {
 public:
  explicit HopControlSampler(const HopControlSpace* space);
  /// Without a state there is no hop to offer: the null control.
  void sample(ompl::control::Control* control) override;
  void sample(ompl::control::Control* control, const ompl::base::State* state) override;
  void sampleNext(ompl::control::Control* control, const ompl::control::Control* previous,
                  const ompl::base::State* state) override;

 private:
  const HopControlSpace* hops_;
  std::vector<HopCandidate> candidates_;
};

/// Performs a hop: the result is the stance with the control's robot on its site, marked
/// refused when the hop may not be made from that stance (the motion validator's verdict), so
/// that the validity checker rejects it.
class HopPropagator final : public ompl::control::StatePropagator {
 public:
  explicit HopPropagator(const ompl::control::SpaceInformationPtr& si);
  void propagate(const ompl::base::State* state, const ompl::control::Control* control,
                 double duration, ompl::base::State* result) const override;
  [[nodiscard]] bool canPropagateBackward() const override { return false; }
};

}  // namespace cliffhop::planner::ompl_climb
