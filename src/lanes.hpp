// src/lanes.hpp - the lane policies every kernel family is written on (the batch kernels
// of src/kernels.hpp, the robot sweep, the trajectory kernels): how W consecutive
// elements of one component are loaded, stored, broadcast, gathered and prefetched, kept
// in a register, and their sin, cos and square root. One policy per architecture: the
// scalar one here, and the SIMD one of the platform (src/arch/<platform>/lanes.hpp, on
// XsimdLanes below), the only place with that platform's intrinsics or asm. Included only
// by the files compiled once per backend (tframe_per_backend_sources in src/CMakeLists.txt).
//
// The operations, for a policy L with register type L::S of L::width lanes and L::I, as
// many integer lanes (int32 for float, int64 for double):
//   load(p), store(p, v)      W elements from or to p (any alignment)
//   load_once(p)              a load kept in a register (the compiler may not fold it into
//                             every instruction that reads it)
//   broadcast(x)              x in every lane
//   load_index(p)             W integers from p
//   gather(base, idx)         base[idx_i] in lane i; gather_run<Count>(base, idx, v):
//                             v[j] = base[idx_i + j], j < Count (a record per lane)
//   prefetch(p)               a hint: p's line into the caches (never faults)
//   sincos(x, s, c), sqrt(x), less(a, b), select(m, a, b), all(m)
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <xsimd/xsimd.hpp>

#include "tframe/isa.hpp"

namespace tframe::detail {
namespace {

/// Integers as wide as T (the lanes of a gather's indices).
template <class T>
using LaneIndex = std::conditional_t<sizeof(T) == 4, std::int32_t, std::int64_t>;

/// One element at a time, plain T (the scalar path, and the tails of every path).
template <class T>
struct ScalarLanes {
    using Scalar = T;
    using S = T;
    using I = LaneIndex<T>;
    static constexpr std::size_t width = 1;
    static S load(const T* p) { return *p; }
    static S load_once(const T* p) { return *p; }
    static void store(T* p, S v) { *p = v; }
    static S broadcast(T v) { return v; }
    static I load_index(const I* p) { return *p; }
    static S gather(const T* base, I idx) { return base[idx]; }
    template <std::size_t Count>
    static void gather_run(const T* base, I idx, S* v) {
        for (std::size_t j = 0; j < Count; ++j) v[j] = base[idx + I(j)];
    }
    static void prefetch(const T*) {}
    static void sincos(S x, S& s, S& c) { s = std::sin(x), c = std::cos(x); }
    static S sqrt(S x) { return std::sqrt(x); }
    static bool less(S a, S b) { return a < b; }
    static S select(bool m, S a, S b) { return m ? a : b; }
    static bool all(bool m) { return m; }
};

/// xsimd registers of architecture Arch: what every SIMD policy shares (a platform's
/// SimdLanes replaces the operations it has better instructions for). Containers are
/// 64-byte aligned, views need not be: unaligned loads cost nothing extra on aligned data.
template <class T, class Arch>
struct XsimdLanes {
    using Scalar = T;
    using S = xsimd::batch<T, Arch>;
    using I = xsimd::batch<LaneIndex<T>, Arch>;
    static constexpr std::size_t width = S::size;
    static S load(const T* p) { return S::load_unaligned(p); }
    static S load_once(const T* p) { return S::load_unaligned(p); }
    static void store(T* p, const S& v) { v.store_unaligned(p); }
    static S broadcast(T v) { return S(v); }
    static I load_index(const LaneIndex<T>* p) { return I::load_unaligned(p); }
    /// (xsimd 8.1's gather is element by element, out of line.)
    static S gather(const T* base, const I& idx) { return S::gather(base, idx); }
    template <std::size_t Count>
    static void gather_run(const T* base, const I& idx, S* v) {
        for (std::size_t j = 0; j < Count; ++j) v[j] = S::gather(base + j, idx);
    }
    static void prefetch(const T* p) { __builtin_prefetch(p, 0, 3); }
    /// sin x and cos x lane by lane (xsimd's range reduction: within a few ulps, the
    /// same on every path; the files that call it silence GCC 12's false
    /// maybe-uninitialized warning inside avx512fintrin.h, which it reaches).
    static void sincos(const S& x, S& s, S& c) {
        const auto sc = xsimd::sincos(x);
        s = sc.first, c = sc.second;
    }
    static S sqrt(const S& x) { return xsimd::sqrt(x); }
    static auto less(const S& a, const S& b) { return a < b; }
    static S select(const xsimd::batch_bool<T, Arch>& m, const S& a, const S& b) { return xsimd::select(m, a, b); }
    static bool all(const xsimd::batch_bool<T, Arch>& m) { return xsimd::all(m); }
};

}  // namespace

/// The lane architecture of the scalar backend.
struct scalar_lanes {};

/// The lane architecture of backend I (ArchOf<Isa::scalar> here, the platform's
/// backends in its lanes.hpp).
template <Isa I>
struct ArchOf;
template <>
struct ArchOf<Isa::scalar> {
    using type = scalar_lanes;
};

}  // namespace tframe::detail

// The platform's SIMD lane policy, SimdLanes<T, Arch>, and its backends' ArchOf.
#if defined(__x86_64__)
#include "src/arch/x86/lanes.hpp"
#elif defined(__aarch64__)
#include "src/arch/aarch64/lanes.hpp"
#endif

namespace tframe::detail {

/// The lane policy of a lane architecture: ScalarLanes, or the platform's SimdLanes.
template <class T, class Arch>
struct LanesOf {
    using type = SimdLanes<T, Arch>;
};
template <class T>
struct LanesOf<T, scalar_lanes> {
    using type = ScalarLanes<T>;
};

/// The lane policy of backend I (the one a file compiled for I uses).
template <class T, Isa I>
using LanesFor = typename LanesOf<T, typename ArchOf<I>::type>::type;

}  // namespace tframe::detail
