#include "cliffhop/planner/ompl/climb_objectives.hpp"

#include <cmath>
#include <limits>

#include "cliffhop/planner/ompl/climb_validity.hpp"

namespace cliffhop::planner::ompl_climb {

namespace ob = ompl::base;

namespace {

// Least cost per metre of progress of one robot, by term.
double perMetre(const ClimbProblem& p, ClimbCost term) {
  switch (term) {
    case ClimbCost::kPropellant:
      return p.costs().leastPropellantPerMetre(p.scenario().robot.dryMass());
    case ClimbCost::kTime:
      return p.costs().leastTimePerMetre();
    case ClimbCost::kRisk:
      return 0.0;  // a grip may hold for certain
  }
  return 0.0;
}

double termOf(ClimbCost term, const HopCost& c, double p_grip) {
  switch (term) {
    case ClimbCost::kPropellant:
      return c.propellant;
    case ClimbCost::kTime:
      return c.flight_time;
    case ClimbCost::kRisk:
      return SearchObjective{0.0, 0.0, 1.0}.of(c, p_grip);
  }
  return 0.0;
}

const char* nameOf(ClimbCost term) {
  switch (term) {
    case ClimbCost::kPropellant:
      return "propellant [kg]";
    case ClimbCost::kTime:
      return "time [s]";
    case ClimbCost::kRisk:
      return "risk [-log P(grip)]";
  }
  return "";
}

}  // namespace

HopObjective::HopObjective(const ob::SpaceInformationPtr& si, ClimbCost term)
    : ob::OptimizationObjective(si),
      space_(si->getStateSpace()->as<StanceStateSpace>()),
      term_(term) {
  description_ = std::string("climb ") + nameOf(term);
  const StanceStateSpace* space = space_;
  const double per_metre = perMetre(space->problem(), term);
  setCostToGoHeuristic([space, per_metre](const ob::State* s, const ob::Goal*) {
    double to_go = 0.0;
    for (std::uint32_t site : space->stance(s)) to_go += space->problem().toGo(site);
    return ob::Cost(per_metre * to_go);
  });
}

ob::Cost HopObjective::stateCost(const ob::State* /*s*/) const { return identityCost(); }

ob::Cost HopObjective::motionCost(const ob::State* s1, const ob::State* s2) const {
  const ClimbProblem& p = space_->problem();
  const auto a = space_->stance(s1);
  const auto b = space_->stance(s2);
  double total = 0.0;
  for (std::size_t r = 0; r < a.size(); ++r) {
    if (a[r] == b[r]) continue;
    const auto c = p.hop(a[r], b[r]);
    if (!c) return infiniteCost();
    total += termOf(term_, *c, p.sites().site(b[r]).p_grip);
  }
  return ob::Cost(total);
}

ob::Cost HopObjective::motionCostHeuristic(const ob::State* s1, const ob::State* s2) const {
  const ClimbProblem& p = space_->problem();
  double progress = 0.0;
  const auto a = space_->stance(s1);
  const auto b = space_->stance(s2);
  for (std::size_t r = 0; r < a.size(); ++r) progress += std::max(0.0, p.toGo(a[r]) - p.toGo(b[r]));
  return ob::Cost(perMetre(p, term_) * progress);
}

ob::OptimizationObjectivePtr makeClimbObjective(const ob::SpaceInformationPtr& si,
                                                const SearchObjective& w) {
  const std::pair<ClimbCost, double> terms[] = {{ClimbCost::kPropellant, w.propellant},
                                                {ClimbCost::kTime, w.time},
                                                {ClimbCost::kRisk, w.risk}};
  int nonzero = 0;
  for (const auto& [term, weight] : terms) nonzero += weight > 0.0;
  if (nonzero == 1) {
    for (const auto& [term, weight] : terms) {
      if (weight > 0.0) return std::make_shared<HopObjective>(si, term);
    }
  }
  auto multi = std::make_shared<ob::MultiOptimizationObjective>(si);
  std::vector<std::pair<std::shared_ptr<HopObjective>, double>> parts;
  for (const auto& [term, weight] : terms) {
    if (weight <= 0.0) continue;
    auto part = std::make_shared<HopObjective>(si, term);
    multi->addObjective(part, weight);
    parts.emplace_back(part, weight);
  }
  multi->lock();
  multi->setCostToGoHeuristic([parts](const ob::State* s, const ob::Goal* g) {
    double h = 0.0;
    for (const auto& [part, weight] : parts) h += weight * part->costToGo(s, g).value();
    return ob::Cost(h);
  });
  return multi;
}

std::optional<SearchObjective> weightsOf(const ob::OptimizationObjective& objective) {
  auto add = [](SearchObjective& w, const HopObjective& h, double weight) {
    (h.term() == ClimbCost::kPropellant ? w.propellant
     : h.term() == ClimbCost::kTime     ? w.time
                                        : w.risk) += weight;
  };
  SearchObjective w{0.0, 0.0, 0.0};
  if (const auto* h = dynamic_cast<const HopObjective*>(&objective)) {
    add(w, *h, 1.0);
    return w;
  }
  const auto* multi = dynamic_cast<const ob::MultiOptimizationObjective*>(&objective);
  if (!multi) return std::nullopt;
  for (unsigned int i = 0; i < multi->getObjectiveCount(); ++i) {
    const auto* h = dynamic_cast<const HopObjective*>(multi->getObjective(i).get());
    if (!h) return std::nullopt;
    add(w, *h, multi->getObjectiveWeight(i));
  }
  return w;
}

}  // namespace cliffhop::planner::ompl_climb
