# libhost: the host's native kernel (free rigid bodies, generalized-alpha); builds alone or from the root.
cmake_minimum_required(VERSION 3.18)
project(libhost VERSION 0.4.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include("${CMAKE_CURRENT_LIST_DIR}/../cmake/eigen.cmake")
include("${CMAKE_CURRENT_LIST_DIR}/../cmake/native_library.cmake")

orcawind_native_library(host SOURCES src/api.cpp src/bodies.cpp PACKAGE orcawind HEADER libhost.h)
