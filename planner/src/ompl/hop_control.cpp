#include "cliffhop/planner/ompl/hop_control.hpp"

#include <algorithm>
#include <cstring>
#include <memory>
#include <ostream>

#include <ompl/control/SpaceInformation.h>

namespace cliffhop::planner::ompl_climb {

namespace oc = ompl::control;
namespace ob = ompl::base;

namespace {
using Hop = HopControlSpace::ControlType;
const Hop* hopOf(const oc::Control* c) { return static_cast<const Hop*>(c); }
Hop* hopOf(oc::Control* c) { return static_cast<Hop*>(c); }
}  // namespace

HopControlSpace::HopControlSpace(const std::shared_ptr<StanceStateSpace>& space)
    : oc::ControlSpace(space), stances_(space.get()) {
  setName("Hop" + getName());
}

oc::Control* HopControlSpace::allocControl() const { return new Hop(); }

void HopControlSpace::freeControl(oc::Control* control) const {
  // OMPL's allocControl/freeControl contract hands us back the raw pointer allocControl made.
  const std::unique_ptr<Hop> owned(hopOf(control));
}

void HopControlSpace::copyControl(oc::Control* destination, const oc::Control* source) const {
  hopOf(destination)->count = hopOf(source)->count;
  hopOf(destination)->robots = hopOf(source)->robots;
  hopOf(destination)->sites = hopOf(source)->sites;
}

bool HopControlSpace::equalControls(const oc::Control* a, const oc::Control* b) const {
  const Hop& x = *hopOf(a);
  const Hop& y = *hopOf(b);
  if (x.count != y.count) return false;
  for (int k = 0; k < x.count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (x.robots[i] != y.robots[i] || x.sites[i] != y.sites[i]) return false;
  }
  return true;
}

void HopControlSpace::nullControl(oc::Control* control) const { hopOf(control)->count = 0; }

oc::ControlSamplerPtr HopControlSpace::allocDefaultControlSampler() const {
  return std::make_shared<HopControlSampler>(this);
}

void HopControlSpace::printControl(const oc::Control* control, std::ostream& out) const {
  const Hop& h = *hopOf(control);
  out << "hop";
  if (h.count == 0) out << " (none)";
  for (int k = 0; k < h.count; ++k) {
    out << " robot " << h.robots[static_cast<std::size_t>(k)] + 1 << " -> site "
        << h.sites[static_cast<std::size_t>(k)];
  }
  out << "\n";
}

// Serialised as count, then count (robot, site) pairs of 32-bit integers.
unsigned int HopControlSpace::getSerializationLength() const {
  return static_cast<unsigned int>(sizeof(std::int32_t) * (1 + 2 * kMaxStanceRobots));
}

void HopControlSpace::serialize(void* serialization, const oc::Control* control) const {
  const Hop& h = *hopOf(control);
  std::array<std::int32_t, 1 + 2 * kMaxStanceRobots> buf{};
  buf[0] = h.count;
  for (std::size_t k = 0; k < static_cast<std::size_t>(h.count); ++k) {
    buf[1 + 2 * k] = h.robots[k];
    buf[2 + 2 * k] = static_cast<std::int32_t>(h.sites[k]);
  }
  std::memcpy(serialization, buf.data(), sizeof(buf));
}

void HopControlSpace::deserialize(oc::Control* control, const void* serialization) const {
  std::array<std::int32_t, 1 + 2 * kMaxStanceRobots> buf{};
  std::memcpy(buf.data(), serialization, sizeof(buf));
  Hop& h = *hopOf(control);
  h.count = std::clamp(buf[0], 0, kMaxStanceRobots);
  for (std::size_t k = 0; k < static_cast<std::size_t>(h.count); ++k) {
    h.robots[k] = buf[1 + 2 * k];
    h.sites[k] = static_cast<std::uint32_t>(buf[2 + 2 * k]);
  }
}

HopControlSampler::HopControlSampler(const HopControlSpace* space)
    : oc::ControlSampler(space), hops_(space) {}

void HopControlSampler::sample(oc::Control* control) { hopOf(control)->count = 0; }

void HopControlSampler::sample(oc::Control* control, const ob::State* state) {
  const StanceStateSpace& space = hops_->stances();
  const ClimbProblem& p = space.problem();
  const std::span<const std::uint32_t> stance = space.stance(state);
  std::vector<int> movers = p.movers(stance);
  Hop& h = *hopOf(control);
  h.count = 0;
  const int want = p.rules().hop_at_once;
  if (static_cast<int>(movers.size()) < want) return;
  // hop_at_once distinct movers, uniformly (a partial Fisher-Yates shuffle).
  for (int k = 0; k < want; ++k) {
    const int j = rng_.uniformInt(k, static_cast<int>(movers.size()) - 1);
    std::swap(movers[static_cast<std::size_t>(k)], movers[static_cast<std::size_t>(j)]);
  }
  for (int k = 0; k < want; ++k) {
    const int robot = movers[static_cast<std::size_t>(k)];
    p.candidates(stance, robot, 1.0, candidates_);
    if (candidates_.empty()) {
      h.count = 0;
      return;
    }
    const int pick = rng_.uniformInt(0, static_cast<int>(candidates_.size()) - 1);
    h.robots[static_cast<std::size_t>(k)] = robot;
    h.sites[static_cast<std::size_t>(k)] = candidates_[static_cast<std::size_t>(pick)].site;
    h.count = k + 1;
  }
}

void HopControlSampler::sampleNext(oc::Control* control, const oc::Control* /*previous*/,
                                   const ob::State* state) {
  sample(control, state);
}

HopPropagator::HopPropagator(const oc::SpaceInformationPtr& si) : oc::StatePropagator(si) {}

void HopPropagator::propagate(const ob::State* state, const oc::Control* control,
                              double /*duration*/, ob::State* result) const {
  const auto* space = si_->getStateSpace()->as<StanceStateSpace>();
  const Hop& h = *hopOf(control);
  StanceStateSpace::StateType next;  // state and result may be the same
  space->copyState(&next, state);
  for (int k = 0; k < h.count; ++k) {
    next.sites[static_cast<std::size_t>(h.robots[static_cast<std::size_t>(k)])] =
        h.sites[static_cast<std::size_t>(k)];
  }
  next.refused = h.count > 0 && !si_->checkMotion(state, &next);
  space->copyState(result, &next);
}

}  // namespace cliffhop::planner::ompl_climb
