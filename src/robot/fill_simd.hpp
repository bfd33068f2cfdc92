// src/robot/fill_simd.hpp - fill_impl on xsimd batches of one architecture (included by
// the per-ISA files only).
#pragma once

// GCC 12 flags its own avx512fintrin.h (the __Y of _mm512_undefined_*) as maybe
// uninitialized inside xsimd's sin/cos range reduction: a false positive of the header.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <xsimd/xsimd.hpp>

#include "src/robot/fill_impl.hpp"

namespace tframe::detail {
namespace {

template <class T, class Arch>
struct SimdFillOps {
    using B = xsimd::batch<T, Arch>;
    static constexpr std::size_t width = B::size;
    static B load(const T* p) { return B::load_unaligned(p); }
    static void store(T* p, const B& v) { v.store_unaligned(p); }
    static void sincos(const B& x, B& s, B& c) {
        const auto sc = xsimd::sincos(x);
        s = sc.first, c = sc.second;
    }
};

template <class T, class Arch>
void fill_simd(const JointFill<T>& j, const T* q, const T* qd, const T* qdd, std::size_t n, T* const* o) {
    fill_impl<T, xsimd::batch<T, Arch>, SimdFillOps<T, Arch>>(j, q, qd, qdd, n, o);
}

}  // namespace
}  // namespace tframe::detail

#define TFRAME_DEFINE_FILL(name, arch)                                                                             \
    namespace tframe::detail {                                                                                     \
    void name(const JointFill<float>& j, const float* q, const float* qd, const float* qdd, std::size_t n,        \
              float* const* o) {                                                                                   \
        fill_simd<float, arch>(j, q, qd, qdd, n, o);                                                               \
    }                                                                                                              \
    void name(const JointFill<double>& j, const double* q, const double* qd, const double* qdd, std::size_t n,    \
              double* const* o) {                                                                                  \
        fill_simd<double, arch>(j, q, qd, qdd, n, o);                                                              \
    }                                                                                                              \
    }
