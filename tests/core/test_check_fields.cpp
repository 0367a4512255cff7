#include "cliffhop/core/check_fields.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "cliffhop/core/error.hpp"

namespace cliffhop {
namespace {

using ::testing::HasSubstr;

struct Inner {
  int count{3};
  template <class S, class V>
  static void describe(S& s, V& v) {
    v.integer("count", s.count, IntBounds{1, 5}, "how many");
  }
};

struct Outer {
  double length{1.0};
  double share{0.5};
  Inner inner{};
  template <class S, class V>
  static void describe(S& s, V& v) {
    v.number("length_m", s.length, Bounds::positive(), "m", "a length");
    v.number("share", s.share, Bounds::closed(0.0, 1.0), "-", "a fraction");
    v.section("inner", s.inner, "a section");
  }
};

std::string failure(const Outer& o) {
  try {
    checkFields(o);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(CheckFields, PassesValuesInRange) { EXPECT_EQ(failure(Outer{}), ""); }

TEST(CheckFields, NamesTheKeyTheRangeAndTheUnit) {
  Outer o;
  o.length = -2.0;
  EXPECT_THAT(failure(o), HasSubstr("length_m"));
  EXPECT_THAT(failure(o), HasSubstr("must be > 0 m, got -2"));
}

TEST(CheckFields, GivesNoUnitForADimensionlessField) {
  Outer o;
  o.share = 1.5;
  EXPECT_THAT(failure(o), HasSubstr("must be in [0, 1], got 1.5"));
}

TEST(CheckFields, NamesASectionsFieldByItsDottedKey) {
  Outer o;
  o.inner.count = 9;
  EXPECT_THAT(failure(o), HasSubstr("inner.count"));
  EXPECT_THAT(failure(o), HasSubstr("must be in [1, 5], got 9"));
}

}  // namespace
}  // namespace cliffhop
