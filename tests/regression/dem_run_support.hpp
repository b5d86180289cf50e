#pragma once
// Shared by the crash-and-resume and determinism tests: a tiny DEM penetration run by the
// `granpen` executable as a separate process (so it can be killed), on the committed layer
// tests/regression/data/tiny_layer.dump (235 grains; see data/README.md).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

extern char** environ;

namespace granpen::test {

namespace fs = std::filesystem;

/// cases/study/tiny_dem.toml with a checkpoint every 2 ms of simulated time (about 230 steps)
/// and a 1.5 mm stop depth: about 6 500 steps, a few seconds in Release.
inline const char* kTinyPenetrationCase = R"(name = "tiny"
material = "spherical"
[particles]
diameter_scale = 1.5
[box]
width_x = "24 mm"
layer_height = "10 mm"
height = "40 mm"
[pack]
seed = 11
[cone]
half_angle = "30 deg"
radius = "5 mm"
speed = "100 mm/s"
stop_depth = "1.5 mm"
gap = "4 mm"
relax_time = "0.005 s"
[run]
rayleigh_fraction = 0.25
force_interval = "0.1 mm"
checkpoint_interval = "0.002 s"
)";

/// kTinyPenetrationCase with some of its `key = value` lines replaced (throws
/// std::invalid_argument for a key it does not have).
inline std::string tiny_case_with(const std::vector<std::pair<std::string, std::string>>& values) {
  std::string c = kTinyPenetrationCase;
  for (const auto& [key, value] : values) {
    const auto at = c.find("\n" + key + " = ");
    if (at == std::string::npos) throw std::invalid_argument("no key " + key + " in the tiny case");
    const auto eol = c.find('\n', at + 1);
    c.replace(at + 1, eol - at - 1, key + " = " + value);
  }
  return c;
}

/// The tiny case with a short stroke for resume tests: a 2 mm gap at 200 mm/s, then 1 mm into
/// the layer (about 1 600 steps).
inline std::string short_stroke_case() {
  return tiny_case_with({{"stop_depth", "\"1 mm\""}, {"speed", "\"200 mm/s\""}, {"gap", "\"2 mm\""},
                         {"relax_time", "\"0.002 s\""}, {"rayleigh_fraction", "0.3"}});
}

inline fs::path tiny_layer() {
  return fs::path(GRANPEN_SOURCE_DIR) / "tests/regression/data/tiny_layer.dump";
}

inline std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A started `granpen` process; output goes to `log`.
struct Child {
  pid_t pid = -1;
  fs::path log;
};

inline Child spawn_granpen(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all{GRANPEN_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  Child c;
  c.log = log;
  if (posix_spawn(&c.pid, GRANPEN_EXE, &fa, nullptr, argv.data(), environ) != 0) c.pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return c;
}

/// Waits for the child; returns the raw wait status.
inline int wait_child(const Child& c) {
  int status = 0;
  while (waitpid(c.pid, &status, 0) < 0) {
  }
  return status;
}

/// Non-blocking: true and the status if the child has ended.
inline bool child_ended(const Child& c, int& status) { return waitpid(c.pid, &status, WNOHANG) == c.pid; }

/// `granpen dem penetrate` arguments for the tiny case.
inline std::vector<std::string> penetrate_args(const fs::path& case_file, const fs::path& out,
                                               int threads, const fs::path& resume = {}) {
  std::vector<std::string> a{"dem", "penetrate", case_file.string(), "--layer", tiny_layer().string(),
                             "-o", out.string(), "--quiet", "--threads", std::to_string(threads)};
  if (!resume.empty()) {
    a.emplace_back("--resume");
    a.push_back(resume.string());
  }
  return a;
}

/// Runs to the end; returns the exit code (-1 if killed).
inline int run_to_end(const std::vector<std::string>& args, const fs::path& log) {
  const Child c = spawn_granpen(args, log);
  if (c.pid < 0) return -1;
  const int status = wait_child(c);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// A scratch folder for one test, unique per process.
inline fs::path regression_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("granpen_regr_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace granpen::test
