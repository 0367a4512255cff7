#include "cliffhop/dynamics/integrator_options.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cliffhop/core/error.hpp"

namespace cliffhop::dynamics {
namespace {

TEST(DopriOptions, TheDefaultsAreValid) { EXPECT_NO_THROW(validate(DopriOptions{})); }

TEST(DopriOptions, ValidateNamesTheFirstBadField) {
  DopriOptions o;
  o.max_steps = 0;
  o.beta = 0.5;
  EXPECT_THAT([&] { validate(o); }, ::testing::ThrowsMessage<InputError>(
                                        ::testing::HasSubstr("'max_steps' must be > 0, got 0")));
}

}  // namespace
}  // namespace cliffhop::dynamics
