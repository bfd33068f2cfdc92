# A points-only project: find_package(tframe COMPONENTS core) needs Eigen and TBB, and
# must not look for urdfdom or cereal (run.cmake configures it with both disabled).
cmake_minimum_required(VERSION 3.25)
project(tframe_points_consumer LANGUAGES CXX)
find_package(tframe 0.1 REQUIRED COMPONENTS core)
foreach(target tframe::urdf tframe::serialize tframe::tframe)
  if(TARGET ${target})
    message(FATAL_ERROR "find_package(tframe COMPONENTS core) defined ${target}")
  endif()
endforeach()
add_executable(points_consumer points.cpp)
target_link_libraries(points_consumer PRIVATE tframe::core)
