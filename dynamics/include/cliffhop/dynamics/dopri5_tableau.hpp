#pragma once
/// \file dopri5_tableau.hpp
/// The Butcher tableau of the Dormand–Prince 5(4) pair (Dormand & Prince 1980) with the
/// coefficients of its 4th-order continuous extension, as in Hairer, Nørsett & Wanner,
/// "Solving Ordinary Differential Equations I", 2nd ed., section II.5 and II.6, and their
/// code DOPRI5. The 7th stage is evaluated at the new point (FSAL: first same as last).

namespace cliffhop::dynamics::dopri5 {

// Nodes c_i.
inline constexpr double c2 = 1.0 / 5.0;
inline constexpr double c3 = 3.0 / 10.0;
inline constexpr double c4 = 4.0 / 5.0;
inline constexpr double c5 = 8.0 / 9.0;

// Stage coefficients a_ij.
inline constexpr double a21 = 1.0 / 5.0;
inline constexpr double a31 = 3.0 / 40.0;
inline constexpr double a32 = 9.0 / 40.0;
inline constexpr double a41 = 44.0 / 45.0;
inline constexpr double a42 = -56.0 / 15.0;
inline constexpr double a43 = 32.0 / 9.0;
inline constexpr double a51 = 19372.0 / 6561.0;
inline constexpr double a52 = -25360.0 / 2187.0;
inline constexpr double a53 = 64448.0 / 6561.0;
inline constexpr double a54 = -212.0 / 729.0;
inline constexpr double a61 = 9017.0 / 3168.0;
inline constexpr double a62 = -355.0 / 33.0;
inline constexpr double a63 = 46732.0 / 5247.0;
inline constexpr double a64 = 49.0 / 176.0;
inline constexpr double a65 = -5103.0 / 18656.0;

// 5th-order weights b_i (also row 7 of the tableau; b2 = b7 = 0).
inline constexpr double b1 = 35.0 / 384.0;
inline constexpr double b3 = 500.0 / 1113.0;
inline constexpr double b4 = 125.0 / 192.0;
inline constexpr double b5 = -2187.0 / 6784.0;
inline constexpr double b6 = 11.0 / 84.0;

// Error weights e_i = b_i - bhat_i (5th minus embedded 4th order; e2 = 0).
inline constexpr double e1 = 71.0 / 57600.0;
inline constexpr double e3 = -71.0 / 16695.0;
inline constexpr double e4 = 71.0 / 1920.0;
inline constexpr double e5 = -17253.0 / 339200.0;
inline constexpr double e6 = 22.0 / 525.0;
inline constexpr double e7 = -1.0 / 40.0;

// Dense output d_i (Hairer's DOPRI5 CONTD5; d2 = 0).
inline constexpr double d1 = -12715105075.0 / 11282082432.0;
inline constexpr double d3 = 87487479700.0 / 32700410799.0;
inline constexpr double d4 = -10690763975.0 / 1880347072.0;
inline constexpr double d5 = 701980252875.0 / 199316789632.0;
inline constexpr double d6 = -1453857185.0 / 822651844.0;
inline constexpr double d7 = 69997945.0 / 29380423.0;

}  // namespace cliffhop::dynamics::dopri5
