# Google Benchmark programs: every bench/*_bench.cpp becomes bench_<name>.
# Run them by hand (they are not tests); figures go to docs/performance.md.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
granpen_available_libraries(granpen_libs)
foreach(src ${bench_sources})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "_bench$" "" stem ${stem})
  add_executable(bench_${stem} ${src})
  target_link_libraries(bench_${stem} PRIVATE ${granpen_libs} benchmark::benchmark)
  granpen_target_defaults(bench_${stem})
endforeach()
