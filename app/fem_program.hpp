#pragma once
// Where `granpen fem` finds the finite-element program: granpen-fem in the folder of the running
// granpen executable (the build's bin/ and the install's bin/ alike).
#include <filesystem>
#include <string>
#include <system_error>

namespace granpen::app {

inline std::string fem_program_path() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "granpen-fem";
  return (self.parent_path() / "granpen-fem").string();
}

}  // namespace granpen::app
