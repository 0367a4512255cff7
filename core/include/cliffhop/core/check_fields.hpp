#pragma once
/// \file check_fields.hpp
/// A visitor over declared fields (cliffhop/core/fields.hpp) that checks every value against
/// its declared range, for parameter structs built in code rather than read from a file (the
/// scenario reader checks the same ranges as it reads). Throws InputError naming the dotted
/// key of the first bad field.

#include <string>
#include <string_view>
#include <utility>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/fields.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/core/interval.hpp"

namespace cliffhop {

/// Checks declared ranges; use as `S::describe(s, checker)` or through \ref checkFields.
class FieldChecker {
 public:
  explicit FieldChecker(std::string prefix = {}) : prefix_(std::move(prefix)) {}

  void number(std::string_view key, const double& x, const Bounds& b, std::string_view unit,
              std::string_view /*doc*/) const {
    if (!b.contains(x)) {
      // No unit for a dimensionless field ("-"), as the scenario reader words it.
      const std::string u = (unit == "-" || unit.empty()) ? "" : " " + std::string(unit);
      throw InputError("must be " + b.describe() + u + ", got " + formatNumber(x), name(key));
    }
  }
  void integer(std::string_view key, const int& x, const IntBounds& b,
               std::string_view /*doc*/) const {
    if (!b.contains(x)) {
      throw InputError("must be " + b.describe() + ", got " + std::to_string(x), name(key));
    }
  }
  void interval(std::string_view key, const Interval& x, const Bounds& b, std::string_view unit,
                std::string_view doc) const {
    number(key, x.lo, b, unit, doc);
    number(key, x.hi, b, unit, doc);
    if (!(x.lo <= x.hi)) {
      throw InputError(
          "must have lo <= hi, got [" + formatNumber(x.lo) + ", " + formatNumber(x.hi) + "]",
          name(key));
    }
  }
  template <class T>
  void flag(std::string_view /*key*/, const T& /*x*/, std::string_view /*doc*/) const {}
  template <class T>
  void text(std::string_view /*key*/, const T& /*x*/, std::string_view /*doc*/) const {}
  template <class T, class C>
  void choice(std::string_view /*key*/, const T& /*x*/, const C& /*choices*/,
              std::string_view /*doc*/) const {}
  template <class T>
  void points(std::string_view /*key*/, const T& /*x*/, std::string_view /*unit*/,
              std::string_view /*doc*/) const {}
  template <class T>
  void pairs(std::string_view /*key*/, const T& /*x*/, std::string_view /*doc*/) const {}
  template <class Sub>
  void section(std::string_view key, const Sub& sub, std::string_view /*doc*/) const {
    FieldChecker inner(name(key));
    Sub::describe(sub, inner);
  }

 private:
  [[nodiscard]] std::string name(std::string_view key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
  }
  std::string prefix_;
};

/// Check every declared field of \p s against its range; throws InputError naming the key.
template <class S>
void checkFields(const S& s) {
  FieldChecker checker;
  S::describe(s, checker);
}

}  // namespace cliffhop
