# The `granpen` command line: main.cpp plus one file per subcommand (cmd_*.cpp), each of which
# registers itself (see app/command.hpp), so adding a subcommand touches no shared file.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(granpen ${app_sources})
granpen_available_libraries(granpen_libs)
target_link_libraries(granpen PRIVATE CLI11::CLI11 ${granpen_libs})
granpen_target_defaults(granpen)
install(TARGETS granpen RUNTIME DESTINATION bin)
