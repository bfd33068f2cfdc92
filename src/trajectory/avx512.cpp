// src/trajectory/avx512.cpp - the avx512 trajectory kernels (compiled with this ISA's flags;
// see src/CMakeLists.txt). Only instantiates kernel_impl.hpp.
// GCC 12 warns that _mm512_undefined_*() values inside its own avx512fintrin.h (reached
// through xsimd's sin/cos) are used uninitialized: a known false positive of the header.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#include <xsimd/xsimd.hpp>

#include <type_traits>

#include "src/trajectory/kernel.hpp"
#include "tframe/detail/batch_kernels.hpp"

namespace {
#include "src/trajectory/kernel_impl.hpp"
}  // namespace

namespace tframe::detail::traj {

const BlockKernels<float>& traj_kernels_avx512_float() {
    static const BlockKernels<float> k = make_kernels<float, SimdPolicy<float, xsimd::avx512f>>();
    return k;
}

const BlockKernels<double>& traj_kernels_avx512_double() {
    static const BlockKernels<double> k = make_kernels<double, SimdPolicy<double, xsimd::avx512f>>();
    return k;
}

}  // namespace tframe::detail::traj
