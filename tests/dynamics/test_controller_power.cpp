#include "cliffhop/dynamics/controller_power.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cliffhop/core/format.hpp"

namespace cliffhop::dynamics {
namespace {

TEST(ControllerPower, IsAccurateOverTheWholeRange) {
  // The controller's factor safety err^-expo1 facold^beta is formed from err^2 by table
  // look-ups and a cubic (detail::ControllerPower); its stated accuracy, 2e-9 relative, over
  // the whole range, for the exponents of beta = 0 (Hairer's 0.2: 0.1 on err^2), the default
  // 0.04 and the largest allowed 0.2, and for the facold^beta side (negative q).
  for (const double q : {0.1, 0.5 * (0.2 - 0.75 * 0.04), 0.5 * (0.2 - 0.75 * 0.2), -0.02, -0.1}) {
    const detail::ControllerPower power(q);
    double worst = 0.0;
    for (double x = 1e-300; x < 1e300; x *= 1.000731) {
      worst = std::max(worst, std::abs(power(x) / std::pow(x, -q) - 1.0));
    }
    RecordProperty("pow_rel_error_q" + formatNumber(q, 3), formatNumber(worst, 3));
    EXPECT_LT(worst, 2e-9) << "q = " << q;
  }
}

TEST(ControllerPower, IsMadeOncePerExponentAndShared) {
  // Made once per exponent and shared: asked again, after another exponent was made, the
  // same object comes back (a fresh table per call would have another address).
  const detail::ControllerPower* const first = detail::sharedControllerPower(0.085);
  const detail::ControllerPower* const other = detail::sharedControllerPower(0.1);
  EXPECT_NE(first, other);
  EXPECT_EQ(detail::sharedControllerPower(0.085), first);
  EXPECT_EQ(detail::sharedControllerPower(0.1), other);
}

}  // namespace
}  // namespace cliffhop::dynamics
