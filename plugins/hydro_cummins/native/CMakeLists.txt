# libcummins: the Cummins backend's trial loads as a libhost kernel; builds alone or from the root.
cmake_minimum_required(VERSION 3.18)
project(libcummins VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include("${CMAKE_CURRENT_LIST_DIR}/../../../cmake/eigen.cmake")
include("${CMAKE_CURRENT_LIST_DIR}/../../../cmake/native_library.cmake")

orcawind_native_library(cummins SOURCES src/kernel.cpp PACKAGE orcawind_hydro_cummins HEADER cummins.h)
