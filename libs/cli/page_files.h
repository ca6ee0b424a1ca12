// Options that name one file per lightmap page (scene::AtlasInfo::pages):
// the tools that see the whole scene at once (compose, evaluate, preview)
// take a lightmap or warp EXR for every page of the atlas, in page order. A
// count that the command line alone shows is wrong is a command-line
// mistake (exit 2); one that is wrong for the scene read is the scene's
// error (exit 1).
#pragma once

#include <cstddef>
#include <string>

namespace lm::cli {

/// Throws CLI::ValidationError (exit 2) naming `option` and both counts when
/// it names `given` files but `expected` were due, one for each of the
/// `per` ("lightmaps") it goes with; with `optional`, none is also right.
void require_file_count(const std::string& option, std::size_t given, std::size_t expected, const std::string& per,
                        bool optional);

/// Throws lm::Error(`layout_path`, ...) naming `option` and both counts
/// unless `given` == `pages`, the lightmap pages of the layout read there.
void require_file_per_page(const std::string& layout_path, int pages, const std::string& option, std::size_t given);

}  // namespace lm::cli
