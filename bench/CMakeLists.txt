# The performance study of docs/performance.md is of x86-64 (its probes use AVX-512, its
# peers are x86 packages): on another platform the benchmark is not built.
if(NOT TFRAME_PLATFORM STREQUAL x86)
  message(STATUS "tframe bench: not built for ${TFRAME_PLATFORM} (the study is of x86-64)")
  return()
endif()
find_package(benchmark 1.7 CONFIG REQUIRED)
find_package(TBB 2021 CONFIG REQUIRED)

add_executable(tframe_bench bench_main.cpp probes_avx512.cpp native_kernel.cpp io_bench.cpp open3d_peer.cpp robot_bench.cpp
  trajectory_bench.cpp peer_bench.cpp pcl_peer.cpp graph_bench.cpp)
set_source_files_properties(probes_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mfma")
# The same kernel built for this machine only, to measure the portable binary's cost.
set_source_files_properties(native_kernel.cpp PROPERTIES COMPILE_OPTIONS "-march=native")
target_include_directories(tframe_bench PRIVATE ${PROJECT_SOURCE_DIR})
# Orocos KDL, the robots' peer (Debian liborocos-kdl-dev).
find_package(orocos_kdl CONFIG REQUIRED)
target_include_directories(tframe_bench PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(tframe_bench PRIVATE tframe::tframe TBB::tbb xsimd benchmark::benchmark ${orocos_kdl_LIBRARIES}
  ${TFRAME_LZF_LIBRARY})  # (raw LZF, the binary_compressed rows' probe)
target_include_directories(tframe_bench SYSTEM PRIVATE ${TFRAME_LZF_INCLUDE_DIR})
tframe_warnings(tframe_bench)
target_compile_definitions(tframe_bench PRIVATE TFRAME_BENCH_CLI="$<TARGET_FILE:tframe_cli>"
  TFRAME_BENCH_ROBOTS="${PROJECT_SOURCE_DIR}/tests/data/robots")
add_dependencies(tframe_bench tframe_cli)

# Peers, each skipped (and said so in the output) when its Debian package is absent; each
# in its own translation unit, the only one that sees its headers.
find_package(Open3D QUIET)
find_package(OpenMP QUIET COMPONENTS CXX)  # Open3D's threads: the rows cap them
if(Open3D_FOUND AND OpenMP_CXX_FOUND)
  message(STATUS "tframe bench: Open3D ${Open3D_VERSION} found, its peer rows are built")
  target_link_libraries(tframe_bench PRIVATE Open3D::Open3D OpenMP::OpenMP_CXX)
  set_source_files_properties(open3d_peer.cpp PROPERTIES COMPILE_DEFINITIONS TFRAME_BENCH_OPEN3D=1)
else()
  message(STATUS "tframe bench: Open3D (with OpenMP) not found (Debian libopen3d-dev): its peer rows say so")
endif()
find_package(PCL 1.10 QUIET COMPONENTS common)
# (pcl_io found directly: PCL's io component pulls in VTK, whose CMake package needs MPI)
find_library(tframe_pcl_io_lib pcl_io)
if(PCL_FOUND AND tframe_pcl_io_lib)
  message(STATUS "tframe bench: PCL ${PCL_VERSION} found, its peer rows are built")
  target_link_libraries(tframe_bench PRIVATE ${PCL_COMMON_LIBRARIES} ${tframe_pcl_io_lib})
  # As system headers (their warnings are not ours); not /usr/include itself, whose -isystem
  # breaks the C++ headers' #include_next.
  set(pcl_includes "")
  foreach(dir ${PCL_INCLUDE_DIRS})
    if(NOT dir STREQUAL "/usr/include")
      list(APPEND pcl_includes "-isystem${dir}")  # (joined: CMake de-duplicates a bare -isystem)
    endif()
  endforeach()
  set_source_files_properties(pcl_peer.cpp PROPERTIES COMPILE_DEFINITIONS "TFRAME_BENCH_PCL=1;${PCL_DEFINITIONS}"
                              COMPILE_OPTIONS "${pcl_includes}")
else()
  message(STATUS "tframe bench: PCL not found (Debian libpcl-dev): its peer rows say so")
endif()

# ROS tf2 (Debian libtf2-dev), the frame graph's peer: its headers need C++17, so its one
# translation unit is an object library of its own standard. (Its CMake package needs
# catkin, which Debian does not ship: the header and the two libraries are found directly.)
find_path(tframe_tf2_include tf2/buffer_core.h)
find_library(tframe_tf2_lib tf2)
find_library(tframe_rostime_lib rostime)
if(tframe_tf2_include AND tframe_tf2_lib AND tframe_rostime_lib)
  set(tf2_FOUND TRUE)
  set(tf2_INCLUDE_DIRS ${tframe_tf2_include})
  set(tf2_LIBRARIES ${tframe_tf2_lib} ${tframe_rostime_lib})
endif()
add_library(tframe_bench_tf2 OBJECT tf2_peer.cpp)
set_target_properties(tframe_bench_tf2 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(tframe_bench_tf2 PRIVATE ${PROJECT_SOURCE_DIR})
if(tf2_FOUND)
  message(STATUS "tframe bench: tf2 found, its peer rows are built")
  target_include_directories(tframe_bench_tf2 SYSTEM PRIVATE ${tf2_INCLUDE_DIRS})
  target_compile_definitions(tframe_bench_tf2 PRIVATE TFRAME_BENCH_TF2=1)
  target_link_libraries(tframe_bench PRIVATE ${tf2_LIBRARIES})
else()
  message(STATUS "tframe bench: tf2 not found (Debian libtf2-dev): its peer rows say so")
endif()
target_sources(tframe_bench PRIVATE $<TARGET_OBJECTS:tframe_bench_tf2>)

# A study without the source tree: the benchmark and the plotting script, installed as
# tframe-bench and tframe-plot (docs/performance.md, "Your own machine").
install(PROGRAMS $<TARGET_FILE:tframe_bench> DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME tframe-bench)
install(PROGRAMS plot.py DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME tframe-plot)
