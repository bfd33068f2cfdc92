# Installs the build tree into a scratch prefix, then configures, builds and runs the
# consumer project against it with find_package(tframe).
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install ${TFRAME_BUILD_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer)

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
