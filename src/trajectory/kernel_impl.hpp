// src/trajectory/kernel_impl.hpp - the trajectory evaluation kernel on lanes. Included
// only by src/trajectory/kernels.cpp (compiled once per ISA), inside an anonymous namespace
// there, so no code compiled with one ISA's flags is shared with another.
//
// Lane notation: every register holds one quantity of W consecutive samples (W = 1 for
// the scalar path): s, the record offsets, then the 26 Segment scalars of each sample's
// own segment (gathered from the records, or broadcast), and the 21 (or 7) output
// components; in the point kernels, a point's x, y, z in and out.

// (no #pragma once: included once per file, inside its anonymous namespace)

template <class T>
struct ScalarPolicy : tframe::detail::traj::ScalarMath<T> {
    using S = T;
    using I = tframe::detail::traj::RecordIndex<T>;
    static constexpr std::size_t width = 1;
    static S load(const T* p) { return *p; }
    static void store(T* p, S v) { *p = v; }
    static I load_index(const I* p) { return *p; }
    static void prefetch(const T*) {}
    static S gather(const T* base, I idx) { return base[idx]; }
    static void gather_record(const T* records, I idx, S* v) {
        for (std::size_t j = 0; j < std::size_t(tframe::detail::traj::kSegmentScalars); ++j) v[j] = records[idx + I(j)];
    }
};

/// The lanes of src/lanes.hpp (load, store, sincos) with the rest of trajectory_math.hpp's
/// math policy, the record indices and the gathers.
template <class T, class Arch>
struct SimdPolicy : tframe::detail::SimdLanes<T, Arch> {
    using Scalar = T;
    using S = xsimd::batch<T, Arch>;
    using I = xsimd::batch<tframe::detail::traj::RecordIndex<T>, Arch>;
    static I load_index(const tframe::detail::traj::RecordIndex<T>* p) { return I::load_unaligned(p); }
    /// A hint: p's line into the caches (no fault past the end of an array).
    static void prefetch(const T* p) { _mm_prefetch(reinterpret_cast<const char*>(p), _MM_HINT_T0); }
    /// The hardware gathers where there are some (xsimd 8.1's gather is element by
    /// element, out of line: 28 % of an evaluation); SSE2 has none.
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
    /// v[j] = the scalar j of each lane's record (records + idx), j < kSegmentScalars.
    /// AVX-512 float: two scalars per 64-bit gather (8 lanes each: half the elements of
    /// the 16-lane gathers), split into even and odd by one permute each.
    static void gather_record(const T* records, const I& idx, S* v) {
        constexpr std::size_t C = std::size_t(tframe::detail::traj::kSegmentScalars);
        std::size_t j = 0;
#if defined(__AVX512F__)
        if constexpr (std::is_same_v<Arch, xsimd::avx512f> && std::is_same_v<T, float>) {
            const __m512i ix = idx;
            const __m256i lo = _mm512_castsi512_si256(ix), hi = _mm512_extracti64x4_epi64(ix, 1);
            const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
            const __m512i odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
            for (; j + 1 < C; j += 2) {
                const __m512 a = _mm512_castpd_ps(_mm512_i32gather_pd(lo, records + j, 4));
                const __m512 b = _mm512_castpd_ps(_mm512_i32gather_pd(hi, records + j, 4));
                v[j] = S(_mm512_permutex2var_ps(a, even, b));
                v[j + 1] = S(_mm512_permutex2var_ps(a, odd, b));
            }
        }
#endif
        for (; j < C; ++j) v[j] = gather(records + j, idx);
    }
    static S sqrt(const S& x) { return xsimd::sqrt(x); }
    static auto less(const S& a, const S& b) { return a < b; }
    static S select(const xsimd::batch_bool<T, Arch>& m, const S& a, const S& b) { return xsimd::select(m, a, b); }
    static bool all(const xsimd::batch_bool<T, Arch>& m) { return xsimd::all(m); }
};

/// The segments of a block's samples, register by register. Uniform: every sample of the
/// block lies on the segment at records + idx[0] (sorted, dense times), whose scalars are
/// broadcast once instead of gathered per register.
template <class T, class P, bool Uniform>
struct BlockSegments {
    using S = typename P::S;
    using Index = tframe::detail::traj::RecordIndex<T>;
    static constexpr std::size_t C = std::size_t(tframe::detail::traj::kSegmentScalars);
    const T* records;
    const Index* idx;
    S u[Uniform ? C : 1];
    TFRAME_DETAIL_FORCE_INLINE BlockSegments(const T* r, const Index* ix) : records(r), idx(ix) {
        if constexpr (Uniform)
            for (std::size_t j = 0; j < C; ++j) u[j] = S(records[idx[0] + Index(j)]);
    }
    /// The segments of samples i .. i + W − 1.
    TFRAME_DETAIL_FORCE_INLINE tframe::detail::traj::Segment<S> at(std::size_t i) const {
        S v[C];
        if constexpr (Uniform) {
            for (std::size_t j = 0; j < C; ++j) v[j] = u[j];
        } else {
            P::gather_record(records, P::load_index(idx + i), v);
        }
        return tframe::detail::traj::segment_from<S>(v);
    }
};

/// kernel.hpp's BlockFn: the block's first count samples into the moving-frame layout.
template <class T, class P, tframe::detail::traj::SampleKind Kind, bool Uniform>
void eval_block(std::size_t count, const T* s, const tframe::detail::traj::RecordIndex<T>* idx, const T* records,
                const T* origin, T* const* out) {
    using namespace tframe::detail;
    using namespace tframe::detail::traj;
    using S = typename P::S;
    constexpr bool motion = Kind == SampleKind::linear_motion || Kind == SampleKind::cubic_motion;
    const V3<S> o{S(origin[0]), S(origin[1]), S(origin[2])};
    const BlockSegments<T, P, Uniform> segments(records, idx);
    for (std::size_t i = 0; i < count; i += P::width) {
        const MovingState<S> st = eval_segment<P, Kind>(segments.at(i), P::load(s + i), o);
        // The next block's output lines, requested a block ahead (kBlock samples ≈ 4
        // registers on AVX-512): beyond L2 the 21 stores per register otherwise wait
        // for their lines' reads, one after another. Integer arithmetic: the last block's
        // addresses lie past the arrays (a prefetch never faults).
        for (std::size_t k = 0; k < (motion ? 21 : 7); ++k)
            P::prefetch(reinterpret_cast<const T*>(reinterpret_cast<std::uintptr_t>(out[k] + i) + kBlock * sizeof(T)));
        const auto put = [&](std::size_t k, const S& v) { P::store(out[k] + i, v); };
        if constexpr (motion)
            store_moving<S>(put, st);
        else
            store_pose<S>(put, Pose<S>{st.origin.p, st.rot.q});
    }
}

/// kernel.hpp's PointBlockFn: the block's first count points, each through its sample's pose (evaluated
/// in registers, never stored), by the batch engine's point formula (point_to_parent).
template <class T, class P, tframe::detail::traj::SampleKind Kind, bool Directions, bool Uniform>
void points_block(std::size_t count, const T* s, const tframe::detail::traj::RecordIndex<T>* idx, const T* records,
                  const T* const* in, T* const* out, const T* shift_back) {
    using namespace tframe::detail;
    using namespace tframe::detail::traj;
    using S = typename P::S;
    const V3<S> zero{S(T(0)), S(T(0)), S(T(0))};
    const V3<S> shift{S(shift_back[0]), S(shift_back[1]), S(shift_back[2])};
    const V3<S> back{S(shift_back[3]), S(shift_back[4]), S(shift_back[5])};
    const BlockSegments<T, P, Uniform> segments(records, idx);
    for (std::size_t i = 0; i < count; i += P::width) {
        const MovingState<S> st = eval_segment<P, Kind>(segments.at(i), P::load(s + i), zero);
        const M3<S> R = rotmat(st.rot.q);
        const V3<S> p{P::load(in[0] + i), P::load(in[1] + i), P::load(in[2] + i)};
        const V3<S> q = Directions ? rotate(R, p) : back + point_to_parent(p + shift, st.origin.p, R);
        P::store(out[0] + i, q.x), P::store(out[1] + i, q.y), P::store(out[2] + i, q.z);
    }
}

/// The vectorized segment lookup (kernel.hpp's LookupFn) on AVX-512: 8 times per
/// register, in double. Lane notation: x (times), b (bucket, int32), then the bucket's
/// t_k, t_k+1, t_k+2 and k (a LookupBucket), k and the segment's times after the step.
/// Every other path answers false.
template <class T, class P>
bool lookup_block(const double* times, const tframe::detail::traj::LookupArgs& a, T* s,
                  tframe::detail::traj::RecordIndex<T>* idx) {
    using namespace tframe::detail::traj;
#if defined(__AVX512F__)
    if constexpr (P::width > 1 && std::is_same_v<typename P::S::arch_type, xsimd::avx512f>) {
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
#endif
    (void)times, (void)a, (void)s, (void)idx;
    return false;
}

template <class T, class P>
tframe::detail::traj::BlockKernels<T> make_kernels() {
    using tframe::detail::traj::SampleKind;
    return {{&eval_block<T, P, SampleKind::linear_pose, false>, &eval_block<T, P, SampleKind::linear_motion, false>,
             &eval_block<T, P, SampleKind::cubic_pose, false>, &eval_block<T, P, SampleKind::cubic_motion, false>},
            {&eval_block<T, P, SampleKind::linear_pose, true>, &eval_block<T, P, SampleKind::linear_motion, true>,
             &eval_block<T, P, SampleKind::cubic_pose, true>, &eval_block<T, P, SampleKind::cubic_motion, true>},
            &lookup_block<T, P>,
            {&points_block<T, P, SampleKind::linear_pose, false, false>,
             &points_block<T, P, SampleKind::linear_pose, true, false>,
             &points_block<T, P, SampleKind::cubic_pose, false, false>,
             &points_block<T, P, SampleKind::cubic_pose, true, false>},
            {&points_block<T, P, SampleKind::linear_pose, false, true>,
             &points_block<T, P, SampleKind::linear_pose, true, true>,
             &points_block<T, P, SampleKind::cubic_pose, false, true>,
             &points_block<T, P, SampleKind::cubic_pose, true, true>}};
}
