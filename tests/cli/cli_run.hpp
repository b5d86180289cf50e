#pragma once
// Runs the granpen executable as a user would and captures its exit code and output, for
// tests of the command line (messages, exit codes, files left behind).
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace granpen::test {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

/// Runs `granpen <args>` through the shell (args are passed as written), in `dir` if given.
inline CliResult run_granpen(const std::string& args, const std::filesystem::path& dir = {}) {
  std::string cmd;
  if (!dir.empty()) cmd = "cd '" + dir.string() + "' && ";
  cmd += std::string("'") + GRANPEN_EXE + "' " + args + " 2>&1";
  CliResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// A fresh, empty scratch folder for one test (unique per process: ctest runs tests in parallel).
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("granpen_cli_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Number of lines of the output (a one-line error message has exactly one).
inline std::size_t line_count(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += (c == '\n');
  return n;
}

}  // namespace granpen::test
