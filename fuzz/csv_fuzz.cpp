// libFuzzer entry point: granpen::fuzz::csv_one (fuzz/targets.hpp).
#include <cstddef>
#include <cstdint>

#include "fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  granpen::fuzz::csv_one(granpen::fuzz::as_text(data, size));
  return 0;
}
