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
  c.octree_bytes = 12345;
  c.octree_fingerprint = fileFingerprint("an octree");
  c.sites = {makeSite({1, 2, 3}, Eigen::Vector3d(0, 1, 1).normalized(), 0, c.classes, c.params),
             makeSite({4, 5, 6}, Eigen::Vector3d(0, 1, 0), 1, c.classes, c.params)};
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
  EXPECT_EQ(d.octree_bytes, 12345U);
  EXPECT_EQ(d.octree_fingerprint, fileFingerprint("an octree"));
  EXPECT_NE(d.octree_fingerprint, fileFingerprint("another octree"));
  // A site is stored as where it is, which way it faces and its class; the rest is derived
  // from the class's rating as when it was made.
  for (std::size_t i = 0; i < 2; ++i) {
    const GripSite& a = c.sites[i];
    const GripSite& b = d.sites[i];
    EXPECT_EQ(b.position, a.position);
    EXPECT_EQ(b.normal, a.normal);
    EXPECT_EQ(b.region, a.region);
    EXPECT_EQ(b.usable, a.usable);
    EXPECT_EQ(b.force_mean, a.force_mean);
    EXPECT_EQ(b.shear_capacity, a.shear_capacity);
    EXPECT_EQ(b.slope, a.slope);
    EXPECT_EQ(b.weight_capacity, a.weight_capacity);
  }
  EXPECT_TRUE(d.sites[0].usable);  // rock, 81 N in shear
  EXPECT_EQ(d.sites[0].force_mean, 97.0);
  EXPECT_FALSE(d.sites[1].usable);  // slab: nothing holds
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
  std::string v9 = bytes;
  v9[16] = 9;
  EXPECT_NE(messageOf(v9).find("version 9"), std::string::npos);
  EXPECT_THROW((void)readSiteFile("/nonexistent/x.sites"), cliffhop::InputError);
}

}  // namespace
