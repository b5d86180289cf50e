// libFuzzer entry point: granpen::fuzz::resume_one (fuzz/targets_dem.hpp).
#include <cstddef>
#include <cstdint>

#include "fuzz/targets_dem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  granpen::fuzz::resume_one(granpen::fuzz::as_text(data, size));
  return 0;
}
