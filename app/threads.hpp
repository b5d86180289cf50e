#pragma once
// The --threads option of the commands that run the DEM engine (dem, compare, run): 0 means
// all cores; the count is capped at what the machine and the OpenMP runtime accept (libgomp
// crashes with SIGSEGV when asked for 100 000 threads).
#include <omp.h>

#include <algorithm>
#include <string>
#include <thread>

#include "core/error.hpp"

namespace granpen::app {

/// The largest --threads accepted: 4 x the hardware threads, at most 1024 and at most
/// OpenMP's thread limit (omp_get_thread_limit, OMP_THREAD_LIMIT).
inline int max_threads() {
  const long hw = std::max(1L, static_cast<long>(std::thread::hardware_concurrency()));
  return static_cast<int>(std::max(1L, std::min({4 * hw, 1024L, static_cast<long>(omp_get_thread_limit())})));
}

/// The thread count to run with for --threads `requested`; InputError naming --threads, the
/// value and the allowed range outside 0 .. max_threads(). 0: OpenMP's default (all cores or
/// OMP_NUM_THREADS), capped the same way.
inline int resolve_threads(int requested) {
  const int cap = max_threads();
  if (requested < 0 || requested > cap)
    throw InputError("--threads = " + std::to_string(requested) + " must be in 0 .. " + std::to_string(cap) +
                     " (0: all cores; at most 4 x the " + std::to_string(std::thread::hardware_concurrency()) +
                     " hardware threads, 1024 and the OpenMP thread limit)");
  return requested > 0 ? requested : std::min(omp_get_max_threads(), cap);
}

}  // namespace granpen::app
