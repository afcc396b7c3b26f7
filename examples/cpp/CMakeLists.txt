# A downstream project that embeds prps (issue 18): copy this folder, then
#   cmake -S . -B build && cmake --build build && build/touchdown SCENARIO.toml
# with prps installed (`make install`, or the Debian package); -DCMAKE_PREFIX_PATH=PREFIX for
# another prefix.
cmake_minimum_required(VERSION 3.22)
project(prps_touchdown LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(prps 0.1 REQUIRED)
add_executable(touchdown touchdown.cpp)
target_link_libraries(touchdown PRIVATE prps::prps)
