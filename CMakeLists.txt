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

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(xsimd 8 CONFIG REQUIRED)
find_package(TBB 2021 CONFIG REQUIRED)
# URDF files (robot.hpp): Debian's liburdfdom-dev.
find_package(urdfdom CONFIG REQUIRED)
# Debian's xsimd export names an `xtl` target it never defines.
if(NOT TARGET xtl)
  add_library(xtl INTERFACE IMPORTED)
endif()

add_subdirectory(src)

include(TframeInstall)

if(TFRAME_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TFRAME_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TFRAME_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
