#include "cliffhop/core/fields.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "cliffhop/core/format.hpp"

namespace cliffhop {
namespace {

TEST(Bounds, PositiveExcludesZeroAndNonFinite) {
  const Bounds b = Bounds::positive();
  EXPECT_TRUE(b.contains(1e-300));
  EXPECT_FALSE(b.contains(0.0));
  EXPECT_FALSE(b.contains(-1.0));
  EXPECT_FALSE(b.contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(b.contains(std::numeric_limits<double>::infinity()));
  EXPECT_EQ(b.describe(), "> 0");
}

TEST(Bounds, ClosedAndOpenEnds) {
  EXPECT_TRUE(Bounds::closed(0, 1).contains(1.0));
  EXPECT_FALSE(Bounds::openClosed(0, 1).contains(0.0));
  EXPECT_TRUE(Bounds::openClosed(0, 1).contains(1.0));
  EXPECT_FALSE(Bounds::open(0, 90).contains(90.0));
  EXPECT_EQ(Bounds::openClosed(0, 1).describe(), "in (0, 1]");
  EXPECT_EQ(Bounds::nonNegative().describe(), ">= 0");
  // Any finite value, but still no NaN.
  EXPECT_TRUE(Bounds::any().contains(-1e300));
  EXPECT_FALSE(Bounds::any().contains(std::numeric_limits<double>::quiet_NaN()));
}

TEST(IntBounds, BothEndsIncluded) {
  const IntBounds b{2, 8};
  EXPECT_TRUE(b.contains(2));
  EXPECT_TRUE(b.contains(8));
  EXPECT_FALSE(b.contains(9));
  EXPECT_EQ(b.describe(), "in [2, 8]");
}

TEST(Interval, MidWidthAt) {
  const Interval i{12e-6, 25e-6};
  EXPECT_DOUBLE_EQ(i.mid(), 18.5e-6);
  EXPECT_DOUBLE_EQ(i.width(), 13e-6);
  EXPECT_DOUBLE_EQ(i.at(0.0), 12e-6);
  EXPECT_DOUBLE_EQ(i.at(1.0), 25e-6);
  EXPECT_TRUE(i.contains(20e-6));
  EXPECT_FALSE(i.contains(26e-6));
}

TEST(FormatNumber, ShortestRoundTrip) {
  EXPECT_EQ(formatNumber(3.71), "3.71");
  EXPECT_EQ(formatNumber(1.2e-5), "1.2e-05");
  EXPECT_EQ(formatNumber(0.1 + 0.2), "0.30000000000000004");
  for (double x : {3.71, 1.0 / 3.0, 6.02214076e23, -4.9e-300}) {
    EXPECT_EQ(std::stod(formatNumber(x)), x) << formatNumber(x);
  }
  EXPECT_EQ(formatNumber(1.2345678, 3), "1.23");
}

}  // namespace
}  // namespace cliffhop
