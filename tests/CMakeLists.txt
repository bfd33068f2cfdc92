find_package(GTest 1.12 CONFIG REQUIRED)
include(GoogleTest)

# The scalar algebra's suite: one binary, one translation unit per concern.
add_executable(tframe_scalar_tests
  compare_test.cpp
  refdata_test.cpp
  properties_test.cpp
  finite_difference_test.cpp
  api_test.cpp)
target_include_directories(tframe_scalar_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tframe_scalar_tests PRIVATE tframe::tframe GTest::gtest_main)
target_compile_definitions(tframe_scalar_tests PRIVATE TFRAME_REFDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/chrono")
tframe_warnings(tframe_scalar_tests)
gtest_discover_tests(tframe_scalar_tests DISCOVERY_TIMEOUT 60)

# The batch engine against the scalar algebra, every ISA path this CPU has.
find_package(TBB 2021 CONFIG REQUIRED)
add_executable(tframe_batch_tests batch_test.cpp)
target_include_directories(tframe_batch_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tframe_batch_tests PRIVATE tframe::tframe TBB::tbb GTest::gtest_main)
target_compile_definitions(tframe_batch_tests PRIVATE TFRAME_REFDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/chrono")
tframe_warnings(tframe_batch_tests)
gtest_discover_tests(tframe_batch_tests DISCOVERY_TIMEOUT 60)

# find_package(tframe) from an installed copy, built and run as a test.
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_COMMAND}
    -DTFRAME_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
