#include "cliffhop/dynamics/body.hpp"

#include <algorithm>
#include <array>
#include <cctype>

namespace cliffhop::dynamics {
namespace {

// One consistent set: for every body the surface gravity is GM/R^2 (to the digits shown; a
// test holds them within 0.1 %), so that the inverse-square model, which puts the point mass GM
// at depth R under the start, begins a hop with the same g as the uniform model.
//
// - Mars: g = 3.71 m/s^2, the paper's value, on which the thruster calibration and every
//   comparison with the paper rest. It is the NASA Mars Fact Sheet's surface gravity, which the
//   fact sheet gives at the equator, so R is the equatorial radius 3396.2 km (fact sheet), not
//   the volumetric mean 3389.5 km (whose GM/R^2 is 3.728, 0.5 % above). GM 42828.37 km^3/s^2
//   (JPL, fact sheet). GM/R^2 = 3.7132.
// - Moon: GM 4902.8 km^3/s^2 (JPL; the NASA Moon Fact Sheet's 0.00490e6) and volumetric mean
//   radius 1737.4 km (fact sheet); g = GM/R^2 = 1.624 (the fact sheet rounds it to 1.62).
// - Ceres: GM 62.6284 km^3/s^2 (IAU/JPL, from Dawn's tracking) and mean radius 469.7 km (Dawn's
//   shape; NASA gives 62.6 km^3/s^2 and 469.7 km); g = GM/R^2 = 0.2839.
// - Phobos: GM 7.087e-4 km^3/s^2 (Jacobson 2010, AJ 139, from spacecraft tracking) and mean
//   radius 11.08 km (Willner et al. 2014, from Mars Express images); g = GM/R^2 = 0.005773.
// - Earth: GM 398600.4418 km^3/s^2 (IERS/WGS 84) and mean radius 6371.0 km (NASA Earth Fact
//   Sheet); g = GM/R^2 = 9.820, gravitation without the spin's centrifugal part (standard
//   gravity, 9.80665, includes it and is the Isp's g0, kStandardGravity).
const std::array<Body, 5> kBodies{{
    {"mars", 3.71, 4.282837e13, 3396.2e3, GravityModel::kUniform},
    {"moon", 1.624, 4.9028e12, 1737.4e3, GravityModel::kUniform},
    {"ceres", 0.2839, 6.26284e10, 469.7e3, GravityModel::kInverseSquare},
    {"phobos", 0.005773, 7.087e5, 11.08e3, GravityModel::kInverseSquare},
    {"earth", 9.820, 3.986004418e14, 6371.0e3, GravityModel::kUniform},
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
