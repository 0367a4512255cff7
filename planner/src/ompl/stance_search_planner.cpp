#include "cliffhop/planner/ompl/stance_search_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/planner/ompl/hop_control.hpp"

namespace cliffhop::planner::ompl_climb {

namespace ob = ompl::base;
namespace oc = ompl::control;

namespace {

using Stance = std::vector<std::uint32_t>;

struct StanceHash {
  std::size_t operator()(const Stance& s) const noexcept {
    std::uint64_t h = 0x9E3779B97F4A7C15ULL;
    for (std::uint32_t v : s) h ^= v + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

struct Node {
  Stance stance;
  double g{0.0};
  long parent{-1};
};

// Every way of choosing k of the movers (indices into movers), in lexicographic order.
void combinations(int n, int k, std::vector<std::vector<int>>& out) {
  out.clear();
  std::vector<int> pick(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) pick[static_cast<std::size_t>(i)] = i;
  while (true) {
    out.push_back(pick);
    int i = k - 1;
    while (i >= 0 && pick[static_cast<std::size_t>(i)] == n - k + i) --i;
    if (i < 0) return;
    ++pick[static_cast<std::size_t>(i)];
    for (int j = i + 1; j < k; ++j)
      pick[static_cast<std::size_t>(j)] = pick[static_cast<std::size_t>(j - 1)] + 1;
  }
}

// Highest grip of a stance, frame W [m].
double topOf(const ClimbProblem& p, const Stance& stance) {
  double z = -std::numeric_limits<double>::infinity();
  for (std::uint32_t site : stance) z = std::max(z, p.sites().site(site).position.z());
  return z;
}

// Expansions between two progress reports within a segment.
constexpr std::size_t kReportEvery = 500;

// What a solve has seen over all its segments, from its start stance on.
struct Tally {
  Tally(const ClimbProblem& problem, const Stance& start, const ProgressFn& progress_fn)
      : p(problem),
        progress(progress_fn),
        best_height(problem.heightClimbed(start)),
        top_z(topOf(problem, start)),
        start_to_go(problem.stanceToGo(start)),
        best_to_go(start_to_go) {}

  const ClimbProblem& p;
  const ProgressFn& progress;
  std::size_t expansions{0};
  std::size_t generated{0};
  double best_height;  // highest lowest-robot height above the start [m]
  double top_z;        // highest grip, frame W [m]
  double start_to_go;  // the start stance's distance to go [m]
  double best_to_go;   // the least distance to go of a stance reached [m]

  void reached(const Stance& stance) {
    best_height = std::max(best_height, p.heightClimbed(stance));
    best_to_go = std::min(best_to_go, p.stanceToGo(stance));
    top_z = std::max(top_z, topOf(p, stance));
  }

  // Tell the progress callback how far the climb has got: the height of the lowest robot of
  // the goal's, or for a place, the distance still to go.
  void report() const {
    if (!progress) return;
    const std::string expanded = ", " + std::to_string(expansions) + " stances expanded";
    if (p.goal().isPlace()) {
      const double share = start_to_go > 0.0 ? 1.0 - best_to_go / start_to_go : 1.0;
      progress(std::clamp(share, 0.0, 1.0), formatNumber(best_to_go, 3) + " m to go of " +
                                                formatNumber(start_to_go, 4) + expanded);
      return;
    }
    const double goal = p.goalHeight();
    const double share = goal > 0.0 ? std::min(1.0, best_height / goal) : 1.0;
    progress(share,
             formatNumber(best_height, 3) + " of " + formatNumber(goal, 4) + " m" + expanded);
  }
};

// One segment of the receding horizon: weighted A* over the stance graph from a committed
// stance until a stance has at most `target` still to go. Successors are the candidate hops of
// the lowest robots that have one, `at_once` of them together.
class SegmentSearch {
 public:
  struct Outcome {
    std::vector<Stance> stances;  // after the start, to the one that reached the target
    bool exhausted{false};        // every stance reachable from the start was expanded
  };

  SegmentSearch(const ob::SpaceInformationPtr& si, const ob::GoalRegion& goal,
                const ob::OptimizationObjective& opt)
      : si_(si),
        space_(*si->getStateSpace()->as<StanceStateSpace>()),
        p_(space_.problem()),
        goal_(goal),
        opt_(opt),
        at_once_(p_.rules().hop_at_once),
        lowest_(std::max({p_.rules().lowest_robots, at_once_, 1})),
        a_(si->allocState()),
        b_(si->allocState()) {}
  ~SegmentSearch() {
    si_->freeState(a_);
    si_->freeState(b_);
  }
  SegmentSearch(const SegmentSearch&) = delete;
  SegmentSearch& operator=(const SegmentSearch&) = delete;

  Outcome run(const Stance& from, double target, double weight, std::size_t budget,
              const ob::PlannerTerminationCondition& ptc, Tally& tally) {
    nodes_.assign(1, Node{from, 0.0, -1});
    index_.clear();
    index_.emplace(from, 0);
    open_ = {};
    closed_.clear();
    space_.set(a_, from);
    open_.emplace(weight * opt_.costToGo(a_, &goal_).value(), 0);
    std::size_t expanded = 0;
    while (!open_.empty() && !ptc()) {
      const long id = open_.top().second;
      open_.pop();
      const auto uid = static_cast<std::size_t>(id);
      if (uid < closed_.size() && closed_[uid]) continue;
      if (closed_.size() <= uid) closed_.resize(uid + 1, 0);
      closed_[uid] = 1;
      const Stance& stance = nodes_[uid].stance;
      tally.reached(stance);
      space_.set(a_, stance);
      if (p_.stanceToGo(stance) <= target + 1e-12 || goal_.isSatisfied(a_)) return {pathTo(id)};
      if (++expanded > budget) return {};
      if (++tally.expansions % kReportEvery == 0) tally.report();
      expand(id, weight, tally);
    }
    return {{}, open_.empty()};
  }

 private:
  // The successors of node \p id into the open list: every choice of at_once movers among the
  // lowest robots that have a move (one with none is passed over for the next lowest, so that
  // the others may open the way for it), times their candidate landings.
  void expand(long id, double weight, Tally& tally) {
    const Stance stance = nodes_[static_cast<std::size_t>(id)].stance;
    movers_.clear();
    per_mover_.clear();
    for (int robot : p_.movers(stance, true)) {
      if (static_cast<int>(movers_.size()) >= lowest_) break;
      p_.candidates(stance, robot, weight, cands_);
      if (cands_.empty()) continue;
      if (at_once_ > 1 && cands_.size() > 4) cands_.resize(4);
      movers_.push_back(robot);
      per_mover_.push_back(cands_);
    }
    if (static_cast<int>(movers_.size()) < at_once_) return;
    combinations(static_cast<int>(movers_.size()), at_once_, combos_);
    for (const std::vector<int>& combo : combos_) {
      // The product of the chosen movers' candidates, in odometer order.
      std::vector<std::size_t> digit(static_cast<std::size_t>(at_once_), 0);
      while (true) {
        Stance next = stance;
        for (int k = 0; k < at_once_; ++k) {
          const auto m = static_cast<std::size_t>(combo[static_cast<std::size_t>(k)]);
          next[static_cast<std::size_t>(movers_[m])] =
              per_mover_[m][digit[static_cast<std::size_t>(k)]].site;
        }
        ++tally.generated;
        offer(id, std::move(next), weight);
        int k = at_once_ - 1;
        while (k >= 0) {
          const auto m = static_cast<std::size_t>(combo[static_cast<std::size_t>(k)]);
          if (++digit[static_cast<std::size_t>(k)] < per_mover_[m].size()) break;
          digit[static_cast<std::size_t>(k)] = 0;
          --k;
        }
        if (k < 0) break;
      }
    }
  }

  // Stance \p next as a successor of node \p id (whose stance is in a_), when it is new and the
  // motion to it is valid.
  void offer(long id, Stance next, double weight) {
    if (index_.count(next) != 0) return;
    space_.set(b_, next);
    if (!si_->checkMotion(a_, b_)) return;
    const double g = nodes_[static_cast<std::size_t>(id)].g;
    const double g2 = opt_.combineCosts(ob::Cost(g), opt_.motionCost(a_, b_)).value();
    const long nid = static_cast<long>(nodes_.size());
    nodes_.push_back(Node{next, g2, id});
    index_.emplace(std::move(next), nid);
    open_.emplace(g2 + weight * opt_.costToGo(b_, &goal_).value(), nid);
  }

  [[nodiscard]] std::vector<Stance> pathTo(long found) const {
    std::vector<Stance> seg;
    for (long id = found; id > 0; id = nodes_[static_cast<std::size_t>(id)].parent)
      seg.push_back(nodes_[static_cast<std::size_t>(id)].stance);
    std::reverse(seg.begin(), seg.end());
    return seg;
  }

  const ob::SpaceInformationPtr& si_;
  const StanceStateSpace& space_;
  const ClimbProblem& p_;
  const ob::GoalRegion& goal_;
  const ob::OptimizationObjective& opt_;
  const int at_once_;
  const int lowest_;
  ob::State* a_;
  ob::State* b_;
  std::vector<Node> nodes_;
  std::unordered_map<Stance, long, StanceHash> index_;
  using Entry = std::pair<double, long>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
  std::vector<char> closed_;
  std::vector<int> movers_;
  std::vector<HopCandidate> cands_;
  std::vector<std::vector<HopCandidate>> per_mover_;
  std::vector<std::vector<int>> combos_;
};

// The committed stances as a control path: each step's control is the hop that made it.
std::shared_ptr<oc::PathControl> controlPath(const ob::SpaceInformationPtr& si,
                                             const std::vector<Stance>& committed) {
  const auto* space = si->getStateSpace()->as<StanceStateSpace>();
  const auto* csi = static_cast<const oc::SpaceInformation*>(si.get());
  auto path = std::make_shared<oc::PathControl>(si);
  ob::State* s = si->allocState();
  oc::Control* u = csi->allocControl();
  auto* hop = static_cast<HopControlSpace::ControlType*>(u);
  for (std::size_t k = 0; k < committed.size(); ++k) {
    space->set(s, committed[k]);
    if (k + 1 == committed.size()) {
      path->append(s);
      break;
    }
    hop->count = 0;
    for (std::size_t r = 0; r < committed[k].size(); ++r) {
      if (committed[k][r] != committed[k + 1][r]) {
        hop->robots[static_cast<std::size_t>(hop->count)] = static_cast<int>(r);
        hop->sites[static_cast<std::size_t>(hop->count)] = committed[k + 1][r];
        ++hop->count;
      }
    }
    path->append(s, u, csi->getPropagationStepSize());
  }
  csi->freeControl(u);
  si->freeState(s);
  return path;
}

}  // namespace

StanceSearchPlanner::StanceSearchPlanner(const ob::SpaceInformationPtr& si)
    : ob::Planner(si, "StanceSearch") {
  specs_.approximateSolutions = true;
  specs_.optimizingPaths = true;
  specs_.directed = true;
  declareParam<double>("heuristic_weight", this, &StanceSearchPlanner::setHeuristicWeight,
                       &StanceSearchPlanner::getHeuristicWeight, "1.:0.5:10.");
  declareParam<double>("horizon", this, &StanceSearchPlanner::setHorizon,
                       &StanceSearchPlanner::getHorizon, "0.:1.:50.");
  declareParam<unsigned int>("max_expansions", this, &StanceSearchPlanner::setMaxExpansions,
                             &StanceSearchPlanner::getMaxExpansions, "100:100:1000000");
}

void StanceSearchPlanner::setHeuristicWeight(double w) {
  if (!(w >= 1.0)) throw InputError("must be >= 1, got " + formatNumber(w), "heuristic_weight");
  weight_ = w;
}

void StanceSearchPlanner::setHorizon(double metres) {
  if (!(metres >= 0.0)) throw InputError("must be >= 0, got " + formatNumber(metres), "horizon");
  horizon_ = metres;
}

void StanceSearchPlanner::clear() {
  ob::Planner::clear();
  reason_.clear();
  expansions_ = generated_ = 0;
  last_path_.clear();
  freeDataStates();
}

void StanceSearchPlanner::setup() {
  ob::Planner::setup();
  if (!si_->getStateSpace()->as<StanceStateSpace>() ||
      !std::dynamic_pointer_cast<oc::SpaceInformation>(si_)) {
    throw ompl::Exception("StanceSearch needs a control::SpaceInformation over stances");
  }
}

ob::PlannerStatus StanceSearchPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  const auto* space = si_->getStateSpace()->as<StanceStateSpace>();
  const ClimbProblem& p = space->problem();
  const auto* goal = dynamic_cast<const ob::GoalRegion*>(pdef_->getGoal().get());
  if (!goal) throw ompl::Exception("StanceSearch needs a goal region (StanceGoal)");
  const ob::State* start_state = pis_.nextStart();
  if (!start_state) {
    reason_ = "no valid start stance";
    return ob::PlannerStatus::INVALID_START;
  }
  reason_.clear();
  stopped_by_check_ = false;
  p.allowBowedArcs(false);
  SegmentSearch search(si_, *goal, *pdef_->getOptimizationObjective());
  std::vector<Stance> committed{
      Stance(space->stance(start_state).begin(), space->stance(start_state).end())};
  Tally tally(p, committed.front(), progress_);
  std::vector<std::size_t> segment_starts;         // index in committed where each segment began
  std::vector<Stance> best_committed = committed;  // the farthest any attempt got
  double horizon = horizon_;
  double weight = weight_;
  int retries = 0;
  std::vector<Stance> stuck_at = committed;  // the committed stances where a segment got stuck
  std::vector<std::size_t> stuck_starts;
  std::string stuck;
  bool reached = goal->isSatisfied(start_state);
  while (!reached && !ptc()) {
    const Stance& from = committed.back();
    const double target = horizon > 0.0 ? std::max(0.0, p.stanceToGo(from) - horizon) : 0.0;
    SegmentSearch::Outcome seg = search.run(from, target, weight, max_expansions_, ptc, tally);
    if (!seg.stances.empty()) {
      segment_starts.push_back(committed.size() - 1);
      committed.insert(committed.end(), seg.stances.begin(), seg.stances.end());
      if (check_) {
        const CommitVerdict v = check_(committed);
        if (v.refused > 0 && v.refused < committed.size()) {
          if (v.stop) {
            committed.resize(v.refused);
            best_committed = committed;  // the stances the check let stand, not an older path
            stopped_by_check_ = true;
            stuck = "stopped by the check of the committed hops";
            break;
          }
          // Search on from the stance the check backed up to, round what it banned, with the
          // horizon and weight of a fresh segment (the arcs allowed stay as they were).
          committed.resize(std::min(v.resume, v.refused - 1) + 1);
          while (!segment_starts.empty() && segment_starts.back() >= committed.size() - 1) {
            segment_starts.pop_back();
          }
          horizon = horizon_;
          weight = weight_;
          retries = 0;
          continue;
        }
      }
      if (p.stanceToGo(committed.back()) < p.stanceToGo(best_committed.back())) {
        best_committed = committed;
      }
      ob::ScopedState<> last(si_);
      space->set(last.get(), committed.back());
      reached = goal->isSatisfied(last.get());
      tally.report();
      horizon = horizon_;
      weight = weight_;
      retries = 0;
      p.allowBowedArcs(false);
      continue;
    }
    if (ptc()) {
      stuck = "stopped by the termination condition";
      break;
    }
    stuck = seg.exhausted ? "no stance left to expand"
                          : "gave up after " + std::to_string(max_expansions_) + " expansions";
    // Search the segment again greedier (twice the weight: the bound loosens, the search
    // narrows), then back up one segment and search it with twice the horizon. Stuck on chords
    // alone however greedy and however far back, do it all again with arcs bowed away from the
    // rock where the chords hit it (until the next segment is committed).
    if (retries < 2) {
      weight *= 2.0;
      ++retries;
      continue;
    }
    if (retries == 2) {  // where the chords got stuck, before backing up from it
      stuck_at = committed;
      stuck_starts = segment_starts;
    }
    if (horizon > 0.0 && retries < 4 && !segment_starts.empty()) {
      committed.resize(segment_starts.back() + 1);
      segment_starts.pop_back();
      horizon *= 2.0;
      ++retries;
      continue;
    }
    if (!p.bowedArcs() && p.canBowArcs()) {
      // From where the chords got stuck: backing up lost the segments since.
      committed = stuck_at;
      segment_starts = stuck_starts;
      p.allowBowedArcs(true);
      weight = weight_;
      horizon = horizon_;
      retries = 0;
      continue;
    }
    break;
  }
  if (!reached) committed = best_committed;
  expansions_ = tally.expansions;
  generated_ = tally.generated;
  best_height_ = tally.best_height;
  best_to_go_ = tally.best_to_go;
  top_z_ = tally.top_z;
  last_path_ = committed;
  if (!reached) reason_ = stuckReason(p, stuck);
  if (committed.size() > 1 || reached) {
    auto path = controlPath(si_, committed);
    ob::ScopedState<> last(si_);
    space->set(last.get(), committed.back());
    const double difference = reached ? 0.0 : goal->distanceGoal(last.get());
    pdef_->addSolutionPath(path, !reached, difference, getName());
    return {true, !reached};
  }
  return ob::PlannerStatus::TIMEOUT;
}

std::string StanceSearchPlanner::stuckReason(const ClimbProblem& p,
                                             const std::string& stuck) const {
  const std::string where =
      p.goal().isPlace() ? "stuck " + formatNumber(best_to_go_, 4) + " m from " + p.goal().text()
                         : "stuck at height " + formatNumber(best_height_, 4) + " m of " +
                               formatNumber(p.goalHeight(), 4);
  std::string why = where + " (" + (stuck.empty() ? "stopped" : stuck) + ")";
  const RejectionLog& log = p.rejections();
  auto most = std::max_element(log.begin(), log.end(),
                               [](const auto& x, const auto& y) { return x.second < y.second; });
  if (most != log.end()) {
    why += "; most rejected: " + most->first + " (" + std::to_string(most->second) + " times)";
  }
  return why;
}

void StanceSearchPlanner::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  // PlannerData keeps pointers: the states live in the planner until clear().
  const auto* space = si_->getStateSpace()->as<StanceStateSpace>();
  freeDataStates();
  for (const Stance& st : last_path_) {
    data_states_.push_back(si_->allocState());
    space->set(data_states_.back(), st);
  }
  for (std::size_t k = 0; k + 1 < data_states_.size(); ++k) {
    data.addEdge(ob::PlannerDataVertex(data_states_[k]),
                 ob::PlannerDataVertex(data_states_[k + 1]));
  }
}

void StanceSearchPlanner::freeDataStates() const {
  for (ob::State* s : data_states_) si_->freeState(s);
  data_states_.clear();
}

StanceSearchPlanner::~StanceSearchPlanner() { freeDataStates(); }

}  // namespace cliffhop::planner::ompl_climb
