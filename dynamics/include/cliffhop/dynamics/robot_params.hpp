#pragma once
/// \file robot_params.hpp
/// Parameters of one SphereX robot (paper Sec. III-A, III-B): a 3 kg, 0.3 m sphere with a
/// thruster along body +z and 3-axis reaction wheels under the PD law of eq. 1.

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/fields.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::dynamics {

/// The main thruster, fixed along body +z.
///
/// The defaults are calibrated (docs/physics.md) so that a vertical full-thrust burn followed by
/// a coast to the apex on Mars, with the mass falling as dm/dt = -T/(Isp g0), rises 1.27 m in
/// 1.50 s on 5.00 g of propellant: the paper's headline hop. 340 s is optimistic for
/// RP-1/H2O2 (the Gamma engines reached 250–265 s); it stays a parameter.
struct ThrusterParams {
  double thrust_max{15.99};  ///< largest thrust [N]
  double isp{340.2};         ///< specific impulse [s]

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.number("thrust_max_n", s.thrust_max, Bounds::positive(), "N",
             "largest thrust of the main engine (along body +z)");
    v.number("isp_s", s.isp, Bounds::positive(), "s", "specific impulse of the main engine");
  }
};

/// 3-axis reaction wheels; limits are per axis.
struct ReactionWheelParams {
  double torque_max{0.02};     ///< largest torque of one wheel [N m]
  double momentum_max{0.05};   ///< largest stored angular momentum of one wheel [N m s]
  double wheel_inertia{1e-4};  ///< moment of inertia of one wheel about its spin axis [kg m^2]

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.number("torque_max_nm", s.torque_max, Bounds::positive(), "N m",
             "largest torque one wheel applies to the body");
    v.number("momentum_max_nms", s.momentum_max, Bounds::positive(), "N m s",
             "largest angular momentum one wheel stores (saturation)");
    v.number("wheel_inertia_kg_m2", s.wheel_inertia, Bounds::positive(), "kg m^2",
             "moment of inertia of one wheel about its spin axis");
  }
};

/// Gains of the attitude PD law (eq. 1), tau = Kp (e_des - e) + Kd (w_des - w) with e the
/// attitude error as a rotation vector. The paper prints the law with a leading minus sign on
/// its error convention; cliffhop's sign is the one that is stable (docs/physics.md).
struct AttitudeGains {
  double kp{0.43};  ///< proportional gain [N m / rad]
  double kd{0.22};  ///< derivative gain [N m s / rad]

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.number("kp_nm_per_rad", s.kp, Bounds::nonNegative(), "N m/rad",
             "proportional gain Kp of eq. 1 (0 in rate-tracking mode is allowed)");
    v.number("kd_nms_per_rad", s.kd, Bounds::nonNegative(), "N m s/rad",
             "derivative gain Kd of eq. 1 (the paper sets Kd = 0 for hops on level ground)");
  }
};

/// One robot.
struct RobotParams {
  double mass{3.0};        ///< mass at the start of the climb, propellant included [kg]
  double diameter{0.3};    ///< sphere diameter [m]
  double inertia{0.027};   ///< moment of inertia about a diameter [kg m^2] (0.4 m r^2: solid)
  double propellant{1.0};  ///< propellant aboard at the start [kg]
  ThrusterParams thruster{};
  ReactionWheelParams wheels{};
  AttitudeGains attitude{};

  /// Radius [m].
  [[nodiscard]] double radius() const noexcept { return 0.5 * diameter; }
  /// Dry mass, without propellant [kg].
  [[nodiscard]] double dryMass() const noexcept { return mass - propellant; }

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.number("mass_kg", s.mass, Bounds::positive(), "kg",
             "mass at the start of the climb, propellant included (paper: 3 kg)");
    v.number("diameter_m", s.diameter, Bounds::positive(), "m", "sphere diameter (paper: 0.3 m)");
    v.number("inertia_kg_m2", s.inertia, Bounds::positive(), "kg m^2",
             "moment of inertia about a diameter (0.4 m r^2 for a solid sphere)");
    v.number("propellant_kg", s.propellant, Bounds::nonNegative(), "kg",
             "propellant aboard at the start of the climb (paper: 1 kg)");
    v.section("thruster", s.thruster, "main engine along body +z");
    v.section("wheels", s.wheels, "3-axis reaction wheels");
    v.section("attitude", s.attitude, "PD attitude law of eq. 1");
  }

  /// Cross-field checks; throws InputError naming the field.
  void validate() const {
    if (propellant >= mass) {
      throw InputError(
          "must be less than mass_kg (" + formatNumber(mass) + "), got " + formatNumber(propellant),
          "propellant_kg");
    }
    // No rigid body of this mass and radius has a larger moment of inertia than a thin shell.
    const double shell = (2.0 / 3.0) * mass * radius() * radius();
    if (inertia > shell * (1.0 + 1e-12)) {
      throw InputError("exceeds that of a thin spherical shell of this mass and diameter (" +
                           formatNumber(shell) + " kg m^2), got " + formatNumber(inertia),
                       "inertia_kg_m2");
    }
  }
};

}  // namespace cliffhop::dynamics
