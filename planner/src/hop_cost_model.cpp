#include "cliffhop/planner/hop_cost_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cliffhop/hop/hop_shooting.hpp"

namespace cliffhop::planner {

HopCostModel::HopCostModel(const dynamics::RobotParams& robot,
                           const dynamics::GravityField& gravity, const hop::HopLimits& limits,
                           const HopTableGrid& grid)
    : grid_(grid) {
  n_rise_ = static_cast<int>(std::lround((grid.rise_max - grid.rise_min) / grid.rise_step)) + 1;
  n_across_ = static_cast<int>(std::lround(grid.across_max / grid.across_step)) + 1;
  const double m_lo = robot.dryMass() + 0.02 * robot.propellant;
  for (int k = 0; k < grid.mass_levels; ++k) {
    masses_.push_back(grid.mass_levels == 1
                          ? robot.mass
                          : m_lo + (robot.mass - m_lo) * k / (grid.mass_levels - 1));
  }
  table_.resize(static_cast<std::size_t>(n_rise_ * n_across_ * grid.mass_levels));
  least_per_metre_.assign(masses_.size(), std::numeric_limits<double>::infinity());
  least_time_per_metre_ = std::numeric_limits<double>::infinity();
  for (int k = 0; k < grid.mass_levels; ++k) {
    for (int i = 0; i < n_rise_; ++i) {
      for (int j = 0; j < n_across_; ++j) {
        const double rise = grid.rise_min + i * grid.rise_step;
        const double across = j * grid.across_step;
        if (std::hypot(rise, across) < 1e-9) {
          table_[static_cast<std::size_t>((k * n_rise_ + i) * n_across_ + j)] = HopCost{0.0, 0.0};
          continue;
        }
        hop::HopRequest req;
        req.robot = robot;
        req.mass = masses_[static_cast<std::size_t>(k)];
        req.gravity = gravity;
        req.limits = limits;
        req.start_W = Eigen::Vector3d(0.0, robot.radius(), 0.0);
        req.target_W = Eigen::Vector3d(across, robot.radius(), rise);
        // Level, sideways and downward hops land too fast on a coast: these end with a
        // braking burn (Brake::kWhenNeeded, as the exact hop does).
        const hop::HopSolution s = hop::optimizeHopShooting(req);
        if (s.status != hop::HopStatus::kOptimal) continue;
        table_[static_cast<std::size_t>((k * n_rise_ + i) * n_across_ + j)] =
            HopCost{s.propellant, s.flight_time};
        if (rise > 0.0) {
          least_per_metre_[static_cast<std::size_t>(k)] =
              std::min(least_per_metre_[static_cast<std::size_t>(k)], s.propellant / rise);
          least_time_per_metre_ = std::min(least_time_per_metre_, s.flight_time / rise);
        }
      }
    }
  }
}

const std::optional<HopCost>& HopCostModel::at(int i, int j, int k) const {
  return table_[static_cast<std::size_t>((k * n_rise_ + i) * n_across_ + j)];
}

std::optional<HopCost> HopCostModel::cost(double rise, double across, double mass) const {
  const double fi = (rise - grid_.rise_min) / grid_.rise_step;
  const double fj = across / grid_.across_step;
  if (fi < 0.0 || fj < 0.0 || fi > n_rise_ - 1 || fj > n_across_ - 1) return std::nullopt;
  const int i = std::min(static_cast<int>(fi), n_rise_ - 2);
  const int j = std::min(static_cast<int>(fj), n_across_ - 2);
  const double u = fi - i, v = fj - j;
  // Mass: linear between the two levels around it (clamped to the table).
  int k = 0;
  double w = 0.0;
  if (masses_.size() > 1) {
    const double fm = (mass - masses_.front()) / (masses_.back() - masses_.front()) *
                      static_cast<double>(masses_.size() - 1);
    const double c = std::clamp(fm, 0.0, static_cast<double>(masses_.size() - 1));
    k = std::min(static_cast<int>(c), static_cast<int>(masses_.size()) - 2);
    w = c - k;
  }
  HopCost out;
  const int levels = masses_.size() > 1 ? 2 : 1;
  for (int dk = 0; dk < levels; ++dk) {
    const double wk = levels == 1 ? 1.0 : (dk == 0 ? 1.0 - w : w);
    for (int di = 0; di < 2; ++di) {
      for (int dj = 0; dj < 2; ++dj) {
        const auto& e = at(i + di, j + dj, k + dk);
        if (!e) return std::nullopt;  // a corner of the cell is not a hop the robot can make
        const double wt = wk * (di ? u : 1.0 - u) * (dj ? v : 1.0 - v);
        out.propellant += wt * e->propellant;
        out.flight_time += wt * e->flight_time;
      }
    }
  }
  return out;
}

double HopCostModel::leastPropellantPerMetre(double mass) const {
  // The lightest level's figure is the least over all masses at or above it: admissible.
  double best = least_per_metre_.front();
  for (std::size_t k = 0; k < masses_.size(); ++k) {
    if (masses_[k] <= mass) best = std::min(best, least_per_metre_[k]);
  }
  return best;
}

int HopCostModel::feasibleEntries() const {
  return static_cast<int>(
      std::count_if(table_.begin(), table_.end(), [](const auto& e) { return e.has_value(); }));
}

}  // namespace cliffhop::planner
