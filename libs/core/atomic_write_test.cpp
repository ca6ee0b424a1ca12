#include "core/atomic_write.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/hash.h"

namespace lm {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "lm-core-tests" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(AtomicWrite, RenamesTheFinishedFileIntoPlace) {
  const fs::path dir = fresh_dir("rename");
  const std::string target = (dir / "out.txt").string();
  write_atomically(target, [](const std::string& temporary) { std::ofstream(temporary) << "done"; });
  EXPECT_EQ(read_file_bytes(target), "done");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
}

TEST(AtomicWrite, AFailedWriteLeavesNothingBehind) {
  const fs::path dir = fresh_dir("failure");
  const std::string target = (dir / "out.exr").string();
  EXPECT_THROW(write_atomically(target,
                                [](const std::string& temporary) {
                                  std::ofstream(temporary) << "partial";
                                  throw Error(temporary, "disk on fire");
                                }),
               Error);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(AtomicWrite, AFailedWriteKeepsTheOldFile) {
  const fs::path dir = fresh_dir("keep");
  const std::string target = (dir / "out.txt").string();
  std::ofstream(target) << "old";
  EXPECT_THROW(write_atomically(target, [](const std::string&) { throw Error("x", "y"); }), Error);
  EXPECT_EQ(read_file_bytes(target), "old");
}

TEST(ReadFileBytes, MissingFileNamesThePath) {
  try {
    read_file_bytes("/nonexistent/lightmap.exr");
    FAIL();
  } catch (const Error& error) {
    EXPECT_EQ(std::string(error.what()).rfind("/nonexistent/lightmap.exr: ", 0), 0u) << error.what();
  }
}

TEST(Hash, Fnv1aMatchesThePublishedTestVectors) {
  // Test vectors of the FNV reference (Fowler, Noll, Vo): "" and "a".
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(hex64(0xaf63dc4c8601ec8cull), "af63dc4c8601ec8c");
}

}  // namespace
}  // namespace lm
