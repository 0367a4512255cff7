#pragma once
/// \file format.hpp
/// Number formatting for messages and tables: the shortest text that reads back as the same
/// double, so that what a message says is exactly the value that was checked.

#include <array>
#include <charconv>
#include <string>

namespace cliffhop {

/// Shortest round-trip decimal form of \p x ("1.5", "1.2e-05", "nan").
[[nodiscard]] inline std::string formatNumber(double x) {
  std::array<char, 64> buf{};
  auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  if (ec != std::errc{}) return "?";
  return std::string(buf.data(), end);
}

/// \p x with \p digits significant digits, for tables ("1.27", "0.00500").
[[nodiscard]] inline std::string formatNumber(double x, int digits) {
  std::array<char, 64> buf{};
  auto [end, ec] =
      std::to_chars(buf.data(), buf.data() + buf.size(), x, std::chars_format::general, digits);
  if (ec != std::errc{}) return "?";
  return std::string(buf.data(), end);
}

}  // namespace cliffhop
