#include "cli/page_files.h"

#include <CLI/CLI.hpp>

#include "core/error.h"

namespace lm::cli {
namespace {

std::string files(std::size_t count) { return std::to_string(count) + (count == 1 ? " file" : " files"); }

}  // namespace

void require_file_count(const std::string& option, std::size_t given, std::size_t expected, const std::string& per,
                        bool optional) {
  if (given == expected || (optional && given == 0)) return;
  throw CLI::ValidationError(option, files(given) + " for " + std::to_string(expected) + " " + per +
                                         " (one per lightmap page, in page order" + (optional ? ", or none)" : ")"));
}

void require_file_per_page(const std::string& layout_path, int pages, const std::string& option, std::size_t given) {
  if (given == std::size_t(pages)) return;
  throw Error(layout_path, std::to_string(pages) + (pages == 1 ? " lightmap page" : " lightmap pages") + " but " +
                               option + " names " + files(given) + " (one per page, in page order)");
}

}  // namespace lm::cli
