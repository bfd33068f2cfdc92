find_package(GTest 1.12 CONFIG REQUIRED)
include(GoogleTest)

# The tool as the C++ suites run it (TFRAME_CLI): under the emulator when cross-compiling
# (cmake/aarch64-linux-gnu.cmake), which ctest puts before every test program itself.
set(tframe_cli_command "$<TARGET_FILE:tframe_cli>")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " tframe_emulator)
  set(tframe_cli_command "${tframe_emulator} $<TARGET_FILE:tframe_cli>")
endif()

# The scalar algebra's suite: one binary, one translation unit per concern.
add_executable(tframe_scalar_tests
  compare_test.cpp
  refdata_test.cpp
  properties_test.cpp
  finite_difference_test.cpp
  group_axioms_test.cpp
  api_test.cpp
  matrix_test.cpp
  error_test.cpp)
target_include_directories(tframe_scalar_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tframe_scalar_tests PRIVATE tframe::tframe GTest::gtest_main)
target_compile_definitions(tframe_scalar_tests PRIVATE TFRAME_REFDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/chrono")
tframe_warnings(tframe_scalar_tests)
gtest_discover_tests(tframe_scalar_tests DISCOVERY_TIMEOUT 60)

# The batch engine against the scalar algebra, every ISA path this CPU has.
find_package(TBB 2021 CONFIG REQUIRED)
add_executable(tframe_batch_tests batch/operations_test.cpp batch/expressions_test.cpp batch/containers_test.cpp)
target_include_directories(tframe_batch_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tframe_batch_tests PRIVATE tframe::tframe TBB::tbb GTest::gtest_main)
target_compile_definitions(tframe_batch_tests PRIVATE TFRAME_REFDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/chrono")
tframe_warnings(tframe_batch_tests)
gtest_discover_tests(tframe_batch_tests DISCOVERY_TIMEOUT 60)

# find_package(tframe) from an installed copy, built and run as a test (not in the
# sanitizer build, whose library needs the sanitizer runtime to link): the consumer
# compiled with default flags, -march=native, -mavx2 -mfma and -mavx512f -mfma, a program
# mixing two sets of flags, and files that must fail to compile or link with tframe's
# message about Eigen's alignment (tests/consumer/run.cmake, docs/building.md).
if(NOT TFRAME_SANITIZE)
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_COMMAND}
    -DTFRAME_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
endif()

# TFRAME_ISA: an unknown path or another platform's is a clear error; every backend of
# the platform can be forced (cmake/TframeBackends.cmake).
add_test(NAME isa.env_unknown COMMAND tframe_batch_tests --gtest_filter=Isa.*)
set_tests_properties(isa.env_unknown PROPERTIES ENVIRONMENT "TFRAME_ISA=mmx"
  PASS_REGULAR_EXPRESSION "TFRAME_ISA: unknown instruction set 'mmx'")
if(TFRAME_PLATFORM STREQUAL x86)
  set(tframe_foreign_isa neon)
else()
  set(tframe_foreign_isa avx2)
endif()
add_test(NAME isa.env_other_platform COMMAND tframe_batch_tests --gtest_filter=Isa.*)
set_tests_properties(isa.env_other_platform PROPERTIES ENVIRONMENT "TFRAME_ISA=${tframe_foreign_isa}"
  PASS_REGULAR_EXPRESSION "TFRAME_ISA=${tframe_foreign_isa} names a path this CPU cannot run; available: scalar")
# Forced: scalar, and the platform's baseline SIMD backend (sse2, neon: every CPU of the
# platform has it; the suite runs the others where the CPU has them).
list(GET TFRAME_BACKENDS 0 1 tframe_forced_backends)
foreach(backend IN LISTS tframe_forced_backends)
  add_test(NAME isa.env_forced_${backend} COMMAND tframe_batch_tests --gtest_filter=Isa.*)
  set_tests_properties(isa.env_forced_${backend} PROPERTIES ENVIRONMENT "TFRAME_ISA=${backend}"
    PASS_REGULAR_EXPRESSION "active: ${backend}\\)")
endforeach()

# The portable binary on older CPUs, emulated: it must never execute an instruction
# the CPU lacks (qemu stops with SIGILL if it does). Nehalem has SSE only, Haswell AVX2
# and no AVX-512. Sizes beyond a million are skipped under emulation.
find_program(QEMU_X86_64 qemu-x86_64)
if(QEMU_X86_64 AND TFRAME_PLATFORM STREQUAL x86 AND NOT CMAKE_CROSSCOMPILING AND NOT TFRAME_SANITIZE)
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
# Each case is a statement that must be rejected; fail_typed_kind.cpp is its own file.
set(fail_compose "tb >> tw")          # parent Base, child Tool
set(fail_inverse "tb >> !bw")         # !bw is χ_{World,(Base)}
set(fail_point "p >> bw")             # p is in Tool, bw maps Base
set(fail_shift "tb << tw")            # parents Base and World differ
set(fail_point_shift "p << tb")       # p is in Tool, not in Base
foreach(case compose inverse point shift point_shift typed_kind)
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/compile/fail_${case}.cpp)
  if(DEFINED fail_${case})
    set(CASE ${case})
    set(STATEMENT ${fail_${case}})
    set(source ${CMAKE_CURRENT_BINARY_DIR}/compile/fail_${case}.cpp)
    configure_file(compile/fail_case.cpp.in ${source} @ONLY)
  endif()
  add_executable(compile_fail_${case} EXCLUDE_FROM_ALL ${source})
  target_link_libraries(compile_fail_${case} PRIVATE tframe::tframe)
  add_test(NAME compile.fail_${case}
    COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target compile_fail_${case})
  set_tests_properties(compile.fail_${case} PROPERTIES
    PASS_REGULAR_EXPRESSION "frames do not chain|is a frame \\(F a frame or batch of frames\\)" RUN_SERIAL TRUE)
endforeach()
add_test(NAME compile.ok_chains COMMAND compile_ok_chains)
# A read-only batch view cannot be written (batch/containers.hpp).
add_executable(compile_fail_const_view EXCLUDE_FROM_ALL compile/fail_const_view.cpp)
target_link_libraries(compile_fail_const_view PRIVATE tframe::tframe)
add_test(NAME compile.fail_const_view
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target compile_fail_const_view)
set_tests_properties(compile.fail_const_view PROPERTIES PASS_REGULAR_EXPRESSION "deleted" RUN_SERIAL TRUE)
# A batch and a frame of the other precision: one message that says so (batch/operators.hpp).
add_executable(compile_fail_mixed_precision EXCLUDE_FROM_ALL compile/fail_mixed_precision.cpp)
target_link_libraries(compile_fail_mixed_precision PRIVATE tframe::tframe)
add_test(NAME compile.fail_mixed_precision
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target compile_fail_mixed_precision)
set_tests_properties(compile.fail_mixed_precision PROPERTIES PASS_REGULAR_EXPRESSION "the same scalar type" RUN_SERIAL TRUE)

# PLY files and the command-line tool on real files.
add_executable(tframe_cli_tests cli_test.cpp)
target_link_libraries(tframe_cli_tests PRIVATE tframe::tframe GTest::gtest_main)
target_compile_definitions(tframe_cli_tests PRIVATE TFRAME_CLI="${tframe_cli_command}"
  TFRAME_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")
add_dependencies(tframe_cli_tests tframe_cli)
tframe_warnings(tframe_cli_tests)
gtest_discover_tests(tframe_cli_tests DISCOVERY_TIMEOUT 60)

# The PLY reader and writer on their own.
add_executable(tframe_ply_tests ply_test.cpp)
target_link_libraries(tframe_ply_tests PRIVATE tframe::tframe GTest::gtest_main)
tframe_warnings(tframe_ply_tests)
gtest_discover_tests(tframe_ply_tests DISCOVERY_TIMEOUT 60)

# The PCD reader and writer, and the cloud model PLY shares; PCL reads what tframe
# writes when pcl-tools is installed (make test-deps does not install it: the test skips).
find_program(TFRAME_PCL_CONVERT pcl_convert_pcd_ascii_binary)
add_executable(tframe_pcd_tests pcd_test.cpp)
target_link_libraries(tframe_pcd_tests PRIVATE tframe::tframe GTest::gtest_main)
target_include_directories(tframe_pcd_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(tframe_pcd_tests tframe_cli)
target_compile_definitions(tframe_pcd_tests PRIVATE TFRAME_PCD_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/pcd"
  TFRAME_CLI="${tframe_cli_command}" TFRAME_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples/data"
  $<$<BOOL:${TFRAME_PCL_CONVERT}>:TFRAME_PCL_CONVERT="${TFRAME_PCL_CONVERT}">)
tframe_warnings(tframe_pcd_tests)
gtest_discover_tests(tframe_pcd_tests DISCOVERY_TIMEOUT 60)
# PCD against a second reader and writer, Open3D 0.16 (Debian libopen3d-dev), when it is
# installed (CI does not install it; not under the sanitizers, not when cross-compiling:
# as DART below). Its PointCloud IO needs OpenMP.
if(NOT CMAKE_CROSSCOMPILING AND NOT TFRAME_SANITIZE)
  find_package(Open3D QUIET)
  find_package(OpenMP QUIET COMPONENTS CXX)
endif()
if(Open3D_FOUND AND OpenMP_CXX_FOUND AND NOT TFRAME_SANITIZE AND NOT CMAKE_CROSSCOMPILING)
  message(STATUS "tframe tests: Open3D ${Open3D_VERSION} found, PCD is checked against it")
  add_executable(tframe_open3d_tests open3d_test.cpp)
  target_link_libraries(tframe_open3d_tests PRIVATE tframe::tframe Open3D::Open3D OpenMP::OpenMP_CXX GTest::gtest_main)
  target_include_directories(tframe_open3d_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(tframe_open3d_tests PRIVATE TFRAME_PCD_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/pcd")
  tframe_warnings(tframe_open3d_tests)
  gtest_discover_tests(tframe_open3d_tests DISCOVERY_TIMEOUT 60)
else()
  message(STATUS "tframe tests: Open3D not found (libopen3d-dev), its PCD cross-check is not built")
endif()

# Serialization (cereal: portable binary in both endiannesses, and JSON).
find_package(cereal 1.3 CONFIG REQUIRED)
add_executable(tframe_serialize_tests serialize_test.cpp)
target_include_directories(tframe_serialize_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tframe_serialize_tests PRIVATE tframe::tframe cereal::cereal GTest::gtest_main)
target_compile_definitions(tframe_serialize_tests PRIVATE TFRAME_ARCHIVE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/archives")
tframe_warnings(tframe_serialize_tests)
gtest_discover_tests(tframe_serialize_tests DISCOVERY_TIMEOUT 60)

# The frame tree, chain files, the JSON screen and the robust rotations.
add_executable(tframe_frame_tree_tests frame_tree_test.cpp)
target_include_directories(tframe_frame_tree_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tframe_frame_tree_tests PRIVATE tframe::tframe cereal::cereal GTest::gtest_main)
target_compile_definitions(tframe_frame_tree_tests PRIVATE TFRAME_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")
tframe_warnings(tframe_frame_tree_tests)
gtest_discover_tests(tframe_frame_tree_tests DISCOVERY_TIMEOUT 60)

# Fuzzing (pcd: the PCD reader on arbitrary bytes, from PCL's files; ply_structured: the PLY reader on files from tests/fuzz/ply_generator.hpp,
# which reads the fuzzer's bytes as choices; urdf: URDF text from its own generator, on a
# thread of 512 KiB). Each target replays its corpus (seeds and every crash input ever found,
# kept in tests/fuzz/corpus/) as a regression test, then fuzzes for a bounded time
# from a copy of it. -malloc_limit_mb makes an allocation the input does not justify
# a failure.
if(TFRAME_FUZZ)
  find_package(cereal 1.3 CONFIG REQUIRED)
  foreach(target ply ply_structured pcd archive_binary archive_json chain urdf)
    string(REGEX REPLACE "_(binary|json)$" "" source ${target})
    add_executable(${target}_fuzz fuzz/${source}_fuzz.cpp)
    if(target STREQUAL archive_json)
      target_compile_definitions(${target}_fuzz PRIVATE TFRAME_FUZZ_JSON)
    endif()
    target_compile_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${target}_fuzz PRIVATE tframe::tframe cereal::cereal)
    if(target STREQUAL ply_structured OR target STREQUAL urdf)
      tframe_warnings(${target}_fuzz)  # the generator is ours: warnings-clean
    endif()
    set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target})
    set(work ${CMAKE_CURRENT_BINARY_DIR}/fuzz/${target})
    add_test(NAME fuzz.${target}.regressions COMMAND ${target}_fuzz -runs=0 -malloc_limit_mb=256 ${corpus})
    add_test(NAME fuzz.${target}.run COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
      sh -c "rm -rf '${work}' && mkdir -p '${work}/corpus' '${work}/crashes' && cp '${corpus}'/* '${work}/corpus/' && \
             $<TARGET_FILE:${target}_fuzz> -max_total_time=${TFRAME_FUZZ_SECONDS} -malloc_limit_mb=256 -rss_limit_mb=2048 \
             -timeout=10 -artifact_prefix='${work}/crashes/' '${work}/corpus'")
    set_tests_properties(fuzz.${target}.run PROPERTIES TIMEOUT 600)
    if(target STREQUAL urdf)  # urdfdom's own leak of a refused model whose links form a cycle
      set_tests_properties(fuzz.${target}.regressions fuzz.${target}.run PROPERTIES
        ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/robustness/lsan.supp:print_suppressions=0")
    endif()
  endforeach()
endif()

# Robustness (issue 10): the tool as a black box under a 1 GiB address-space limit and
# timeouts, on a generated hostile corpus (make_corpus.py: hand-made cases with what the
# tool must do; ply_corpus_gen: files from the fuzzing generator) and in file-system
# situations (what it may touch), with several runs on one output and signals mid-write.
# The sanitizer runtime reserves terabytes of address space: no limit there.
if(EXISTS /usr/bin/python3)
  set(TFRAME_TEST_PYTHON /usr/bin/python3)
else()
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(TFRAME_TEST_PYTHON ${Python3_EXECUTABLE})
endif()
set(robustness ${CMAKE_CURRENT_SOURCE_DIR}/robustness)
set(robustness_work ${CMAKE_CURRENT_BINARY_DIR}/robustness)
set(robustness_limit "")
if(TFRAME_SANITIZE)
  set(robustness_limit --no-as-limit)
endif()
add_executable(ply_corpus_gen robustness/ply_corpus_gen.cpp)
target_include_directories(ply_corpus_gen PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
tframe_warnings(ply_corpus_gen)
add_test(NAME robustness.corpus.make
  COMMAND sh -c "rm -rf '${robustness_work}/corpus' '${robustness_work}/generated' && \
                 mkdir -p '${robustness_work}/generated' && \
                 '${TFRAME_TEST_PYTHON}' '${robustness}/make_corpus.py' '${robustness_work}/corpus' && \
                 $<TARGET_FILE:ply_corpus_gen> '${robustness_work}/generated' 120")
set_tests_properties(robustness.corpus.make PROPERTIES FIXTURES_SETUP robustness_corpus)
add_test(NAME robustness.cli_on_every_corpus_file_within_limits
  COMMAND ${TFRAME_TEST_PYTHON} ${robustness}/cli_sandbox_test.py $<TARGET_FILE:tframe_cli> corpus
          ${robustness_work}/corpus ${robustness_work}/generated --timeout 5 ${robustness_limit})
set_tests_properties(robustness.cli_on_every_corpus_file_within_limits PROPERTIES
  FIXTURES_REQUIRED robustness_corpus TIMEOUT 600)
add_test(NAME robustness.cli_touches_nothing_but_its_output
  COMMAND ${TFRAME_TEST_PYTHON} ${robustness}/cli_sandbox_test.py $<TARGET_FILE:tframe_cli> scenarios ${robustness_limit})
set_tests_properties(robustness.cli_touches_nothing_but_its_output PROPERTIES TIMEOUT 300)
add_test(NAME robustness.cli_concurrent_runs_and_signals
  COMMAND ${TFRAME_TEST_PYTHON} ${robustness}/cli_concurrency_test.py $<TARGET_FILE:tframe_cli> ${robustness_limit})
set_tests_properties(robustness.cli_concurrent_runs_and_signals PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
# fk, trajectory and deskew on hostile inputs (TUM, times, joint tables, URDF, scans).
add_test(NAME robustness.commands_on_hostile_inputs_within_limits
  COMMAND ${TFRAME_TEST_PYTHON} ${robustness}/commands_sandbox_test.py $<TARGET_FILE:tframe_cli> --timeout 60
          ${robustness_limit})
set_tests_properties(robustness.commands_on_hostile_inputs_within_limits PROPERTIES TIMEOUT 600
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${robustness}/lsan.supp:print_suppressions=0")
# Item 12: two files of about 150 MB, written at test time and removed after.
add_test(NAME robustness.large.make
  COMMAND ${TFRAME_TEST_PYTHON} ${robustness}/make_corpus.py ${robustness_work}/large --large)
add_test(NAME robustness.cli_memory_follows_the_file
  COMMAND ${TFRAME_TEST_PYTHON} ${robustness}/cli_sandbox_test.py $<TARGET_FILE:tframe_cli> corpus
          ${robustness_work}/large --timeout 30 ${robustness_limit})
add_test(NAME robustness.large.remove COMMAND ${CMAKE_COMMAND} -E rm -rf ${robustness_work}/large)
set_tests_properties(robustness.large.make PROPERTIES FIXTURES_SETUP robustness_large)
set_tests_properties(robustness.large.remove PROPERTIES FIXTURES_CLEANUP robustness_large)
set_tests_properties(robustness.cli_memory_follows_the_file PROPERTIES
  FIXTURES_REQUIRED robustness_large TIMEOUT 300 RUN_SERIAL TRUE)
# The file rules of docs/robustness.md (issue 10): `ctest -L robustness` runs them alone.
set_tests_properties(robustness.corpus.make robustness.cli_on_every_corpus_file_within_limits
  robustness.cli_touches_nothing_but_its_output robustness.cli_concurrent_runs_and_signals
  robustness.commands_on_hostile_inputs_within_limits
  robustness.large.make robustness.cli_memory_follows_the_file robustness.large.remove
  PROPERTIES LABELS "robustness")

# Robots (robot.hpp) against Orocos KDL, a long-double reference with finite-difference
# accelerations, and the paper's Fig. 2 example.
find_package(orocos_kdl CONFIG REQUIRED)
add_executable(tframe_robot_tests robot_test.cpp)
target_include_directories(tframe_robot_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}
  ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(tframe_robot_tests PRIVATE tframe::tframe TBB::tbb ${orocos_kdl_LIBRARIES} GTest::gtest_main)
target_compile_definitions(tframe_robot_tests PRIVATE TFRAME_ROBOT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/robots")
tframe_warnings(tframe_robot_tests)
gtest_discover_tests(tframe_robot_tests DISCOVERY_TIMEOUT 60)
# Floating and planar joints against a second library, DART 6.12 (Debian libdart-dev and
# libdart-utils-urdf-dev), when it is installed (not under the sanitizers: DART is not
# instrumented; not when cross-compiling: DART's config is the build machine's).
if(NOT CMAKE_CROSSCOMPILING)
  find_package(DART 6.12 CONFIG QUIET COMPONENTS utils-urdf)
endif()
if(DART_FOUND AND NOT TFRAME_SANITIZE AND NOT CMAKE_CROSSCOMPILING)
  message(STATUS "tframe tests: DART ${DART_VERSION} found, floating and planar joints are checked against it")
  add_executable(tframe_dart_tests dart_test.cpp)
  target_link_libraries(tframe_dart_tests PRIVATE tframe::tframe dart dart-utils-urdf GTest::gtest_main)
  target_compile_definitions(tframe_dart_tests PRIVATE TFRAME_ROBOT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/robots")
  tframe_warnings(tframe_dart_tests)
  gtest_discover_tests(tframe_dart_tests DISCOVERY_TIMEOUT 60)
else()
  message(STATUS "tframe tests: DART not found (libdart-dev, libdart-utils-urdf-dev), its cross-check is not built")
endif()
add_executable(tframe_robot_cli_tests robot_cli_test.cpp)
target_link_libraries(tframe_robot_cli_tests PRIVATE tframe::tframe GTest::gtest_main)
target_compile_definitions(tframe_robot_cli_tests PRIVATE TFRAME_CLI="${tframe_cli_command}"
  TFRAME_ROBOT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/robots")
add_dependencies(tframe_robot_cli_tests tframe_cli)
tframe_warnings(tframe_robot_cli_tests)
gtest_discover_tests(tframe_robot_cli_tests DISCOVERY_TIMEOUT 60)

# Trajectories and deskew (issue 13): against SciPy's values in data/trajectories
# (make_reference.py), closed forms and finite differences.
add_executable(tframe_trajectory_tests trajectory_test.cpp)
target_include_directories(tframe_trajectory_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tframe_trajectory_tests PRIVATE tframe::tframe TBB::tbb GTest::gtest_main)
target_compile_definitions(tframe_trajectory_tests PRIVATE TFRAME_TRAJ_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/trajectories")
tframe_warnings(tframe_trajectory_tests)
gtest_discover_tests(tframe_trajectory_tests DISCOVERY_TIMEOUT 60)
add_executable(tframe_trajectory_cli_tests trajectory_cli_test.cpp)
target_include_directories(tframe_trajectory_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tframe_trajectory_cli_tests PRIVATE tframe::tframe GTest::gtest_main)
target_compile_definitions(tframe_trajectory_cli_tests PRIVATE TFRAME_CLI="${tframe_cli_command}"
  TFRAME_TRAJ_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/trajectories")
add_dependencies(tframe_trajectory_cli_tests tframe_cli)
tframe_warnings(tframe_trajectory_cli_tests)
gtest_discover_tests(tframe_trajectory_cli_tests DISCOVERY_TIMEOUT 60)
# The SciPy references are reproducible: make_reference.py (Debian's python3-scipy) run
# again gives the committed files byte for byte.
if(EXISTS /usr/bin/python3)
  set(traj_ref_work ${CMAKE_CURRENT_BINARY_DIR}/trajectories_ref)
  add_test(NAME trajectory.scipy_references_reproduce
    COMMAND sh -c "rm -rf '${traj_ref_work}' && mkdir -p '${traj_ref_work}' && cd '${traj_ref_work}' && \
                   /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/data/trajectories/make_reference.py' && \
                   for f in unix small two; do for e in .tum _at.csv; do \
                     cmp \"$f$e\" '${CMAKE_CURRENT_SOURCE_DIR}/data/trajectories/'\"$f$e\" || exit 1; done; done")
endif()

# The figures of a performance study (bench/plot.py, Debian's python3-matplotlib) on a
# small stored run: it draws, marks the caches, refuses malformed files, and the committed
# docs/figures regenerate byte for byte from the newest bench/results/*.json.
foreach(part Draws MarksTheCaches RefusesMalformedFiles CommittedFigures)
  add_test(NAME plot.${part} COMMAND ${TFRAME_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py -k ${part})
endforeach()

# Every C++ block of README.md and docs/*.md compiled and run, and the blocks that must
# not compile refused with their message (tests/docs/snippets.py; the Python blocks are
# run by python/tests/test_doc_snippets.py). Generated at configure time: editing a page
# configures again.
file(GLOB tframe_doc_pages ${PROJECT_SOURCE_DIR}/docs/*.md)
list(APPEND tframe_doc_pages ${PROJECT_SOURCE_DIR}/README.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${tframe_doc_pages}
             ${CMAKE_CURRENT_SOURCE_DIR}/docs/snippets.py)
set(tframe_snippets ${CMAKE_CURRENT_BINARY_DIR}/doc_snippets.d)
execute_process(COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/snippets.py cpp ${tframe_snippets}
                RESULT_VARIABLE tframe_snippets_result)
if(NOT tframe_snippets_result EQUAL 0)
  message(FATAL_ERROR "tests/docs/snippets.py could not extract the documentation's code blocks")
endif()
add_executable(doc_snippets ${tframe_snippets}/ok.cpp)
target_link_libraries(doc_snippets PRIVATE tframe::tframe TBB::tbb)
file(MAKE_DIRECTORY ${tframe_snippets}/run)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/data/robots/ur5.urdf ${tframe_snippets}/run/ur5.urdf COPYONLY)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/data/trajectories/small.tum ${tframe_snippets}/run/poses.tum COPYONLY)
foreach(f manipulator.json mobile_base.tum arm_joints.csv)  # (docs/frame_graph.md's graph; ur5.urdf is above)
  configure_file(${PROJECT_SOURCE_DIR}/examples/data/${f} ${tframe_snippets}/run/${f} COPYONLY)
endforeach()
add_test(NAME docs.cpp_snippets COMMAND doc_snippets WORKING_DIRECTORY ${tframe_snippets}/run)
file(STRINGS ${tframe_snippets}/fail_list.txt tframe_snippet_fails)
foreach(entry IN LISTS tframe_snippet_fails)
  string(REGEX REPLACE "^([0-9]+)\\|.*" "\\1" n "${entry}")
  string(REGEX REPLACE "^[0-9]+\\|[^|]*\\|" "" expected "${entry}")
  add_executable(doc_snippet_fail_${n} EXCLUDE_FROM_ALL ${tframe_snippets}/fail_${n}.cpp)
  target_link_libraries(doc_snippet_fail_${n} PRIVATE tframe::tframe)
  add_test(NAME docs.cpp_snippet_fails_${n}
    COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target doc_snippet_fail_${n})
  set_tests_properties(docs.cpp_snippet_fails_${n} PROPERTIES
    PASS_REGULAR_EXPRESSION "${expected}" RUN_SERIAL TRUE)
endforeach()

# The frame graph and joint tables (tests/data/graph: SciPy references, make_reference.py).
add_executable(tframe_frame_graph_tests frame_graph_test.cpp)
target_include_directories(tframe_frame_graph_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tframe_frame_graph_tests PRIVATE tframe::tframe GTest::gtest_main)
target_compile_definitions(tframe_frame_graph_tests PRIVATE
  TFRAME_ROBOT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/robots"
  TFRAME_GRAPH_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/graph"
  TFRAME_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")
tframe_warnings(tframe_frame_graph_tests)
gtest_discover_tests(tframe_frame_graph_tests DISCOVERY_TIMEOUT 60)
# A lookup's allocations (a replaced operator new and C allocator in this binary alone).
add_executable(tframe_graph_allocation_tests graph_allocation_test.cpp)
target_link_libraries(tframe_graph_allocation_tests PRIVATE tframe::tframe TBB::tbb GTest::gtest_main)
target_compile_definitions(tframe_graph_allocation_tests PRIVATE TFRAME_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")
tframe_warnings(tframe_graph_allocation_tests)
gtest_discover_tests(tframe_graph_allocation_tests DISCOVERY_TIMEOUT 60)
add_executable(tframe_graph_cli_tests graph_cli_test.cpp)
target_include_directories(tframe_graph_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tframe_graph_cli_tests PRIVATE tframe::tframe GTest::gtest_main)
target_compile_definitions(tframe_graph_cli_tests PRIVATE TFRAME_CLI="${tframe_cli_command}"
  TFRAME_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")
add_dependencies(tframe_graph_cli_tests tframe_cli)
tframe_warnings(tframe_graph_cli_tests)
gtest_discover_tests(tframe_graph_cli_tests DISCOVERY_TIMEOUT 60)
