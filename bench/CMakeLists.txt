find_package(benchmark 1.7 CONFIG REQUIRED)
find_package(TBB 2021 CONFIG REQUIRED)

add_executable(tframe_bench bench_main.cpp probes_avx512.cpp native_kernel.cpp)
set_source_files_properties(probes_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mfma")
# The same kernel built for this machine only, to measure the portable binary's cost.
set_source_files_properties(native_kernel.cpp PROPERTIES COMPILE_OPTIONS "-march=native")
target_include_directories(tframe_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tframe_bench PRIVATE tframe::tframe TBB::tbb xsimd benchmark::benchmark)
tframe_warnings(tframe_bench)
