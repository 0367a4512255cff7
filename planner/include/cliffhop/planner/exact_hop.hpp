#pragma once
/// \file exact_hop.hpp
/// A planned hop solved exactly: the search and the fixed gait choose where a robot hops, this
/// optimises the hop (Ipopt, with the terrain's clearance and the tethers held slack, at full
/// thrust or else throttled; NLopt's shooting where Ipopt does not converge; Ipopt for longer
/// where neither has) at the robot's mass and makes it a hop of the plan, with its thrust
/// profile; and the path the robot flies it on, to check that its tethers stay slack on the way.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/formation/tether_params.hpp"
#include "cliffhop/hop/hop_optimizer.hpp"
#include "cliffhop/planner/plan.hpp"
#include "cliffhop/planner/scenario.hpp"
#include "cliffhop/planner/site_source.hpp"

namespace cliffhop::planner {

/// Iterations of one Ipopt solve of a hop between sites: a converging hop takes 3 to 40 about
/// rough rock (measured over the 750 hops of the default cliff's climb), a stalling one
/// hundreds. The simulation's correction hops give up at the same count.
constexpr int kExactHopIpoptIterations = 60;

/// Iterations of the last Ipopt solve of a hop that neither it nor the shooting made at first.
/// On Phobos, where the burns are impulses (thrust 900 times the weight) and the least-
/// propellant hop over rough rock is held near its chord by its tethers, Ipopt converges on a
/// fifth of the hops only after 60 to 2000 iterations, and the shooting on few of them; 300
/// plan the suite's Phobos cliff (docs/hop-optimisation.md). Spent only where both have
/// failed: on Mars it is rarely reached.
constexpr int kPatientHopIpoptIterations = 300;

/// The Ipopt options of a hop between sites (the planner's exact hops, the simulation's
/// corrections and re-solves): at most kExactHopIpoptIterations iterations per solve, and at
/// most 5 of Ipopt's restoration phase per restoration (max_resto_iter). A hop between sites
/// that enters restoration is mostly one no full-thrust burn makes, which the throttled
/// fallback (HopOptimizerOptions::throttle_fallback) then solves: the restoration limit takes
/// 14 % off the iterations of those failures (measured over the default cliff's climb).
[[nodiscard]] hop::HopOptimizerOptions exactHopOptions();

/// The hop of \p scenario's robot from \p start_W to \p target_W (robot centres, frame W [m])
/// at take-off mass \p mass [kg] (0: the robot's), under the body's gravity and landing no
/// faster than its spines take: the one place a hop request is made from a scenario. The
/// terrain's clearance is the caller's (none: the plane y = 0).
[[nodiscard]] hop::HopRequest scenarioHop(const Scenario& scenario, const Eigen::Vector3d& start_W,
                                          const Eigen::Vector3d& target_W, double mass = 0.0);

/// Why solveExactHop made no hop.
enum class HopRefusal {
  none,               ///< the hop was made
  unsolved,           ///< no optimiser found the hop
  out_of_propellant,  ///< the hop needs more propellant than the robot has left
};

/// Spacing of the points of a hop's flown path (solveExactHop's \p flown_path) [s]: 3 to 6 cm
/// apart at the 1.5 to 3 m/s of a hop.
inline constexpr double kFlownPathInterval = 0.02;

/// How much nearer its tethers' far ends than the flown-path check allows the optimisers keep
/// a robot (tethersHeldSlack) [m]: they hold it at their nodes and samples, the arc between
/// them and the landing guidance's corrections take it a few centimetres farther.
inline constexpr double kReachMargin = 0.03;

/// Robot \p robot (0-based) hopping from site \p from to site \p to at take-off mass \p mass
/// [kg], starting at \p start_time [s]. Nothing, with \p why set (and \p refusal, when
/// given), when the hop cannot be made or needs more propellant than the robot has left.
/// \p flown_path, when given, gets the robot's centre every kFlownPathInterval s from take-off,
/// and at touchdown, as `cliffhop simulate` flies the hop by default, alone: the profile in the
/// 6-DOF model, the PD loop steering the engine within the wheels' limits and the landing
/// guidance correcting it (hop_replay.hpp, guided). Empty when that flight fails. Both
/// optimisers keep the robot within \p reach of the tethers' far ends (tethersHeldSlack).
[[nodiscard]] std::optional<PlannedHop> solveExactHop(
    const Scenario& scenario, const SiteSource& sites, int robot, std::uint32_t from,
    std::uint32_t to, double mass, double start_time, std::string& why,
    HopRefusal* refusal = nullptr, std::vector<Eigen::Vector3d>* flown_path = nullptr,
    std::span<const hop::TetherReach> reach = {});

/// How far the tethers of \p robot (0-based), one of \p movers, let it fly while they all
/// stay slack, the others gripping at \p centres (robot centres [m], robot r at index r): within
/// \p reach [m] of each gripping robot it is tied to and, when it is tied to the hub, within
/// \p reach of the centre of the smallest ball round the gripping robots tied to the hub, where
/// the hub can stay. What it leaves out of tautAlongFlights' rule is the hub's freedom to move
/// within that ball, and tethers to other movers. Empty when no tether of a gripping robot
/// holds it.
[[nodiscard]] std::vector<hop::TetherReach> tethersHeldSlack(
    const formation::TetherParams& tethers, std::span<const Eigen::Vector3d> centres,
    std::span<const int> movers, int robot, double reach);

/// Where flying robots take one of their tethers taut (tautAlongFlights).
struct TautFlight {
  /// The flying robot whose tethers they are (0-based).
  int robot{0};
  /// How long its tethers must be to stay slack there (formation::slackSpan) [m].
  double span{0.0};
  /// When, since take-off [s].
  double time{0.0};
};

/// Whether the robots \p movers (0-based) can fly \p paths with their tethers slack: the
/// others grip at \p centres (robot centres [m], robot r at index r; the movers' entries are
/// where they take off), \p paths holds each mover's centre every \p interval s from take-off
/// (a path that has ended holds its last point). A mover's tethers are those it ends and, when
/// it is tied to the hub, every tether of the hub: they can all be slack while the robots tied
/// to each other are within \p reach [m] and those tied to the hub fit in a ball of radius
/// \p reach. A tether between two gripping robots is not looked at (the stance's statics hold
/// it). Nothing when every mover's tethers stay within reach; else the mover, the place and
/// the time where they need the most length.
[[nodiscard]] std::optional<TautFlight> tautAlongFlights(
    const formation::TetherParams& tethers, std::vector<Eigen::Vector3d> centres,
    std::span<const int> movers, std::span<const std::vector<Eigen::Vector3d>> paths,
    double interval, double reach);

}  // namespace cliffhop::planner
