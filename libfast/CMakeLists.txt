cmake_minimum_required(VERSION 3.18)
project(libfast VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include("${CMAKE_CURRENT_LIST_DIR}/../cmake/eigen.cmake")

# libfast's sources compiled once, position-independent, for the shared library here and for the
# FMU shim (fmu/), which links the same objects in statically.
add_library(fast_objects OBJECT
  src/api.cpp
  src/bem.cpp
  src/blade.cpp
  src/controller.cpp
  src/model.cpp
  src/polar.cpp
  src/rotor.cpp
  src/rotor_state.cpp
  src/stall.cpp
  src/structure.cpp
  src/tower.cpp
  src/turbine.cpp)
target_include_directories(fast_objects PUBLIC include PRIVATE src)
target_link_libraries(fast_objects PRIVATE Eigen3::Eigen)
set_target_properties(fast_objects PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                                              VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(fast_objects PRIVATE -Wall -Wextra -Wpedantic)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(fast_objects PRIVATE -O3)
endif()

add_library(fast SHARED $<TARGET_OBJECTS:fast_objects>)
target_include_directories(fast PUBLIC include)
target_link_libraries(fast PRIVATE ${CMAKE_DL_LIBS})

# C tests of the ABI (for the sanitizer builds in CI): cmake -DLIBFAST_TESTS=ON -DLIBFAST_TEST_MODEL=file
option(LIBFAST_TESTS "build the C ABI tests" OFF)
if(LIBFAST_TESTS)
  enable_language(C)
  enable_testing()
  add_executable(test_abi tests/test_abi.c)
  target_link_libraries(test_abi PRIVATE fast m)
  target_compile_options(test_abi PRIVATE -Wall -Wextra -pedantic)
  add_test(NAME abi COMMAND test_abi ${LIBFAST_TEST_MODEL})
endif()

if(SKBUILD)
  install(TARGETS fast LIBRARY DESTINATION orcawind/_lib)
  install(FILES include/libfast.h DESTINATION orcawind/_lib/include)
else()
  install(TARGETS fast LIBRARY DESTINATION lib)
  install(FILES include/libfast.h DESTINATION include)
endif()
