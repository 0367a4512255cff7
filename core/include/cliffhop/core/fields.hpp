#pragma once
/// \file fields.hpp
/// Declared parameters. Every parameter struct of cliffhop lists its fields once, in a static
/// `describe(self, visitor)` template, with the key used in scenario files, the unit, the
/// physical range and a one-line doc. Readers (YAML), writers (YAML, JSON) and the parameter
/// table are visitors over that list, so a field is named in one place only (as OMPL's
/// `declareParam` does for planners).
///
/// A visitor offers these members, each taking the field by (possibly const) reference:
///
///     v.number(key, double&, Bounds, unit, doc)
///     v.integer(key, int&, IntBounds, doc)
///     v.flag(key, bool&, doc)
///     v.text(key, std::string&, doc)
///     v.interval(key, Interval&, Bounds, unit, doc)        // [lo, hi], lo <= hi
///     v.choice(key, E&, std::span<const Choice<E>>, doc)   // an enum by name
///     v.points(key, std::vector<Eigen::Vector3d>&, unit, doc)
///     v.pairs(key, std::vector<std::array<int, 2>>&, doc)
///     v.section(key, Sub&, doc)                            // Sub::describe(sub, v)
///
/// Keys carry the unit of their value (`mass_kg`, `loading_angle_deg`), so a scenario file can
/// be read without the manual. Values are SI unless the key says otherwise.

#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>

#include "cliffhop/core/interval.hpp"

namespace cliffhop {

/// Allowed range of a real-valued field. NaN and infinities are always rejected.
struct Bounds {
  double min{-std::numeric_limits<double>::infinity()};  ///< lower limit
  double max{std::numeric_limits<double>::infinity()};   ///< upper limit
  bool min_open{false};                                  ///< exclude \ref min itself
  bool max_open{false};                                  ///< exclude \ref max itself

  /// Any finite value.
  static constexpr Bounds any() { return {}; }
  /// x > 0.
  static constexpr Bounds positive() {
    return {0.0, std::numeric_limits<double>::infinity(), true, false};
  }
  /// x >= 0.
  static constexpr Bounds nonNegative() {
    return {0.0, std::numeric_limits<double>::infinity(), false, false};
  }
  /// lo <= x <= hi.
  static constexpr Bounds closed(double lo, double hi) { return {lo, hi, false, false}; }
  /// lo < x <= hi.
  static constexpr Bounds openClosed(double lo, double hi) { return {lo, hi, true, false}; }
  /// lo < x < hi.
  static constexpr Bounds open(double lo, double hi) { return {lo, hi, true, true}; }

  [[nodiscard]] bool contains(double x) const noexcept {
    if (!std::isfinite(x)) return false;
    if (min_open ? !(x > min) : !(x >= min)) return false;
    if (max_open ? !(x < max) : !(x <= max)) return false;
    return true;
  }

  /// Human-readable form: "> 0", "in [0, 1]", "in (0, 90)".
  [[nodiscard]] std::string describe() const {
    std::ostringstream s;
    s.precision(6);
    const bool has_min = std::isfinite(min);
    const bool has_max = std::isfinite(max);
    if (has_min && has_max) {
      s << "in " << (min_open ? "(" : "[") << min << ", " << max << (max_open ? ")" : "]");
    } else if (has_min) {
      s << (min_open ? "> " : ">= ") << min;
    } else if (has_max) {
      s << (max_open ? "< " : "<= ") << max;
    } else {
      s << "finite";
    }
    return s.str();
  }
};

/// Allowed range of an integer field, both ends included.
struct IntBounds {
  int min{std::numeric_limits<int>::min()};
  int max{std::numeric_limits<int>::max()};
  [[nodiscard]] constexpr bool contains(int x) const noexcept { return min <= x && x <= max; }
  [[nodiscard]] std::string describe() const {
    return "in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  }
};

/// One name of an enumeration, for fields chosen by name in a file.
template <class E>
struct Choice {
  std::string_view name;
  E value;
};

/// The name of \p value in \p names ("?" for a value the list does not name).
template <class E, std::size_t K>
[[nodiscard]] std::string choiceName(const Choice<E> (&names)[K], E value) {
  for (const auto& c : names) {
    if (c.value == value) return std::string(c.name);
  }
  return "?";
}

}  // namespace cliffhop
