# The library: header-only scalar algebra plus the compiled batch kernels. One portable
# binary: arch/kernels.cpp is compiled once per instruction set, dispatch.cpp (baseline
# flags) picks one at run time.
add_library(tframe
  abi.cpp
  dispatch.cpp
  frame_tree.cpp
  graph/frame_graph.cpp
  graph/joint_trajectory.cpp
  robot/robot.cpp
  robot/urdf.cpp
  io/cloud.cpp
  io/pcd.cpp
  io/ply.cpp
  io/output_file.cpp
  trajectory/trajectory.cpp)
add_library(tframe::tframe ALIAS tframe)

# The instruction sets: the entries of TFRAME_ISA_LIST in include/tframe/isa.hpp, each
# compiled with its flags below (an entry without flags is baseline code). Every file of
# tframe_per_isa_sources is compiled once per entry with -DTFRAME_ARCH_ISA=<name>.
set(tframe_per_isa_sources arch/kernels.cpp robot/sweep_kernels.cpp trajectory/kernels.cpp)
set(tframe_isa_flags_avx2 -mavx2 -mfma)
set(tframe_isa_flags_avx512 -mavx512f -mfma)
file(READ ${PROJECT_SOURCE_DIR}/include/tframe/isa.hpp tframe_isa_header)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/tframe/isa.hpp)
string(REGEX MATCHALL "\n    X\\([a-z0-9_]+," tframe_isa_entries "${tframe_isa_header}")
foreach(entry IN LISTS tframe_isa_entries)
  string(REGEX REPLACE "\n    X\\(([a-z0-9_]+)," "\\1" isa "${entry}")
  add_library(tframe_isa_${isa} OBJECT ${tframe_per_isa_sources})
  target_compile_definitions(tframe_isa_${isa} PRIVATE TFRAME_ARCH_ISA=${isa} ${TFRAME_EIGEN_DEFINITIONS})
  target_compile_options(tframe_isa_${isa} PRIVATE ${tframe_isa_flags_${isa}})
  target_include_directories(tframe_isa_${isa} PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR})
  target_link_libraries(tframe_isa_${isa} PRIVATE Eigen3::Eigen xsimd)
  target_compile_features(tframe_isa_${isa} PRIVATE cxx_std_20)
  set_target_properties(tframe_isa_${isa} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  tframe_warnings(tframe_isa_${isa})
  target_sources(tframe PRIVATE $<TARGET_OBJECTS:tframe_isa_${isa}>)
  list(APPEND tframe_isas ${isa})
endforeach()
if(NOT tframe_isas)
  message(FATAL_ERROR "no instruction set found in include/tframe/isa.hpp's TFRAME_ISA_LIST")
endif()
message(STATUS "tframe: kernels for ${tframe_isas}")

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
  PUBLIC Eigen3::Eigen cereal::cereal
  PRIVATE TBB::tbb $<BUILD_INTERFACE:xsimd> urdfdom::urdfdom_model ${TFRAME_LZF_LIBRARY})
# PCD's binary_compressed: Debian's liblzf (liblzf-dev).
target_include_directories(tframe SYSTEM PRIVATE ${TFRAME_LZF_INCLUDE_DIR})
set_target_properties(tframe PROPERTIES POSITION_INDEPENDENT_CODE ON)
tframe_warnings(tframe)

# The command-line tool (point-cloud files).
add_executable(tframe_cli cli/main.cpp cli/fk.cpp cli/trajectory.cpp cli/lookup.cpp cli/deskew.cpp)
set_target_properties(tframe_cli PROPERTIES OUTPUT_NAME tframe)
target_link_libraries(tframe_cli PRIVATE tframe TBB::tbb)
tframe_warnings(tframe_cli)
target_include_directories(tframe_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(tframe_cli PRIVATE TFRAME_VERSION="${PROJECT_VERSION}")
