// tframe/batch/fold.hpp - the folding rule of the expressions, pure functions.
//
// A chain X_0 >> X_1 >> ... is evaluated in one pass over its batches; single frames
// cost nothing per element if they are combined before the pass. The rule: a single
// frame appended right after a single frame is not stored, the two become one, their
// composition (the scalar algebra's >> and <<, so the folded chain gives what the
// unfolded one would, up to rounding). A batch between two single frames keeps them
// apart: a >> B >> c is not (a >> c) >> B.
#pragma once

#include "tframe/detail/kinematics.hpp"
#include "tframe/moving_frame.hpp"

namespace tframe::detail {

/// The first single rigid frame of a run: f, or !f when inverted (R its rotation).
template <class T>
TFRAME_DETAIL_FORCE_INLINE Pose<T> fold_first(const Pose<T>& f, const M3<T>& R, bool inverted) {
    return inverted ? invert(f, R) : f;
}
/// A run of single rigid frames `acc` continued by >> f, or by << f when inverted.
template <class T>
TFRAME_DETAIL_FORCE_INLINE Pose<T> fold(const Pose<T>& acc, const Pose<T>& f, const M3<T>& R, bool inverted) {
    return inverted ? relative(acc, f, R) : compose(acc, f, R);
}
/// A single (moving) frame `acc` continued by the single frame f (its inversion applied).
template <class T>
inline MovingFrame<T> fold(const MovingFrame<T>& acc, const MovingFrame<T>& f) {
    return acc >> f;
}

}  // namespace tframe::detail
