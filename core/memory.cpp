#include "core/memory.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace granpen {
namespace {

// MemAvailable of /proc/meminfo in bytes; sysconf's free pages where it is missing.
std::uintmax_t kernel_available() {
  std::ifstream in("/proc/meminfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream ss(line.substr(13));
    std::uintmax_t kib = 0;
    if (ss >> kib) return kib * 1024;
  }
  const long pages = ::sysconf(_SC_AVPHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) return static_cast<std::uintmax_t>(pages) * static_cast<std::uintmax_t>(page);
  return std::numeric_limits<std::uintmax_t>::max();
}

// The address space this process has mapped (VmSize), in bytes.
std::uintmax_t mapped_bytes() {
  std::ifstream in("/proc/self/statm");
  std::uintmax_t pages = 0;
  if (!(in >> pages)) return 0;
  return pages * static_cast<std::uintmax_t>(::sysconf(_SC_PAGESIZE));
}

}  // namespace

AvailableMemory available_memory() {
  AvailableMemory m{kernel_available(), "MemAvailable in /proc/meminfo"};
  rlimit lim{};
  if (::getrlimit(RLIMIT_AS, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY) {
    const std::uintmax_t cap = lim.rlim_cur;
    const std::uintmax_t used = mapped_bytes();
    const std::uintmax_t left = cap > used ? cap - used : 0;
    if (left < m.bytes) m = {left, "ulimit -v"};
  }
  return m;
}

std::string format_bytes(double bytes) {
  char buf[32];
  if (bytes >= 1e9) std::snprintf(buf, sizeof buf, "%.1f GB", bytes / 1e9);
  else std::snprintf(buf, sizeof buf, "%.0f MB", bytes / 1e6);
  return buf;
}

}  // namespace granpen
