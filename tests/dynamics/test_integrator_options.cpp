#include "cliffhop/dynamics/integrator_options.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cliffhop/core/error.hpp"

namespace cliffhop::dynamics {
namespace {

TEST(DopriOptions, TheDefaultsAreValid) { EXPECT_NO_THROW(validate(DopriOptions{})); }

TEST(DopriOptions, ValidateNamesTheFirstBadField) {
  DopriOptions o;
  o.beta = 0.5;
  o.max_steps = 0;
  try {
    validate(o);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "max_steps");
    EXPECT_THAT(e.what(), ::testing::HasSubstr("must be > 0, got 0"));
  }
}

}  // namespace
}  // namespace cliffhop::dynamics
