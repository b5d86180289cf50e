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

# granpen_add_library(NAME [DEPENDS granpen::x ...] [PUBLIC_LIBS ...])
# One static library per source folder, from every *.cpp in it, aliased granpen::NAME.
# Headers live next to the sources and are included as "NAME/header.hpp".
function(granpen_add_library name)
  cmake_parse_arguments(ARG "" "" "DEPENDS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT sources)
    # A folder still without sources is a header-only (or empty) library.
    add_library(granpen_${name} INTERFACE)
    add_library(granpen::${name} ALIAS granpen_${name})
    target_include_directories(granpen_${name} INTERFACE ${PROJECT_SOURCE_DIR}
                               ${PROJECT_BINARY_DIR}/generated)
    target_link_libraries(granpen_${name} INTERFACE ${ARG_DEPENDS} ${ARG_PUBLIC_LIBS})
    return()
  endif()
  add_library(granpen_${name} STATIC ${sources})
  add_library(granpen::${name} ALIAS granpen_${name})
  target_include_directories(granpen_${name} PUBLIC ${PROJECT_SOURCE_DIR}
                             ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(granpen_${name} PUBLIC ${ARG_DEPENDS} ${ARG_PUBLIC_LIBS}
                        PRIVATE ${ARG_PRIVATE_LIBS})
  granpen_target_defaults(granpen_${name})
endfunction()

# granpen_available_libraries(OUT): the granpen:: library targets defined so far, in dependency
# order (tests and benchmarks link all of them).
function(granpen_available_libraries out)
  set(libs)
  foreach(lib core mesh solver dem compare)
    if(TARGET granpen::${lib})
      list(APPEND libs granpen::${lib})
    endif()
  endforeach()
  set(${out} ${libs} PARENT_SCOPE)
endfunction()
