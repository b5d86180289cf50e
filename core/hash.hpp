#pragma once
// 64-bit FNV-1a (Fowler, Noll & Vo; offset basis and prime of the FNV specification): the one
// hash granpen uses for file checksums (checkpoints, snapshots) and input stamps. It detects
// truncation and corruption, not tampering.
#include <cstdint>
#include <string_view>

namespace granpen {

constexpr std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char ch : bytes) {
    h ^= static_cast<unsigned char>(ch);
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace granpen
