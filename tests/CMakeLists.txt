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
  if(GRANPEN_SANITIZE)
    # GCC 12 with -fsanitize=address reports -Wmaybe-uninitialized inside libstdc++'s std::regex
    # (its std::function states) where nothing is uninitialised; the normal build keeps it.
    target_compile_options(${test_target} PRIVATE -Wno-maybe-uninitialized)
  endif()
  if(EXISTS ${dir}/tests.cmake)
    include(${dir}/tests.cmake)
  endif()
  gtest_discover_tests(${test_target} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${folder})
endforeach()

# Every VTK file granpen writes, loaded by VTK's own readers (python3-vtk9 of Debian's
# interpreter): arrays, components and the one convention (tests/vtk/check_vtk_files.py).
set(GRANPEN_VTK_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter with python3-vtk9 for tests/vtk")
if(EXISTS ${GRANPEN_VTK_PYTHON} AND TARGET granpen)
  add_test(NAME vtk.files_load_in_vtk
           COMMAND ${GRANPEN_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/vtk/check_vtk_files.py
                   $<TARGET_FILE:granpen> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/vtk_files)
  set_tests_properties(vtk.files_load_in_vtk PROPERTIES LABELS vtk TIMEOUT 300)
endif()
# The screenshot check (bench/vtk_screenshots.py: VTK offscreen under xvfb-run), into the build
# folder; skipped (77) without a display or xvfb.
if(EXISTS ${GRANPEN_VTK_PYTHON} AND TARGET granpen)
  add_test(NAME vtk.screenshots
           COMMAND ${GRANPEN_VTK_PYTHON} ${PROJECT_SOURCE_DIR}/bench/vtk_screenshots.py $<TARGET_FILE:granpen>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/vtk_screenshots
                   --work ${CMAKE_CURRENT_BINARY_DIR}/vtk_screenshots_work)
  set_tests_properties(vtk.screenshots PROPERTIES LABELS vtk TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
