cmake_minimum_required(VERSION 3.18)
project(liblumped VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include("${CMAKE_CURRENT_LIST_DIR}/../../../cmake/eigen.cmake")
include("${CMAKE_CURRENT_LIST_DIR}/../../../cmake/native_library.cmake")

orcawind_native_library(lumped SOURCES src/api.cpp src/coupling.cpp src/solve.cpp src/state.cpp src/system.cpp PACKAGE orcawind_mooring_lumped HEADER lumped.h)
