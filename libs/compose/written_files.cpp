#include "compose/written_files.h"

#include <cstdio>

#include "core/atomic_write.h"

namespace lm::compose {

WrittenFiles::~WrittenFiles() {
  if (!is_kept_)
    for (const std::string& path : paths_) std::remove(path.c_str());
}

void WrittenFiles::record(const std::string& path) {
  if (path != "-") paths_.push_back(path);
}

void WrittenFiles::bytes(const std::string& path, const std::string& data) {
  write_file_bytes(path, data);
  record(path);
}

}  // namespace lm::compose
