#include "cliffhop/planner/scenario.hpp"

#include "cliffhop/core/check_fields.hpp"
#include "cliffhop/core/error.hpp"

namespace cliffhop::planner {

void Scenario::resolve() {
  checkFields(*this);
  try {
    robot.validate();
  } catch (const InputError& e) {
    throw e.underKey("robot");
  }
  try {
    microspines.validate();
  } catch (const InputError& e) {
    throw e.underKey("microspines");
  }
  try {
    tethers.validate();
    (void)formation::resolveTetherEdges(tethers, formation.robots);
  } catch (const InputError& e) {
    throw e.underKey("tethers");
  }
  try {
    formation.resolve(robot.diameter, tethers);
  } catch (const InputError& e) {
    throw e.underKey("formation");
  }
  plan.validate(formation.robots);
}

Scenario defaultScenario() {
  Scenario s;
  s.resolve();
  return s;
}

}  // namespace cliffhop::planner
