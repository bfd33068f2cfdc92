# The kernel backends of the platform tframe is built for: the one list CMake and the
# C++ code share (docs/architecture.md, "Kernel backends"). Per platform:
#   TFRAME_PLATFORM            the folder src/arch/<platform>/ (its lane policy, lanes.hpp,
#                              and its CPU checks, cpu.cpp)
#   TFRAME_BACKENDS            the backends, least to most preferred: names of the public
#                              enum tframe::Isa (include/tframe/isa.hpp); scalar first
#   TFRAME_BACKEND_FLAGS_<b>   the compiler flags of backend b's translation units
#   TFRAME_MAX_REGISTER_BYTES  the widest register of any backend, in bytes
# Every file of tframe_per_backend_sources (src/CMakeLists.txt) is compiled once per
# backend, with -DTFRAME_ARCH_ISA=<b> and its flags.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(TFRAME_PLATFORM x86)
  set(TFRAME_BACKENDS scalar sse2 avx2 avx512)
  set(TFRAME_BACKEND_FLAGS_avx2 -mavx2 -mfma)
  set(TFRAME_BACKEND_FLAGS_avx512 -mavx512f -mfma)
  set(TFRAME_MAX_REGISTER_BYTES 64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  # Advanced SIMD (NEON) is part of every AArch64 CPU: baseline flags.
  set(TFRAME_PLATFORM aarch64)
  set(TFRAME_BACKENDS scalar neon)
  set(TFRAME_MAX_REGISTER_BYTES 16)
  # Baseline code computes as on x86-64, whose baseline has no FMA: GCC would otherwise
  # contract a*b+c into a fused multiply-add wherever the CPU has one, and two inlined
  # copies of one formula could round differently. The NEON backend contracts, as the
  # AVX2 and AVX-512 ones do.
  add_compile_options(-ffp-contract=off)
  set(TFRAME_BACKEND_FLAGS_neon -ffp-contract=fast)
else()
  message(FATAL_ERROR "tframe: no kernel backends for the processor '${CMAKE_SYSTEM_PROCESSOR}': add its list "
                      "to cmake/TframeBackends.cmake and its folder src/arch/<platform>/ (docs/architecture.md)")
endif()
