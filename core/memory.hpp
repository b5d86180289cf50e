#pragma once
// The memory a process may still allocate, so that a large allocation can be refused with a
// clear message before it is tried (instead of std::bad_alloc, or the OOM killer, minutes in).
#include <cstdint>
#include <string>

namespace granpen {

struct AvailableMemory {
  std::uintmax_t bytes = 0;
  std::string source;  // what limits it: "MemAvailable in /proc/meminfo" or "ulimit -v"
};

/// The smaller of the memory the kernel reports available (MemAvailable, else free pages) and
/// what the address-space limit (ulimit -v, RLIMIT_AS) leaves to this process.
AvailableMemory available_memory();

/// "1.5 GB", "640 MB": a byte count for messages (decimal units).
std::string format_bytes(double bytes);

}  // namespace granpen
