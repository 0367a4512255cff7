#pragma once
/// \file interval.hpp
/// A closed range of a physical quantity, such as the 12–25 um tip radii of a spine skin.

namespace cliffhop {

/// Closed interval [lo, hi] of a quantity; the unit is the one of the field that holds it.
struct Interval {
  double lo{0.0};  ///< lower end
  double hi{0.0};  ///< upper end

  [[nodiscard]] constexpr double mid() const noexcept { return 0.5 * (lo + hi); }
  [[nodiscard]] constexpr double width() const noexcept { return hi - lo; }
  [[nodiscard]] constexpr bool contains(double x) const noexcept { return lo <= x && x <= hi; }
  /// The point a fraction \p u in [0, 1] of the way from lo to hi.
  [[nodiscard]] constexpr double at(double u) const noexcept { return lo + u * (hi - lo); }
  friend constexpr bool operator==(const Interval&, const Interval&) = default;
};

}  // namespace cliffhop
