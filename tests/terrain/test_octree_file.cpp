#include "cliffhop/terrain/octree_file.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "cliffhop/core/error.hpp"

namespace {

using namespace cliffhop::terrain;
namespace fs = std::filesystem;

const std::string kCorridor = std::string(CLIFFHOP_TEST_DATA_DIR) + "/octomap-fr079-corridor.bt";

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "cliffhop-test-octree-file";
  fs::create_directories(d);
  return d / name;
}

std::string fileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

octomap::OcTree smallTree() {
  octomap::OcTree t(0.1);
  for (int i = 0; i < 30; ++i) {
    for (int k = 0; k < 20; ++k) t.updateNode(i * 0.1, 0.05 * (i % 3), k * 0.1, true);
  }
  t.updateNode(0.5, 1.0, 0.5, false);  // a free voxel too
  return t;
}

std::string messageOf(const std::string& bytes) {
  try {
    (void)parseOctree(bytes, "bad.bt");
  } catch (const cliffhop::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OctreeFile, LoadsTheRealCorridorScan) {
  OctreeFileInfo info;
  const auto t = readOctree(kCorridor, &info);
  EXPECT_TRUE(info.binary);
  EXPECT_NEAR(t->getResolution(), 0.08, 1e-12);
  EXPECT_EQ(t->size(), 532566U);
  EXPECT_EQ(info.nodes, t->size());
}

TEST(OctreeFile, WrittenFilesOpenInOctoMapsOwnReaders) {
  const octomap::OcTree t = smallTree();
  const fs::path bt = scratch("small.bt");
  const fs::path ot = scratch("small.ot");
  writeOctree(t, bt);
  writeOctree(t, ot);
  octomap::OcTree b(0.1);
  ASSERT_TRUE(b.readBinary(bt.string()));
  EXPECT_EQ(b.getNumLeafNodes(), t.getNumLeafNodes());
  std::unique_ptr<octomap::AbstractOcTree> o(octomap::AbstractOcTree::read(ot.string()));
  ASSERT_NE(o, nullptr);
  EXPECT_EQ(o->size(), t.size());
  // And in ours, with the same occupancy.
  const auto rb = readOctree(bt);
  const auto ro = readOctree(ot);
  for (int i = 0; i < 30; ++i) {
    const auto* n = rb->search(i * 0.1, 0.05 * (i % 3), 0.5);
    ASSERT_NE(n, nullptr);
    EXPECT_TRUE(rb->isNodeOccupied(n));
    const auto* m = ro->search(i * 0.1, 0.05 * (i % 3), 0.5);
    ASSERT_NE(m, nullptr);
    EXPECT_TRUE(ro->isNodeOccupied(m));
  }
  const auto* f = rb->search(0.5, 1.0, 0.5);
  ASSERT_NE(f, nullptr);
  EXPECT_FALSE(rb->isNodeOccupied(f));
}

TEST(OctreeFile, TruncatedFilesAreErrorsNotCrashes) {
  const octomap::OcTree t = smallTree();
  for (const char* name : {"t.bt", "t.ot"}) {
    const fs::path p = scratch(name);
    writeOctree(t, p);
    const std::string bytes = fileBytes(p);
    for (std::size_t cut :
         {bytes.size() - 1, bytes.size() / 2, bytes.size() / 5, std::size_t{10}}) {
      const std::string m = messageOf(bytes.substr(0, cut));
      EXPECT_NE(m, "") << name << " cut at " << cut;
      EXPECT_NE(m.find("bad.bt"), std::string::npos) << m;
    }
  }
  const std::string corridor = fileBytes(kCorridor);
  EXPECT_NE(messageOf(corridor.substr(0, corridor.size() - 1000)).find("truncated"),
            std::string::npos);
}

TEST(OctreeFile, CorruptDataIsAnError) {
  const octomap::OcTree t = smallTree();
  const fs::path p = scratch("c.bt");
  writeOctree(t, p);
  std::string bytes = fileBytes(p);
  const std::size_t data = bytes.find("data\n") + 5;
  // All "has children": deeper than 16 levels.
  std::string deep = bytes.substr(0, data) + std::string(4000, '\xff');
  EXPECT_NE(messageOf(deep).find("corrupt"), std::string::npos) << messageOf(deep);
  // Garbage in the data: the node count no longer matches, or the data ends early.
  std::string flipped = bytes;
  for (std::size_t i = data; i < flipped.size(); i += 7)
    flipped[i] = static_cast<char>(~flipped[i]);
  EXPECT_NE(messageOf(flipped), "");
}

TEST(OctreeFile, BadHeadersNameTheProblem) {
  EXPECT_NE(messageOf("").find("empty"), std::string::npos);
  EXPECT_NE(messageOf("hello\n").find("not an OctoMap octree file"), std::string::npos);
  EXPECT_NE(messageOf("# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0\ndata\n")
                .find("bad resolution"),
            std::string::npos);
  EXPECT_NE(messageOf("# Octomap OcTree binary file\nid OcTree\nsize 1\nres nan\ndata\n")
                .find("bad resolution"),
            std::string::npos);
  EXPECT_NE(messageOf("# Octomap OcTree binary file\nid ColorOcTree\nsize 1\nres 0.1\ndata\n")
                .find("ColorOcTree"),
            std::string::npos);
  EXPECT_NE(messageOf("# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.1\n").find("data"),
            std::string::npos);
  EXPECT_THROW((void)readOctree(scratch("none.bt")), cliffhop::InputError);
}

TEST(OctreeFile, WritingNeedsAnOctomapExtensionAndLeavesNothingOnError) {
  const octomap::OcTree t = smallTree();
  EXPECT_THROW(writeOctree(t, scratch("x.txt")), cliffhop::InputError);
  EXPECT_THROW(writeOctree(t, scratch("no/such/dir/x.bt")), cliffhop::InputError);
  EXPECT_FALSE(fs::exists(scratch("x.txt")));
}

}  // namespace
