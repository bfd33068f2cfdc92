# A project that uses an installed tframe the way a user would: main.cpp built once per
# set of -m flags, a program whose two files have different flags, and two files that
# must not compile (run.cmake builds them and checks the message).
cmake_minimum_required(VERSION 3.25)
project(tframe_consumer LANGUAGES CXX)
find_package(tframe 0.1 REQUIRED)

set(flags_default "")
set(flags_native -march=native)
set(flags_avx2 -mavx2 -mfma)
set(flags_avx512 -mavx512f -mfma)
foreach(variant default native avx2 avx512)
  add_executable(consumer_${variant} main.cpp)
  target_compile_options(consumer_${variant} PRIVATE ${flags_${variant}})
  target_link_libraries(consumer_${variant} PRIVATE tframe::tframe)
endforeach()
target_compile_definitions(consumer_default PRIVATE CONSUMER_ARCHIVE)

add_executable(mixed mixed_a.cpp mixed_b.cpp)
set_source_files_properties(mixed_b.cpp PROPERTIES COMPILE_OPTIONS -march=native)
target_link_libraries(mixed PRIVATE tframe::tframe)

# As a project that does not use the package's target would compile (tframe's include
# directory and Eigen's, none of its definitions): each must fail with tframe's message.
get_target_property(tframe_includes tframe::core INTERFACE_INCLUDE_DIRECTORIES)
add_library(wrong_align_64 OBJECT EXCLUDE_FROM_ALL wrong_align.cpp)
target_compile_definitions(wrong_align_64 PRIVATE EIGEN_MAX_ALIGN_BYTES=64)
add_library(eigen_first_avx512 OBJECT EXCLUDE_FROM_ALL eigen_first.cpp)
target_compile_options(eigen_first_avx512 PRIVATE -mavx512f -mfma)
foreach(target wrong_align_64 eigen_first_avx512)
  target_include_directories(${target} PRIVATE ${tframe_includes})
  target_link_libraries(${target} PRIVATE Eigen3::Eigen)
  target_compile_features(${target} PRIVATE cxx_std_20)
endforeach()

# Stands for a file compiled against the headers of a build that pinned 32: it refers to
# the tag such headers would (include/tframe/abi.hpp), which this library does not define.
add_executable(link_tag_32 EXCLUDE_FROM_ALL link_tag.cpp)
target_link_libraries(link_tag_32 PRIVATE tframe::tframe)
