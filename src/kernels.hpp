// src/kernels.hpp - the batch kernels, templated on a lane policy. Included only by the
// per-ISA translation units in src/arch/, each compiled with its own -m flags, which
// put everything here in an anonymous namespace so no ISA-specific code leaks into a
// symbol another translation unit could link to.
//
// Lane notation: a register of type S holds one scalar component (say the x of the
// position) of W consecutive elements i, i+1, ..., i+W-1. Each kernel loads every
// component of those W elements, evaluates the same formulas as the scalar classes
// (tframe/detail/kinematics.hpp) on W lanes at once, and stores W results.
// [begin, end) must be a multiple of W long; the dispatcher (src/dispatch.cpp) runs the
// remainder on the scalar path.
#pragma once

#include <cstddef>

#include "src/kernel_table.hpp"
#include "tframe/detail/batch_kernels.hpp"
#include "tframe/detail/kinematics.hpp"

namespace tframe::detail {
namespace {

template <class T, class L>
struct Kernels {
    using S = typename L::S;
    static constexpr std::size_t W = L::width;

    static S load(const Operand<T>& op, std::size_t k, std::size_t i) {
        return op.broadcast ? L::broadcast(op.comp[k][0]) : L::load(op.comp[k] + i);
    }
    static V3<S> load3(const Operand<T>& op, std::size_t k, std::size_t i) {
        return {load(op, k, i), load(op, k + 1, i), load(op, k + 2, i)};
    }
    static Q4<S> load4(const Operand<T>& op, std::size_t k, std::size_t i) {
        return {load(op, k, i), load(op, k + 1, i), load(op, k + 2, i), load(op, k + 3, i)};
    }
    static V3<S> load3(const T* const* c, std::size_t i) { return {L::load(c[0] + i), L::load(c[1] + i), L::load(c[2] + i)}; }
    static void store3(T* const* c, std::size_t i, const V3<S>& v) {
        L::store(c[0] + i, v.x);
        L::store(c[1] + i, v.y);
        L::store(c[2] + i, v.z);
    }
    static void store4(T* const* c, std::size_t i, const Q4<S>& q) {
        L::store(c[0] + i, q.w);
        L::store(c[1] + i, q.x);
        L::store(c[2] + i, q.y);
        L::store(c[3] + i, q.z);
    }

    static Pose<S> pose(const Operand<T>& op, std::size_t i) {
        return {load3(op, layout::pos, i), load4(op, layout::rot, i)};
    }
    static MovingState<S> state(const Operand<T>& op, std::size_t i) {
        const Pose<S> p = pose(op, i);
        if (!op.moving) {
            const S z(0.0f);
            const V3<S> o{z, z, z};
            const Q4<S> q0{z, z, z, z};
            return {{p.r, o, o}, {p.q, q0, q0}};
        }
        return {{p.r, load3(op, layout::vel, i), load3(op, layout::acc, i)},
                {p.q, load4(op, layout::rot_dt, i), load4(op, layout::rot_dtdt, i)}};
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
            const V3<S> p = point_to_parent(V3<S>{L::load(x + i), L::load(y + i), L::load(z + i)}, t, R);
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

    // ---- chains: operand 0 applied first, each next one with >> or << ----
    static void chain_points(const Operand<T>& src, const Operand<T>* ops, std::size_t count, T* const* out,
                             std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; i += W) {
            V3<S> p = load3(src, 0, i);
            for (std::size_t k = 0; k < count; ++k) {
                const Pose<S> f = pose(ops[k], i);
                const M3<S> R = rotmat(f.q);
                p = ops[k].inverted ? point_to_local(p, f.r, R) : point_to_parent(p, f.r, R);
            }
            store3(out, i, p);
        }
    }

    static void chain_moving_points(const Operand<T>& src, const Operand<T>* ops, std::size_t count,
                                    T* const* out, std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; i += W) {
            PointState<S> p{load3(src, 0, i), load3(src, 3, i), load3(src, 6, i)};
            for (std::size_t k = 0; k < count; ++k) {
                const MovingState<S> f = state(ops[k], i);
                const M3<S> R = rotmat(f.rot.q);
                p = ops[k].inverted ? moving_point_to_local(p, f, R) : moving_point_to_parent(p, f, R);
            }
            store3(out, i, p.p);
            store3(out + 3, i, p.v);
            store3(out + 6, i, p.a);
        }
    }

    static void chain_frames(const Operand<T>* ops, std::size_t count, T* const* out, std::size_t begin,
                             std::size_t end) {
        for (std::size_t i = begin; i < end; i += W) {
            Pose<S> acc = pose(ops[0], i);
            if (ops[0].inverted) acc = invert(acc, rotmat(acc.q));
            for (std::size_t k = 1; k < count; ++k) {
                const Pose<S> f = pose(ops[k], i);
                const M3<S> R = rotmat(f.q);
                acc = ops[k].inverted ? relative(acc, f, R) : compose(acc, f, R);
            }
            store3(out + layout::pos, i, acc.r);
            store4(out + layout::rot, i, acc.q);
        }
    }

    static void chain_moving_frames(const Operand<T>* ops, std::size_t count, T* const* out, std::size_t begin,
                                    std::size_t end) {
        for (std::size_t i = begin; i < end; i += W) {
            MovingState<S> acc = state(ops[0], i);
            if (ops[0].inverted) acc = invert(acc, rotmat(acc.rot.q));
            for (std::size_t k = 1; k < count; ++k) {
                const MovingState<S> f = state(ops[k], i);
                const M3<S> R = rotmat(f.rot.q);
                acc = ops[k].inverted ? relative(acc, f, R) : compose(acc, f, R);
            }
            store3(out + layout::pos, i, acc.origin.p);
            store4(out + layout::rot, i, acc.rot.q);
            store3(out + layout::vel, i, acc.origin.v);
            store4(out + layout::rot_dt, i, acc.rot.q_dt);
            store3(out + layout::acc, i, acc.origin.a);
            store4(out + layout::rot_dtdt, i, acc.rot.q_dtdt);
        }
    }

    static KernelTable<T> table(Isa isa) {
        return {isa, W, &transform_points, &chain_points, &chain_moving_points, &chain_frames,
                &chain_moving_frames};
    }
};

}  // namespace
}  // namespace tframe::detail
