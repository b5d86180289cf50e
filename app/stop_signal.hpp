#pragma once
// SIGINT, SIGTERM and SIGHUP ask a long job (DEM runs, compare, run) to stop cleanly: it
// writes its checkpoint at the next step and the process exits with the conventional code
// 128 + the signal number (130, 143, 129; README.md, exit codes).
#include <optional>
#include <string_view>

#include "core/error.hpp"

namespace granpen::app {

/// Installs the handlers (idempotent).
void install_stop_handlers();
/// Whether one of the signals arrived.
bool stop_requested();
/// 128 + the first signal that arrived; 130 (SIGINT) if none did.
int stop_exit_code();
/// "SIGINT", "SIGTERM", "SIGHUP": the first signal that arrived.
const char* stop_signal_name();

/// Prints "<command>: interrupted (SIGINT): <why>" to standard error.
void report_stop(std::string_view command, std::string_view why);

/// Runs `job` (a study: its DEM runs check stop_requested). If a stop signal arrived, the job
/// ended early (a ComputeError saying so) or its result is not wanted any more: reports the
/// stop and returns nothing; the caller exits with stop_exit_code().
template <class Job>
auto run_until_stopped(std::string_view command, Job&& job) -> std::optional<decltype(job())> {
  try {
    auto result = job();
    if (!stop_requested()) return result;
    report_stop(command, "stopped before the report was written");
  } catch (const ComputeError& e) {
    if (!stop_requested()) throw;
    report_stop(command, e.what());
  }
  return std::nullopt;
}

}  // namespace granpen::app
