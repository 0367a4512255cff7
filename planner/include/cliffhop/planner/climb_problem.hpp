#pragma once
/// \file climb_problem.hpp
/// The climb as a search problem, without any planner in it: the grip sites, the hop cost
/// table, the stance rules, the goal, and the coarse route that tells which way is up on a
/// real cliff. The OMPL state space, validity checker, motion validator, control sampler and
/// objectives (planner/ompl/) are thin views of this one object, so every planner that runs on
/// them sees the same problem.
///
/// The coarse route (design notes, "Planning"): the wall is cut into square cells along x and
/// z; a cell without a usable grip site is impassable, the others cost their size times a
/// factor that grows with the share of their sites that do not hold; Dijkstra from the goal's
/// row gives every cell its distance to go. A site's distance to go, interpolated between
/// cell centres and never below its height under the goal, measures progress: on a flat wall
/// it is the height still to climb, around a slab it is the way round.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cliffhop/planner/climb_goal.hpp"
#include "cliffhop/planner/hop_cost_model.hpp"
#include "cliffhop/planner/scenario.hpp"
#include "cliffhop/planner/site_source.hpp"
#include "cliffhop/planner/stance_checker.hpp"

namespace cliffhop::planner {

/// Largest formation a stance state holds.
inline constexpr int kMaxStanceRobots = 8;

/// What a climb minimises; the weights of a mixture (all three may be non-zero).
struct SearchObjective {
  double propellant{1.0};  ///< weight of propellant [1/kg]
  double time{0.0};        ///< weight of time [1/s]
  double risk{0.0};        ///< weight of risk: -log P(the grip holds), summed over hops [-]
  /// Cost of one hop of \p cost landing on a site gripped with probability \p p_grip.
  [[nodiscard]] double of(const HopCost& cost, double p_grip) const;
  /// Name: "propellant", "time", "risk" or "weighted".
  [[nodiscard]] std::string name() const;
};

/// Arcs already screened (ClimbProblem::arcBow), by hopKey: 0 the chord clears, 1 or 2 an arc
/// bowed by half or all of arc_bulge, -1 none does, -2 the chord does not and the bows are not
/// yet tried. An open-addressed table of 9 bytes a slot, at most half full: a 254 m climb
/// screens a few hundred thousand arcs, which a node-based map holds in four times the memory.
/// Not thread-safe: one climb's searches use it one after another.
class ArcScreenCache {
 public:
  /// The level stored for \p key (a hopKey of two different sites), inserting \p fresh when
  /// there is none; the second member says whether it was inserted.
  std::pair<std::int8_t*, bool> findOrInsert(std::uint64_t key, std::int8_t fresh);
  [[nodiscard]] std::size_t size() const { return used_; }

 private:
  void grow();
  std::vector<std::uint64_t> keys_;  // 0: an empty slot (hopKey(0, 0) is no hop)
  std::vector<std::int8_t> levels_;
  std::size_t used_{0};
};

/// The rules of the climb's moves.
struct ClimbRules {
  double reach{1.8};            ///< farthest hop considered [m]
  double min_rise{0.3};         ///< least progress (distance to go gained) a hop must make [m]
  int candidates_per_robot{8};  ///< landing sites offered per robot and stance, best first
  /// Only the robots farthest from the goal may hop (a climbing formation keeps together).
  int lowest_robots{2};
  int hop_at_once{1};  ///< robots hopping together
  /// Interior points of the chord between a hop's end centres must clear the terrain by the
  /// robot's radius less this [m] (a screen: the exact hop then shapes the arc as it needs).
  double arc_allowance{0.02};
  /// Farthest a hop's arc may bow away from the rock, at its middle, to clear it [m]: the chord
  /// is tried, then arcs bowed by half this and by this along the ends' mean outward normal,
  /// once the search allows them (ClimbProblem::allowBowedArcs). 0: the chord only.
  double arc_bulge{0.3};
  double route_cell{1.0};  ///< cell size of the coarse route [m]
  /// The search keeps to the sites of a band of the wall: from this far below the lower of
  /// the start and the goal to this far above the higher [m]. At least the formation's
  /// greatest span (robots x tethers.max_length) plus a hop's reach is used, so no stance
  /// that reaches the goal is left out; more lets a route go round below the start or above
  /// the goal. The coarse route and the sites' distances to go cover the band alone, so a
  /// climb of 20 m up a kilometre of cliff costs what it costs on 300 m.
  double band_margin{20.0};
  /// Offer no landing site from which the robot could not hop on (one hop of look-ahead).
  bool look_ahead{true};
  /// Every tether must be able to stay slack while robots fly (the hop optimiser knows no
  /// tether pull; 1 cm taut pulls 1 N, which over a 1.5 s hop of a 3 kg robot moves its
  /// landing by decimetres): along the chords of the hops, the robots tied to the hub fit in a
  /// ball of the rest length plus this, and robots tied to each other lie within it [m].
  /// Negative: no such rule.
  double flight_slack{0.0};
  /// The same rule along the paths the robots fly, checked once each hop is solved exactly
  /// (solveExactHop's flown path: the 6-DOF model, the PD loop within the wheels' limits,
  /// guided to the site): a tether of a flying robot may reach this much farther along it than
  /// flight_slack lets it along the chords [m]. A hop that breaks it is planned round as one
  /// no solve makes (planClimb). A thrust that turns faster than the wheels follow takes the
  /// robot decimetres off its arc and snatches the robot at the tether's other end off its
  /// grip; an arc that comes into its site a centimetre past the chord pulls its neighbour by a
  /// few newtons (400 N/m tethers: 15 N at a landing 4 cm past), which the stance checked at
  /// the site never sees. Negative, or flight_slack negative: the flown paths are not checked.
  double flown_slack{0.0};
  /// Solve each hop with its tethers held slack along the way (tethersHeldSlack, to
  /// kReachMargin inside the flown-path rule): the optimisers then find the hop within reach,
  /// at some more propellant, that the rule would refuse when flown free. On Phobos the free
  /// least-propellant hops over rough rock loop metres off their chords. false: the hops fly
  /// free and the flown-path rule alone refuses them. Off when the flown paths are not checked.
  bool hold_tethers_slack{true};
  /// A hop refused for its flown path (flown_slack) takes with it the landings within this of
  /// its site from the same site [m]: flown the same way, they take the same tether taut, and
  /// found one exact solve and one search at a time they cost a repair each. 0: the hop alone.
  double flown_ban_radius{0.35};
  /// Hops the search must not take, (from site << 32) | to site, sorted: hops whose exact
  /// solve failed, for the search that plans round them.
  std::vector<std::uint64_t> banned_hops{};
  StanceOptions stance{};
  /// Which arcs between sites clear the rock, kept across the problems that share it: the
  /// searches of one climb, each from where the last was planned round a hop, screen the same
  /// arcs. Valid for one site source, robot radius, arc_allowance and arc_bulge; empty: each
  /// problem screens its own.
  std::shared_ptr<ArcScreenCache> arc_cache{};
};

/// The key of hop \p from -> \p to in ClimbRules::banned_hops.
[[nodiscard]] constexpr std::uint64_t hopKey(std::uint32_t from, std::uint32_t to) {
  return (std::uint64_t{from} << 32U) | to;
}

/// A landing site offered for one robot's hop from a stance.
struct HopCandidate {
  std::uint32_t site{0};
  HopCost cost{};
  double key{0.0};  ///< cost of the hop less the weighted progress it makes (smaller first)
};

/// Why a hop is refused when a tether of its robot would go taut on the way
/// (ClimbRules::flight_slack).
inline constexpr std::string_view kTautInFlight = "a tether would go taut in flight";

/// Counts of why moves were refused: where a search is stuck.
using RejectionLog = std::map<std::string, std::size_t>;

/// The climb of one scenario's formation on one set of sites, from a start stance to a goal
/// height. Holds references to \p scenario, \p sites and \p costs: they must outlive it.
class ClimbProblem {
 public:
  /// Throws InputError when the formation is larger than kMaxStanceRobots, the start stance
  /// names a site that does not exist, or a rule is out of range.
  ClimbProblem(const Scenario& scenario, const SiteSource& sites, const HopCostModel& costs,
               std::vector<std::uint32_t> start, const ClimbGoal& goal, ClimbRules rules = {},
               SearchObjective objective = {});
  /// The climb to \p goal_height [m] above the start.
  ClimbProblem(const Scenario& scenario, const SiteSource& sites, const HopCostModel& costs,
               std::vector<std::uint32_t> start, double goal_height, ClimbRules rules = {},
               SearchObjective objective = {})
      : ClimbProblem(scenario, sites, costs, std::move(start), ClimbGoal::ofHeight(goal_height),
                     rules, objective) {}

  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] const SiteSource& sites() const { return sites_; }
  [[nodiscard]] const HopCostModel& costs() const { return costs_; }
  [[nodiscard]] const ClimbRules& rules() const { return rules_; }
  [[nodiscard]] const SearchObjective& objective() const { return objective_; }
  [[nodiscard]] const std::vector<std::uint32_t>& start() const { return start_; }
  [[nodiscard]] int robots() const { return static_cast<int>(start_.size()); }
  [[nodiscard]] const ClimbGoal& goal() const { return goal_; }
  /// Height of the goal above the start's lowest site [m]: for a place, its centre's (which may
  /// be below the start).
  [[nodiscard]] double goalHeight() const { return goal_height_; }
  /// Height of the goal, frame W [m].
  [[nodiscard]] double goalZ() const { return goal_z_; }
  /// Height of the start's lowest site, frame W [m].
  [[nodiscard]] double startZ() const { return z0_; }
  /// The mass the statics and the cost table use: take-off mass, the heaviest [kg].
  [[nodiscard]] double mass() const { return scenario_.robot.mass; }

  /// Distance still to go from site \p i to the goal along the coarse route [m] (0 at or
  /// above the goal; very large where the route is cut off).
  [[nodiscard]] double toGo(std::uint32_t i) const;
  /// Largest distance to go over the robots of \p stance [m]: 0 means the goal is reached.
  [[nodiscard]] double stanceToGo(std::span<const std::uint32_t> stance) const;
  /// Admissible estimate of the objective still to pay from \p stance: the least cost per
  /// metre of the table times the distance every robot has to go.
  [[nodiscard]] double heuristic(std::span<const std::uint32_t> stance) const;
  /// Least objective cost per metre of progress of one robot [objective/m].
  [[nodiscard]] double costPerMetre() const { return per_metre_; }
  /// Height of the lowest robot of \p stance above the start [m].
  [[nodiscard]] double heightClimbed(std::span<const std::uint32_t> stance) const;

  /// The robots allowed to hop next from \p stance, farthest from the goal first: the
  /// lowest_robots of them, or with \p every all that have still to go (for a search that
  /// skips those with no move to make and takes the next).
  [[nodiscard]] std::vector<int> movers(std::span<const std::uint32_t> stance,
                                        bool every = false) const;
  /// Landing sites for robot \p robot's hop from \p stance: usable, within reach, making
  /// at least min_rise of progress, not overlapping another robot, costed by the table and
  /// with an arc that clears the terrain; the best candidates_per_robot of them, best first,
  /// ranked by cost less \p progress_weight times the progress (weighted A*'s view).
  void candidates(std::span<const std::uint32_t> stance, int robot, double progress_weight,
                  std::vector<HopCandidate>& out) const;
  /// The hop of robot \p robot from site \p from to site \p to, as the table costs it, when
  /// it is a move of the climb (within reach, costed, its arc clear); otherwise nothing and,
  /// when \p why is given, the reason.
  [[nodiscard]] std::optional<HopCost> hop(std::uint32_t from, std::uint32_t to,
                                           std::string* why = nullptr) const;
  /// Can every tether stay slack while the robots that differ between \p from and \p to fly
  /// the chords of their hops (ClimbRules::flight_slack)?
  [[nodiscard]] bool slackInFlight(std::span<const std::uint32_t> from,
                                   std::span<const std::uint32_t> to) const;
  /// Objective cost of a hop landing on site \p to.
  [[nodiscard]] double hopObjective(const HopCost& cost, std::uint32_t to) const;

  /// Is \p stance a valid stance to stand in (tethers, equilibrium)? Counts refusals.
  [[nodiscard]] StanceVerdict arrive(std::span<const std::uint32_t> stance) const;
  /// May the robots of \p hopping leave \p stance (contingency: they fail and hang)? Counts
  /// refusals; the last answer is cached.
  [[nodiscard]] StanceVerdict leave(std::span<const std::uint32_t> stance,
                                    formation::RobotMask hopping) const;

  /// Refusals so far, by reason.
  [[nodiscard]] const RejectionLog& rejections() const { return rejected_; }
  /// Count one refusal.
  void reject(const std::string& why) const { ++rejected_[why]; }
  /// Forget the refusals and the cache (a new run).
  void clearRejections() const;

  /// Ban the hops \p keys (hopKey) from here on, beside rules().banned_hops: hops a check of a
  /// search's committed path refused as it went (StanceSearchPlanner::setCommitCheck).
  void ban(std::span<const std::uint64_t> keys) const;

  /// Whether hops may take arcs bowed away from the rock (ClimbRules::arc_bulge) where the
  /// chord does not clear; off at first. A search turns them on where the chord-only moves
  /// leave it stuck: the exact hop follows a chord most reliably, and the robot flies it best.
  void allowBowedArcs(bool allow) const;
  [[nodiscard]] bool bowedArcs() const { return bowed_arcs_; }
  /// Whether bowing an arc can change anything: there is terrain to hit and arc_bulge > 0.
  [[nodiscard]] bool canBowArcs() const { return clearance_.has_value() && rules_.arc_bulge > 0.0; }

  /// Whether the coarse route has no way from \p stance to the goal: some robot's site lies
  /// in a cell that no chain of cells with usable sites joins to the goal's.
  [[nodiscard]] bool cutOff(std::span<const std::uint32_t> stance) const;
  /// The highest usable site, frame W [m], of the cells a chain of cells with usable sites
  /// joins to those of \p stance's sites: as high as the coarse route lets the formation go.
  [[nodiscard]] double reachableTopZ(std::span<const std::uint32_t> stance) const;

  /// The box of the sites within the band of the wall the search keeps to
  /// (ClimbRules::band_margin), frame W [m]: lowest and highest x, y and z.
  [[nodiscard]] const std::array<Eigen::Vector3d, 2>& bandBox() const { return band_box_; }

  /// The coarse route's distance to go at each cell centre, row-major by z then x [m], and
  /// its grid, for reports.
  [[nodiscard]] const std::vector<double>& routeField() const { return route_; }

 private:
  void buildRoute();
  // Does the chord of a hop between the centres on sites from and to, or an arc bowed away
  // from the rock (ClimbRules::arc_bulge), clear the terrain (ends excepted)?
  // 0 when the chord clears, 1 or 2 when only an arc bowed by half or all of arc_bulge does,
  // -1 when none does.
  [[nodiscard]] int arcBow(std::uint32_t from, std::uint32_t to) const;
  // The screen itself: the chord alone (bowed false), or the chord then the bowed arcs.
  [[nodiscard]] int screenArc(std::uint32_t from, std::uint32_t to, bool bowed) const;
  [[nodiscard]] bool banned(std::uint32_t from, std::uint32_t to) const;
  // The best landing sites from one site, ignoring the other robots, with clear arcs.
  struct FromSite {
    std::vector<HopCandidate> best;  // best first, at most `keep` of them
    bool truncated{false};           // more sites qualified than kept
    std::string none;                // why there are none
  };
  [[nodiscard]] FromSite rankFrom(std::uint32_t from, double progress_weight,
                                  std::size_t keep) const;

  const Scenario& scenario_;
  const SiteSource& sites_;
  const HopCostModel& costs_;
  std::vector<std::uint32_t> start_;
  ClimbGoal goal_;
  double goal_height_;
  ClimbRules rules_;
  SearchObjective objective_;
  StanceChecker checker_;
  std::optional<SignedDistance> clearance_;
  double z0_{0.0};
  double goal_z_{0.0};
  double per_metre_{0.0};
  // Tethers: robots (0-based) tied to the hub, and pairs tied to each other.
  std::vector<int> hub_robots_;
  std::vector<std::array<int, 2>> robot_pairs_;
  // Coarse route.
  std::array<Eigen::Vector3d, 2> band_box_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  double x_min_{0.0}, z_min_{0.0};
  int nx_{0}, nz_{0};
  std::vector<double> route_;
  std::vector<double> site_to_go_;
  std::vector<double> cell_top_z_;  // highest usable site of each cell; -inf for none
  [[nodiscard]] std::size_t cellOf(const Eigen::Vector3d& p) const;
  [[nodiscard]] Eigen::Vector3d cellCentre(std::size_t c) const;  // frame W, y = 0 [m]
  // Book-keeping of refusals and the last contingency verdict.
  mutable RejectionLog rejected_;
  mutable std::vector<std::uint32_t> leave_stance_;
  mutable formation::RobotMask leave_mask_{0};
  mutable StanceVerdict leave_verdict_{};
  mutable bool leave_cached_{false};
  // Landing sites by take-off site, for one progress weight.
  mutable std::unordered_map<std::uint32_t, FromSite> from_cache_;
  mutable double from_cache_weight_{-1.0};
  mutable bool bowed_arcs_{false};
  // The hops banned: rules_.banned_hops and those banned since (ban), sorted.
  mutable std::vector<std::uint64_t> banned_;
};

}  // namespace cliffhop::planner
