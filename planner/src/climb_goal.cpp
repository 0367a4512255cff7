#include "cliffhop/planner/climb_goal.hpp"

#include <algorithm>
#include <cmath>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::planner {

double ClimbGoal::fromPlace(const Eigen::Vector3d& p_W) const {
  if (!place_xz_m) return 0.0;
  const double d = std::hypot(p_W.x() - place_xz_m->x(), p_W.z() - place_xz_m->y());
  return std::max(0.0, d - radius_m);
}

std::string ClimbGoal::text() const {
  if (!place_xz_m) return formatNumber(height_m, 4) + " m up";
  return "the place (" + formatNumber(place_xz_m->x(), 4) + ", " +
         formatNumber(place_xz_m->y(), 4) + ") within " + formatNumber(radius_m, 3) + " m";
}

void ClimbGoal::validate() const {
  if (place_xz_m) {
    if (!std::isfinite(place_xz_m->x()) || !std::isfinite(place_xz_m->y())) {
      throw InputError("must be finite", "plan.goal_x_m");
    }
    if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
      throw InputError("must be > 0 m, got " + formatNumber(radius_m), "plan.goal_radius_m");
    }
  } else if (!(height_m > 0.0) || !std::isfinite(height_m)) {
    throw InputError("must be > 0 m, got " + formatNumber(height_m), "plan.goal_height_m");
  }
}

}  // namespace cliffhop::planner
