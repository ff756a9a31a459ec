# libhost: the host's native kernel (free rigid bodies, generalized-alpha); builds alone or from the root.
cmake_minimum_required(VERSION 3.18)
project(libhost VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Eigen: from the cmeel-eigen wheel when Python can tell where it is, else the system's.
if(NOT TARGET Eigen3::Eigen)
  if(NOT Python_EXECUTABLE)
    find_package(Python COMPONENTS Interpreter QUIET)
  endif()
  if(Python_EXECUTABLE)
    execute_process(COMMAND "${Python_EXECUTABLE}" -m cmeel cmake
                    OUTPUT_VARIABLE CMEEL_PREFIX OUTPUT_STRIP_TRAILING_WHITESPACE
                    ERROR_QUIET RESULT_VARIABLE CMEEL_RESULT)
    if(CMEEL_RESULT EQUAL 0 AND EXISTS "${CMEEL_PREFIX}")
      list(APPEND CMAKE_PREFIX_PATH "${CMEEL_PREFIX}")
    endif()
  endif()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()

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
