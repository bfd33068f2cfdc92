// src/lanes.hpp - lane policies for src/kernels.hpp: how W consecutive elements of one
// component are loaded, stored and broadcast. Included only by src/arch/*.cpp.
#pragma once

#include <cstddef>

#include <xsimd/xsimd.hpp>

namespace tframe::detail {
namespace {

/// One element at a time, plain T (the scalar path, and the tails of every path).
template <class T>
struct ScalarLanes {
    using S = T;
    static constexpr std::size_t width = 1;
    static S load(const T* p) { return *p; }
    static void store(T* p, S v) { *p = v; }
    static S broadcast(T v) { return v; }
};

/// xsimd registers of architecture Arch. Containers are 64-byte aligned, views need
/// not be: unaligned loads cost nothing extra on aligned data on these CPUs.
template <class T, class Arch>
struct SimdLanes {
    using S = xsimd::batch<T, Arch>;
    static constexpr std::size_t width = S::size;
    static S load(const T* p) {
        typename S::register_type v = S::load_unaligned(p);
        // One load per value: without this barrier GCC folds the load into every FMA
        // that reads the value (a point's x, y, z each feed three), and the 3x load
        // traffic costs ~20 % of the point transform in place beyond L2 (77-82 % of the
        // read-write probe against 119-122 % with one load, N = 10^6 floats).
        asm("" : "+v"(v));
        return S(v);
    }
    static void store(T* p, const S& v) { v.store_unaligned(p); }
    static S broadcast(T v) { return S(v); }
};

}  // namespace
}  // namespace tframe::detail
