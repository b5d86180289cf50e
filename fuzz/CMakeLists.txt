# libFuzzer targets for granpen's parsers (issue 7). Built only with -DGRANPEN_FUZZ=ON and clang:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DGRANPEN_FUZZ=ON -DGRANPEN_SANITIZE=ON \
#       -DGRANPEN_BUILD_TESTS=OFF -DGRANPEN_BUILD_BENCH=OFF
#   ninja -C build-fuzz fuzz_all
#   fuzz/run_fuzz.sh build-fuzz 1000000      # every target to 1e6 executions (not run in CI)
# The granpen libraries the targets link are instrumented for coverage (-fsanitize=fuzzer-no-link);
# GRANPEN_SANITIZE adds ASan + UBSan. Seeds: fuzz/corpus/<target>/ (from cases/ and tests/);
# inputs that once crashed are kept in fuzz/crashes/<target>/ and replayed by the regression
# tests in tests/regression/ (which are built in every configuration, fuzzing or not).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GRANPEN_FUZZ needs clang (libFuzzer): CC=clang CXX=clang++")
endif()

foreach(lib core closedform mesh slipline dem compare)
  if(TARGET granpen_${lib})
    target_compile_options(granpen_${lib} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endforeach()

add_custom_target(fuzz_all)
# fuzz_NAME from fuzz/NAME_fuzz.cpp, linked with the libraries it names.
function(granpen_add_fuzzer name)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE GRANPEN_FUZZ_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  granpen_target_defaults(fuzz_${name})
  add_dependencies(fuzz_all fuzz_${name})
endfunction()

granpen_add_fuzzer(toml_reader granpen::core)
granpen_add_fuzzer(material granpen::core)
granpen_add_fuzzer(csv granpen::core)
if(TARGET granpen::dem)
  granpen_add_fuzzer(dem_case granpen::dem)
  granpen_add_fuzzer(dump granpen::dem)
  granpen_add_fuzzer(checkpoint granpen::dem)
  granpen_add_fuzzer(snapshot granpen::dem)
  granpen_add_fuzzer(resume granpen::dem)
endif()
if(TARGET granpen::compare)
  granpen_add_fuzzer(study granpen::compare)
  granpen_add_fuzzer(force_csv granpen::compare)
endif()
