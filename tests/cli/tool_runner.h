// Runs a built tool of the suite for end-to-end tests: exit status, stdout
// and stderr, and a scratch folder per test.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

namespace lm::test {

struct ToolRun {
  int exit_code = -1;
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};

inline std::string tool_path(const std::string& tool) { return std::string(LM_TOOLS_DIR) + "/" + tool; }

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// The scratch root of this build tree: two build trees (worktrees) running
/// the same test at once must not delete each other's files.
inline std::filesystem::path scratch_root() {
  return std::filesystem::temp_directory_path() / "lm-tests" /
         ("build-" + std::to_string(std::hash<std::string>{}(LM_TOOLS_DIR)));
}

/// A fresh empty folder named after the running test, removed first if present.
inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = scratch_root() / (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Runs `tool args` through the shell (args already quoted as needed).
inline ToolRun run(const std::string& tool, const std::string& args) {
  const std::filesystem::path dir = scratch_root();
  std::filesystem::create_directories(dir);
  const std::string stem = (dir / ("run-" + std::to_string(::getpid()))).string();
  const std::string command =
      tool_path(tool) + " " + args + " >" + stem + ".out 2>" + stem + ".err </dev/null";
  const int status = std::system(command.c_str());
  ToolRun result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = slurp(stem + ".out");
  result.err = slurp(stem + ".err");
  return result;
}

/// The error contract: exit 1, exactly one line on stderr that names `file`.
inline void expect_one_line_error(const ToolRun& run, const std::string& file) {
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_NE(run.err.find(file), std::string::npos) << run.err;
}

}  // namespace lm::test
