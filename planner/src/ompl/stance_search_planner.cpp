#include "cliffhop/planner/ompl/stance_search_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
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
  const ob::OptimizationObjectivePtr opt = pdef_->getOptimizationObjective();
  const ob::State* start_state = pis_.nextStart();
  if (!start_state) {
    reason_ = "no valid start stance";
    return ob::PlannerStatus::INVALID_START;
  }
  reason_.clear();
  expansions_ = generated_ = 0;
  const int n = p.robots();
  const int at_once = p.rules().hop_at_once;
  const int lowest = std::max({p.rules().lowest_robots, at_once, 1});

  std::vector<Stance> committed{
      Stance(space->stance(start_state).begin(), space->stance(start_state).end())};
  std::vector<std::size_t> segment_starts;  // index in committed where each segment began
  double best_height = p.heightClimbed(committed.front());
  auto topOf = [&p](const Stance& stance) {
    double z = -std::numeric_limits<double>::infinity();
    for (std::uint32_t site : stance) z = std::max(z, p.sites().site(site).position.z());
    return z;
  };
  double top_z = topOf(committed.front());
  double horizon = horizon_;
  double weight = weight_;
  int retries = 0;
  std::vector<Stance> best_committed = committed;  // the farthest any attempt got
  std::string stuck;

  ob::State* a = si_->allocState();
  ob::State* b = si_->allocState();
  std::vector<HopCandidate> cands;
  std::vector<std::vector<HopCandidate>> per_mover;
  std::vector<std::vector<int>> combos;

  bool reached = goal->isSatisfied(start_state);
  while (!reached && !ptc()) {
    const Stance& from = committed.back();
    const double target = horizon > 0.0 ? std::max(0.0, p.stanceToGo(from) - horizon) : 0.0;
    // Weighted A* from `from` to a stance with at most `target` to go.
    std::vector<Node> nodes{Node{from, 0.0, -1}};
    std::unordered_map<Stance, long, StanceHash> index{{from, 0}};
    using Entry = std::pair<double, long>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    space->set(a, from);
    open.emplace(weight * opt->costToGo(a, goal).value(), 0);
    std::vector<char> closed;
    long found = -1;
    std::size_t seg_expansions = 0;
    while (!open.empty() && !ptc()) {
      const long id = open.top().second;
      open.pop();
      const auto uid = static_cast<std::size_t>(id);
      if (uid < closed.size() && closed[uid]) continue;
      if (closed.size() <= uid) closed.resize(uid + 1, 0);
      closed[uid] = 1;
      const Stance stance = nodes[uid].stance;
      const double g = nodes[uid].g;
      best_height = std::max(best_height, p.heightClimbed(stance));
      top_z = std::max(top_z, topOf(stance));
      space->set(a, stance);
      if (p.stanceToGo(stance) <= target + 1e-12 || goal->isSatisfied(a)) {
        found = id;
        break;
      }
      if (++seg_expansions > max_expansions_) break;
      ++expansions_;
      // The lowest robots that have a move to make (a robot with none is passed over for the
      // next lowest, so that the others may open the way for it).
      std::vector<int> movers;
      per_mover.clear();
      for (int robot : p.movers(stance, true)) {
        if (static_cast<int>(movers.size()) >= lowest) break;
        p.candidates(stance, robot, weight, cands);
        if (cands.empty()) continue;
        if (at_once > 1 && cands.size() > 4) cands.resize(4);
        movers.push_back(robot);
        per_mover.push_back(cands);
      }
      if (static_cast<int>(movers.size()) < at_once) continue;
      combinations(static_cast<int>(movers.size()), at_once, combos);
      for (const std::vector<int>& combo : combos) {
        // The product of the chosen movers' candidates, odometer order.
        std::vector<std::size_t> digit(static_cast<std::size_t>(at_once), 0);
        bool empty = false;
        for (int m : combo) empty = empty || per_mover[static_cast<std::size_t>(m)].empty();
        if (empty) continue;
        while (true) {
          Stance next = stance;
          for (int k = 0; k < at_once; ++k) {
            const auto m = static_cast<std::size_t>(combo[static_cast<std::size_t>(k)]);
            next[static_cast<std::size_t>(movers[m])] =
                per_mover[m][digit[static_cast<std::size_t>(k)]].site;
          }
          ++generated_;
          if (index.count(next) == 0) {
            space->set(b, next);
            if (si_->checkMotion(a, b)) {
              const double g2 = opt->combineCosts(ob::Cost(g), opt->motionCost(a, b)).value();
              const long nid = static_cast<long>(nodes.size());
              nodes.push_back(Node{next, g2, id});
              index.emplace(std::move(next), nid);
              open.emplace(g2 + weight * opt->costToGo(b, goal).value(), nid);
            }
          }
          int k = at_once - 1;
          while (k >= 0) {
            const auto m = static_cast<std::size_t>(combo[static_cast<std::size_t>(k)]);
            if (++digit[static_cast<std::size_t>(k)] < per_mover[m].size()) break;
            digit[static_cast<std::size_t>(k)] = 0;
            --k;
          }
          if (k < 0) break;
        }
      }
    }
    if (found >= 0) {
      std::vector<Stance> seg;
      for (long id = found; id > 0; id = nodes[static_cast<std::size_t>(id)].parent)
        seg.push_back(nodes[static_cast<std::size_t>(id)].stance);
      std::reverse(seg.begin(), seg.end());
      segment_starts.push_back(committed.size() - 1);
      committed.insert(committed.end(), seg.begin(), seg.end());
      if (p.stanceToGo(committed.back()) < p.stanceToGo(best_committed.back())) {
        best_committed = committed;
      }
      space->set(a, committed.back());
      reached = goal->isSatisfied(a);
      horizon = horizon_;
      weight = weight_;
      retries = 0;
      continue;
    }
    if (ptc()) {
      stuck = "stopped by the termination condition";
      break;
    }
    stuck = open.empty() ? "no stance left to expand"
                         : "gave up after " + std::to_string(max_expansions_) + " expansions";
    // Search the segment again greedier (twice the weight: the bound loosens, the search
    // narrows), then back up one segment and search it with twice the horizon.
    if (retries < 2) {
      weight *= 2.0;
      ++retries;
      continue;
    }
    if (horizon > 0.0 && retries < 4 && !segment_starts.empty()) {
      committed.resize(segment_starts.back() + 1);
      segment_starts.pop_back();
      horizon *= 2.0;
      ++retries;
      continue;
    }
    break;
  }
  si_->freeState(a);
  si_->freeState(b);
  if (!reached) committed = best_committed;
  best_height_ = best_height;
  top_z_ = top_z;

  // The committed stances as a control path: each step's control is the hop that made it.
  const auto* csi = static_cast<const oc::SpaceInformation*>(si_.get());
  auto path = std::make_shared<oc::PathControl>(si_);
  ob::State* s = si_->allocState();
  oc::Control* u = csi->allocControl();
  auto* hop = static_cast<HopControlSpace::ControlType*>(u);
  for (std::size_t k = 0; k < committed.size(); ++k) {
    space->set(s, committed[k]);
    if (k + 1 == committed.size()) {
      path->append(s);
      break;
    }
    hop->count = 0;
    for (int r = 0; r < n; ++r) {
      const auto rs = static_cast<std::size_t>(r);
      if (committed[k][rs] != committed[k + 1][rs]) {
        hop->robots[static_cast<std::size_t>(hop->count)] = r;
        hop->sites[static_cast<std::size_t>(hop->count)] = committed[k + 1][rs];
        ++hop->count;
      }
    }
    path->append(s, u, csi->getPropagationStepSize());
  }
  csi->freeControl(u);
  space->set(s, committed.back());
  const double difference = goal->distanceGoal(s);
  si_->freeState(s);
  last_path_ = committed;
  if (!reached) {
    const RejectionLog& log = p.rejections();
    auto most = std::max_element(log.begin(), log.end(),
                                 [](const auto& x, const auto& y) { return x.second < y.second; });
    reason_ = "stuck at height " + formatNumber(best_height, 4) + " m of " +
              formatNumber(p.goalHeight(), 4) + " (" + (stuck.empty() ? "stopped" : stuck) + ")";
    if (most != log.end()) {
      reason_ +=
          "; most rejected: " + most->first + " (" + std::to_string(most->second) + " times)";
    }
  }
  if (committed.size() > 1 || reached) {
    pdef_->addSolutionPath(path, !reached, reached ? 0.0 : difference, getName());
    return {true, !reached};
  }
  return ob::PlannerStatus::TIMEOUT;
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
