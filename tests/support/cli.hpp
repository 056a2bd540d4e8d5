#pragma once
// Runs the rockblast command line from a test and captures what it printed.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

namespace rb::test {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

inline CliResult run_cli(const std::string& args) {
  const std::string cmd = std::string(ROCKBLAST_BINARY) + " " + args + " 2>&1";
  CliResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string source_path(const std::string& rel) {
  return std::string(ROCKBLAST_SOURCE_DIR) + "/" + rel;
}

/// A shipped case's name as a test name ("sph-noh" -> "sph_noh": gtest allows no '-').
inline std::string case_test_name(std::string name) {
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

/// Removes this process's scratch folders at exit, unless ROCKBLAST_KEEP_TEST_OUTPUT is set.
struct ScratchCleanup {
  std::vector<std::filesystem::path> dirs;
  ~ScratchCleanup() {
    if (std::getenv("ROCKBLAST_KEEP_TEST_OUTPUT")) return;
    std::error_code ec;
    for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
  }
};
inline ScratchCleanup g_scratch_cleanup;

/// A fresh scratch folder under the system temp folder. The process id is part of its name:
/// test executables of several builds (worktrees) may run at the same time on one machine,
/// and a shared name let one delete the other's output mid-run.
inline std::filesystem::path scratch(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() /
           ("rockblast-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  g_scratch_cleanup.dirs.push_back(p);
  return p;
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

inline nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

/// Writes a case built in the test to dir/case.json and runs it into dir/out (result.h5,
/// summary.json there); threads 0 leaves the CLI's default.
inline CliResult run_case_json(const nlohmann::json& c, const std::filesystem::path& dir,
                               int threads = 0) {
  write_file(dir / "case.json", c.dump(2));
  return run_cli("run " + (dir / "case.json").string() + " --out " + (dir / "out").string() +
                 (threads > 0 ? " --threads " + std::to_string(threads) : std::string()) +
                 " --log warn");
}

/// Runs a case through the CLI into a fresh scratch folder and returns its summary.json,
/// checking the run completed.
inline nlohmann::json run_case(const std::string& case_file, int threads, const std::string& name,
                               const std::string& extra = "") {
  const auto dir = scratch(name);
  const auto r = run_cli("run " + source_path(case_file) + " --out " + dir.string() +
                         " --threads " + std::to_string(threads) + " --log warn " + extra);
  if (r.exit_code != 0) return {{"status", "exit " + std::to_string(r.exit_code) + ": " + r.output}};
  return read_json(dir / "summary.json");
}

}  // namespace rb::test
