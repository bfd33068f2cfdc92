cmake_minimum_required(VERSION 3.25)
project(tframe VERSION 0.1.0 LANGUAGES CXX)

# Options default to ON only when tframe is the top-level project ({fmt}'s pattern),
# so a consumer using add_subdirectory() builds the library alone.
set(TFRAME_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(TFRAME_BUILD_TESTS "Build the tests" ${TFRAME_TOP_LEVEL})
option(TFRAME_BUILD_EXAMPLES "Build the examples" ${TFRAME_TOP_LEVEL})
option(TFRAME_BUILD_BENCH "Build the benchmarks" ${TFRAME_TOP_LEVEL})
# Off by default so a newer compiler's new warning never breaks a user's build; CI
# turns it on (.ci/run), so our code stays warning-free with g++ 12 and clang 14.
option(TFRAME_WERROR "Treat warnings in tframe's own targets as errors" OFF)
# AddressSanitizer + UndefinedBehaviorSanitizer on everything (CI runs the suite so).
option(TFRAME_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# libFuzzer targets for the PLY reader and the deserializers (needs clang).
option(TFRAME_FUZZ "Build and run the fuzz targets (clang)" OFF)
set(TFRAME_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs in the test suite")
# The Python module (python/): ON by default when pybind11, a Python interpreter with its
# development files and numpy are found. Debian's /usr/bin/python3 is preferred when it
# exists (the python3 first on PATH may be another interpreter without Debian's numpy);
# pass -DPython_EXECUTABLE=... to pick another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
endif()
set(TFRAME_PYTHON_FOUND OFF)
set(TFRAME_PYTHON_WHY "")
if(TFRAME_SANITIZE)
  # An instrumented extension module cannot load into an uninstrumented interpreter.
  set(TFRAME_PYTHON_WHY "not with TFRAME_SANITIZE (the interpreter is not instrumented)")
elseif(CMAKE_CROSSCOMPILING)
  set(TFRAME_PYTHON_WHY "cross-compiling (the interpreter found is the build machine's)")
elseif(TFRAME_TOP_LEVEL OR TFRAME_BUILD_PYTHON)
  find_package(Python 3.7 QUIET COMPONENTS Interpreter Development.Module)
  if(NOT Python_FOUND)
    set(TFRAME_PYTHON_WHY "no Python interpreter with its development files")
  else()
    execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE _tframe_numpy
                    OUTPUT_QUIET ERROR_QUIET)
    if(NOT _tframe_numpy EQUAL 0)
      set(TFRAME_PYTHON_WHY "${Python_EXECUTABLE} has no numpy (Debian: python3-numpy)")
    else()
      set(PYBIND11_FINDPYTHON ON)
      find_package(pybind11 2.10 CONFIG QUIET)
      if(NOT pybind11_FOUND)
        set(TFRAME_PYTHON_WHY "no pybind11 (Debian: pybind11-dev)")
      else()
        set(TFRAME_PYTHON_FOUND ON)
      endif()
    endif()
  endif()
endif()
option(TFRAME_BUILD_PYTHON "Build the Python module (python/)" ${TFRAME_PYTHON_FOUND})
if(TFRAME_BUILD_PYTHON AND NOT TFRAME_PYTHON_FOUND)
  message(FATAL_ERROR "tframe: TFRAME_BUILD_PYTHON is ON but ${TFRAME_PYTHON_WHY}")
endif()
if(TFRAME_BUILD_PYTHON)
  message(STATUS "tframe: building the Python module for ${Python_EXECUTABLE} (Python ${Python_VERSION}, pybind11 ${pybind11_VERSION})")
else()
  if(TFRAME_PYTHON_FOUND OR TFRAME_PYTHON_WHY STREQUAL "")
    set(TFRAME_PYTHON_WHY "TFRAME_BUILD_PYTHON is OFF")
  endif()
  message(STATUS "tframe: not building the Python module: ${TFRAME_PYTHON_WHY}")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
if(TFRAME_SANITIZE)
  # Every check stops the program. tests/sanitizer-ignorelist.txt leaves RapidJSON
  # 1.1.0's own undefined behaviour (fixed in later releases) uninstrumented.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/tests/sanitizer-ignorelist.txt)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(TframeWarnings)
# The kernel backends of the platform built for (TFRAME_PLATFORM, TFRAME_BACKENDS, ...).
include(TframeBackends)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(xsimd 8 CONFIG REQUIRED)
find_package(TBB 2021 CONFIG REQUIRED)
# Header-only: the installed tframe/serialize.hpp includes it, so tframe carries it.
find_package(cereal 1.3 CONFIG REQUIRED)
# URDF files (robot.hpp): Debian's liburdfdom-dev.
find_package(urdfdom CONFIG REQUIRED)
# PCD's binary_compressed (LZF): Debian's liblzf-dev (a library and a header, no CMake
# package).
find_path(TFRAME_LZF_INCLUDE_DIR liblzf/lzf.h)
find_library(TFRAME_LZF_LIBRARY lzf)
if(NOT TFRAME_LZF_INCLUDE_DIR OR NOT TFRAME_LZF_LIBRARY)
  message(FATAL_ERROR "tframe needs liblzf (Debian: liblzf-dev) for PCD's binary_compressed")
endif()
# Debian's xsimd export names an `xtl` target it never defines.
if(NOT TARGET xtl)
  add_library(xtl INTERFACE IMPORTED)
endif()

# Eigen's alignment for everything that is compiled, whatever its -m flags: the values
# include/tframe/abi.hpp checks (read from it). tframe::tframe carries them as PUBLIC
# definitions, so every consumer gets them (docs/building.md).
file(READ ${PROJECT_SOURCE_DIR}/include/tframe/abi.hpp tframe_abi_header)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/tframe/abi.hpp)
set(TFRAME_EIGEN_DEFINITIONS "")
foreach(macro EIGEN_MAX_ALIGN_BYTES EIGEN_MAX_STATIC_ALIGN_BYTES)
  if(NOT tframe_abi_header MATCHES "#define TFRAME_${macro} ([0-9]+)")
    message(FATAL_ERROR "include/tframe/abi.hpp defines no TFRAME_${macro}")
  endif()
  list(APPEND TFRAME_EIGEN_DEFINITIONS ${macro}=${CMAKE_MATCH_1})
endforeach()
message(STATUS "tframe: Eigen pinned to ${TFRAME_EIGEN_DEFINITIONS}")

add_subdirectory(src)

include(TframeInstall)

if(TFRAME_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TFRAME_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(TFRAME_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TFRAME_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
