#pragma once
// Shared by the fuzz targets: granpen's own exceptions are the expected answer to bad input
// (they carry the one-line message the user sees); anything else escaping a parser (a
// std::length_error, std::bad_alloc, toml::parse_error, a crash or a sanitizer report) is a bug
// that libFuzzer reports.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"

namespace granpen::fuzz {

template <class F>
void expect_granpen_errors_only(F&& body) {
  try {
    body();
  } catch (const InputError&) {
  } catch (const FileError&) {
  } catch (const ComputeError&) {
  }
}

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace granpen::fuzz
