#pragma once
// Subcommand registration for the `granpen` executable. Each app/cmd_*.cpp file defines one
// subcommand and registers it with a static `Registration`, so main.cpp never changes when a
// subcommand is added:
//
//   namespace {
//   const granpen::app::Registration reg{"model", 10, [](CLI::App& parent) {
//     auto* sub = parent.add_subcommand("model", "...");
//     auto opts = std::make_shared<Options>();
//     sub->add_option(...);
//     return [opts] { return run_model(*opts); };   // called only if `model` was given
//   }};
//   }
//
// The returned runner returns the process exit code. It may throw granpen::InputError,
// FileError or ComputeError; main prints "granpen <sub>: error: <message>" and exits non-zero.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace granpen::app {

/// Exit codes of the granpen executable.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInputError = 2;    // bad flag, bad value, bad file contents
inline constexpr int kExitFileError = 3;     // unreadable or unwritable file
inline constexpr int kExitComputeError = 4;  // no trustworthy result (no convergence, ...)
inline constexpr int kExitInterrupted = 130; // SIGINT after a checkpoint

using Runner = std::function<int()>;
using Factory = std::function<Runner(CLI::App& parent)>;

struct RegisteredCommand {
  std::string name;
  int order;  // position in --help
  Factory factory;
};

/// All registered subcommands (filled by static Registration objects before main runs).
std::vector<RegisteredCommand>& command_registry();

struct Registration {
  Registration(std::string name, int order, Factory factory);
};

}  // namespace granpen::app
