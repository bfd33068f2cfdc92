// src/trajectory/kernels.cpp - the trajectory evaluation kernels of one instruction set.
// CMake compiles this file once per entry of TFRAME_ISA_LIST (include/tframe/isa.hpp),
// with -DTFRAME_ARCH_ISA=<name> and that entry's -m flags (src/CMakeLists.txt's
// tframe_per_isa_sources); it only instantiates kernel_impl.hpp with the entry's lanes.
// GCC 12 warns that _mm512_undefined_*() values inside its own avx512fintrin.h (reached
// through xsimd's sin/cos) are used uninitialized: a known false positive of the header.
#if defined(__GNUC__) && !defined(__clang__) && defined(__AVX512F__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#include <xsimd/xsimd.hpp>

#include <cstdint>
#include <type_traits>

#include "src/per_isa.hpp"
#include "src/state_io.hpp"
#include "src/trajectory/kernel.hpp"
#include "tframe/detail/batch_kernels.hpp"

namespace {
#include "src/trajectory/kernel_impl.hpp"

/// The policy of the kernel on a lane architecture (src/lanes.hpp's ArchOf gives entry
/// I's architecture).
template <class T, class Arch>
struct PolicyOf {
    using type = SimdPolicy<T, Arch>;
};
template <class T>
struct PolicyOf<T, tframe::detail::scalar_lanes> {
    using type = ScalarPolicy<T>;
};
template <class T>
using Policy = typename PolicyOf<T, typename tframe::detail::ArchOf<tframe::detail::kIsa>::type>::type;

}  // namespace

namespace tframe::detail::traj {

template <>
const BlockKernels<float>& traj_kernels_for<float, kIsa>() {
    static const BlockKernels<float> k = make_kernels<float, Policy<float>>();
    return k;
}

template <>
const BlockKernels<double>& traj_kernels_for<double, kIsa>() {
    static const BlockKernels<double> k = make_kernels<double, Policy<double>>();
    return k;
}

}  // namespace tframe::detail::traj
