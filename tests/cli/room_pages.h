// A real multi-page atlas for the tests of the tools that see the whole
// scene at once: scenes/real/room.glb unwrapped at 16 texels per metre into
// 256² pages (four of them), each page baked by `bake --page K`. Built once
// per test executable, in a folder of its own.
#pragma once

#include <algorithm>
#include <filesystem>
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

/// The room's pages, made in scratch_root()/`folder` on the first call (a
/// failed tool fails the test that asked).
inline const RoomPages& room_pages(const std::string& folder) {
  static RoomPages room;
  if (room.pages > 0) return room;
  RoomPages made;
  made.dir = scratch_root() / folder;
  std::filesystem::remove_all(made.dir);
  std::filesystem::create_directories(made.dir);
  made.atlas = made.dir / "atlas.glb";
  made.report = made.dir / "atlas-report.json";
  const ToolRun unwrap = run("unwrap", std::string(LM_SOURCE_DIR) + "/scenes/real/room.glb -o " + made.atlas.string() +
                                           " --resolution 256 --texels-per-unit 16 --report " + made.report.string() +
                                           " --quiet");
  EXPECT_EQ(unwrap.exit_code, 0) << unwrap.err;
  made.pages = 4;  // unwrap's warning says so; the tests check the atlas records it
  for (int k = 0; k < made.pages; ++k) {
    made.lightmaps.push_back(made.dir / ("page" + std::to_string(k) + ".exr"));
    const ToolRun bake = run("bake", made.atlas.string() + " --page " + std::to_string(k) + " --samples 4 -o " +
                                         made.lightmaps.back().string() + " --quiet");
    EXPECT_EQ(bake.exit_code, 0) << bake.err;
  }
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
