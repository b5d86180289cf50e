# A project outside granpen that uses the installed package (tests/install/install_test.cpp
# configures it against a fresh `cmake --install` and runs it).
cmake_minimum_required(VERSION 3.25)
project(granpen_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(granpen 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE granpen::closedform)
