// src/trajectory/kernel_impl.hpp - the trajectory evaluation kernel on a lane policy P
// (src/lanes.hpp: its loads, stores, gathers and prefetches, and the math policy of
// trajectory_math.hpp). Included only by src/trajectory/kernels.cpp (compiled once per
// backend), inside an anonymous namespace there, so no code compiled with one backend's
// flags is shared with another.
//
// Lane notation: every register holds one quantity of W consecutive samples (W = 1 for
// the scalar path): s, the record offsets, then the 26 Segment scalars of each sample's
// own segment (gathered from the records, or broadcast), and the 21 (or 7) output
// components; in the point kernels, a point's x, y, z in and out.

// (no #pragma once: included once per file, inside its anonymous namespace)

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
            P::template gather_run<C>(records, P::load_index(idx + i), v);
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

/// The vectorized segment lookup (kernel.hpp's LookupFn): on AVX-512 only
/// (src/arch/x86/trajectory_lookup.hpp); every other path answers false.
template <class T, class P>
bool lookup_block(const double* times, const tframe::detail::traj::LookupArgs& a, T* s,
                  tframe::detail::traj::RecordIndex<T>* idx) {
#if defined(__AVX512F__)
    if constexpr (P::width > 1 && std::is_same_v<typename P::S::arch_type, xsimd::avx512f>)
        return tframe::detail::traj::avx512_lookup_block(times, a, s, idx);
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
