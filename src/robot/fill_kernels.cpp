// src/robot/fill_kernels.cpp - the joint fill of one instruction set. CMake compiles
// this file once per entry of TFRAME_ISA_LIST (tframe_per_isa_sources in
// src/CMakeLists.txt), with -DTFRAME_ARCH_ISA=<name> and that entry's -m flags, like
// src/arch/kernels.cpp: fill_impl (src/robot/fill_impl.hpp) on the entry's lanes.

// GCC 12 flags its own avx512fintrin.h (the __Y of _mm512_undefined_*) as maybe
// uninitialized inside xsimd's sin/cos range reduction: a false positive of the header.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <cmath>
#include <type_traits>

#include "src/per_isa.hpp"
#include "src/robot/fill_impl.hpp"

namespace tframe::detail {

namespace {

/// The entry's lanes (load, store, width) and sin/cos: std:: on plain T, xsimd's on
/// registers.
template <class T>
struct FillOps : Lanes<T> {
    using S = typename Lanes<T>::S;
    static void sincos(const S& x, S& s, S& c) {
        if constexpr (std::is_same_v<S, T>) {
            s = std::sin(x), c = std::cos(x);
        } else {
            const auto sc = xsimd::sincos(x);
            s = sc.first, c = sc.second;
        }
    }
};

template <class T>
void fill(const JointFill<T>& j, const T* q, const T* qd, const T* qdd, std::size_t n, T* const* o) {
    fill_impl<T, typename FillOps<T>::S, FillOps<T>>(j, q, qd, qdd, n, o);
}

}  // namespace

template <>
FillFn<float> fill_kernel<float, kIsa>() {
    return &fill<float>;
}

template <>
FillFn<double> fill_kernel<double, kIsa>() {
    return &fill<double>;
}

}  // namespace tframe::detail
