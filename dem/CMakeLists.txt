# granpen::dem: the discrete-element engine (contact sub-models, neighbour grid, periodic box,
# floor, cone intruder, integrator, workflows pack / penetrate / repose, checkpoints, output).
granpen_add_library(dem DEPENDS granpen::core granpen::mesh PUBLIC_LIBS OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
target_compile_options(granpen_dem PRIVATE -fno-math-errno)  # sqrt inlined without the errno branch (results unchanged)
# The contact kernel's batch loops vectorise (omp simd); built for this machine's CPU they use its
# widest vectors and fused multiply-add (docs/performance.md: measured gain, and the figures
# without it). Off for a binary that must run on other x86-64 machines.
option(GRANPEN_NATIVE "Compile the DEM engine for the build machine's CPU (-march=native)" ON)
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native GRANPEN_HAVE_MARCH_NATIVE)
if(GRANPEN_NATIVE AND GRANPEN_HAVE_MARCH_NATIVE)
  target_compile_options(granpen_dem PRIVATE -march=native)
endif()
