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
#include <numbers>
#include <type_traits>

#include "src/per_isa.hpp"
#include "src/robot/fill_impl.hpp"

namespace tframe::detail {

namespace {

/// (−1)^⌊n/2⌋ / n!: the n-th Taylor coefficient of sin (n odd) or cos (n even) at 0.
constexpr double taylor(int n) {
    double f = 1;
    for (int k = 2; k <= n; ++k) f *= k;
    return ((n / 2) % 2 == 0 ? 1.0 : -1.0) / f;
}

/// The entry's lanes (load, store, width) and sin/cos: std:: on plain T; on registers, for
/// x = θ/2 within ±π/2 (a joint within ±180°), sin and cos of h = x/2 (within ±π/4) by
/// their Taylor series to the first term below half an ulp (h¹⁷ and h¹⁶ in double, h⁹ and
/// h¹⁰ in float), then the double angle: sin x = 2 sin h cos h, cos x = cos²h − sin²h
/// (about 25 instructions against xsimd's 63 per AVX2 register of doubles). A lane beyond
/// ±π/2 (or a register with one) takes xsimd's sincos, lane by lane, so a sample's result
/// does not depend on its neighbours. Accuracy against long double, every path:
/// tests/robot_fill_test.cpp.
template <class T>
struct FillOps : Lanes<T> {
    using S = typename Lanes<T>::S;
    static void sincos(const S& x, S& s, S& c) {
        if constexpr (std::is_same_v<S, T>) {
            s = std::sin(x), c = std::cos(x);
        } else {
            constexpr int odd = sizeof(T) == 4 ? 9 : 17, even = sizeof(T) == 4 ? 10 : 16;
            const S h = x * S(T(0.5)), z = h * h;
            S ps(T(taylor(odd))), pc(T(taylor(even)));
            for (int n = odd - 2; n >= 3; n -= 2) ps = ps * z + S(T(taylor(n)));
            for (int n = even - 2; n >= 2; n -= 2) pc = pc * z + S(T(taylor(n)));
            const S sh = (h * z) * ps + h, ch = z * pc + S(T(1));
            s = (sh + sh) * ch;
            c = ch * ch - sh * sh;
            const auto far = !(xsimd::abs(x) <= S(T(std::numbers::pi / 2)));
            if (xsimd::any(far)) {
                const auto sc = xsimd::sincos(x);
                s = xsimd::select(far, sc.first, s), c = xsimd::select(far, sc.second, c);
            }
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
