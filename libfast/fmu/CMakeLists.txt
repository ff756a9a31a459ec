# The FMI 3.0 co-simulation shim over libfast: one self-contained shared library (libfast linked in
# statically, its symbols kept private) that `orcawind export-fmu` copies into an FMU as
# binaries/x86_64-linux/<modelIdentifier>.so. It links libfast's own objects (libfast/'s fast_objects):
# built after libfast/ in the wheel, or on its own (cmake -S libfast/fmu -B build/fmu), bringing libfast/ in.
cmake_minimum_required(VERSION 3.18)
if(NOT TARGET fast)
  project(orcawind_fmu LANGUAGES CXX)
  add_subdirectory("${CMAKE_CURRENT_LIST_DIR}/.." libfast)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

add_library(orcawind_fmu SHARED fmu.cpp config.cpp)
target_link_libraries(orcawind_fmu PRIVATE fast_objects ${CMAKE_DL_LIBS})
set_target_properties(orcawind_fmu PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(orcawind_fmu PRIVATE -Wall -Wextra -Wpedantic $<$<CONFIG:Release>:-O3>)
# only the fmi3* functions are exported: libfast's lf_* stay inside, so no other libfast in the
# importer's process can take their place; the C++ runtime is linked in for hosts without one
target_link_options(orcawind_fmu PRIVATE "-Wl,--version-script=${CMAKE_CURRENT_LIST_DIR}/exports.map" -Wl,-Bsymbolic
                    -static-libstdc++ -static-libgcc)
set_target_properties(orcawind_fmu PROPERTIES LINK_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/exports.map")

if(SKBUILD)
  install(TARGETS orcawind_fmu LIBRARY DESTINATION orcawind/_lib)
endif()
