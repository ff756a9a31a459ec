# Eigen for the native libraries: from the cmeel-eigen wheel when Python can tell where it is, else
# the system's. Included by libfast/, libhost/ and plugins/mooring_lumped/native/, each buildable alone.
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
