// src/kernels.hpp - the batch kernels, templated on a lane policy. Included only by the
// per-ISA translation units in src/arch/, each compiled with its own -m flags. The
// kernels are in an anonymous namespace, and the formulas they call are instantiated
// in the SIMD files only with xsimd register types (never plain T) and forced inline, so no
// ISA-specific code leaks into a symbol another translation unit could link to.
//
// Lane notation: a register of type S holds one scalar component (say the x of the
// position) of W consecutive elements i, i+1, ..., i+W-1. Each kernel loads every
// component of those W elements, evaluates the same formulas as the scalar classes
// (tframe/detail/kinematics.hpp) on W lanes at once, and stores W results.
// [begin, end) is a multiple of W long, except for the chains (chain()): there it is at
// least W long, and when its length is not a multiple of W (the dispatcher,
// src/dispatch.cpp, asks so only when no output array is an input) the remainder is
// computed as part of the last full register [end − W, end), which overlaps the one
// before it: its first elements are computed again, into the same values.
// No standard-library templates are
// used here: an instantiation compiled with AVX-512 flags could be picked by the
// linker for baseline code.
#pragma once

#include <cstddef>

#include "src/kernel_table.hpp"
#include "src/state_io.hpp"
#include "tframe/detail/batch_kernels.hpp"
#include "tframe/detail/kinematics.hpp"

namespace tframe::detail {
namespace {

/// A value known at compile time, as a function argument (std::integral_constant, which
/// this file may not use): converts to V wherever a constant is needed.
template <auto V>
struct Constant {
    constexpr operator decltype(V)() const { return V; }
};

/// Calls f(Constant<b_0>{}, Constant<b_1>{}, ...) for the run-time flags b_0, b_1, ...:
/// the flags are tested here, once per call, so the loop f picks (`pass<b_0, b_1>(...)`)
/// is specialized on them and has no branch.
template <class F>
TFRAME_DETAIL_FORCE_INLINE void with_flags(const F& f) {
    f();
}
template <class F, class... Flags>
TFRAME_DETAIL_FORCE_INLINE void with_flags(const F& f, bool flag, Flags... flags) {
    const auto bind = [&](auto c) { with_flags([&](auto... cs) { f(c, cs...); }, flags...); };
    flag ? bind(Constant<true>{}) : bind(Constant<false>{});
}

template <class T, class L>
struct Kernels {
    using S = typename L::S;
    static constexpr std::size_t W = L::width;

    /// The register after the one at i in a pass over [0, n), n >= W: i + W, or the last
    /// register n − W when fewer than W elements would be left after i + W.
    TFRAME_DETAIL_FORCE_INLINE static std::size_t next(std::size_t i, std::size_t n) {
        const std::size_t j = i + W;
        return j < n && n - j < W ? n - W : j;
    }

    TFRAME_DETAIL_FORCE_INLINE static S load(const Operand<T>& op, std::size_t k, std::size_t i) { return L::load(op.comp[k] + (i & op.index_mask)); }
    TFRAME_DETAIL_FORCE_INLINE static V3<S> load3(const Operand<T>& op, std::size_t k, std::size_t i) {
        return {load(op, k, i), load(op, k + 1, i), load(op, k + 2, i)};
    }
    TFRAME_DETAIL_FORCE_INLINE static Q4<S> load4(const Operand<T>& op, std::size_t k, std::size_t i) {
        return {load(op, k, i), load(op, k + 1, i), load(op, k + 2, i), load(op, k + 3, i)};
    }
    TFRAME_DETAIL_FORCE_INLINE static V3<S> load3(const T* const* c, std::size_t i) { return {L::load(c[0] + i), L::load(c[1] + i), L::load(c[2] + i)}; }
    TFRAME_DETAIL_FORCE_INLINE static void store3(T* const* c, std::size_t i, const V3<S>& v) {
        L::store(c[0] + i, v.x);
        L::store(c[1] + i, v.y);
        L::store(c[2] + i, v.z);
    }
    TFRAME_DETAIL_FORCE_INLINE static void store4(T* const* c, std::size_t i, const Q4<S>& q) {
        L::store(c[0] + i, q.w);
        L::store(c[1] + i, q.x);
        L::store(c[2] + i, q.y);
        L::store(c[3] + i, q.z);
    }

    /// Element i's components as registers, and back (src/state_io.hpp).
    template <bool Moving>
    TFRAME_DETAIL_FORCE_INLINE static MovingState<S> state(const Operand<T>& op, std::size_t i) {
        if constexpr (!Moving) {
            const S z(0.0f);
            return {{load3(op, layout::pos, i), {z, z, z}, {z, z, z}},
                    {load4(op, layout::rot, i), {z, z, z, z}, {z, z, z, z}}};
        } else {
            return load_moving<S>([&](std::size_t k) { return load(op, k, i); });
        }
    }
    TFRAME_DETAIL_FORCE_INLINE static Pose<S> pose(const Operand<T>& op, std::size_t i) {
        return load_pose<S>([&](std::size_t k) { return load(op, k, i); });
    }
    TFRAME_DETAIL_FORCE_INLINE static void store_state(T* const* out, std::size_t i, const Pose<S>& p) {
        store_pose<S>([&](std::size_t k, const S& v) { L::store(out[k] + i, v); }, p);
    }
    TFRAME_DETAIL_FORCE_INLINE static void store_state(T* const* out, std::size_t i, const MovingState<S>& m) {
        store_moving<S>([&](std::size_t k, const S& v) { L::store(out[k] + i, v); }, m);
    }

    // ---- one rigid transform × many points: the bandwidth-bound workhorse ----
    static void transform_points(const T* rt, const T* const* in, T* const* out, std::size_t begin,
                                 std::size_t end) {
        M3<S> R;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) R.m[a][b] = L::broadcast(rt[3 * a + b]);
        const V3<S> t{L::broadcast(rt[9]), L::broadcast(rt[10]), L::broadcast(rt[11])};
        const T *x = in[0], *y = in[1], *z = in[2];
        T *ox = out[0], *oy = out[1], *oz = out[2];
        const auto one = [&](std::size_t i) {
            const V3<S> p = point_to_parent(V3<S>{L::load_once(x + i), L::load_once(y + i), L::load_once(z + i)}, t, R);
            L::store(ox + i, p.x);
            L::store(oy + i, p.y);
            L::store(oz + i, p.z);
        };
        // Two registers per iteration: half the loop overhead, where it shows (in L1).
        std::size_t i = begin;
        for (; i + 2 * W <= end; i += 2 * W) {
            one(i);
            one(i + W);
        }
        if (i < end) one(i);
    }

    // ---- chains: X_0 >> X_1 >> ... with X_k = inverted_k ? !s_k : s_k ----
    //
    // A chain runs in blocks (chain() below), one pass per operand: each pass is a
    // straight-line loop specialized (by template) on the operand's kind, combining the
    // running result (the first operand, or a block buffer in cache) with the next operand,
    // and writing the buffer, or the output after the last operand. A single loop over a
    // run-time list of operands kept the compiler from scheduling the formulas (and
    // from keeping them in registers); this way `a >> b` is one loop with no branches.
    // Aliasing: a block of every input is read before that block of the output is
    // written, so the output may be exactly an input.

    // Block lengths, in elements: 1 KiB per array for moving frames (a pass streams 63
    // arrays; their blocks must stay in L1), 4 KiB for the others (fewer arrays; longer
    // blocks spread the per-block set-up; docs/performance.md, "What moved the numbers").
    // A chain that needs no block buffer (one pass, its first operand read in place) takes
    // Chain::unbuffered_block: 16 KiB per array for a single moving composition, whose two
    // loops each then stream their arrays 16 times longer before switching (against 1 KiB:
    // +5–9 % at N = 10³, +30–36 % at 10⁵–10⁶; docs/performance.md, "The composition target").
    static constexpr std::size_t kMovingBlock = 1024 / sizeof(T);
    static constexpr std::size_t kBlock = 4096 / sizeof(T);
    static constexpr std::size_t kLongBlock = 16384 / sizeof(T);

    /// An operand moved on by `shift` elements (broadcasts stay), for one block; its
    /// first `comps` components are the ones used (all set).
    static Operand<T> at(Operand<T> op, std::size_t shift, std::size_t comps) {
        if (op.index_mask != 0)
            for (std::size_t k = 0; k < comps; ++k) op.comp[k] += shift;
        return op;
    }
    static std::size_t frame_comps(const Operand<T>& op) { return op.moving ? 21 : 7; }

    /// What a pass reads as the running result, or as its right operand: an operand at
    /// rest (ω = α = 0), a moving operand or the buffer as a chain's first step wrote it
    /// (q̇, q̈), or (the running result only) the buffer as a pass wrote it, in rates form
    /// (ω and α).
    enum class Acc { rigid, moving, rates };
    static Acc kind_of(const Operand<T>& op) { return op.moving ? Acc::moving : Acc::rigid; }
    /// Calls f(Constant<k>{}): the kind as a template argument.
    template <class F>
    TFRAME_DETAIL_FORCE_INLINE static void with_kind(Acc k, const F& f) {
        switch (k) {
            case Acc::rigid: return f(Constant<Acc::rigid>{});
            case Acc::moving: return f(Constant<Acc::moving>{});
            case Acc::rates: return f(Constant<Acc::rates>{});
        }
    }
    /// The same for an operand's kind (rigid or moving: operands are never in rates form).
    template <class F>
    TFRAME_DETAIL_FORCE_INLINE static void with_operand_kind(const Operand<T>& op, const F& f) {
        op.moving ? f(Constant<Acc::moving>{}) : f(Constant<Acc::rigid>{});
    }

    /// The one driver of the four chains. Per block of Chain::block elements: the running
    /// result starts as the source (Chain::from_source: points) or as the first operand,
    /// read in place unless it is inverted or alone (then Chain::first writes !X_0 or X_0
    /// into the buffer, or into the output when it is alone); every further operand is
    /// one Chain::pass from the running result into the buffer, the last one into the
    /// output. A chain that never writes the buffer runs in blocks of
    /// Chain::unbuffered_block elements. Chain::comps is the number of arrays of the
    /// running result and the output, Chain::op_comps(op) those an operand's passes read.
    template <class Chain>
    static void chain(const Operand<T>* src, const Operand<T>* ops, std::size_t count, T* const* out,
                      std::size_t begin, std::size_t end) {
        constexpr std::size_t C = Chain::comps, B = Chain::block;
        T buf[C][B];
        T* buf_out[C];
        Operand<T> acc_buf{};
        // The buffer is written by every pass but the last, and by an inverted first operand
        // that is not alone.
        const bool buffered = Chain::from_source ? count > 1 : count > 2 || (count == 2 && ops[0].inverted);
        if (buffered) {
            for (std::size_t k = 0; k < C; ++k) acc_buf.comp[k] = buf_out[k] = buf[k];
            acc_buf.index_mask = ~std::size_t(0);
        }
        const std::size_t len = buffered ? B : Chain::unbuffered_block;
        const Operand<T>* rest = Chain::from_source ? ops : ops + 1;
        const std::size_t passes = Chain::from_source ? count : count - 1;
        // Each block's operands and output, moved on to it; the first block of a call at
        // 0 (the usual case: one block, or one thread's first) takes them as they are.
        T* moved_out[C];
        Operand<T> moved_first, moved_op;
        const auto block = [&](std::size_t blk, std::size_t n) {
            T* const* dst_out = out;
            const Operand<T>* first = Chain::from_source ? src : ops;
            if (blk != 0) {
                for (std::size_t k = 0; k < C; ++k) moved_out[k] = out[k] + blk;
                dst_out = moved_out;
                moved_first = at(*first, blk, Chain::from_source ? C : Chain::op_comps(*first));
                first = &moved_first;
            }
            const Operand<T>* acc = first;
            Acc kind = kind_of(*first);
            if constexpr (!Chain::from_source) {
                if (first->inverted || passes == 0) {
                    Chain::first(*first, passes == 0 ? dst_out : buf_out, n);
                    acc = &acc_buf;
                    kind = Acc::moving;
                }
            }
            for (std::size_t k = 0; k < passes; ++k) {
                const Operand<T>* op = &rest[k];
                if (blk != 0) {
                    moved_op = at(*op, blk, Chain::op_comps(*op));
                    op = &moved_op;
                }
                const bool last = k + 1 == passes;
                Chain::pass(kind, *acc, *op, last ? dst_out : buf_out, n, last);
                acc = &acc_buf;
                kind = Acc::rates;
            }
        };
        // An uneven range (not a multiple of W long: no output array is an input) ends in
        // the register [end − W, end), which overlaps the one before it. Without a buffer
        // every pass reads operands and writes the output only, so the last block takes
        // it (its passes' last register: next()), the block before it kept short enough to
        // leave it a register. A pass over the buffer reads what it writes, so there the
        // register is a block of its own.
        const std::size_t even = end - (end - begin) % W;
        const std::size_t stop = buffered ? even : end;
        for (std::size_t blk = begin, n = 0; blk < stop; blk += n) {
            n = stop - blk < len ? stop - blk : len;
            if (stop - blk > n && stop - blk - n < W) n -= W;
            block(blk, n);
        }
        if (stop < end) block(end - W, W);
    }

    // ---- the passes of each chain ----

    /// Points through frames: dst = acc >> op (position only).
    template <bool Inv>
    static void point_pass(const Operand<T>& acc, const Operand<T>& op, T* const* dst, std::size_t n) {
        for (std::size_t i = 0; i < n; i = next(i, n)) {
            const V3<S> p = load3(acc, 0, i);
            const Pose<S> f = pose(op, i);
            const M3<S> R = rotmat(f.q);
            store3(dst, i, Inv ? point_to_local(p, f.r, R) : point_to_parent(p, f.r, R));
        }
    }
    struct PointChain {
        static constexpr std::size_t comps = 3, block = kBlock, unbuffered_block = kBlock;
        static constexpr bool from_source = true;
        static std::size_t op_comps(const Operand<T>&) { return 7; }
        static void pass(Acc, const Operand<T>& acc, const Operand<T>& op, T* const* dst, std::size_t n, bool) {
            with_flags([&](auto inv) { point_pass<inv>(acc, op, dst, n); }, op.inverted);
        }
    };

    /// Moving points through moving frames: dst = acc >> op (position, velocity,
    /// acceleration).
    template <bool OpMoving, bool Inv>
    static void moving_point_pass(const Operand<T>& acc, const Operand<T>& op, T* const* dst, std::size_t n) {
        for (std::size_t i = 0; i < n; i = next(i, n)) {
            const PointState<S> p{load3(acc, 0, i), load3(acc, 3, i), load3(acc, 6, i)};
            const MovingState<S> f = state<OpMoving>(op, i);
            const M3<S> R = rotmat(f.rot.q);
            const PointState<S> r = Inv ? moving_point_to_local(p, f, R) : moving_point_to_parent(p, f, R);
            store3(dst, i, r.p);
            store3(dst + 3, i, r.v);
            store3(dst + 6, i, r.a);
        }
    }
    struct MovingPointChain {
        static constexpr std::size_t comps = 9, block = kMovingBlock, unbuffered_block = kMovingBlock;
        static constexpr bool from_source = true;
        static std::size_t op_comps(const Operand<T>& op) { return frame_comps(op); }
        static void pass(Acc, const Operand<T>& acc, const Operand<T>& op, T* const* dst, std::size_t n, bool) {
            with_flags([&](auto moving, auto inv) { moving_point_pass<moving, inv>(acc, op, dst, n); }, op.moving,
                       op.inverted);
        }
    };

    /// Frames: dst = acc >> op, or dst = op or !op for the first.
    template <bool Inv>
    static void pose_pass(const Operand<T>& acc, const Operand<T>& op, T* const* dst, std::size_t n) {
        for (std::size_t i = 0; i < n; i = next(i, n)) {
            const Pose<S> a = pose(acc, i), f = pose(op, i);
            const M3<S> R = rotmat(f.q);
            store_state(dst, i, Inv ? relative(a, f, R) : compose(a, f, R));
        }
    }
    template <bool Inv>
    static void pose_first(const Operand<T>& op, T* const* dst, std::size_t n) {
        for (std::size_t i = 0; i < n; i = next(i, n)) {
            const Pose<S> f = pose(op, i);
            store_state(dst, i, Inv ? invert(f, rotmat(f.q)) : f);
        }
    }
    struct FrameChain {
        static constexpr std::size_t comps = 7, block = kBlock, unbuffered_block = kBlock;
        static constexpr bool from_source = false;
        static std::size_t op_comps(const Operand<T>&) { return 7; }
        static void first(const Operand<T>& op, T* const* dst, std::size_t n) {
            with_flags([&](auto inv) { pose_first<inv>(op, dst, n); }, op.inverted);
        }
        static void pass(Acc, const Operand<T>& acc, const Operand<T>& op, T* const* dst, std::size_t n, bool) {
            with_flags([&](auto inv) { pose_pass<inv>(acc, op, dst, n); }, op.inverted);
        }
    };

    template <bool Moving>
    TFRAME_DETAIL_FORCE_INLINE static PointState<S> origin(const Operand<T>& op, std::size_t i) {
        if constexpr (!Moving) {
            const S z(0.0f);
            return {load3(op, layout::pos, i), {z, z, z}, {z, z, z}};
        } else {
            return {load3(op, layout::pos, i), load3(op, layout::vel, i), load3(op, layout::acc, i)};
        }
    }
    template <bool Moving>
    TFRAME_DETAIL_FORCE_INLINE static RotationState<S> rotation(const Operand<T>& op, std::size_t i) {
        if constexpr (!Moving) {
            const S z(0.0f);
            return {load4(op, layout::rot, i), {z, z, z, z}, {z, z, z, z}};
        } else {
            return {load4(op, layout::rot, i), load4(op, layout::rot_dt, i), load4(op, layout::rot_dtdt, i)};
        }
    }

    /// The rates form of a chain's running result: the buffer holds it in the slots of
    /// the moving-frame layout, ω and α in the first three of q̇'s and q̈'s.
    TFRAME_DETAIL_FORCE_INLINE static MovingRates<S> load_rates(const Operand<T>& op, std::size_t i) {
        return {{load3(op, layout::pos, i), load3(op, layout::vel, i), load3(op, layout::acc, i)},
                {load4(op, layout::rot, i), load3(op, layout::rot_dt, i), load3(op, layout::rot_dtdt, i)}};
    }
    TFRAME_DETAIL_FORCE_INLINE static void store_rates(T* const* out, std::size_t i, const MovingRates<S>& m) {
        store3(out + layout::pos, i, m.origin.p);
        store4(out + layout::rot, i, m.rot.q);
        store3(out + layout::vel, i, m.origin.v);
        store3(out + layout::rot_dt, i, m.rot.w);
        store3(out + layout::acc, i, m.origin.a);
        store3(out + layout::rot_dtdt, i, m.rot.al);
    }

    /// An operand of kind K (rigid or moving) as q̇, q̈.
    template <Acc K>
    TFRAME_DETAIL_FORCE_INLINE static MovingState<S> moving_state(const Operand<T>& op, std::size_t i) {
        static_assert(K != Acc::rates, "operands are never in rates form");
        return state<K == Acc::moving>(op, i);
    }
    /// The running result of a moving-frame chain in rates form, whatever Acc it is.
    template <Acc K>
    TFRAME_DETAIL_FORCE_INLINE static MovingRates<S> running(const Operand<T>& op, std::size_t i) {
        if constexpr (K == Acc::rates) {
            return load_rates(op, i);
        } else if constexpr (K == Acc::moving) {
            return rates(state<true>(op, i));
        } else {
            const S z(0.0f);
            return {{load3(op, layout::pos, i), {z, z, z}, {z, z, z}}, {load4(op, layout::rot, i), {z, z, z}, {z, z, z}}};
        }
    }

    /// Moving frames: dst[0, n) = acc >> op (or acc << op when Inv).
    ///
    /// A single composition (an operand in, q̇, q̈ out) is compose() (relative()) of
    /// kinematics.hpp on MovingStates, the scalar classes' formula, evaluated as its two
    /// independent halves, the origin and the rotation, each loading only what it needs:
    /// with all 42 inputs live at once the formulas spill registers. The origin half
    /// writes only origin components, so a rotation component read by the second half is
    /// never one just written.
    ///
    /// In a chain, the running result is in rates form (compose_rates: ω, α compose in
    /// less than half the operations of q̇, q̈): written so into the block buffer
    /// (OutRates), read so from it (K = rates), converted back (derivatives()) after the
    /// last operand. Each element's inputs are all read before its outputs are written, so
    /// dst may be exactly an input.
    template <Acc K, Acc Op, bool Inv, bool OutRates>
    static void moving_pass(const Operand<T>& acc, const Operand<T>& op, T* const* dst, std::size_t n) {
        if constexpr (K != Acc::rates && !OutRates) {
            constexpr bool AccMoving = K == Acc::moving, OpMoving = Op == Acc::moving;
            // Two loops over the block (in L2 at 16 KiB per array: the second loop reads the
            // right operand's rotation again): each iteration is short enough that the
            // out-of-order window holds several, and their dependency chains overlap.
            for (std::size_t i = 0; i < n; i = next(i, n)) {
                const MovingState<S> f = state<OpMoving>(op, i);
                const PointState<S> a = origin<AccMoving>(acc, i);
                const M3<S> R = rotmat(f.rot.q);
                const PointState<S> o = Inv ? moving_point_to_local(a, f, R) : moving_point_to_parent(a, f, R);
                store3(dst + layout::pos, i, o.p);
                store3(dst + layout::vel, i, o.v);
                store3(dst + layout::acc, i, o.a);
            }
            for (std::size_t i = 0; i < n; i = next(i, n)) {
                const RotationState<S> a = rotation<AccMoving>(acc, i), f = rotation<OpMoving>(op, i);
                const RotationState<S> r = Inv ? relative_rotation(a, f) : compose_rotation(a, f);
                store4(dst + layout::rot, i, r.q);
                store4(dst + layout::rot_dt, i, r.q_dt);
                store4(dst + layout::rot_dtdt, i, r.q_dtdt);
            }
        } else {
            for (std::size_t i = 0; i < n; i = next(i, n)) {
                const MovingRates<S> r = chain_step<K, Op, Inv>(acc, op, i);
                if constexpr (OutRates)
                    store_rates(dst, i, r);
                else
                    store_state(dst, i, derivatives(r));
            }
        }
    }
    template <Acc K, Acc Op, bool Inv>
    TFRAME_DETAIL_FORCE_INLINE static MovingRates<S> chain_step(const Operand<T>& acc, const Operand<T>& op, std::size_t i) {
        const MovingState<S> f = moving_state<Op>(op, i);
        const M3<S> R = rotmat(f.rot.q);
        const MovingRates<S> a = running<K>(acc, i);
        return Inv ? relative(a, f, R) : compose(a, f, R);
    }

    /// dst[0, n) = !op or op.
    template <Acc Op, bool Inv>
    static void moving_first(const Operand<T>& op, T* const* dst, std::size_t n) {
        for (std::size_t i = 0; i < n; i = next(i, n)) {
            const MovingState<S> f = moving_state<Op>(op, i);
            store_state(dst, i, Inv ? invert(f, rotmat(f.rot.q)) : f);
        }
    }

    /// A chain of moving frames: the running result stays in the block buffer in rates
    /// form from the first pass to the last, which converts back (moving_pass).
    struct MovingFrameChain {
        static constexpr std::size_t comps = 21, block = kMovingBlock, unbuffered_block = kLongBlock;
        static constexpr bool from_source = false;
        static std::size_t op_comps(const Operand<T>& op) { return frame_comps(op); }
        static void first(const Operand<T>& op, T* const* dst, std::size_t n) {
            with_operand_kind(op, [&](auto op_kind) {
                with_flags([&](auto inv) { moving_first<op_kind, inv>(op, dst, n); }, op.inverted);
            });
        }
        static void pass(Acc kind, const Operand<T>& acc, const Operand<T>& op, T* const* dst, std::size_t n,
                         bool last) {
            with_kind(kind, [&](auto acc_kind) {
                with_operand_kind(op, [&](auto op_kind) {
                    with_flags([&](auto inv, auto out_rates) {
                        moving_pass<acc_kind, op_kind, inv, out_rates>(acc, op, dst, n);
                    }, op.inverted, !last);
                });
            });
        }
    };

    // ---- the entry points (KernelTable) ----

    static void chain_points(const Operand<T>& src, const Operand<T>* ops, std::size_t count, T* const* out,
                             std::size_t begin, std::size_t end) {
        chain<PointChain>(&src, ops, count, out, begin, end);
    }
    static void chain_moving_points(const Operand<T>& src, const Operand<T>* ops, std::size_t count,
                                    T* const* out, std::size_t begin, std::size_t end) {
        chain<MovingPointChain>(&src, ops, count, out, begin, end);
    }
    static void chain_frames(const Operand<T>* ops, std::size_t count, T* const* out, std::size_t begin,
                             std::size_t end) {
        chain<FrameChain>(nullptr, ops, count, out, begin, end);
    }
    static void chain_moving_frames(const Operand<T>* ops, std::size_t count, T* const* out, std::size_t begin,
                                    std::size_t end) {
        chain<MovingFrameChain>(nullptr, ops, count, out, begin, end);
    }

    static KernelTable<T> table(Isa isa) {
        return {isa, W, &transform_points, &chain_points, &chain_moving_points, &chain_frames,
                &chain_moving_frames};
    }
};

}  // namespace
}  // namespace tframe::detail
