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

# TFRAME_ISA: an unknown or unavailable path is a clear error.
add_test(NAME isa.env_unknown COMMAND tframe_batch_tests --gtest_filter=Isa.*)
set_tests_properties(isa.env_unknown PROPERTIES ENVIRONMENT "TFRAME_ISA=neon"
  PASS_REGULAR_EXPRESSION "TFRAME_ISA: unknown instruction set 'neon'")
add_test(NAME isa.env_forced COMMAND tframe_batch_tests --gtest_filter=Isa.*)
set_tests_properties(isa.env_forced PROPERTIES ENVIRONMENT "TFRAME_ISA=sse2"
  PASS_REGULAR_EXPRESSION "active: sse2")

# The portable binary on older CPUs, emulated: it must never execute an instruction
# the CPU lacks (qemu stops with SIGILL if it does). Nehalem has SSE only, Haswell AVX2
# and no AVX-512. Sizes beyond a million are skipped under emulation.
find_program(QEMU_X86_64 qemu-x86_64)
if(QEMU_X86_64)
  foreach(cpu Nehalem Haswell)
    add_test(NAME qemu.${cpu}.batch COMMAND ${QEMU_X86_64} -cpu ${cpu} $<TARGET_FILE:tframe_batch_tests>)
    add_test(NAME qemu.${cpu}.scalar COMMAND ${QEMU_X86_64} -cpu ${cpu} $<TARGET_FILE:tframe_scalar_tests>)
    set_tests_properties(qemu.${cpu}.batch qemu.${cpu}.scalar PROPERTIES ENVIRONMENT "TFRAME_TEST_LARGE=0")
  endforeach()
  set_tests_properties(qemu.Nehalem.batch PROPERTIES PASS_REGULAR_EXPRESSION "available here: scalar sse2 \\(active: sse2\\)")
  set_tests_properties(qemu.Haswell.batch PROPERTIES PASS_REGULAR_EXPRESSION "available here: scalar sse2 avx2 \\(active: avx2\\)")
  # A pass regex overrides the exit code: a failed test or a fault must still fail.
  set_tests_properties(qemu.Nehalem.batch qemu.Haswell.batch PROPERTIES
    FAIL_REGULAR_EXPRESSION "\\[  FAILED  \\];uncaught target signal")
endif()

# Checked frames: run-time (Named) and compile-time (Typed).
add_executable(tframe_checked_tests checked_test.cpp)
target_include_directories(tframe_checked_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tframe_checked_tests PRIVATE tframe::tframe GTest::gtest_main)
tframe_warnings(tframe_checked_tests)
gtest_discover_tests(tframe_checked_tests DISCOVERY_TIMEOUT 60)

# Compile-time checks in both directions: ok_chains must build (a normal target), each
# fail_* must fail to build with the static_assert's message.
add_executable(compile_ok_chains compile/ok_chains.cpp)
target_link_libraries(compile_ok_chains PRIVATE tframe::tframe)
tframe_warnings(compile_ok_chains)
foreach(case compose inverse point shift point_shift typed_kind)
  add_executable(compile_fail_${case} EXCLUDE_FROM_ALL compile/fail_${case}.cpp)
  target_link_libraries(compile_fail_${case} PRIVATE tframe::tframe)
  add_test(NAME compile.fail_${case}
    COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target compile_fail_${case})
  set_tests_properties(compile.fail_${case} PROPERTIES
    PASS_REGULAR_EXPRESSION "frames do not chain|is a frame \\(F a frame or batch of frames\\)" RUN_SERIAL TRUE)
endforeach()
add_test(NAME compile.ok_chains COMMAND compile_ok_chains)

# PLY files and the command-line tool on real files.
add_executable(tframe_cli_tests cli_test.cpp)
target_link_libraries(tframe_cli_tests PRIVATE tframe::tframe GTest::gtest_main)
target_compile_definitions(tframe_cli_tests PRIVATE TFRAME_CLI="$<TARGET_FILE:tframe_cli>"
  TFRAME_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")
add_dependencies(tframe_cli_tests tframe_cli)
tframe_warnings(tframe_cli_tests)
gtest_discover_tests(tframe_cli_tests DISCOVERY_TIMEOUT 60)

# Serialization (cereal: portable binary in both endiannesses, and JSON).
find_package(cereal 1.3 CONFIG REQUIRED)
add_executable(tframe_serialize_tests serialize_test.cpp)
target_include_directories(tframe_serialize_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tframe_serialize_tests PRIVATE tframe::tframe cereal::cereal GTest::gtest_main)
tframe_warnings(tframe_serialize_tests)
gtest_discover_tests(tframe_serialize_tests DISCOVERY_TIMEOUT 60)
