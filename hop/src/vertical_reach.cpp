#include "cliffhop/hop/vertical_reach.hpp"

#include <cmath>
#include <limits>

#include "cliffhop/core/constants.hpp"
#include "cliffhop/dynamics/integrator.hpp"
#include "cliffhop/hop/burn_coast.hpp"

namespace cliffhop::hop {

VerticalReach verticalReach(const dynamics::RobotParams& robot,
                            const dynamics::GravityField& gravity, double propellant, double mass) {
  VerticalReach out;
  const double m0 = mass > 0.0 ? mass : robot.mass;
  const double T = robot.thruster.thrust_max;
  const double mdot = T / (robot.thruster.isp * kStandardGravity);
  out.burn_time = propellant / mdot;
  out.lifts = T > m0 * gravity.surfaceGravity();
  if (!out.lifts || propellant <= 0.0) {
    out.burn_time = out.lifts ? 0.0 : out.burn_time;
    return out;
  }
  if (gravity.isUniform()) {
    const BurnCoastHop h =
        burnCoastForBurnTime(m0, T, robot.thruster.isp, gravity.surfaceGravity(), out.burn_time);
    out.rise = h.rise;
    out.flight_time = h.flight_time;
    out.burnout_speed = h.burnout_speed;
    out.burnout_height = h.burnout_height;
    out.escape_speed = std::numeric_limits<double>::infinity();
    return out;
  }
  // Inverse-square: integrate the radial burn (height z, speed v, mass m).
  using State = Eigen::Vector3d;
  const double gm = gravity.gm(), R = gravity.radius();
  auto burn = [&](double /*t*/, const State& x, State& dx) {
    const double r = R + x(0);
    dx(0) = x(1);
    dx(1) = T / x(2) - gm / (r * r);
    dx(2) = -mdot;
  };
  const auto b = dynamics::integrateDopri5(burn, 0.0, State(0.0, 0.0, m0), out.burn_time);
  out.burnout_height = b.x(0);
  out.burnout_speed = b.x(1);
  const double rb = R + b.x(0);
  out.escape_speed = std::sqrt(2.0 * gm / rb);
  if (out.burnout_speed >= out.escape_speed) {
    out.escapes = true;
    out.rise = std::numeric_limits<double>::infinity();
    out.flight_time = std::numeric_limits<double>::infinity();
    return out;
  }
  // Coast: energy gives the apex; the time to it is that of a radial Kepler orbit, found by
  // integrating to the apex event (speed crossing zero).
  const double ra = 1.0 / (1.0 / rb - out.burnout_speed * out.burnout_speed / (2.0 * gm));
  out.rise = ra - R;
  using Coast = Eigen::Vector2d;
  auto coast = [&](double /*t*/, const Coast& x, Coast& dx) {
    const double r = R + x(0);
    dx(0) = x(1);
    dx(1) = -gm / (r * r);
  };
  dynamics::Event<Coast> apex;
  apex.g = [](double, const Coast& x) { return x(1); };
  apex.direction = dynamics::EventDirection::kFalling;
  apex.terminal = true;
  apex.name = "apex";
  const dynamics::Event<Coast> events[] = {apex};
  // Bound the search: a radial orbit reaches its apex within the period of the ellipse of
  // semi-major axis ra / 2 (half of it, with margin).
  const double a = 0.5 * ra;
  const double t_bound = 2.0 * kPi * std::sqrt(a * a * a / gm);
  const auto c = dynamics::integrateDopri5(coast, 0.0, Coast(b.x(0), b.x(1)), t_bound,
                                           dynamics::DopriOptions{},
                                           std::span<const dynamics::Event<Coast>>(events));
  out.flight_time = out.burn_time + c.t;
  return out;
}

}  // namespace cliffhop::hop
