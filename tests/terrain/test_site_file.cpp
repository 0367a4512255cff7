#include "cliffhop/terrain/site_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "cliffhop/core/error.hpp"

namespace {

using namespace cliffhop::terrain;

SiteFileContents sample() {
  SiteFileContents c;
  c.resolution = 0.1;
  c.params.spacing = 0.4;
  RegionClass r{"rock", {}, {}};
  r.rating.force_mean = 97.0;
  r.rating.shear_capacity = 81.0;
  c.classes = {r, RegionClass{"slab", {}, {}}};
  c.height_field = HeightField(0.05, 0.05, 0.1, 3, 2, {0.f, 1.f, 2.f, 3.f, 4.f, 5.f});
  GripSite s;
  s.position = {1, 2, 3};
  s.normal = Eigen::Vector3d(0, 1, 1).normalized();
  s.region = 1;
  s.usable = true;
  s.weight_capacity = std::numeric_limits<double>::infinity();
  c.sites = {s, GripSite{}};
  return c;
}

std::string messageOf(const std::string& bytes) {
  try {
    (void)decodeSiteFile(bytes, "f.sites");
  } catch (const cliffhop::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SiteFile, RoundTrips) {
  const SiteFileContents c = sample();
  const SiteFileContents d = decodeSiteFile(encodeSiteFile(c), "x");
  EXPECT_EQ(d.resolution, c.resolution);
  EXPECT_EQ(d.params.spacing, 0.4);
  ASSERT_EQ(d.classes.size(), 2U);
  EXPECT_EQ(d.classes[0].name, "rock");
  EXPECT_EQ(d.classes[0].rating.shear_capacity, 81.0);
  EXPECT_EQ(d.height_field.heights(), c.height_field.heights());
  EXPECT_EQ(d.height_field.x0(), 0.05);
  ASSERT_EQ(d.sites.size(), 2U);
  EXPECT_EQ(d.sites[0].position, c.sites[0].position);
  EXPECT_EQ(d.sites[0].normal, c.sites[0].normal);
  EXPECT_EQ(d.sites[0].region, 1);
  EXPECT_TRUE(d.sites[0].usable);
  EXPECT_TRUE(std::isinf(d.sites[0].weight_capacity));
  EXPECT_EQ(siteFilePath("dir/cliff.bt"), std::filesystem::path("dir/cliff.sites"));
}

TEST(SiteFile, CorruptOrTruncatedFilesAreErrors) {
  const std::string bytes = encodeSiteFile(sample());
  EXPECT_NE(messageOf(bytes.substr(0, bytes.size() - 3)).find("truncated"), std::string::npos);
  EXPECT_NE(messageOf(bytes.substr(0, 20)).find("f.sites"), std::string::npos);
  std::string flipped = bytes;
  flipped[bytes.size() - 9] ^= 0x10;
  EXPECT_NE(messageOf(flipped).find("checksum"), std::string::npos);
  EXPECT_NE(messageOf("not a site file at all, but long enough for a header.").find("magic"),
            std::string::npos);
  std::string v2 = bytes;
  v2[16] = 2;
  EXPECT_NE(messageOf(v2).find("version 2"), std::string::npos);
  EXPECT_THROW((void)readSiteFile("/nonexistent/x.sites"), cliffhop::InputError);
}

}  // namespace
