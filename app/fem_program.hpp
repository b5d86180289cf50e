#pragma once
// The finite-element program: granpen-fem in the folder of the running granpen executable (the
// build's bin/ and the install's bin/ alike), and how `granpen fem` runs it.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>

#include <unistd.h>

#include "app/command.hpp"

namespace granpen::app {

inline std::string fem_program_path() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "granpen-fem";
  return (self.parent_path() / "granpen-fem").string();
}

/// Replaces this process by granpen-fem with `argv` ("granpen", "fem", ...; null-terminated).
/// Returns only if that fails, after one error line, with kExitFileError.
inline int exec_fem_program(char** argv) {
  const std::string program = fem_program_path();
  ::execv(program.c_str(), argv);
  std::cerr << "granpen fem: error: cannot run the finite-element program '" << program
            << "': " << std::strerror(errno)
            << " (it is built and installed beside granpen; rebuild or reinstall granpen)\n";
  return kExitFileError;
}

}  // namespace granpen::app
