# Installs the build tree into a scratch prefix, then configures the consumer project
# against it with find_package(tframe) once and builds it: main.cpp with default flags,
# -march=native, -mavx2 -mfma and -mavx512f -mfma (Eigen refuses -mavx512f without
# -mfma), run where this CPU has the instruction set; a program of two files with
# different flags; and three targets that must fail to build with tframe's message.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endfunction()
# Builds a target that must not build; its output must match the regular expression.
function(must_fail target regex)
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build --target ${target}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${target} built, but must fail with: ${regex}")
  endif()
  if(NOT out MATCHES "${regex}")
    message(FATAL_ERROR "${target} failed without the expected message (${regex}):\n${out}")
  endif()
  message("${target}: fails as it must (${regex})")
endfunction()

run(${CMAKE_COMMAND} --install ${TFRAME_BUILD_DIR} --prefix ${prefix})
set(launcher "")
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} ${launcher})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j2)

set(cpu_flags "")
if(EXISTS /proc/cpuinfo)
  file(STRINGS /proc/cpuinfo cpu_flags REGEX "^flags" LIMIT_COUNT 1)
endif()
set(runs default native)  # native: whatever this CPU has
if(cpu_flags MATCHES " avx2( |$)" AND cpu_flags MATCHES " fma( |$)")
  list(APPEND runs avx2)
endif()
if(cpu_flags MATCHES " avx512f( |$)")
  list(APPEND runs avx512)
endif()
file(MAKE_DIRECTORY ${WORK_DIR}/run)
foreach(variant IN LISTS runs)
  message("consumer_${variant}:")
  run(${WORK_DIR}/build/consumer_${variant} ${WORK_DIR}/run)
endforeach()
run(${WORK_DIR}/build/mixed)

# A points-only project: find_package(tframe COMPONENTS core) with urdfdom and cereal out
# of reach, built and run (docs/building.md, "Package components").
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR}/points -B ${WORK_DIR}/points -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} ${launcher}
    -DCMAKE_DISABLE_FIND_PACKAGE_urdfdom=ON -DCMAKE_DISABLE_FIND_PACKAGE_cereal=ON)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/points -j2)
run(${WORK_DIR}/points/points_consumer)

must_fail(wrong_align_64 "tframe: EIGEN_MAX_ALIGN_BYTES is 64 in this file, libtframe was built with 16[^\n]*-DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MAX_STATIC_ALIGN_BYTES=16")
must_fail(eigen_first_avx512 "tframe: EIGEN_MAX_STATIC_ALIGN_BYTES is 64 in this file, libtframe was built with 16")
must_fail(link_tag_32 "undefined [^\n]*tframe::detail::abi::eigen_max_align_bytes_32_static_32")

# The installed study (bench/CMakeLists.txt): tframe-bench runs a few rows without the
# source tree and tframe-plot draws them (when this Python has matplotlib).
if(EXISTS ${prefix}/bin/tframe-bench)
  run(${prefix}/bin/tframe-bench "--benchmark_filter=^transform/(tframe|probe).*/float/N:1000$|^fma_peak"
      --benchmark_min_time=0.01 --benchmark_out_format=json --benchmark_out=${WORK_DIR}/study.json)
  execute_process(COMMAND /usr/bin/python3 -c "import matplotlib" RESULT_VARIABLE no_matplotlib OUTPUT_QUIET ERROR_QUIET)
  if(no_matplotlib EQUAL 0)
    run(${prefix}/bin/tframe-plot ${WORK_DIR}/study.json --out ${WORK_DIR}/figures)
    if(NOT EXISTS ${WORK_DIR}/figures/throughput.png OR NOT EXISTS ${WORK_DIR}/figures/roofline.png)
      message(FATAL_ERROR "tframe-plot wrote no figures into ${WORK_DIR}/figures")
    endif()
  else()
    message("tframe-plot not run: /usr/bin/python3 has no matplotlib (Debian python3-matplotlib)")
  endif()
endif()
