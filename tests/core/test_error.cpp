#include "cliffhop/core/error.hpp"

#include <gtest/gtest.h>

namespace cliffhop {
namespace {

TEST(InputError, MessageNamesFileLineAndKey) {
  const InputError e("must be > 0 kg, got -3", "robot.mass_kg", "a.yaml", 7);
  EXPECT_STREQ(e.what(), "a.yaml:7: 'robot.mass_kg' must be > 0 kg, got -3");
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.key(), "robot.mass_kg");
}

TEST(InputError, LocatedAndPrefixedKeepTheDetail) {
  const InputError e = InputError("must be 1", "mass_kg").underKey("robot").locatedIn("f.yaml", 3);
  EXPECT_EQ(e.key(), "robot.mass_kg");
  EXPECT_STREQ(e.what(), "f.yaml:3: 'robot.mass_kg' must be 1");
  // An error that already names its file keeps it.
  const InputError f = e.locatedIn("other.yaml", 9);
  EXPECT_EQ(f.file(), "f.yaml");
  EXPECT_EQ(f.line(), 3);
}

TEST(InputError, WithoutLocation) {
  EXPECT_STREQ(InputError("no such scenario file", "", "x.yaml").what(),
               "x.yaml: no such scenario file");
  EXPECT_STREQ(InputError("bad").what(), "bad");
}

}  // namespace
}  // namespace cliffhop
