#include "cli/run_tool.h"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>

#include "core/error.h"
#include "core/hash.h"
#include "lm/version.h"

namespace lm::cli {
namespace {

CommonOptions g_options;
std::string g_tool = "lm";
std::string g_command_line;
std::mutex g_stderr_mutex;

// The command line as recorded in output headers. The output path,
// --threads and --quiet do not change what a tool computes, so they are left
// out: an output is byte-identical wherever it is written and whatever the
// thread count.
std::string command_line(int argc, char** argv) {
  std::ostringstream line;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--threads" || arg == "-o" || arg == "--output") {
      ++i;
      continue;
    }
    if (arg.rfind("--threads=", 0) == 0 || arg.rfind("--output=", 0) == 0 || arg == "-q" || arg == "--quiet") continue;
    line << (i ? " " : "") << arg;
  }
  return line.str();
}

long long now_ms() {
  using namespace std::chrono;
  return duration_cast<milliseconds>(steady_clock::now().time_since_epoch()).count();
}

// Errors are printed as one line: a message with newlines is folded.
std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

}  // namespace

int run_tool(CLI::App& app, int argc, char** argv, const std::function<void()>& job) {
  g_tool = std::filesystem::path(argv[0]).filename().string();
  g_command_line = command_line(argc, argv);
  app.add_option("--threads", g_options.threads, "Worker threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app.add_flag("-q,--quiet", g_options.quiet, "No progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);  // --help
    std::cerr << g_tool << ": " << one_line(error.what()) << " (see --help)\n";
    return 2;
  }
  const int threads = g_options.threads > 0 ? g_options.threads : tbb::info::default_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  try {
    job();
    return 0;
  } catch (const std::bad_alloc&) {
    std::cerr << g_tool << ": out of memory\n";
  } catch (const std::exception& error) {
    std::cerr << g_tool << ": " << one_line(error.what()) << "\n";
  }
  return 1;
}

CLI::Option* add_page_option(CLI::App& app, int& page) {
  return app.add_option("--page", page, "Lightmap page of the atlas to work on (unwrap packs several when its charts at "
                                        "--texels-per-unit need them)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

const CommonOptions& common_options() { return g_options; }

std::map<std::string, std::string> provenance(const std::string& tool, const std::vector<std::string>& inputs) {
  std::map<std::string, std::string> attributes{
      {"tool", tool}, {"version", kVersion}, {"command", g_command_line}};
  for (const std::string& input : inputs)
    attributes["input:" + input] = input == "-" ? "stdin" : file_hash(input);
  return attributes;
}

Progress::Progress(std::string stage)
    : stage_(std::move(stage)), enabled_(!g_options.quiet && ::isatty(STDERR_FILENO)) {}

Progress::~Progress() {
  if (!enabled_ || last_ms_ < 0) return;
  std::lock_guard<std::mutex> lock(g_stderr_mutex);
  std::cerr << "\r" << g_tool << ": " << stage_ << " done      \n";
}

void Progress::update(double fraction) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(g_stderr_mutex);
  const long long now = now_ms();
  if (now - last_ms_ < 100) return;
  last_ms_ = now;
  char percent[16];
  std::snprintf(percent, sizeof percent, "%5.1f%%", 100.0 * fraction);
  std::cerr << "\r" << g_tool << ": " << stage_ << " " << percent << std::flush;
}

void warn(const std::string& text) {
  std::lock_guard<std::mutex> lock(g_stderr_mutex);
  std::cerr << g_tool << ": warning: " << one_line(text) << "\n";
}

}  // namespace lm::cli
