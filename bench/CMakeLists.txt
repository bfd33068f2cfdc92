find_package(benchmark 1.7 CONFIG REQUIRED)
find_package(TBB 2021 CONFIG REQUIRED)

add_executable(tframe_bench bench_main.cpp probes_avx512.cpp native_kernel.cpp io_bench.cpp open3d_peer.cpp robot_bench.cpp
  trajectory_bench.cpp)
set_source_files_properties(probes_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mfma")
# The same kernel built for this machine only, to measure the portable binary's cost.
set_source_files_properties(native_kernel.cpp PROPERTIES COMPILE_OPTIONS "-march=native")
target_include_directories(tframe_bench PRIVATE ${PROJECT_SOURCE_DIR})
# Orocos KDL, the robots' peer (Debian liborocos-kdl-dev).
find_package(orocos_kdl CONFIG REQUIRED)
target_include_directories(tframe_bench PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(tframe_bench PRIVATE tframe::tframe TBB::tbb xsimd benchmark::benchmark ${orocos_kdl_LIBRARIES})
tframe_warnings(tframe_bench)
target_compile_definitions(tframe_bench PRIVATE TFRAME_BENCH_CLI="$<TARGET_FILE:tframe_cli>")
add_dependencies(tframe_bench tframe_cli)

# Peers, each skipped (and said so in the output) when its Debian package is absent.
find_package(Open3D QUIET)
if(Open3D_FOUND)
  message(STATUS "tframe bench: Open3D ${Open3D_VERSION} found, its peer rows are built")
  target_link_libraries(tframe_bench PRIVATE Open3D::Open3D)
  set_source_files_properties(open3d_peer.cpp PROPERTIES COMPILE_DEFINITIONS TFRAME_BENCH_OPEN3D=1)
else()
  message(STATUS "tframe bench: Open3D not found (Debian libopen3d-dev): its peer rows say so")
endif()
