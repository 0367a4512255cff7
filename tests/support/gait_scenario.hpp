#pragma once
/// \file gait_scenario.hpp
/// A scenario for tests of the paper's gait: the default formation with tethers long and soft
/// enough for its 1.27 m hops in the 1.5 m square (the default tethers are taut at the start).

#include "cliffhop/planner/scenario.hpp"

namespace cliffhop::test {

[[nodiscard]] inline planner::Scenario gaitScenario() {
  planner::Scenario s = planner::defaultScenario();
  s.tethers.rest_length = 1.5;
  s.tethers.stiffness = 30.0;
  s.tethers.max_length = 3.0;
  return s;
}

}  // namespace cliffhop::test
