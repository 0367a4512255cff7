#include "cliffhop/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cliffhop {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cliffhop-atomic-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::size_t entries() const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}));
  }
  fs::path dir_;
};

TEST_F(AtomicFile, WritesAndReplaces) {
  const fs::path p = dir_ / "out.txt";
  writeTextFileAtomically(p, "first");
  EXPECT_EQ(read(p), "first");
  writeTextFileAtomically(p, "second");
  EXPECT_EQ(read(p), "second");
  EXPECT_EQ(entries(), 1u);  // no temporary left behind
}

TEST_F(AtomicFile, FailureLeavesTargetUntouchedAndNoTemporary) {
  const fs::path p = dir_ / "out.txt";
  writeTextFileAtomically(p, "kept");
  EXPECT_THROW(writeFileAtomically(p,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("generator failed");
                                   }),
               std::runtime_error);
  EXPECT_EQ(read(p), "kept");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicFile, MissingDirectoryIsAnInputError) {
  try {
    writeTextFileAtomically(dir_ / "no" / "such" / "out.txt", "x");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cliffhop
