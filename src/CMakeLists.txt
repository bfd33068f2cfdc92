# The library: header-only scalar algebra plus the compiled kernels. One portable binary:
# the kernel files are compiled once per backend of the platform, dispatch.cpp (baseline
# flags) picks one at run time (src/backend.hpp).
add_library(tframe
  abi.cpp
  dispatch.cpp
  frame_tree.cpp
  graph/frame_graph.cpp
  graph/joint_trajectory.cpp
  robot/robot.cpp
  io/cloud.cpp
  io/pcd.cpp
  io/ply.cpp
  io/output_file.cpp
  trajectory/trajectory.cpp)
add_library(tframe::core ALIAS tframe)

# The kernel backends of the platform (cmake/TframeBackends.cmake, included by the top
# CMakeLists.txt): every file of
# tframe_per_backend_sources is compiled once per backend, with -DTFRAME_ARCH_ISA=<name>
# and the backend's flags; the platform's CPU checks are baseline code.
set(tframe_per_backend_sources arch/kernels.cpp robot/sweep_kernels.cpp trajectory/kernels.cpp)
list(TRANSFORM TFRAME_BACKENDS PREPEND "tframe::Isa::" OUTPUT_VARIABLE tframe_backend_enums)
list(JOIN tframe_backend_enums "," tframe_backend_enums)
set(tframe_backend_definitions TFRAME_BACKENDS=${tframe_backend_enums}
    TFRAME_MAX_REGISTER_BYTES=${TFRAME_MAX_REGISTER_BYTES})
target_sources(tframe PRIVATE arch/${TFRAME_PLATFORM}/cpu.cpp)
target_compile_definitions(tframe PRIVATE ${tframe_backend_definitions})
foreach(backend IN LISTS TFRAME_BACKENDS)
  add_library(tframe_backend_${backend} OBJECT ${tframe_per_backend_sources})
  target_compile_definitions(tframe_backend_${backend} PRIVATE TFRAME_ARCH_ISA=${backend}
    ${tframe_backend_definitions} ${TFRAME_EIGEN_DEFINITIONS})
  target_compile_options(tframe_backend_${backend} PRIVATE ${TFRAME_BACKEND_FLAGS_${backend}})
  target_include_directories(tframe_backend_${backend} PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR})
  target_link_libraries(tframe_backend_${backend} PRIVATE Eigen3::Eigen xsimd)
  target_compile_features(tframe_backend_${backend} PRIVATE cxx_std_20)
  set_target_properties(tframe_backend_${backend} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  tframe_warnings(tframe_backend_${backend})
  target_sources(tframe PRIVATE $<TARGET_OBJECTS:tframe_backend_${backend}>)
endforeach()
message(STATUS "tframe: kernel backends for ${TFRAME_PLATFORM}: ${TFRAME_BACKENDS}")

target_include_directories(tframe
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${PROJECT_SOURCE_DIR})
target_compile_features(tframe PUBLIC cxx_std_20)
# Eigen's alignment, pinned for the library and for every file that links it, whatever
# its -m flags (include/tframe/abi.hpp, docs/building.md).
target_compile_definitions(tframe PUBLIC ${TFRAME_EIGEN_DEFINITIONS})
target_link_libraries(tframe
  PUBLIC Eigen3::Eigen
  PRIVATE TBB::tbb $<BUILD_INTERFACE:xsimd> ${TFRAME_LZF_LIBRARY})
# PCD's binary_compressed: Debian's liblzf (liblzf-dev).
target_include_directories(tframe SYSTEM PRIVATE ${TFRAME_LZF_INCLUDE_DIR})
set_target_properties(tframe PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME core)
tframe_warnings(tframe)

# The package components beside the core above (find_package(tframe COMPONENTS ...),
# cmake/tframeConfig.cmake.in, docs/building.md): each adds one dependency.
#   tframe::urdf       URDF files and the frame graph (its files name URDF robots): urdfdom
#   tframe::serialize  the cereal archives (tframe/serialize.hpp, header-only): cereal
#   tframe::tframe     all of them
add_library(tframe_urdf robot/urdf.cpp graph/frame_graph.cpp)
add_library(tframe::urdf ALIAS tframe_urdf)
target_include_directories(tframe_urdf PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tframe_urdf PUBLIC tframe PRIVATE TBB::tbb urdfdom::urdfdom_model)
set_target_properties(tframe_urdf PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME urdf)
tframe_warnings(tframe_urdf)
add_library(tframe_serialize INTERFACE)
add_library(tframe::serialize ALIAS tframe_serialize)
target_link_libraries(tframe_serialize INTERFACE tframe cereal::cereal)
set_target_properties(tframe_serialize PROPERTIES EXPORT_NAME serialize)
add_library(tframe_all INTERFACE)
add_library(tframe::tframe ALIAS tframe_all)
target_link_libraries(tframe_all INTERFACE tframe tframe_urdf tframe_serialize)
set_target_properties(tframe_all PROPERTIES EXPORT_NAME tframe)

# The command-line tool (point-cloud files).
add_executable(tframe_cli cli/main.cpp cli/fk.cpp cli/trajectory.cpp cli/lookup.cpp cli/deskew.cpp)
set_target_properties(tframe_cli PROPERTIES OUTPUT_NAME tframe)
target_link_libraries(tframe_cli PRIVATE tframe_all TBB::tbb)
tframe_warnings(tframe_cli)
target_include_directories(tframe_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(tframe_cli PRIVATE TFRAME_VERSION="${PROJECT_VERSION}")
