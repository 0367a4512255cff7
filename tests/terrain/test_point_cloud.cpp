#include "cliffhop/terrain/point_cloud.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "cliffhop/core/error.hpp"

namespace {

using namespace cliffhop::terrain;

std::string messageOf(auto&& f) {
  try {
    f();
  } catch (const cliffhop::InputError& e) {
    return e.what();
  }
  return "";
}

template <class T>
void append(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}

/// A binary little-endian PLY of \p n vertices (x, y, z of type T, plus extra properties).
template <class T>
std::string binaryPly(int n, const char* type) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\ncomment made by a test\n"
      "element vertex " +
      std::to_string(n) + "\nproperty uchar intensity\nproperty " + type + " x\nproperty " + type +
      " y\nproperty " + type +
      " z\nproperty float confidence\nelement face 0\n"
      "property list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < n; ++i) {
    append<unsigned char>(s, 7);
    append<T>(s, static_cast<T>(i));
    append<T>(s, static_cast<T>(0.5));
    append<T>(s, static_cast<T>(-i));
    append<float>(s, 1.0F);
  }
  return s;
}

TEST(PointCloud, ReadsXyzWithCommentsAndExtraColumns) {
  const auto p =
      parseXyz("# a scan\n1 2 3\n\n  4.5\t5 6 255 255 0  # coloured\n-1e-3 0 7\n", "a.xyz");
  ASSERT_EQ(p.size(), 3U);
  EXPECT_EQ(p[1], Eigen::Vector3d(4.5, 5, 6));
  EXPECT_EQ(p[2].x(), -1e-3);
}

TEST(PointCloud, BadXyzNamesTheLine) {
  EXPECT_NE(messageOf([] { (void)parseXyz("1 2 3\n1 nan 3\n", "a.xyz"); }).find("a.xyz:2:"),
            std::string::npos);
  EXPECT_NE(messageOf([] { (void)parseXyz("1 2 3\n1 2 inf\n", "a.xyz"); }).find("not finite"),
            std::string::npos);
  EXPECT_NE(messageOf([] { (void)parseXyz("1 2 x\n", "a.xyz"); }).find("'x' is not a number"),
            std::string::npos);
  EXPECT_NE(messageOf([] { (void)parseXyz("1 2\n", "a.xyz"); }).find("three coordinates"),
            std::string::npos);
  EXPECT_NE(messageOf([] { (void)parseXyz("# nothing\n\n", "a.xyz"); }).find("no points"),
            std::string::npos);
}

TEST(PointCloud, ReadsAsciiPly) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement camera 1\nproperty float f\nelement vertex 2\n"
      "property double x\nproperty double y\nproperty double z\nproperty uchar red\n"
      "end_header\n3.5\n1 2 3 200\n4 5 6 100\n";
  const auto p = parsePly(ply, "a.ply");
  ASSERT_EQ(p.size(), 2U);
  EXPECT_EQ(p[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_NE(messageOf([&] {
              (void)parsePly(ply.substr(0, ply.size() - 10), "a.ply");
            }).find("ends after 1 of 2 vertices"),
            std::string::npos);
}

TEST(PointCloud, ReadsBinaryPlyOfFloatsAndDoubles) {
  for (const auto& bytes : {binaryPly<float>(100, "float"), binaryPly<double>(100, "double")}) {
    const auto p = parsePly(bytes, "b.ply");
    ASSERT_EQ(p.size(), 100U);
    EXPECT_EQ(p[42], Eigen::Vector3d(42, 0.5, -42));
  }
  // Through a file, by its extension.
  const auto path = std::filesystem::temp_directory_path() / "cliffhop-test-cloud.ply";
  std::ofstream(path, std::ios::binary) << binaryPly<float>(10, "float32");
  EXPECT_EQ(readPointCloud(path).size(), 10U);
}

TEST(PointCloud, BadPlyIsAnError) {
  const std::string good = binaryPly<float>(50, "float");
  EXPECT_NE(messageOf([&] {
              (void)parsePly(good.substr(0, good.size() - 5), "b.ply");
            }).find("ends after 49 of 50 vertices"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { (void)parsePly(good.substr(0, 60), "b.ply"); }).find("b.ply"),
            std::string::npos);
  std::string be = good;
  be.replace(be.find("binary_little_endian"), 20, "binary_big_endian");
  EXPECT_NE(messageOf([&] { (void)parsePly(be, "b.ply"); }).find("binary_big_endian"),
            std::string::npos);
  std::string nan = good;
  const float q = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan[good.find("end_header\n") + 11 + 1 + 4], &q, 4);
  EXPECT_NE(messageOf([&] { (void)parsePly(nan, "b.ply"); }).find("vertex 0 has a coordinate"),
            std::string::npos);
  EXPECT_NE(messageOf([] {
              (void)parsePly(
                  "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
                  "property float y\nproperty float z\nend_header\n",
                  "e.ply");
            }).find("no points"),
            std::string::npos);
  EXPECT_NE(messageOf([] {
              (void)parsePly(
                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                  "property float y\nend_header\n1 2\n",
                  "e.ply");
            }).find("no float x, y, z"),
            std::string::npos);
  EXPECT_NE(messageOf([] { (void)parsePly("PLY?\n", "e.ply"); }).find("not a PLY file"),
            std::string::npos);
  EXPECT_NE(messageOf([] { (void)readPointCloud("cloud.las"); }).find(".las"), std::string::npos);
  EXPECT_NE(messageOf([] { (void)readPointCloud("/nonexistent/c.xyz"); }).find("no such"),
            std::string::npos);
}

}  // namespace
