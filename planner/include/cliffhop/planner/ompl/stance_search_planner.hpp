#pragma once
/// \file stance_search_planner.hpp
/// The planner that scales to climbs of hundreds of hops, as an ompl::base::Planner: weighted
/// A* over the stance graph (Bretl), run in segments of a receding horizon. From the stance
/// the last segment reached it searches until the formation has made `horizon` metres of
/// progress (distance to go along the coarse route), commits that segment, and goes on; a
/// segment that finds no way on within max_expansions is searched again with the heuristic
/// weight doubled (twice, so up to 4 w), then from the segment before with the horizon doubled
/// (twice); stuck still, on a terrain, all of it again with hops over arcs bowed away from the
/// rock where their chords hit it (ClimbProblem::allowBowedArcs), until the next segment is
/// committed.
/// Successors are the candidate hops of the robots farthest from the goal
/// (ClimbProblem::candidates), checked with the SpaceInformation's motion validator (reach,
/// arc, contingency, equilibrium) and costed by the problem definition's objective; the
/// heuristic is the objective's cost-to-go. Within a segment the plan costs at most
/// heuristic_weight times the best (weight 1: optimal within the candidate moves).
///
/// A check of the committed stances (setCommitCheck) sees each segment as it is committed: a
/// step it refuses (a hop that cannot be flown) is cut off with the steps after it, the search
/// backs up to the stance the check names and searches on from there, round whatever the check
/// banned. A repair costs one segment, not a search of the rest of the climb.
///
/// The space information must be a control::SpaceInformation over a StanceStateSpace with a
/// HopControlSpace: the solution is a control::PathControl whose controls are the hops.

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/Planner.h>

#include "cliffhop/core/progress.hpp"

#include "cliffhop/planner/ompl/stance_state_space.hpp"

namespace cliffhop::planner::ompl_climb {

class StanceSearchPlanner final : public ompl::base::Planner {
 public:
  explicit StanceSearchPlanner(const ompl::base::SpaceInformationPtr& si);
  ~StanceSearchPlanner() override;
  StanceSearchPlanner(const StanceSearchPlanner&) = delete;
  StanceSearchPlanner& operator=(const StanceSearchPlanner&) = delete;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  /// w of weighted A*: >= 1.
  void setHeuristicWeight(double w);
  [[nodiscard]] double getHeuristicWeight() const { return weight_; }
  /// Progress a segment must make before it is committed [m]; 0: the whole climb at once.
  void setHorizon(double metres);
  [[nodiscard]] double getHorizon() const { return horizon_; }
  /// Stances a segment may expand before it gives up.
  void setMaxExpansions(unsigned int n) { max_expansions_ = n; }
  [[nodiscard]] unsigned int getMaxExpansions() const { return max_expansions_; }

  /// Told of the climb as the search goes: the share of the goal height the lowest robot has
  /// reached, and "12.3 of 50 m, 4512 stances expanded".
  void setProgress(ProgressFn progress) { progress_ = std::move(progress); }

  /// What a check of the committed stances answers.
  struct CommitVerdict {
    /// Index of the first committed stance whose step into it is refused; 0: none is.
    std::size_t refused{0};
    /// Index of the stance to search on from (< refused) when one is refused.
    std::size_t resume{0};
    /// Give up: the solve ends at the stance before the refused step.
    bool stop{false};
  };
  /// Called with every stance committed so far, the start first, each time a segment is
  /// committed. The check bans what it refuses in the problem (ClimbProblem::ban) before it
  /// answers; the stances before the first it has not seen are the ones it saw last time.
  using CommitCheck =
      std::function<CommitVerdict(const std::vector<std::vector<std::uint32_t>>& committed)>;
  void setCommitCheck(CommitCheck check) { check_ = std::move(check); }
  /// Whether the last solve ended because the check said stop.
  [[nodiscard]] bool stoppedByCheck() const { return stopped_by_check_; }

  /// Why the last solve did not reach the goal (empty when it did).
  [[nodiscard]] const std::string& lastReason() const { return reason_; }
  /// Stances expanded and successors checked by the last solve.
  [[nodiscard]] std::size_t expansions() const { return expansions_; }
  [[nodiscard]] std::size_t generated() const { return generated_; }
  /// Highest lowest-robot height the last solve reached above the start [m].
  [[nodiscard]] double bestHeight() const { return best_height_; }
  /// Highest grip of any robot over the stances the last solve expanded, frame W [m].
  [[nodiscard]] double topZ() const { return top_z_; }

 private:
  double weight_{3.0};
  double horizon_{4.0};
  unsigned int max_expansions_{20000};
  std::string reason_;
  ProgressFn progress_;
  CommitCheck check_;
  bool stopped_by_check_{false};
  std::size_t expansions_{0};
  std::size_t generated_{0};
  double best_height_{0.0};
  double best_to_go_{0.0};
  double top_z_{0.0};
  void freeDataStates() const;
  // Why the solve stopped short: where, the search's own \p stuck, the commonest refusal.
  [[nodiscard]] std::string stuckReason(const ClimbProblem& p, const std::string& stuck) const;

  std::vector<std::vector<std::uint32_t>> last_path_;
  mutable std::vector<ompl::base::State*> data_states_;  // handed to PlannerData
};

}  // namespace cliffhop::planner::ompl_climb
