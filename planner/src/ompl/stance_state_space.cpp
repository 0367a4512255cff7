#include "cliffhop/planner/ompl/stance_state_space.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <ostream>

#include <ompl/util/RandomNumbers.h>

namespace cliffhop::planner::ompl_climb {

namespace ob = ompl::base;

namespace {
const StanceStateSpace::StateType* st(const ob::State* s) {
  return static_cast<const StanceStateSpace::StateType*>(s);
}
StanceStateSpace::StateType* st(ob::State* s) {
  return static_cast<StanceStateSpace::StateType*>(s);
}
}  // namespace

StanceStateSpace::StanceStateSpace(std::shared_ptr<const ClimbProblem> problem)
    : problem_(std::move(problem)) {
  setName("Stance" + getName());
  type_ = ob::STATE_SPACE_TYPE_COUNT + 1;  // a space of our own
  // Over the band of the wall the search keeps to.
  const auto& [lo, hi] = problem_->bandBox();
  extent_ = robots() * std::max((hi - lo).norm(), 1e-3);
}

std::span<const std::uint32_t> StanceStateSpace::stance(const ob::State* state) const {
  return {st(state)->sites.data(), static_cast<std::size_t>(robots())};
}

void StanceStateSpace::set(ob::State* state, std::span<const std::uint32_t> sites) const {
  std::copy(sites.begin(), sites.end(), st(state)->sites.begin());
  st(state)->refused = false;
}

unsigned int StanceStateSpace::getDimension() const { return static_cast<unsigned int>(robots()); }

double StanceStateSpace::getMaximumExtent() const { return extent_; }

double StanceStateSpace::getMeasure() const {
  return std::pow(static_cast<double>(problem_->sites().size()), robots());
}

void StanceStateSpace::enforceBounds(ob::State* /*state*/) const {}

bool StanceStateSpace::satisfiesBounds(const ob::State* state) const {
  for (std::uint32_t s : stance(state)) {
    if (s >= problem_->sites().size()) return false;
  }
  return true;
}

void StanceStateSpace::copyState(ob::State* destination, const ob::State* source) const {
  st(destination)->sites = st(source)->sites;
  st(destination)->refused = st(source)->refused;
}

unsigned int StanceStateSpace::getSerializationLength() const {
  return static_cast<unsigned int>(sizeof(std::uint32_t)) * static_cast<unsigned int>(robots()) +
         1U;
}

void StanceStateSpace::serialize(void* serialization, const ob::State* state) const {
  auto* out = static_cast<unsigned char*>(serialization);
  std::memcpy(out, st(state)->sites.data(),
              sizeof(std::uint32_t) * static_cast<std::size_t>(robots()));
  out[sizeof(std::uint32_t) * static_cast<std::size_t>(robots())] = st(state)->refused ? 1 : 0;
}

void StanceStateSpace::deserialize(ob::State* state, const void* serialization) const {
  const auto* in = static_cast<const unsigned char*>(serialization);
  std::memcpy(st(state)->sites.data(), in,
              sizeof(std::uint32_t) * static_cast<std::size_t>(robots()));
  st(state)->refused = in[sizeof(std::uint32_t) * static_cast<std::size_t>(robots())] != 0;
}

double StanceStateSpace::distance(const ob::State* a, const ob::State* b) const {
  const SiteSource& sites = problem_->sites();
  double d = 0.0;
  for (int r = 0; r < robots(); ++r) {
    const auto i = static_cast<std::size_t>(r);
    d += (sites.site(st(a)->sites[i]).position - sites.site(st(b)->sites[i]).position).norm();
  }
  return d;
}

bool StanceStateSpace::equalStates(const ob::State* a, const ob::State* b) const {
  return st(a)->refused == st(b)->refused &&
         std::equal(st(a)->sites.begin(), st(a)->sites.begin() + robots(), st(b)->sites.begin());
}

void StanceStateSpace::interpolate(const ob::State* from, const ob::State* to, double t,
                                   ob::State* state) const {
  copyState(state, t < 1.0 ? from : to);
}

ob::StateSamplerPtr StanceStateSpace::allocDefaultStateSampler() const {
  return std::make_shared<StanceSampler>(this);
}

ob::State* StanceStateSpace::allocState() const { return new StateType(); }

void StanceStateSpace::freeState(ob::State* state) const {
  // OMPL's allocState/freeState contract hands us back the raw pointer allocState made.
  const std::unique_ptr<StateType> owned(st(state));
}

void StanceStateSpace::printState(const ob::State* state, std::ostream& out) const {
  out << "stance [";
  for (int r = 0; r < robots(); ++r)
    out << (r ? " " : "") << st(state)->sites[static_cast<std::size_t>(r)];
  out << "]" << (st(state)->refused ? " refused" : "") << "\n";
}

void StanceStateSpace::registerProjections() {
  registerDefaultProjection(std::make_shared<StanceProjection>(this));
}

StanceSampler::StanceSampler(const StanceStateSpace* space)
    : ob::StateSampler(space), space_(space) {
  const ClimbProblem& p = space->problem();
  const SiteSource& sites = p.sites();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::uint32_t s : p.start()) mean += sites.site(s).position;
  mean /= static_cast<double>(p.robots());
  double lowest = std::numeric_limits<double>::infinity();
  for (std::uint32_t s : p.start()) lowest = std::min(lowest, sites.site(s).position.z());
  for (std::uint32_t s : p.start()) {
    Eigen::Vector3d o = sites.site(s).position - mean;
    o.z() = sites.site(s).position.z() - lowest;  // heights above the lowest
    offsets_.push_back(o);
  }
  const auto& [lo, hi] = p.bandBox();
  x_min_ = lo.x();
  x_max_ = hi.x();
  z_min_ = lo.z();
  z_max_ = hi.z();
  // Only the wall between the start and the goal matters.
  const double reach = p.goal().isPlace() ? p.goal().radius_m : 0.0;
  z_min_ = std::max(z_min_, std::min(p.startZ(), p.goalZ() - reach) - 1.0);
  z_max_ = std::min(z_max_, std::max(p.startZ(), p.goalZ() + reach) + 1.0);
}

void StanceSampler::layoutAt(double x, double z, ob::State* state) {
  const ClimbProblem& p = space_->problem();
  const SiteSource& sites = p.sites();
  auto* s = static_cast<StanceStateSpace::StateType*>(state);
  s->refused = false;
  for (int r = 0; r < p.robots(); ++r) {
    const Eigen::Vector3d& o = offsets_[static_cast<std::size_t>(r)];
    const Eigen::Vector3d want{x + o.x(), o.y(), z + o.z()};
    const auto site = sites.nearestUsable(want, 1.0);
    s->sites[static_cast<std::size_t>(r)] =
        site ? *site
             : static_cast<std::uint32_t>(rng_.uniformInt(0, static_cast<int>(sites.size()) - 1));
  }
}

void StanceSampler::sampleUniform(ob::State* state) {
  layoutAt(rng_.uniformReal(x_min_, x_max_), rng_.uniformReal(z_min_, z_max_), state);
}

void StanceSampler::sampleUniformNear(ob::State* state, const ob::State* near, double distance) {
  const ClimbProblem& p = space_->problem();
  const SiteSource& sites = p.sites();
  const auto* n = static_cast<const StanceStateSpace::StateType*>(near);
  auto* s = static_cast<StanceStateSpace::StateType*>(state);
  s->refused = false;
  const double per_robot = distance / p.robots();
  for (int r = 0; r < p.robots(); ++r) {
    const auto i = static_cast<std::size_t>(r);
    const Eigen::Vector3d c = sites.site(n->sites[i]).position;
    const Eigen::Vector3d want{c.x() + rng_.uniformReal(-per_robot, per_robot), c.y(),
                               c.z() + rng_.uniformReal(-per_robot, per_robot)};
    s->sites[i] = sites.nearestUsable(want, std::max(per_robot, 0.2)).value_or(n->sites[i]);
  }
}

void StanceSampler::sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) {
  sampleUniformNear(state, mean, 2.0 * std_dev);
}

StanceProjection::StanceProjection(const StanceStateSpace* space)
    : ob::ProjectionEvaluator(space), space_(space) {}

void StanceProjection::defaultCellSizes() { cellSizes_ = {0.5, 0.5}; }

void StanceProjection::project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> out) const {
  const SiteSource& sites = space_->problem().sites();
  double x = 0.0, z = 0.0;
  for (std::uint32_t s : space_->stance(state)) {
    x += sites.site(s).position.x();
    z += sites.site(s).position.z();
  }
  out(0) = x / space_->robots();
  out(1) = z / space_->robots();
}

}  // namespace cliffhop::planner::ompl_climb
