#include "cliffhop/formation/formation_params.hpp"

#include <algorithm>
#include <array>
#include <numeric>
#include <string>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::formation {
namespace {

constexpr double kSpacing = 1.5;  // the paper's square of side 1.5 m

}  // namespace

std::vector<Eigen::Vector3d> FormationParams::layoutFor(int robots, const TetherParams& tethers,
                                                        double diameter) {
  std::vector<Eigen::Vector3d> grid = defaultPositions(robots);
  for (Eigen::Vector3d& p : grid) p /= kSpacing;  // in spacings
  const std::vector<std::array<int, 2>> edges = resolveTetherEdges(tethers, robots);
  std::vector<int> place(static_cast<std::size_t>(robots));
  std::iota(place.begin(), place.end(), 0);
  std::vector<int> best = place;
  std::vector<Eigen::Vector3d> placed(grid.size());
  auto span = [&] {
    for (std::size_t r = 0; r < place.size(); ++r) {
      placed[r] = grid[static_cast<std::size_t>(place[r])];
    }
    return slackSpan(placed, edges);  // in spacings
  };
  double shortest = span();
  // At most 8! = 40320 numberings, each a few distances: microseconds to milliseconds.
  while (std::next_permutation(place.begin(), place.end())) {
    const double longest = span();
    if (longest < shortest - 1e-9) {
      shortest = longest;
      best = place;
    }
  }
  double spacing = kSpacing;
  if (shortest > 0.0) spacing = std::min(spacing, 0.9 * tethers.rest_length / shortest);
  spacing = std::max(spacing, 2.0 * diameter);
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(robots));
  for (int r = 0; r < robots; ++r) {
    out[static_cast<std::size_t>(r)] =
        spacing * grid[static_cast<std::size_t>(best[static_cast<std::size_t>(r)])];
  }
  return out;
}

std::vector<Eigen::Vector3d> FormationParams::defaultPositions(int robots) {
  std::vector<Eigen::Vector3d> out;
  const int columns = (robots + 1) / 2;
  for (int k = 0; k < robots; ++k) {
    const int column = (columns - 1) - k / 2;
    const bool top = (k % 2) == 0;
    out.emplace_back(kSpacing * column, 0.0, top ? kSpacing : 0.0);
  }
  return out;
}

void FormationParams::resolve(double diameter, const TetherParams& tethers) {
  if (positions.empty()) positions = layoutFor(robots, tethers, diameter);
  if (static_cast<int>(positions.size()) != robots) {
    throw InputError("lists " + std::to_string(positions.size()) + " positions but robots is " +
                         std::to_string(robots) + " (omit positions_m for the default grid)",
                     "positions_m");
  }
  for (std::size_t i = 0; i < positions.size(); ++i) {
    for (std::size_t j = i + 1; j < positions.size(); ++j) {
      const double d = (positions[i] - positions[j]).norm();
      if (d < diameter) {
        throw InputError("robots " + std::to_string(i + 1) + " and " + std::to_string(j + 1) +
                             " overlap: centres " + formatNumber(d) +
                             " m apart, less than the diameter " + formatNumber(diameter) + " m",
                         "positions_m");
      }
    }
  }
}

}  // namespace cliffhop::formation
