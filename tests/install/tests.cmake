# tests/install/install_test.cpp installs this build into a scratch prefix and builds
# consumer/ against it with the same CMake, generator and compiler.
set(_consumer_link_flags "")
if(GRANPEN_SANITIZE)
  set(_consumer_link_flags "-fsanitize=address,undefined,float-cast-overflow")
elseif(GRANPEN_TSAN)
  set(_consumer_link_flags "-fsanitize=thread")
endif()
target_compile_definitions(${test_target} PRIVATE
  GRANPEN_BINARY_DIR="${PROJECT_BINARY_DIR}"
  GRANPEN_CMAKE_COMMAND="${CMAKE_COMMAND}"
  GRANPEN_CMAKE_GENERATOR="${CMAKE_GENERATOR}"
  GRANPEN_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
  GRANPEN_CONSUMER_LINK_FLAGS="${_consumer_link_flags}")
