// The `granpen` executable. The finite-element subcommand lives in its own program, granpen-fem
// (app/fem/), so that granpen itself loads neither PETSc nor MPI: `granpen fem ...` executes
// granpen-fem from granpen's own folder with the same arguments (same pid and environment, so
// `mpirun -np 2 granpen fem ...` works as before).
#include <cstdlib>
#include <string_view>

#include "app/cli.hpp"
#include "app/command.hpp"
#include "app/fem_program.hpp"

#include <unistd.h>

namespace {

// OpenMP threads that spin at barriers (libgomp's default) are descheduled when other processes
// compete for the cores, and a 2-thread DEM run then falls far below 1-thread speed (measured in
// docs/performance.md); sleeping at barriers costs a few microseconds per DEM step on an idle
// machine. libgomp reads OMP_WAIT_POLICY only when it is loaded, so unless the user chose a
// policy granpen re-executes itself once with "passive", for the subcommands that run OpenMP
// threads (dem, compare, run). If the re-exec fails it simply goes on.
void prefer_passive_openmp_wait(int argc, char** argv) {
  if (argc < 2) return;
  const std::string_view sub = argv[1];
  if (sub != "dem" && sub != "compare" && sub != "run") return;
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  if (::setenv("OMP_WAIT_POLICY", "passive", 1) != 0) return;
  ::execv("/proc/self/exe", argv);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string_view(argv[1]) == "fem") return granpen::app::exec_fem_program(argv);
  prefer_passive_openmp_wait(argc, argv);
  return granpen::app::run_command_line(argc, argv);
}
