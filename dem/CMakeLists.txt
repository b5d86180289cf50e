# granpen::dem: the discrete-element engine (contact sub-models, neighbour grid, periodic box,
# floor, cone intruder, integrator, workflows pack / penetrate / repose, checkpoints, output).
granpen_add_library(dem DEPENDS granpen::core PUBLIC_LIBS OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
target_compile_options(granpen_dem PRIVATE -fno-math-errno)  # sqrt inlined without the errno branch (results unchanged)
