// src/arch/x86/trajectory_lookup.hpp - the trajectory's vectorized segment lookup on
// AVX-512 (kernel.hpp's LookupFn), the one trajectory kernel a backend has on its own:
// included by src/trajectory/kernels.cpp when it is compiled with AVX-512F; the other
// backends look a block up time by time.
#pragma once

#if defined(__AVX512F__)
#include <immintrin.h>

#include <cstddef>
#include <type_traits>

#include "src/trajectory/kernel.hpp"

namespace tframe::detail::traj {
namespace {

/// The vectorized segment lookup (kernel.hpp's LookupFn) on AVX-512: 8 times per
/// register, in double. Lane notation: x (times), b (bucket, int32), then the bucket's
/// t_k, t_k+1, t_k+2 and k (a LookupBucket), k and the segment's times after the step.
/// The answer and the values written are exactly the scalar lookup's.
template <class T>
bool avx512_lookup_block(const double* times, const LookupArgs& a, T* s, RecordIndex<T>* idx) {
    const __m512d t0 = _mm512_set1_pd(a.t[0]), tN = _mm512_set1_pd(a.t[a.N]), scale = _mm512_set1_pd(a.scale);
    const __m256i last_bucket = _mm256_set1_epi32(int(a.nbuckets - 1));
    const __m512d one = _mm512_set1_pd(1), last = _mm512_set1_pd(double(a.N - 1));
    const __m512d first = _mm512_set1_pd(double(a.first)), C = _mm512_set1_pd(kSegmentScalars);
    for (std::size_t i = 0; i < kBlock; i += 8) {
        const __m512d x = _mm512_loadu_pd(times + i);
        if (_mm512_cmp_pd_mask(x, t0, _CMP_GE_OQ) != 0xff || _mm512_cmp_pd_mask(x, tN, _CMP_LE_OQ) != 0xff)
            return false;
        const __m256i b = _mm256_min_epi32(_mm512_cvttpd_epi32(_mm512_mul_pd(_mm512_sub_pd(x, t0), scale)), last_bucket);
        // The four reads of a lane hit one 32-byte entry and depend on b alone (no
        // chain of reads: the lookup's latency is one read's).
        const __m256i e = _mm256_slli_epi32(b, 2);
        const __m512d bk0 = _mm512_i32gather_pd(e, a.buckets, 8), bk1 = _mm512_i32gather_pd(e, a.buckets + 1, 8);
        const __m512d bk2 = _mm512_i32gather_pd(e, a.buckets + 2, 8), bk = _mm512_i32gather_pd(e, a.buckets + 3, 8);
        // One step: x past t_k+1 lies on k + 1 (unless k is the last segment).
        const __mmask8 step = _mm512_cmp_pd_mask(x, bk1, _CMP_GE_OQ) & _mm512_cmp_pd_mask(bk, last, _CMP_LT_OQ);
        const __m512d k = _mm512_mask_add_pd(bk, step, bk, one);
        const __m512d tk = _mm512_mask_blend_pd(step, bk0, bk1);
        const __m512d tk1 = _mm512_mask_blend_pd(step, bk1, bk2);
        const __mmask8 ok = _mm512_cmp_pd_mask(x, tk, _CMP_GE_OQ) &
                            (_mm512_cmp_pd_mask(x, tk1, _CMP_LT_OQ) | _mm512_cmp_pd_mask(k, last, _CMP_EQ_OQ));
        if (ok != 0xff) return false;
        const __m512d sd = _mm512_sub_pd(x, tk);
        const __m256i off = _mm512_cvttpd_epi32(_mm512_mul_pd(_mm512_sub_pd(k, first), C));  // exact: < 2³¹
        if constexpr (std::is_same_v<T, float>) {
            _mm256_storeu_ps(s + i, _mm512_cvtpd_ps(sd));
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(idx + i), off);
        } else {
            _mm512_storeu_pd(s + i, sd);
            _mm512_storeu_si512(idx + i, _mm512_cvtepi32_epi64(off));
        }
    }
    return true;
}

}  // namespace
}  // namespace tframe::detail::traj
#endif
