# libhost: the host's native kernel (free rigid bodies, generalized-alpha); builds alone or from the root.
cmake_minimum_required(VERSION 3.18)
project(libhost VERSION 0.4.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include("${CMAKE_CURRENT_LIST_DIR}/../cmake/eigen.cmake")

add_library(host SHARED src/api.cpp src/bodies.cpp)
target_include_directories(host PUBLIC include PRIVATE src)
target_link_libraries(host PRIVATE Eigen3::Eigen)
set_target_properties(host PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(host PRIVATE -Wall -Wextra -Wpedantic)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(host PRIVATE -O3)
endif()

if(SKBUILD)
  install(TARGETS host LIBRARY DESTINATION orcawind/_lib)
  install(FILES include/libhost.h DESTINATION orcawind/_lib/include)
else()
  install(TARGETS host LIBRARY DESTINATION lib)
  install(FILES include/libhost.h DESTINATION include)
endif()
