// What every executable of the suite shares (docs/conventions.md
// "Command-line tools"): --threads, --quiet, the mapping of errors to exit
// codes and one-line messages, provenance attributes and progress.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace lm::cli {

/// Options every tool has.
struct CommonOptions {
  int threads = 0;  ///< 0 = all cores
  bool quiet = false;
};

/// Adds --threads and --quiet to `app`, parses argv, limits TBB to the asked
/// thread count and calls `job`. Returns the process exit code: 0 success,
/// 1 a failed input or job (lm::Error or any std::exception: "<tool>: <message>"
/// on stderr), 2 a command-line mistake.
int run_tool(CLI::App& app, int argc, char** argv, const std::function<void()>& job);

/// --page N: the page of a multi-page lightmap atlas the tool works on
/// (unwrap --max-pages; scene::select_page checks it against the scene).
CLI::Option* add_page_option(CLI::App& app, int& page);

/// The options parsed by run_tool (valid inside `job`).
const CommonOptions& common_options();

/// Provenance for output headers: tool, version, the command line, and
/// "input:<path>" = content hash for every input path.
std::map<std::string, std::string> provenance(const std::string& tool, const std::vector<std::string>& inputs);

/// A progress line on stderr, only when stderr is a terminal and --quiet is off.
/// Thread-safe; updates at most ~10 times a second.
class Progress {
 public:
  explicit Progress(std::string stage);
  ~Progress();
  void update(double fraction);  ///< fraction in [0, 1]

 private:
  std::string stage_;
  bool enabled_;
  long long last_ms_ = -1000;
};

/// A warning line "<tool>: warning: <text>" on stderr (even with --quiet: warnings matter).
void warn(const std::string& text);

}  // namespace lm::cli
