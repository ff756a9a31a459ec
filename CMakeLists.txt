# The native parts of the orcawind wheel: libfast (the turbine) and its FMI 3.0 shim, libhost (the
# host's rigid bodies) and liblumped (the mooring lines).
# Each folder also builds on its own.
cmake_minimum_required(VERSION 3.18)
project(orcawind_native LANGUAGES CXX)
add_subdirectory(libfast)
add_subdirectory(libfast/fmu)  # the FMI 3.0 co-simulation shim (orcawind export-fmu)
add_subdirectory(libhost)
add_subdirectory(plugins/mooring_lumped/native)
add_subdirectory(plugins/hydro_cummins/native)  # the Cummins trial loads as a libhost kernel
