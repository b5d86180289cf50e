# Shared build settings for granpen targets.

# ThreadSanitizer build (scripts/tsan, docs/reliability.md): clang with LLVM's libomp, so that the
# OpenMP runtime's synchronisation is seen through its Archer tool (OMP_TOOL_LIBRARIES).
option(GRANPEN_TSAN "Build with ThreadSanitizer (clang + libomp; see scripts/tsan)" OFF)
if(GRANPEN_TSAN AND GRANPEN_SANITIZE)
  message(FATAL_ERROR "GRANPEN_TSAN and GRANPEN_SANITIZE (ASan) cannot be combined")
endif()
if(GRANPEN_TSAN AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GRANPEN_TSAN needs clang with libomp (CC=clang CXX=clang++): GCC's libgomp "
                      "is not instrumented and every OpenMP barrier would be reported as a race")
endif()

# Warnings (and -Werror in CI) plus the opt-in sanitizer build, applied to every granpen target.
function(granpen_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion)
  if(GRANPEN_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(GRANPEN_SANITIZE)
    # float-cast-overflow is not part of GCC's -fsanitize=undefined: without it a double out of
    # an integer's range (e.g. (long long)8.9e94) converts silently.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined,float-cast-overflow
                           -fno-omit-frame-pointer -fno-sanitize-recover=undefined,float-cast-overflow)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined,float-cast-overflow)
  endif()
  if(GRANPEN_TSAN)
    target_compile_options(${target} PRIVATE -fsanitize=thread -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=thread)
  endif()
endfunction()

# Install layout: libraries in lib/, headers in include/granpen/<folder>/, the CMake package
# (granpenConfig.cmake, targets granpen::<folder>) in lib/cmake/granpen/.
include(GNUInstallDirs)
set(GRANPEN_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/granpen)
set(GRANPEN_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/granpen)
# Headers are included with their folder ("closedform/wg_malt.hpp"): the source tree and the
# generated headers in the build, include/granpen in the install.
set(_granpen_include_dirs $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${GRANPEN_INSTALL_INCLUDEDIR}>)

# granpen_add_library(NAME [DEPENDS granpen::x ...] [PUBLIC_LIBS ...])
# One static library per source folder, from every *.cpp in it, aliased granpen::NAME and
# installed as granpen::NAME. Headers live next to the sources and are included as
# "NAME/header.hpp".
function(granpen_add_library name)
  cmake_parse_arguments(ARG "" "" "DEPENDS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT sources)
    # A folder still without sources is a header-only (or empty) library.
    add_library(granpen_${name} INTERFACE)
    add_library(granpen::${name} ALIAS granpen_${name})
    target_include_directories(granpen_${name} INTERFACE ${_granpen_include_dirs})
    target_link_libraries(granpen_${name} INTERFACE ${ARG_DEPENDS} ${ARG_PUBLIC_LIBS})
    granpen_install_library(${name})
    return()
  endif()
  add_library(granpen_${name} STATIC ${sources})
  add_library(granpen::${name} ALIAS granpen_${name})
  target_include_directories(granpen_${name} PUBLIC ${_granpen_include_dirs})
  target_link_libraries(granpen_${name} PUBLIC ${ARG_DEPENDS} ${ARG_PUBLIC_LIBS}
                        PRIVATE ${ARG_PRIVATE_LIBS})
  # Position-independent, so the static libraries also link into shared objects (the Python
  # module in python/, or a consumer's own plug-in).
  set_target_properties(granpen_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  granpen_target_defaults(granpen_${name})
  granpen_install_library(${name})
endfunction()

# granpen_install_library(NAME): installs granpen_NAME into the export set granpenTargets
# (exported as granpen::NAME, cmake/GranpenInstall.cmake writes the package files) and the
# folder's headers under include/granpen/NAME/, so "NAME/header.hpp" works from the install.
function(granpen_install_library name)
  set_target_properties(granpen_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS granpen_${name} EXPORT granpenTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
  install(FILES ${headers} DESTINATION ${GRANPEN_INSTALL_INCLUDEDIR}/${name})
endfunction()

# granpen_available_libraries(OUT): the granpen:: library targets defined so far, in dependency
# order, except granpen::fem (PETSc and MPI), which a target that runs FE links itself.
function(granpen_available_libraries out)
  set(libs)
  foreach(lib core closedform mesh slipline dem compare)
    if(TARGET granpen::${lib})
      list(APPEND libs granpen::${lib})
    endif()
  endforeach()
  set(${out} ${libs} PARENT_SCOPE)
endfunction()
