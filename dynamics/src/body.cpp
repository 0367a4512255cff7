#include "cliffhop/dynamics/body.hpp"

#include <algorithm>
#include <array>
#include <cctype>

namespace cliffhop::dynamics {
namespace {

// Surface gravity as the paper and docs/paper-notes.md use it; GM and mean radius from the
// IAU/JPL values (GM/R^2 differs from g by spin and shape, by under 2 %).
const std::array<Body, 5> kBodies{{
    {"mars", 3.71, 4.282837e13, 3389.5e3, GravityModel::kUniform},
    {"moon", 1.62, 4.9028e12, 1737.4e3, GravityModel::kUniform},
    {"ceres", 0.28, 6.26284e10, 469.73e3, GravityModel::kInverseSquare},
    {"phobos", 0.0057, 7.087e5, 11.08e3, GravityModel::kInverseSquare},
    {"earth", 9.80665, 3.986004418e14, 6371.0e3, GravityModel::kUniform},
}};

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

}  // namespace

std::span<const Body> knownBodies() { return kBodies; }

std::optional<Body> findBody(std::string_view name) {
  const std::string key = lower(name);
  for (const Body& b : kBodies) {
    if (b.name == key) return b;
  }
  return std::nullopt;
}

std::string knownBodyNames() {
  std::string out;
  for (const Body& b : kBodies) {
    if (!out.empty()) out += ", ";
    out += b.name;
  }
  return out;
}

}  // namespace cliffhop::dynamics
