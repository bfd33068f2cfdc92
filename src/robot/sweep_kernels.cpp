// src/robot/sweep_kernels.cpp - the sweep of src/robot/sweep.hpp on one backend. CMake
// compiles this file once per backend (tframe_per_backend_sources in src/CMakeLists.txt),
// with -DTFRAME_ARCH_ISA=<name> and the backend's flags, like src/arch/kernels.cpp. No
// standard-library templates are used: an instantiation compiled with these flags could
// be picked by the linker for baseline code.
//
// Lanes: element i of a register holds sample i0 + i. A register's samples go through
// every step before the next register starts, so a link's frame stays in registers
// for its children and only the outputs are written. The last n mod W samples are one
// padded register (read into a register through a copy, written out through one), so
// every sample goes through the same instructions.
//
// Two forms of one sweep (segment<X>): X = MovingRates<S> (forward: every rate) or
// X = Pose<S> (forward_poses): the same steps, each joint's J from detail/joint_motion.hpp
// (joint_motion, or its pose part joint_pose), the same compose() of
// detail/kinematics.hpp on poses; no rate is read, computed or written.

// GCC 12 flags its own avx512fintrin.h (the __Y of _mm512_undefined_*) as maybe
// uninitialized inside xsimd's sin/cos range reduction: a false positive of the header.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <cstdint>
#include <type_traits>

#include "src/per_isa.hpp"
#include "src/robot/sweep.hpp"
#include "src/state_io.hpp"
#include "tframe/detail/batch_kernels.hpp"
#include "tframe/detail/joint_motion.hpp"
#include "tframe/detail/kinematics.hpp"

namespace tframe::detail {
namespace {

template <class T>
struct Sweep {
    using L = Lanes<T>;
    using S = typename L::S;
    static constexpr std::size_t W = L::width;
    using Step = SweepStep<T>;

    /// Whole registers: plain loads and stores.
    struct Full {
        TFRAME_DETAIL_FORCE_INLINE S load(const T* p) const { return L::load(p); }
        TFRAME_DETAIL_FORCE_INLINE void store(T* p, const S& v) const { L::store(p, v); }
    };
    /// The last r < W samples: through a register-wide copy (the lanes past r repeat the
    /// first sample, so they hold ordinary values; they are never written).
    struct Part {
        std::size_t r;
        TFRAME_DETAIL_FORCE_INLINE S load(const T* p) const {
            alignas(64) T v[W];
            for (std::size_t k = 0; k < W; ++k) v[k] = p[k < r ? k : 0];
            return L::load(v);
        }
        TFRAME_DETAIL_FORCE_INLINE void store(T* p, const S& v) const {
            alignas(64) T o[W];
            L::store(o, v);
            for (std::size_t k = 0; k < r; ++k) p[k] = o[k];
        }
    };

    TFRAME_DETAIL_FORCE_INLINE static V3<S> vec(const T* v) { return {S(v[0]), S(v[1]), S(v[2])}; }
    TFRAME_DETAIL_FORCE_INLINE static Q4<S> quat(const T* q) { return {S(q[0]), S(q[1]), S(q[2]), S(q[3])}; }

    /// A fixed frame in rates form: at rest.
    TFRAME_DETAIL_FORCE_INLINE static MovingRates<S> fixed(const T* r, const T* q) {
        const S z(T(0));
        return {{vec(r), {z, z, z}, {z, z, z}}, {quat(q), {z, z, z}, {z, z, z}}};
    }

    TFRAME_DETAIL_FORCE_INLINE static Pose<S> fixed_pose(const T* r, const T* q) { return {vec(r), quat(q)}; }

    /// The step's constants in lanes (detail/joint_motion.hpp).
    template <class Step>
    TFRAME_DETAIL_FORCE_INLINE static JointConstants<S> constants(const Step& st) {
        return {vec(st.r), quat(st.qo), quat(st.qn), vec(st.n), vec(st.u), vec(st.v)};
    }

    /// The coordinates of a step at p + i (the positions only, without `rates`), θ's sine
    /// and cosine of half: what joint_motion takes.
    template <class Step, class IO>
    TFRAME_DETAIL_FORCE_INLINE static void coordinates(const Step& st, std::size_t i, const IO& io, bool rates,
                                                       S* c, S& sh, S& ch) {
        // Constant trip counts per kind, so that c stays in registers.
        const S mult(st.mult);
        const auto take = [&](std::size_t n) {
            for (std::size_t k = 0; k < n; ++k) c[k] = rates || k % 3 == 0 ? mult * io.load(st.c[k] + i) : S(T(0));
        };
        if (st.kind == JointType::planar) {
            take(9);
            L::sincos(S(T(0.5)) * c[6], sh, ch);
        } else {
            take(3);
            c[0] = c[0] + S(st.off);
            if (st.kind != JointType::prismatic) L::sincos(S(T(0.5)) * c[0], sh, ch);
        }
    }

    /// The step's own frame L for the samples at p + i: the joint's J relative to its
    /// parent in rates form (detail/joint_motion.hpp), or a fixed frame.
    /// The joints of one coordinate inline with the kind a constant (the formula's switch
    /// folds and c stays in registers); planar and floating joints out of line, so that
    /// their code does not crowd the registers of the common case (inline, all kinds in
    /// one body: the UR5's tool frame 1.5× slower).
    template <class IO>
    TFRAME_DETAIL_FORCE_INLINE static MovingRates<S> local(const Step& st, std::size_t i, const IO& io) {
        if (st.kind == JointType::fixed) return fixed(st.r, st.qo);
        if (st.kind == JointType::planar || st.kind == JointType::floating) return local_multi(st, i, io);
        const S mult(st.mult);
        const S c[3] = {mult * io.load(st.c[0] + i) + S(st.off), mult * io.load(st.c[1] + i),
                        mult * io.load(st.c[2] + i)};
        if (st.kind == JointType::prismatic) return joint_motion(JointType::prismatic, constants(st), c, c[0], c[0]);
        S sh, ch;
        L::sincos(S(T(0.5)) * c[0], sh, ch);
        return joint_motion(JointType::revolute, constants(st), c, sh, ch);
    }
    template <class IO>
    __attribute__((noinline)) static MovingRates<S> local_multi(const Step& st, std::size_t i, const IO& io) {
        if (st.kind == JointType::floating)
            return floating_motion(constants(st), rates(read(st.frame, i, io)), st.origin_identity);
        S c[9], sh, ch;
        coordinates(st, i, io, true, c, sh, ch);
        return joint_motion(JointType::planar, constants(st), c, sh, ch);
    }

    /// The pose of the step's J for the samples at p + i (joint_pose, floating_pose of
    /// detail/joint_motion.hpp: local() without the rates), or a fixed frame; laid out as
    /// local() (the common kinds inline with the kind a constant). Any step type with the
    /// joint's constants and arrays (SweepStep, JacobianStep).
    template <class AnyStep, class IO>
    TFRAME_DETAIL_FORCE_INLINE static Pose<S> local_pose(const AnyStep& st, std::size_t i, const IO& io) {
        if (st.kind == JointType::fixed) return fixed_pose(st.r, st.qo);
        if (st.kind == JointType::planar || st.kind == JointType::floating) return local_pose_multi(st, i, io);
        const S z(T(0));
        const S c[3] = {S(st.mult) * io.load(st.c[0] + i) + S(st.off), z, z};
        if (st.kind == JointType::prismatic) return joint_pose(JointType::prismatic, constants(st), c, c[0], c[0]);
        S sh, ch;
        L::sincos(S(T(0.5)) * c[0], sh, ch);
        return joint_pose(JointType::revolute, constants(st), c, sh, ch);
    }
    template <class AnyStep, class IO>
    __attribute__((noinline)) static Pose<S> local_pose_multi(const AnyStep& st, std::size_t i, const IO& io) {
        if (st.kind == JointType::floating)
            return floating_pose(constants(st), load_pose<S>([&](std::size_t k) { return io.load(st.frame[k] + i); }),
                                 st.origin_identity);
        S c[9], sh, ch;
        coordinates(st, i, io, false, c, sh, ch);
        return joint_pose(JointType::planar, constants(st), c, sh, ch);
    }

    /// The two forms' parts, by X: the step's own frame, a fixed frame, X's rotation.
    template <class X, class IO>
    TFRAME_DETAIL_FORCE_INLINE static X own(const Step& st, std::size_t i, const IO& io) {
        if constexpr (std::is_same_v<X, Pose<S>>) return local_pose(st, i, io);
        else return local(st, i, io);
    }
    template <class X>
    TFRAME_DETAIL_FORCE_INLINE static X fixed_as(const T* r, const T* q) {
        if constexpr (std::is_same_v<X, Pose<S>>) return fixed_pose(r, q);
        else return fixed(r, q);
    }
    TFRAME_DETAIL_FORCE_INLINE static const Q4<S>& rotation(const Pose<S>& x) { return x.q; }
    TFRAME_DETAIL_FORCE_INLINE static const Q4<S>& rotation(const MovingRates<S>& x) { return x.rot.q; }

    /// A slot holds 19 arrays (kSweepSlotStride apart) of a chunk: X in rates form at chunk
    /// index i (a pose: the first 7).
    static constexpr std::size_t C = kSweepChunk, P = kSweepSlotStride<T>;
    TFRAME_DETAIL_FORCE_INLINE static void save(T* slot, std::size_t i, const MovingRates<S>& x) {
        const S v[19] = {x.origin.p.x, x.origin.p.y, x.origin.p.z, x.origin.v.x, x.origin.v.y, x.origin.v.z,
                         x.origin.a.x, x.origin.a.y, x.origin.a.z, x.rot.q.w,    x.rot.q.x,    x.rot.q.y,
                         x.rot.q.z,    x.rot.w.x,    x.rot.w.y,    x.rot.w.z,    x.rot.al.x,   x.rot.al.y,
                         x.rot.al.z};
        for (std::size_t k = 0; k < 19; ++k) L::store(slot + k * P + i, v[k]);
    }
    TFRAME_DETAIL_FORCE_INLINE static void save(T* slot, std::size_t i, const Pose<S>& x) {
        store_pose<S>([&](std::size_t k, const S& v) { L::store(slot + k * P + i, v); }, x);
    }
    template <class X>
    TFRAME_DETAIL_FORCE_INLINE static X restore(const T* slot, std::size_t i) {
        const auto g = [&](std::size_t k) { return L::load(slot + k * P + i); };
        if constexpr (std::is_same_v<X, Pose<S>>) {
            return load_pose<S>(g);
        } else {
            return {{{g(0), g(1), g(2)}, {g(3), g(4), g(5)}, {g(6), g(7), g(8)}},
                    {{g(9), g(10), g(11), g(12)}, {g(13), g(14), g(15)}, {g(16), g(17), g(18)}}};
        }
    }

    /// A frame in q̇, q̈ form from the 21 arrays of the moving-frame layout, at p + i.
    template <class IO>
    TFRAME_DETAIL_FORCE_INLINE static MovingState<S> read(const T* const* in, std::size_t i, const IO& io) {
        return load_moving<S>([&](std::size_t k) { return io.load(in[k] + i); });
    }

    /// The parent's output read back as X (a pose: its first 7 arrays).
    template <class X, class IO>
    TFRAME_DETAIL_FORCE_INLINE static X read_as(const T* const* in, std::size_t i, const IO& io) {
        if constexpr (std::is_same_v<X, Pose<S>>) return load_pose<S>([&](std::size_t k) { return io.load(in[k] + i); });
        else return rates(read(in, i, io));
    }

    /// Ahead of the stores of `count` arrays at p + i: each line 4 lines ahead is asked
    /// for, for writing, when a register starts a line (see put).
    template <class IO>
    TFRAME_DETAIL_FORCE_INLINE static void prefetch_out(T* const* out, std::size_t count, std::size_t i) {
        if constexpr (std::is_same_v<IO, Full>)
            if (i * sizeof(T) % 64 == 0)
                for (std::size_t k = 0; k < count; ++k)
                    __builtin_prefetch(reinterpret_cast<const void*>(reinterpret_cast<std::uintptr_t>(out[k] + i) + 4 * 64),
                                       1, 3);
    }

    /// A pose into the 7 arrays of the pose layout, at p + i.
    template <class IO>
    TFRAME_DETAIL_FORCE_INLINE static void put(T* const* out, std::size_t i, const Pose<S>& x, const IO& io) {
        prefetch_out<IO>(out, 7, i);
        store_pose<S>([&](std::size_t k, const S& v) { io.store(out[k] + i, v); }, x);
    }

    /// X in q̇, q̈ form into the 21 arrays of the moving-frame layout, at p + i.
    template <class IO>
    TFRAME_DETAIL_FORCE_INLINE static void put(T* const* out, std::size_t i, const MovingRates<S>& x, const IO& io) {
        // The outputs leave L2 beyond a few thousand samples (the UR5's 8 links: 13 MB of
        // doubles at M = 10⁴): each line 4 lines ahead is asked for, for writing, when a
        // register starts a line. All links of the UR5 at M = 10⁴, idle, alternating
        // binaries: 0.76–0.78 ms against 0.86–0.88 (double), 0.37–0.38 against 0.47–0.48
        // (float); 8 and 16 lines ahead gave less (docs/robots.md, "Speed"). Integer arithmetic: the address may lie
        // past the array (a prefetch never faults).
        prefetch_out<IO>(out, 21, i);
        store_moving<S>([&](std::size_t k, const S& v) { io.store(out[k] + i, v); }, derivatives(x));
    }

    /// One register of samples through a segment: steps[0] reads its B from a slot (or
    /// starts at the top), every further step from the step before it, in registers.
    /// at: the chunk's first sample; i: the register's index in the chunk; c0: the
    /// chunk's index in the pinned scratch.
    /// X: MovingRates<S> (every rate) or Pose<S> (poses only).
    template <class X, class IO>
    TFRAME_DETAIL_FORCE_INLINE static void segment(const Step* steps, std::size_t count, std::size_t at,
                                                   std::size_t c0, std::size_t i, T* slots, T* const* pins,
                                                   const IO& io) {
        X x{};
        for (std::size_t k = 0; k < count; ++k) {
            const Step& st = steps[k];
            const X l = own<X>(st, at + i, io);
            if (st.base == Step::kTop) {
                x = l;
            } else {
                const X b = st.base == Step::kPrevious ? x
                            : st.base == Step::kOutput ? read_as<X>(st.in, at + i, io)
                                                       : restore<X>(slots + std::size_t(st.base) * 19 * P, i);
                x = compose(l, b, rotmat(rotation(b)));
            }
            if (st.has_tip) x = compose(fixed_as<X>(st.tip_r, st.tip_q), x, rotmat(rotation(x)));
            if (st.save >= 0) save(slots + std::size_t(st.save) * 19 * P, i, x);
            if (st.out[0] != nullptr) put(st.out, at + i, x, io);
            if (st.pin >= 0) put(pins + 21 * std::size_t(st.pin), c0 + i, x, io);
        }
    }

    /// Chunk by chunk, segment by segment (a segment is a step that reads a slot or the
    /// top and the steps after it that read their predecessor), register by register:
    /// each segment's outputs are 21 streams of one chunk (which the hardware prefetchers
    /// follow), its slots stay in L1, and the links inside a segment stay in registers.
    template <class X>
    static void run(const Step* steps, std::size_t count, std::size_t begin, std::size_t n, T* slots,
                    T* const* pins) {
        for (std::size_t c0 = 0; c0 < n; c0 += C) {
            const std::size_t len = n - c0 < C ? n - c0 : C;
            for (std::size_t g = 0, end = 0; g < count; g = end) {
                for (end = g + 1; end < count && steps[end].base == Step::kPrevious;) ++end;
                std::size_t i = 0;
                for (; i + W <= len; i += W) segment<X>(steps + g, end - g, begin + c0, c0, i, slots, pins, Full{});
                if (i < len) segment<X>(steps + g, end - g, begin + c0, c0, i, slots, pins, Part{len - i});
            }
        }
    }

    // ---------------------------------------------------------------------------------
    // Jacobians (JacobianStep, JacobianColumn of src/robot/sweep.hpp). Lanes as above: a
    // register's samples go down the chains (poses only), each moving joint's p_k, a_k
    // kept in the scratch (L1: 6 registers per joint), then every column is written.

    TFRAME_DETAIL_FORCE_INLINE static void keep(T* work, int slot, std::size_t c, const S& v) {
        L::store(work + (12 * std::size_t(slot) + c) * W, v);
    }
    TFRAME_DETAIL_FORCE_INLINE static S kept(const T* work, int slot, std::size_t c) {
        return L::load(work + (12 * std::size_t(slot) + c) * W);
    }

    template <class IO>
    TFRAME_DETAIL_FORCE_INLINE static void jacobian_register(const JacobianRequest<T>& rq, std::size_t i,
                                                             const IO& io) {
        using JStep = JacobianStep<T>;
        const S z(T(0)), one(T(1));
        Pose<S> x{{z, z, z}, {one, z, z, z}};
        V3<S> pf{z, z, z};
        const M3<S> I{{{one, z, z}, {z, one, z}, {z, z, one}}};
        M3<S> Rb = I;
        for (std::size_t k = 0; k < rq.count; ++k) {
            const JStep& st = rq.steps[k];
            const Pose<S> l = local_pose(st, i, io);
            const bool moving = st.kind != JointType::fixed;
            M3<S> R = I;
            if (st.base == JStep::kTop) {
                x = l;
            } else {
                R = rotmat(x.q);
                x = compose(l, x, R);
            }
            if (moving) {
                // p_k: the moved joint frame's origin; R_B: its parent's axes.
                keep(rq.work, st.slot, 0, x.r.x), keep(rq.work, st.slot, 1, x.r.y), keep(rq.work, st.slot, 2, x.r.z);
                for (std::size_t a = 0; a < 3; ++a)
                    for (std::size_t b = 0; b < 3; ++b) keep(rq.work, st.slot, 3 + 3 * a + b, R.m[a][b]);
            }
            if (st.has_tip) x = compose(Pose<S>{vec(st.tip_r), quat(st.tip_q)}, x, rotmat(x.q));
            if (st.ends == JStep::Ends::frame) pf = x.r;
            if (st.ends == JStep::Ends::base) Rb = rotmat(x.q);
        }
        for (std::size_t c = 0; c < rq.n_cols; ++c) {
            const JacobianColumn<T>& col = rq.columns[c];
            M3<S> R;
            for (std::size_t a = 0; a < 3; ++a)
                for (std::size_t b = 0; b < 3; ++b) R.m[a][b] = kept(rq.work, col.slot, 3 + 3 * a + b);
            const V3<S> ak = rotate(R, vec(col.axis));
            V3<S> lin = ak, ang{z, z, z};
            if (col.rotation) {
                const V3<S> pk{kept(rq.work, col.slot, 0), kept(rq.work, col.slot, 1), kept(rq.work, col.slot, 2)};
                lin = cross(ak, pf - pk);
                ang = ak;
            }
            if (rq.to_base) lin = rotate_back(Rb, lin), ang = rotate_back(Rb, ang);
            if (col.w != T(1)) {
                const S w(col.w);
                lin = w * lin, ang = w * ang;
            }
            const S v[6] = {lin.x, lin.y, lin.z, ang.x, ang.y, ang.z};
            for (std::size_t r = 0; r < 6; ++r)
                io.store(col.out[r] + i, col.add ? io.load(col.out[r] + i) + v[r] : v[r]);
        }
    }

    static void jacobian(const JacobianRequest<T>& rq, std::size_t begin, std::size_t n) {
        std::size_t i = 0;
        for (; i + W <= n; i += W) jacobian_register(rq, begin + i, Full{});
        if (i < n) jacobian_register(rq, begin + i, Part{n - i});
    }
};
}  // namespace

template <>
SweepFn<float> sweep_kernel<float, kIsa>() {
    return &Sweep<float>::run<MovingRates<Sweep<float>::S>>;
}

template <>
SweepFn<double> sweep_kernel<double, kIsa>() {
    return &Sweep<double>::run<MovingRates<Sweep<double>::S>>;
}

template <>
SweepFn<float> sweep_poses_kernel<float, kIsa>() {
    return &Sweep<float>::run<Pose<Sweep<float>::S>>;
}

template <>
SweepFn<double> sweep_poses_kernel<double, kIsa>() {
    return &Sweep<double>::run<Pose<Sweep<double>::S>>;
}

template <>
JacobianFn<float> jacobian_kernel<float, kIsa>() {
    return &Sweep<float>::jacobian;
}

template <>
JacobianFn<double> jacobian_kernel<double, kIsa>() {
    return &Sweep<double>::jacobian;
}

}  // namespace tframe::detail
