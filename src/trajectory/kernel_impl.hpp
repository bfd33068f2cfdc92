// src/trajectory/kernel_impl.hpp - the trajectory evaluation kernel on lanes. Included
// only by src/trajectory/{scalar,sse2,avx2,avx512}.cpp, inside an anonymous namespace
// there, so no code compiled with one ISA's flags is shared with another.
//
// Lane notation: every register holds one quantity of W consecutive samples (W = 1 for
// the scalar path): s, then the 25 Segment scalars of each sample's own segment (gathered
// into the block by trajectory.cpp), and the 21 (or 7) output components.

// (no #pragma once: included once per file, inside its anonymous namespace)

template <class T>
struct ScalarPolicy : tframe::detail::traj::ScalarMath<T> {
    using S = T;
    static constexpr std::size_t width = 1;
    static S load(const T* p) { return *p; }
    static void store(T* p, S v) { *p = v; }
};

template <class T, class Arch>
struct SimdPolicy {
    using Scalar = T;
    using S = xsimd::batch<T, Arch>;
    static constexpr std::size_t width = S::size;
    static S load(const T* p) { return S::load_unaligned(p); }
    static void store(T* p, const S& v) { v.store_unaligned(p); }
    static S sqrt(const S& x) { return xsimd::sqrt(x); }
    static void sincos(const S& x, S& s, S& c) {
        const auto sc = xsimd::sincos(x);
        s = sc.first, c = sc.second;
    }
    static auto less(const S& a, const S& b) { return a < b; }
    static S select(const xsimd::batch_bool<T, Arch>& m, const S& a, const S& b) { return xsimd::select(m, a, b); }
};

template <class T, class P, tframe::detail::traj::SampleKind Kind>
void eval_block(const T* s, const T* c, const T* origin, T* const* out) {
    using namespace tframe::detail;
    using namespace tframe::detail::traj;
    using S = typename P::S;
    constexpr bool motion = Kind == SampleKind::linear_motion || Kind == SampleKind::cubic_motion;
    const V3<S> o{S(origin[0]), S(origin[1]), S(origin[2])};
    for (std::size_t i = 0; i < kBlock; i += P::width) {
        S v[kSegmentScalars];
        for (std::size_t j = 0; j < std::size_t(kSegmentScalars); ++j) v[j] = P::load(c + j * kBlock + i);
        const Segment<S> g{{v[0], v[1], v[2]},    {v[3], v[4], v[5]},     {v[6], v[7], v[8]},
                           {v[9], v[10], v[11]},  {v[12], v[13], v[14], v[15]},
                           {v[16], v[17], v[18]}, {v[19], v[20], v[21]}, {v[22], v[23], v[24]}};
        const MovingState<S> st = eval_segment<P, Kind>(g, P::load(s + i), o);
        const auto put3 = [&](std::size_t k, const V3<S>& x) {
            P::store(out[k] + i, x.x), P::store(out[k + 1] + i, x.y), P::store(out[k + 2] + i, x.z);
        };
        const auto put4 = [&](std::size_t k, const Q4<S>& q) {
            P::store(out[k] + i, q.w), P::store(out[k + 1] + i, q.x), P::store(out[k + 2] + i, q.y),
                P::store(out[k + 3] + i, q.z);
        };
        put3(layout::pos, st.origin.p);
        put4(layout::rot, st.rot.q);
        if constexpr (motion) {
            put3(layout::vel, st.origin.v);
            put4(layout::rot_dt, st.rot.q_dt);
            put3(layout::acc, st.origin.a);
            put4(layout::rot_dtdt, st.rot.q_dtdt);
        }
    }
}

template <class T, class P>
tframe::detail::traj::BlockKernels<T> make_kernels() {
    using tframe::detail::traj::SampleKind;
    return {{&eval_block<T, P, SampleKind::linear_pose>, &eval_block<T, P, SampleKind::linear_motion>,
             &eval_block<T, P, SampleKind::cubic_pose>, &eval_block<T, P, SampleKind::cubic_motion>}};
}
