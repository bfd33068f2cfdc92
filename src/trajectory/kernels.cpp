// src/trajectory/kernels.cpp - the trajectory evaluation kernels of one backend: the
// trajectory family of the registry (src/backend.hpp). CMake compiles this file once per
// backend (tframe_per_backend_sources in src/CMakeLists.txt), with
// -DTFRAME_ARCH_ISA=<name> and the backend's flags; it only instantiates kernel_impl.hpp
// on the backend's lane policy (src/lanes.hpp).
// GCC 12 warns that _mm512_undefined_*() values inside its own avx512fintrin.h (reached
// through xsimd's sin/cos) are used uninitialized: a known false positive of the header.
#if defined(__GNUC__) && !defined(__clang__) && defined(__AVX512F__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <xsimd/xsimd.hpp>

#include <cstdint>
#include <type_traits>

#if defined(__AVX512F__)
#include "src/arch/x86/trajectory_lookup.hpp"
#endif
#include "src/per_isa.hpp"
#include "src/state_io.hpp"
#include "src/trajectory/kernel.hpp"
#include "tframe/detail/batch_kernels.hpp"

namespace {
#include "src/trajectory/kernel_impl.hpp"
}  // namespace

namespace tframe::detail::traj {

template <>
const BlockKernels<float>& traj_kernels_for<float, kIsa>() {
    static const BlockKernels<float> k = make_kernels<float, Lanes<float>>();
    return k;
}

template <>
const BlockKernels<double>& traj_kernels_for<double, kIsa>() {
    static const BlockKernels<double> k = make_kernels<double, Lanes<double>>();
    return k;
}

}  // namespace tframe::detail::traj
