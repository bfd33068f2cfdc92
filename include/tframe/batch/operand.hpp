// tframe/batch/operand.hpp - one operand of a chain as an expression holds it (Step), and
// the one conversion to the kernels' Operand (detail/batch_kernels.hpp).
//
// The two differ in one thing: a single frame broadcast against the batches is held by
// value in a Step, so that an expression outlives the frames it was built from
// (`pts >> make_frame()`), while the kernels take every operand as pointers. A Step
// also holds a batch's arrays as pointers; it is built from a frame (step_of) or a
// batch (step_of), read back as a frame (pose_of, value_of) or handed to the kernels
// (to_operand).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>

#include "tframe/batch/containers.hpp"
#include "tframe/detail/kinematics.hpp"

namespace tframe::detail {

/// One operand of a chain: a batch of frames (pointers to its arrays), or one frame
/// broadcast (its components stored here). Applied as >> (inverted: >> its inverse).
template <class T>
struct Step {
    static constexpr std::size_t max_components = components(Kind::moving_frame);
    union {
        const T* comp[max_components];  ///< a batch's arrays
        T value[max_components];        ///< a single frame's components (only the first 7 when rigid)
    };
    std::size_t n;  ///< batch size; 0 for a single frame
    Extent extent;  ///< a batch's addresses (its SoaRef's extent()), for the aliasing check
    Kind kind;      ///< Kind::frame or Kind::moving_frame
    bool single;
    bool inverted;

    bool moving() const { return kind == Kind::moving_frame; }
};

/// A single rigid frame (a pose).
template <class T>
inline Step<T> step_of(const Pose<T>& p, bool inverted = false) {
    Step<T> s;
    T* v = s.value;
    v[layout::pos] = p.r.x, v[layout::pos + 1] = p.r.y, v[layout::pos + 2] = p.r.z;
    v[layout::rot] = p.q.w, v[layout::rot + 1] = p.q.x, v[layout::rot + 2] = p.q.y, v[layout::rot + 3] = p.q.z;
    s.n = 0;
    s.kind = Kind::frame;
    s.single = true;
    s.inverted = inverted;
    return s;
}
/// A single moving frame.
template <class T>
inline Step<T> step_of(const MovingFrame<T>& f) {
    Step<T> s;
    T* v[Step<T>::max_components];
    for (std::size_t k = 0; k < Step<T>::max_components; ++k) v[k] = &s.value[k];
    put(v, 0, f);
    s.n = 0;
    s.kind = Kind::moving_frame;
    s.single = true;
    s.inverted = false;
    return s;
}
/// s becomes the step of a batch of frames or moving frames (writable or read-only).
template <class U, std::size_t K, class T>
inline void set_step(Step<T>& s, const SoaRef<U, K>& b) {
    static_assert(is_frame_kind(kind_with<K>), "an operand of a chain is a frame or a batch of frames");
    for (std::size_t k = 0; k < Step<T>::max_components; ++k) s.comp[k] = k < K ? b.component(k) : nullptr;
    s.n = b.size();
    s.extent = b.extent();
    s.kind = kind_with<K>;
    s.single = false;
    s.inverted = false;
}
/// The step of a batch of frames or moving frames.
template <class U, std::size_t K, class T = std::remove_const_t<U>>
inline Step<T> step_of(const SoaRef<U, K>& b) {
    Step<T> s;
    set_step(s, b);
    return s;
}

/// The pose a single step holds (its inversion not applied).
template <class T>
inline Pose<T> pose_of(const Step<T>& s) {
    const T* v = s.value;
    return {{v[layout::pos], v[layout::pos + 1], v[layout::pos + 2]},
            {v[layout::rot], v[layout::rot + 1], v[layout::rot + 2], v[layout::rot + 3]}};
}
/// The frame a single step stands for, its inversion applied.
template <class T>
inline MovingFrame<T> value_of(const Step<T>& s) {
    std::array<const T*, Step<T>::max_components> v;
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = &s.value[k];
    const MovingFrame<T> f = s.moving() ? get<T, components(Kind::moving_frame)>(v.data(), 0)
                                        : MovingFrame<T>(get<T, components(Kind::frame)>(v.data(), 0));
    return s.inverted ? !f : f;
}
/// The step as the kernels take it: pointers only (into the step for a single frame,
/// so the step must outlive the operand).
template <class T>
inline Operand<T> to_operand(const Step<T>& s) {
    Operand<T> op;
    if (s.single) {
        const std::size_t valid = components(s.kind);  // a rigid step holds no motion
        for (std::size_t k = 0; k < Step<T>::max_components; ++k) op.comp[k] = k < valid ? &s.value[k] : nullptr;
    } else {
        std::copy(s.comp, s.comp + Step<T>::max_components, op.comp);  // (null beyond its kind's: step_of)
    }
    op.broadcast = s.single;
    op.moving = s.moving();
    op.inverted = s.inverted;
    op.index_mask = s.single ? 0 : ~std::size_t(0);
    return op;
}

/// {R row-major, t} of a pose: the argument of the point-transform kernels.
template <class T>
inline std::array<T, 12> rigid_transform(const Pose<T>& p) {
    const M3<T> R = rotmat(p.q);
    std::array<T, 12> rt;
    for (std::size_t a = 0; a < 3; ++a)
        for (std::size_t b = 0; b < 3; ++b) rt[3 * a + b] = R.m[a][b];
    rt[9] = p.r.x, rt[10] = p.r.y, rt[11] = p.r.z;
    return rt;
}
/// The same of a frame (its cached rotmat() is this very matrix).
template <class T>
inline std::array<T, 12> rigid_transform(const Frame<T>& f) {
    return rigid_transform(pose(f));
}

}  // namespace tframe::detail
