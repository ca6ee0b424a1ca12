// The files one compose run writes, each atomically (core/atomic_write.h),
// removed again unless the whole run finished: a failed run leaves no
// output behind (docs/conventions.md "Command-line tools").
#pragma once

#include <string>
#include <vector>

namespace lm::compose {

class WrittenFiles {
 public:
  WrittenFiles() = default;
  WrittenFiles(const WrittenFiles&) = delete;
  WrittenFiles& operator=(const WrittenFiles&) = delete;
  /// Removes every recorded file unless keep() was called.
  ~WrittenFiles();

  /// Records `path`, just written, for removal on failure ("-", standard output, is not a file).
  void record(const std::string& path);
  /// Writes `data` to `path` (write_file_bytes) and records it.
  void bytes(const std::string& path, const std::string& data);
  /// The run finished: the files stay.
  void keep() { is_kept_ = true; }

 private:
  std::vector<std::string> paths_;
  bool is_kept_ = false;
};

}  // namespace lm::compose
