# A project that uses an installed tframe the way a user would.
cmake_minimum_required(VERSION 3.25)
project(tframe_consumer LANGUAGES CXX)
find_package(tframe 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tframe::tframe)
