#include "cliffhop/formation/formation_params.hpp"

#include <string>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::formation {

std::vector<Eigen::Vector3d> FormationParams::defaultPositions(int robots) {
  constexpr double kSpacing = 1.5;  // the paper's square of side 1.5 m
  std::vector<Eigen::Vector3d> out;
  const int columns = (robots + 1) / 2;
  for (int k = 0; k < robots; ++k) {
    const int column = (columns - 1) - k / 2;
    const bool top = (k % 2) == 0;
    out.emplace_back(kSpacing * column, 0.0, top ? kSpacing : 0.0);
  }
  return out;
}

void FormationParams::resolve(double diameter) {
  if (positions.empty()) positions = defaultPositions(robots);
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
