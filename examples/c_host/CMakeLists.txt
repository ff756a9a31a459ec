# The C host, built against libfast's own sources (no Python needed to build or run it):
#   cmake -S examples/c_host -B build/c_host -DCMAKE_PREFIX_PATH=$(python -m cmeel cmake) && cmake --build build/c_host
cmake_minimum_required(VERSION 3.18)
project(c_host LANGUAGES C CXX)
set(CMAKE_C_STANDARD 99)
add_subdirectory(${CMAKE_CURRENT_LIST_DIR}/../../libfast libfast)
add_executable(c_host main.c)
target_link_libraries(c_host PRIVATE fast m)
target_compile_options(c_host PRIVATE -Wall -Wextra -pedantic)
