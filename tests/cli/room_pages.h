// A real multi-page atlas for the tests of the tools that see the whole
// scene at once: scenes/real/room.glb unwrapped at 16 texels per metre into
// 256² pages (four of them), each page baked by `bake --page K`. Made once
// for all the processes of a test executable, in a folder of its own.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "exr/exr_io.h"
#include "tool_runner.h"

namespace lm::test {

struct RoomPages {
  std::filesystem::path dir, atlas, report;
  std::vector<std::filesystem::path> lightmaps;  ///< by page
  int pages = 0;
};

// Whether the room at `made` was completed after the tools and the scene it comes from last changed.
inline bool is_current(const RoomPages& made, const std::filesystem::path& stamp) {
  namespace fs = std::filesystem;
  if (!fs::exists(stamp)) return false;
  const auto made_at = fs::last_write_time(stamp);
  for (const fs::path& input : {fs::path(tool_path("unwrap")), fs::path(tool_path("bake")),
                                fs::path(std::string(LM_SOURCE_DIR) + "/scenes/real/room.glb")})
    if (fs::last_write_time(input) > made_at) return false;
  return fs::exists(made.atlas);
}

/// The room's pages in scratch_root()/`folder`, made there unless a run of
/// the current tools made them already. ctest runs each test of an
/// executable in a process of its own, several at once: a file lock lets
/// one of them make the room while the others wait. A failed tool fails
/// the test that asked.
inline const RoomPages& room_pages(const std::string& folder) {
  namespace fs = std::filesystem;
  static RoomPages room;
  if (room.pages > 0) return room;
  RoomPages made;
  made.dir = scratch_root() / folder;
  made.atlas = made.dir / "atlas.glb";
  made.report = made.dir / "atlas-report.json";
  made.pages = 4;  // unwrap's warning says so; the tests check the atlas records it
  for (int k = 0; k < made.pages; ++k) made.lightmaps.push_back(made.dir / ("page" + std::to_string(k) + ".exr"));
  fs::create_directories(scratch_root());
  const fs::path stamp = scratch_root() / (folder + ".done");
  const int lock = ::open((scratch_root() / (folder + ".lock")).c_str(), O_CREAT | O_RDWR, 0644);
  ::flock(lock, LOCK_EX);
  if (!is_current(made, stamp)) {
    fs::remove(stamp);
    fs::remove_all(made.dir);
    fs::create_directories(made.dir);
    const ToolRun unwrap = run("unwrap", std::string(LM_SOURCE_DIR) + "/scenes/real/room.glb -o " + made.atlas.string() +
                                             " --resolution 256 --texels-per-unit 16 --report " + made.report.string() +
                                             " --quiet");
    bool ok = unwrap.exit_code == 0;
    EXPECT_TRUE(ok) << unwrap.err;
    for (int k = 0; k < made.pages && ok; ++k) {
      const ToolRun bake = run("bake", made.atlas.string() + " --page " + std::to_string(k) + " --samples 4 -o " +
                                           made.lightmaps[std::size_t(k)].string() + " --quiet");
      ok = bake.exit_code == 0;
      EXPECT_TRUE(ok) << bake.err;
    }
    if (ok) std::ofstream(stamp) << "made\n";
  }
  ::flock(lock, LOCK_UN);
  ::close(lock);
  room = made;
  return room;
}

/// The paths joined by spaces, each behind `option` when one is given ("--warp a --warp b").
inline std::string listed(const std::vector<std::filesystem::path>& paths, const std::string& option = "") {
  std::string text;
  for (const auto& path : paths) text += (option.empty() ? " " : " " + option + " ") + path.string();
  return text;
}

/// A copy of `lightmap` with every texel 0 (a page blackened), at `path`.
inline std::filesystem::path blackened(const std::filesystem::path& lightmap, const std::filesystem::path& path) {
  exr::ExrFile file = exr::read_exr(lightmap.string());
  for (Channel& channel : file.image.channels) std::fill(channel.texels.begin(), channel.texels.end(), 0.0f);
  exr::write_exr(path.string(), file.image);
  return path;
}

}  // namespace lm::test
