# The native parts of the orcawind wheel: libfast (the turbine), libhost (the host's rigid bodies)
# and liblumped (the mooring lines).
# Each folder also builds on its own.
cmake_minimum_required(VERSION 3.18)
project(orcawind_native LANGUAGES CXX)
add_subdirectory(libfast)
add_subdirectory(libhost)
add_subdirectory(plugins/mooring_lumped/native)
