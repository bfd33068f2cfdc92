// src/state_io.hpp - a frame's components into registers and out of them, in the layouts
// of tframe/detail/batch_kernels.hpp (a pose's 7 components, a moving frame's 21), for
// the files compiled once per ISA: the batch kernels (src/kernels.hpp), the robots' sweep
// (src/robot/sweep_kernels.cpp) and the trajectory kernels (src/trajectory/kernel_impl.hpp).
// Where a component lives and how a register of it is read or written is the caller's
// (a lane policy at an index, a padded tail through a copy): load(k) returns component
// k's register, store(k, v) writes v as component k.
#pragma once

#include <cstddef>

#include "tframe/detail/batch_kernels.hpp"
#include "tframe/detail/kinematics.hpp"

namespace tframe::detail {
namespace {

/// {r, q} from components 0–6.
template <class S, class Load>
TFRAME_DETAIL_FORCE_INLINE Pose<S> load_pose(const Load& load) {
    return {{load(layout::pos), load(layout::pos + 1), load(layout::pos + 2)},
            {load(layout::rot), load(layout::rot + 1), load(layout::rot + 2), load(layout::rot + 3)}};
}

/// {r, q, ṙ, q̇, r̈, q̈} from components 0–20. Built in one expression: GCC 12 keeps an
/// aggregate that copies a named local V3/Q4 of registers in memory (stores and reloads
/// in every iteration).
template <class S, class Load>
TFRAME_DETAIL_FORCE_INLINE MovingState<S> load_moving(const Load& load) {
    return {{{load(layout::pos), load(layout::pos + 1), load(layout::pos + 2)},
             {load(layout::vel), load(layout::vel + 1), load(layout::vel + 2)},
             {load(layout::acc), load(layout::acc + 1), load(layout::acc + 2)}},
            {{load(layout::rot), load(layout::rot + 1), load(layout::rot + 2), load(layout::rot + 3)},
             {load(layout::rot_dt), load(layout::rot_dt + 1), load(layout::rot_dt + 2), load(layout::rot_dt + 3)},
             {load(layout::rot_dtdt), load(layout::rot_dtdt + 1), load(layout::rot_dtdt + 2),
              load(layout::rot_dtdt + 3)}}};
}

template <class S, class Store>
TFRAME_DETAIL_FORCE_INLINE void store_v3(const Store& store, std::size_t k, const V3<S>& v) {
    store(k, v.x), store(k + 1, v.y), store(k + 2, v.z);
}
template <class S, class Store>
TFRAME_DETAIL_FORCE_INLINE void store_q4(const Store& store, std::size_t k, const Q4<S>& q) {
    store(k, q.w), store(k + 1, q.x), store(k + 2, q.y), store(k + 3, q.z);
}

/// Components 0–6, in order.
template <class S, class Store>
TFRAME_DETAIL_FORCE_INLINE void store_pose(const Store& store, const Pose<S>& p) {
    store_v3(store, layout::pos, p.r);
    store_q4(store, layout::rot, p.q);
}

/// Components 0–20, in order.
template <class S, class Store>
TFRAME_DETAIL_FORCE_INLINE void store_moving(const Store& store, const MovingState<S>& m) {
    store_v3(store, layout::pos, m.origin.p);
    store_q4(store, layout::rot, m.rot.q);
    store_v3(store, layout::vel, m.origin.v);
    store_q4(store, layout::rot_dt, m.rot.q_dt);
    store_v3(store, layout::acc, m.origin.a);
    store_q4(store, layout::rot_dtdt, m.rot.q_dtdt);
}

}  // namespace
}  // namespace tframe::detail
