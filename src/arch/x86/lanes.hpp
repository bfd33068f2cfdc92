// src/arch/x86/lanes.hpp - the lane policy of x86-64 (SSE2, AVX2+FMA, AVX-512F) and the
// lane architecture of each x86 backend. Included through src/lanes.hpp only, by files
// compiled once per backend: the only place with x86 intrinsics and asm (with the AVX-512
// segment lookup, src/arch/x86/trajectory_lookup.hpp).
#pragma once

#include <immintrin.h>

#include <type_traits>

#include <xsimd/xsimd.hpp>

namespace tframe::detail {

template <>
struct ArchOf<Isa::sse2> {
    using type = xsimd::sse2;
};
template <>
struct ArchOf<Isa::avx2> {
    using type = xsimd::fma3<xsimd::avx2>;
};
template <>
struct ArchOf<Isa::avx512> {
    using type = xsimd::avx512f;
};

namespace {

template <class T, class Arch>
struct SimdLanes : XsimdLanes<T, Arch> {
    using S = typename XsimdLanes<T, Arch>::S;
    using I = typename XsimdLanes<T, Arch>::I;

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
    static void prefetch(const T* p) { _mm_prefetch(reinterpret_cast<const char*>(p), _MM_HINT_T0); }
    /// The hardware gathers where there are some (xsimd 8.1's gather is element by
    /// element, out of line: 28 % of a trajectory evaluation); SSE2 has none.
    static S gather(const T* base, const I& idx) {
#if defined(__AVX512F__)
        if constexpr (std::is_same_v<Arch, xsimd::avx512f>) {
            if constexpr (std::is_same_v<T, float>) return S(_mm512_i32gather_ps(idx, base, 4));
            else return S(_mm512_i64gather_pd(idx, base, 8));
        }
#endif
#if defined(__AVX2__)
        if constexpr (std::is_same_v<Arch, xsimd::fma3<xsimd::avx2>>) {
            if constexpr (std::is_same_v<T, float>) return S(_mm256_i32gather_ps(base, idx, 4));
            else return S(_mm256_i64gather_pd(base, idx, 8));
        }
#endif
        return S::gather(base, idx);
    }
    /// v[j] = base[idx_i + j] in lane i, j < Count (a record per lane). AVX-512 float:
    /// two scalars per 64-bit gather (8 lanes each: half the elements of the 16-lane
    /// gathers), split into even and odd by one permute each.
    template <std::size_t Count>
    static void gather_run(const T* base, const I& idx, S* v) {
        std::size_t j = 0;
#if defined(__AVX512F__)
        if constexpr (std::is_same_v<Arch, xsimd::avx512f> && std::is_same_v<T, float>) {
            const __m512i ix = idx;
            const __m256i lo = _mm512_castsi512_si256(ix), hi = _mm512_extracti64x4_epi64(ix, 1);
            const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
            const __m512i odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
            for (; j + 1 < Count; j += 2) {
                const __m512 a = _mm512_castpd_ps(_mm512_i32gather_pd(lo, base + j, 4));
                const __m512 b = _mm512_castpd_ps(_mm512_i32gather_pd(hi, base + j, 4));
                v[j] = S(_mm512_permutex2var_ps(a, even, b));
                v[j + 1] = S(_mm512_permutex2var_ps(a, odd, b));
            }
        }
#endif
        for (; j < Count; ++j) v[j] = gather(base + j, idx);
    }
};

}  // namespace
}  // namespace tframe::detail
