// src/lanes.hpp - lane policies for src/kernels.hpp: how W consecutive elements of one
// component are loaded, stored and broadcast, and their sin and cos. Included only by the files compiled once
// per entry of TFRAME_ISA_LIST (tframe_per_isa_sources in src/CMakeLists.txt).
#pragma once

#include <cmath>
#include <cstddef>

#include <xsimd/xsimd.hpp>

#include "tframe/isa.hpp"

namespace tframe::detail {
namespace {

/// One element at a time, plain T (the scalar path, and the tails of every path).
template <class T>
struct ScalarLanes {
    using S = T;
    static constexpr std::size_t width = 1;
    static S load(const T* p) { return *p; }
    static S load_once(const T* p) { return *p; }
    static void store(T* p, S v) { *p = v; }
    static S broadcast(T v) { return v; }
    static void sincos(S x, S& s, S& c) { s = std::sin(x), c = std::cos(x); }
};

/// xsimd registers of architecture Arch. Containers are 64-byte aligned, views need
/// not be: unaligned loads cost nothing extra on aligned data on these CPUs.
template <class T, class Arch>
struct SimdLanes {
    using S = xsimd::batch<T, Arch>;
    static constexpr std::size_t width = S::size;
    static S load(const T* p) { return S::load_unaligned(p); }
    /// A load kept in a register: GCC otherwise folds the load into every FMA that reads
    /// the value (a point's x, y, z each feed three: 3 loads per value). For the point
    /// transform in place beyond L2 that costs ~20 % (N = 10⁶ floats: 78-102 % of the
    /// read-write probe folded, 116-127 % kept; paired, alternating binaries); in the
    /// compositions in cache, folded loads are 3-12 % faster, so only the point
    /// transform uses this.
    static S load_once(const T* p) {
        typename S::register_type v = S::load_unaligned(p);
        asm("" : "+v"(v));
        return S(v);
    }
    static void store(T* p, const S& v) { v.store_unaligned(p); }
    static S broadcast(T v) { return S(v); }
    /// sin x and cos x lane by lane (xsimd's range reduction: within a few ulps, the
    /// same on every path; the files that call it silence GCC 12's false
    /// maybe-uninitialized warning inside avx512fintrin.h, which it reaches).
    static void sincos(const S& x, S& s, S& c) {
        const auto sc = xsimd::sincos(x);
        s = sc.first, c = sc.second;
    }
};

}  // namespace

/// The lane architecture of the scalar entry of TFRAME_ISA_LIST.
struct scalar_lanes {};

/// The lane policy of an entry's lane architecture: ScalarLanes, or xsimd registers.
template <class T, class Arch>
struct LanesOf {
    using type = SimdLanes<T, Arch>;
};
template <class T>
struct LanesOf<T, scalar_lanes> {
    using type = ScalarLanes<T>;
};

/// The lane architecture of entry I of TFRAME_ISA_LIST.
template <Isa I>
struct ArchOf;
#define TFRAME_ISA_ARCH(name, lanes, check) \
    template <>                             \
    struct ArchOf<Isa::name> {              \
        using type = lanes;                 \
    };
TFRAME_ISA_LIST(TFRAME_ISA_ARCH)
#undef TFRAME_ISA_ARCH

/// The lane policy of entry I (the one a per-ISA file compiled for I uses).
template <class T, Isa I>
using LanesFor = typename LanesOf<T, typename ArchOf<I>::type>::type;

}  // namespace tframe::detail
