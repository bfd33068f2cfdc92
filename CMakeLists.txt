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

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(TframeWarnings)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(xsimd 8 CONFIG REQUIRED)
find_package(TBB 2021 CONFIG REQUIRED)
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
