#include "cliffhop/planner/stance_checker.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <utility>

#include "cliffhop/core/format.hpp"
#include "cliffhop/formation/tether_catch.hpp"
#include "cliffhop/formation/tether_statics.hpp"

namespace cliffhop::planner {

const char* toString(StanceCode code) noexcept {
  switch (code) {
    case StanceCode::kValid:
      return "valid";
    case StanceCode::kUnusableSite:
      return "unusable_site";
    case StanceCode::kRobotsOverlap:
      return "robots_overlap";
    case StanceCode::kTetherOverStretched:
      return "tether_over_stretched";
    case StanceCode::kEquilibriumOverStretched:
      return "equilibrium_over_stretched";
    case StanceCode::kStaticsFailed:
      return "statics_failed";
    case StanceCode::kAnchorOverloaded:
      return "anchor_overloaded";
    case StanceCode::kContingencyAnchorOverloaded:
      return "contingency_anchor_overloaded";
    case StanceCode::kContingencyOverStretched:
      return "contingency_over_stretched";
    case StanceCode::kContingencyNoEquilibrium:
      return "contingency_no_equilibrium";
    case StanceCode::kCatchFailed:
      return "catch_failed";
    case StanceCode::kCatchAnchorOverloaded:
      return "catch_anchor_overloaded";
  }
  return "valid";
}

const char* describe(StanceCode code) noexcept {
  switch (code) {
    case StanceCode::kValid:
      return "a valid stance";
    case StanceCode::kUnusableSite:
      return "a robot on a site it cannot grip";
    case StanceCode::kRobotsOverlap:
      return "two robots overlapping";
    case StanceCode::kTetherOverStretched:
      return "two robots farther apart than their tether reaches (tethers.max_length_m)";
    case StanceCode::kEquilibriumOverStretched:
      return "a tether stretched beyond tethers.max_length_m in equilibrium";
    case StanceCode::kStaticsFailed:
      return "no equilibrium of the formation found";
    case StanceCode::kAnchorOverloaded:
      return "a grip overloaded in equilibrium";
    case StanceCode::kContingencyAnchorOverloaded:
      return "a grip that lets go if the hopping robots fail to grip";
    case StanceCode::kContingencyOverStretched:
      return "a tether stretched beyond tethers.max_length_m if the hopping robots fail to grip";
    case StanceCode::kContingencyNoEquilibrium:
      return "no equilibrium if the hopping robots fail to grip";
    case StanceCode::kCatchFailed:
      return "a fall the tethers do not catch";
    case StanceCode::kCatchAnchorOverloaded:
      return "a grip pulled off by the snatch of a fall";
  }
  return "a valid stance";
}

namespace {

// "the tether from the hub to robot 2", "the tether between robots 1 and 3".
std::string tetherName(const std::array<int, 2>& e) {
  if (e[0] == 0 || e[1] == 0)
    return "the tether from the hub to robot " + std::to_string(e[0] + e[1]);
  return "the tether between robots " + std::to_string(e[0]) + " and " + std::to_string(e[1]);
}

StanceVerdict rejected(StanceCode code, std::string reason) {
  StanceVerdict v;
  v.code = code;
  v.reason = std::move(reason);
  return v;
}

}  // namespace

StanceChecker::StanceChecker(const Scenario& scenario, const SiteSource& sites,
                             StanceOptions options)
    : scenario_(scenario), sites_(sites), options_(options) {}

std::vector<Eigen::Vector3d> StanceChecker::centres(std::span<const std::uint32_t> stance) const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(stance.size());
  for (std::uint32_t s : stance) out.push_back(sites_.robotCentre(s, scenario_.robot.radius()));
  return out;
}

StanceVerdict StanceChecker::check(std::span<const std::uint32_t> stance, double mass,
                                   formation::RobotMask hopping) const {
  const int n = static_cast<int>(stance.size());
  const double g = scenario_.body.surface_gravity;
  for (int r = 0; r < n; ++r) {
    if (!sites_.site(stance[static_cast<std::size_t>(r)]).usable) {
      return rejected(StanceCode::kUnusableSite,
                      "robot " + std::to_string(r + 1) + " is on an unusable site");
    }
  }
  std::vector<Eigen::Vector3d> pos = centres(stance);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if ((pos[static_cast<std::size_t>(a)] - pos[static_cast<std::size_t>(b)]).norm() <
          scenario_.robot.diameter) {
        return rejected(StanceCode::kRobotsOverlap, "robots " + std::to_string(a + 1) + " and " +
                                                        std::to_string(b + 1) + " overlap");
      }
    }
  }
  // A stance that stretches a robot-to-robot tether beyond its stop is not a stance.
  // The scenario's tethers were checked when it was made: only the stance can be wrong here.
  const formation::StanceNetwork at = formation::TetherNetwork::atStance(scenario_.tethers, pos);
  if (at.stretched) {
    return rejected(StanceCode::kTetherOverStretched, "tethers: " + at.stretched->describe());
  }
  const formation::TetherNetwork& net = *at.network;
  std::vector<formation::GripCapacity> grips;
  grips.reserve(stance.size());
  for (std::uint32_t s : stance) grips.push_back(sites_.site(s).grip);

  const formation::StaticsSolution eq =
      formation::solveStatics(net, formation::allRobots(n), mass, g);
  if (eq.status == formation::StaticsStatus::kOverStretched && !eq.over_stretched.empty()) {
    const std::array<int, 2>& e = net.edges()[eq.over_stretched.front()];
    const double length =
        (eq.nodes[static_cast<std::size_t>(e[0])] - eq.nodes[static_cast<std::size_t>(e[1])])
            .norm();
    return rejected(StanceCode::kEquilibriumOverStretched,
                    "in equilibrium " + tetherName(e) + " is " + formatNumber(length, 4) +
                        " m long, beyond tethers.max_length_m (" +
                        formatNumber(scenario_.tethers.max_length) + " m)");
  }
  if (eq.status != formation::StaticsStatus::kConverged) {
    return rejected(eq.status == formation::StaticsStatus::kOverStretched
                        ? StanceCode::kEquilibriumOverStretched
                        : StanceCode::kStaticsFailed,
                    std::string("equilibrium: ") + formation::toString(eq.status));
  }
  StanceVerdict v;
  v.equilibrium_margin = std::numeric_limits<double>::infinity();
  for (int r = 0; r < n; ++r) {
    const double u =
        grips[static_cast<std::size_t>(r)].utilisation(eq.wall_forces[static_cast<std::size_t>(r)]);
    v.equilibrium_margin =
        std::min(v.equilibrium_margin, u > 0.0 ? 1.0 / u : std::numeric_limits<double>::infinity());
    if (u > 1.0) {
      v.code = StanceCode::kAnchorOverloaded;
      v.reason = "robot " + std::to_string(r + 1) +
                 "'s grip is overloaded in equilibrium: its load of " +
                 formatNumber(eq.wall_forces[static_cast<std::size_t>(r)].norm(), 4) + " N is " +
                 formatNumber(100.0 * u, 4) + " % of what it holds in that direction";
      return v;
    }
  }
  v.contingency_margin = std::numeric_limits<double>::infinity();
  if (hopping != 0) {
    const formation::CascadeResult c = formation::solveCascade(net, hopping, grips, mass, g);
    if (c.status != formation::CascadeStatus::kStable || !c.release_order.empty()) {
      v.code = !c.release_order.empty() ? StanceCode::kContingencyAnchorOverloaded
               : c.status == formation::CascadeStatus::kOverStretched
                   ? StanceCode::kContingencyOverStretched
                   : StanceCode::kContingencyNoEquilibrium;
      v.reason = std::string(kContingencyWords) + ", " +
                 (c.release_order.empty()
                      ? std::string(formation::toString(c.status))
                      : "robot " + std::to_string(c.release_order.front()) + " lets go");
      return v;
    }
    for (int r = 0; r < n; ++r) {
      if (formation::contains(hopping, r)) continue;
      const double u = c.utilisation[static_cast<std::size_t>(r)];
      v.contingency_margin = std::min(v.contingency_margin,
                                      u > 0.0 ? 1.0 / u : std::numeric_limits<double>::infinity());
    }
    if (options_.dynamic_catch) {
      const formation::CatchResult k = formation::simulateCatch(net, hopping, mass, g);
      if (k.status != formation::CatchStatus::kCaught) {
        v.code = StanceCode::kCatchFailed;
        v.reason = std::string("dynamic catch: ") + formation::toString(k.status);
        return v;
      }
      for (int r = 0; r < n; ++r) {
        if (formation::contains(hopping, r)) continue;
        const double u = grips[static_cast<std::size_t>(r)].utilisation(
            k.peak_wall_force[static_cast<std::size_t>(r)]);
        v.contingency_margin = std::min(
            v.contingency_margin, u > 0.0 ? 1.0 / u : std::numeric_limits<double>::infinity());
        if (u > 1.0) {
          v.code = StanceCode::kCatchAnchorOverloaded;
          v.reason = "dynamic catch: robot " + std::to_string(r + 1) + " is snatched off";
          return v;
        }
      }
    }
  }
  return v;
}

}  // namespace cliffhop::planner
