# The command line. granpen_cli: the shared front end (cli.cpp: parsing, the subcommand registry,
# one-line errors and exit codes; stop_signal.cpp). `granpen`: main.cpp plus one file per
# subcommand (cmd_*.cpp), each of which registers itself (see app/command.hpp), so adding a
# subcommand touches no shared file. `granpen-fem` (fem/): the finite-element subcommand, the
# only executable that links granpen::fem and with it PETSc and MPI; `granpen fem` executes it.
add_library(granpen_cli STATIC cli.cpp stop_signal.cpp)
target_include_directories(granpen_cli PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(granpen_cli PUBLIC CLI11::CLI11 granpen::core)
granpen_target_defaults(granpen_cli)

file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM app_sources ${CMAKE_CURRENT_SOURCE_DIR}/cli.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/stop_signal.cpp)
add_executable(granpen ${app_sources})
granpen_available_libraries(granpen_libs)
target_link_libraries(granpen PRIVATE granpen_cli ${granpen_libs})
granpen_target_defaults(granpen)

file(GLOB fem_app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fem/*.cpp)
add_executable(granpen-fem ${fem_app_sources})
target_link_libraries(granpen-fem PRIVATE granpen_cli granpen::fem PkgConfig::PETSC MPI::MPI_C)
granpen_target_defaults(granpen-fem)
# `granpen fem` needs granpen-fem beside it.
add_dependencies(granpen granpen-fem)
install(TARGETS granpen granpen-fem RUNTIME DESTINATION bin)
