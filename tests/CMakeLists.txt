# Every folder under tests/ with *_test.cpp files becomes one GoogleTest executable
# (granpen_<folder>_tests) linked against all granpen libraries; a folder may add its own
# settings in an optional tests.cmake (it sees the target name in ${test_target}).
# Test data shipped with the sources is reached through GRANPEN_SOURCE_DIR; the executable
# under test through GRANPEN_EXE.
granpen_available_libraries(granpen_libs)

file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(folder ${dir} NAME)
  file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  if(NOT test_sources)
    continue()
  endif()
  set(test_target granpen_${folder}_tests)
  add_executable(${test_target} ${test_sources})
  target_link_libraries(${test_target} PRIVATE ${granpen_libs} GTest::gtest GTest::gtest_main
                        GTest::gmock)
  target_include_directories(${test_target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${test_target} PRIVATE
    GRANPEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRANPEN_EXE="$<TARGET_FILE:granpen>")
  add_dependencies(${test_target} granpen)
  granpen_target_defaults(${test_target})
  if(EXISTS ${dir}/tests.cmake)
    include(${dir}/tests.cmake)
  endif()
  gtest_discover_tests(${test_target} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${folder})
endforeach()
