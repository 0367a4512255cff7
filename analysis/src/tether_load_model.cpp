#include "cliffhop/analysis/tether_load_model.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/formation/formation_params.hpp"

namespace cliffhop::analysis {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxRobots = 8;

}  // namespace

const char* toString(GripDirections g) noexcept {
  switch (g) {
    case GripDirections::kIsotropic:
      return "isotropic";
    case GripDirections::kHooks:
      return "hooks";
  }
  return "?";
}

TetherLoadModel::TetherLoadModel(Kind kind, const planner::Scenario& scenario,
                                 const TetherLoadOptions& options)
    : kind_(kind),
      mass_(scenario.robot.mass),
      gravity_(scenario.body.surface_gravity),
      options_(options) {
  if (!(std::isfinite(mass_) && mass_ > 0.0)) {
    throw InputError("must be > 0 kg, got " + formatNumber(mass_), "robot.mass_kg");
  }
  if (!(std::isfinite(gravity_) && gravity_ > 0.0)) {
    throw InputError("must be > 0 m/s^2, got " + formatNumber(gravity_),
                     "body.surface_gravity_m_s2");
  }
  const double f = scenario.microspines.pull_off_fraction;
  unit_grip_ = {1.0, f,
                options.grip == GripDirections::kHooks ? scenario.microspines.friction.lo
                                                       : formation::GripCapacity::kInf};
  options_.catch_options.unit_grip = unit_grip_;
  if (!(unit_grip_.pull_off > 0.0)) {
    // No pull-off at all: any outward load is infinite; the catch's check wants > 0.
    options_.catch_options.unit_grip.pull_off = std::numeric_limits<double>::min();
  }
  options_.catch_options.validate();
  formations_.resize(kMaxRobots + 1);
  for (int n = 2; n <= kMaxRobots; ++n) {
    Formation& fm = formations_[static_cast<std::size_t>(n)];
    try {
      std::vector<Eigen::Vector3d> positions =
          n == scenario.formation.robots && !scenario.formation.positions.empty()
              ? scenario.formation.positions
              : formation::FormationParams::defaultPositions(n);
      fm.network.emplace(scenario.tethers, std::move(positions));
    } catch (const InputError& e) {
      fm.error = "has no tether network of " + std::to_string(n) +
                 " robots: " + (e.key().empty() ? "" : "'" + e.key() + "' ") + e.detail();
    }
  }
}

const formation::TetherNetwork& TetherLoadModel::network(int robots) const {
  if (robots < 2 || robots > kMaxRobots) {
    throw InputError("must be in 2-8, got " + std::to_string(robots), "robots");
  }
  const Formation& fm = formations_[static_cast<std::size_t>(robots)];
  if (!fm.network) throw InputError("the scenario " + fm.error, "robots");
  return *fm.network;
}

std::vector<double> TetherLoadModel::anchorLoads(int robots, formation::RobotMask failing) const {
  const formation::TetherNetwork& net = network(robots);
  const formation::RobotMask all = formation::allRobots(robots);
  const formation::RobotMask anchored = all & ~failing;
  std::vector<double> loads;
  if (kind_ == Kind::kStatic) {
    const formation::StaticsSolution s =
        formation::solveStatics(net, anchored, mass_, gravity_, options_.statics);
    if (s.status == formation::StaticsStatus::kNotConverged) {
      throw std::runtime_error("tether statics did not converge for failing set " +
                               std::to_string(failing) + " of " + std::to_string(robots) +
                               " robots (residual " + formatNumber(s.residual) + " N)");
    }
    const bool stop = s.status == formation::StaticsStatus::kOverStretched;
    for (int r = 0; r < robots; ++r) {
      if (!formation::contains(anchored, r)) continue;
      loads.push_back(stop ? kInf
                           : unit_grip_.utilisation(s.wall_forces[static_cast<std::size_t>(r)]));
    }
    return loads;
  }
  const formation::CatchResult c =
      formation::simulateCatch(net, failing, mass_, gravity_, options_.catch_options);
  if (c.status == formation::CatchStatus::kIntegrationFailed) {
    throw std::runtime_error("the catch of failing set " + std::to_string(failing) + " of " +
                             std::to_string(robots) + " robots could not be integrated");
  }
  const bool stop = c.status == formation::CatchStatus::kTetherAtStop;
  for (int r = 0; r < robots; ++r) {
    if (!formation::contains(anchored, r)) continue;
    loads.push_back(stop ? kInf : c.peak_load[static_cast<std::size_t>(r)]);
  }
  return loads;
}

std::unique_ptr<LoadModel> makeTetherLoadModel(std::string_view name,
                                               const planner::Scenario& scenario,
                                               const TetherLoadOptions& options) {
  if (name == "tethered") {
    return std::make_unique<TetherLoadModel>(TetherLoadModel::Kind::kStatic, scenario, options);
  }
  if (name == "dynamic") {
    return std::make_unique<TetherLoadModel>(TetherLoadModel::Kind::kDynamic, scenario, options);
  }
  throw InputError("must be tethered or dynamic, got '" + std::string(name) + "'", "model");
}

}  // namespace cliffhop::analysis
