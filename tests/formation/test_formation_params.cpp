#include "cliffhop/formation/formation_params.hpp"

#include <gtest/gtest.h>

#include "cliffhop/core/error.hpp"

namespace cliffhop::formation {
namespace {

TEST(Formation, DefaultIsThePapersSquare) {
  const auto p = FormationParams::defaultPositions(4);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0], Eigen::Vector3d(1.5, 0, 1.5));
  EXPECT_EQ(p[1], Eigen::Vector3d(1.5, 0, 0));
  EXPECT_EQ(p[2], Eigen::Vector3d(0, 0, 1.5));
  EXPECT_EQ(p[3], Eigen::Vector3d(0, 0, 0));
}

TEST(Formation, OddCountsFillTopFirst) {
  const auto p = FormationParams::defaultPositions(3);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], Eigen::Vector3d(1.5, 0, 1.5));
  EXPECT_EQ(p[2], Eigen::Vector3d(0, 0, 1.5));
}

TEST(Formation, ResolveFillsAndChecks) {
  FormationParams f;
  f.robots = 6;
  f.resolve(0.3);
  EXPECT_EQ(f.positions.size(), 6u);

  f.robots = 5;  // positions now list 6
  EXPECT_THROW(f.resolve(0.3), InputError);

  f.robots = 2;
  f.positions = {{0, 0, 0}, {0.1, 0, 0}};
  try {
    f.resolve(0.3);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cliffhop::formation
