// granpen-fem: the finite-element subcommand as a program of its own, the only granpen executable
// that links PETSc and MPI. `granpen fem ARGS` executes it as `granpen fem ARGS` (argv unchanged);
// run directly, `granpen-fem ARGS` is the same as `granpen fem ARGS`.
#include <string_view>
#include <vector>

#include "app/cli.hpp"

int main(int argc, char** argv) {
  if (argc >= 2 && std::string_view(argv[1]) == "fem")
    return granpen::app::run_command_line(argc, argv);
  static char fem[] = "fem";
  std::vector<char*> args{argv[0], fem};
  for (int i = 1; i <= argc; ++i) args.push_back(argv[i]);  // argv[argc] is the final nullptr
  return granpen::app::run_command_line(argc + 1, args.data());
}
