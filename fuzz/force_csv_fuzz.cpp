// libFuzzer entry point: granpen::fuzz::force_csv_one (fuzz/targets_compare.hpp).
#include <cstddef>
#include <cstdint>

#include "fuzz/targets_compare.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  granpen::fuzz::force_csv_one(granpen::fuzz::as_text(data, size));
  return 0;
}
