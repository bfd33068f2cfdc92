# The library: header-only scalar algebra plus the compiled batch kernels. One portable
# binary: each file in arch/ is compiled for its instruction set, dispatch.cpp (baseline
# flags) picks one at run time.
add_library(tframe
  dispatch.cpp
  frame_tree.cpp
  io/ply.cpp
  io/output_file.cpp
  arch/scalar.cpp
  arch/sse2.cpp
  arch/avx2.cpp
  arch/avx512.cpp
  trajectory/trajectory.cpp
  trajectory/scalar.cpp
  trajectory/sse2.cpp
  trajectory/avx2.cpp
  trajectory/avx512.cpp)
add_library(tframe::tframe ALIAS tframe)
set_source_files_properties(arch/avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
set_source_files_properties(arch/avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mfma")
set_source_files_properties(trajectory/avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
set_source_files_properties(trajectory/avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mfma")

target_include_directories(tframe
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${PROJECT_SOURCE_DIR})
target_compile_features(tframe PUBLIC cxx_std_20)
target_link_libraries(tframe
  PUBLIC Eigen3::Eigen
  PRIVATE TBB::tbb $<BUILD_INTERFACE:xsimd>)
set_target_properties(tframe PROPERTIES POSITION_INDEPENDENT_CODE ON)
tframe_warnings(tframe)

# The command-line tool (point-cloud files).
add_executable(tframe_cli cli/main.cpp cli/trajectory.cpp cli/deskew.cpp)
set_target_properties(tframe_cli PROPERTIES OUTPUT_NAME tframe)
target_link_libraries(tframe_cli PRIVATE tframe TBB::tbb)
tframe_warnings(tframe_cli)
