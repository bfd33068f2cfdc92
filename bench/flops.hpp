// bench/flops.hpp - floating-point operations per element of each batch operation,
// counted by running the library's own formulas (tframe/detail/kinematics.hpp, which
// uses only +, -, * on its lane type) on a lane type that counts instead of computing.
// The call sequence per element is the one of the kernels in src/kernels.hpp (e.g. a
// composition computes the right operand's rotation matrix, then the origin and the
// rotation halves); a broadcast frame's rotation matrix is hoisted where the kernel
// hoists it. FLOPs are additions, subtractions and multiplications (an FMA counts 2, as
// the FMA ceiling does); sign flips are free. These counts place the operations on the
// roofline (bench/plot.py): they are the arithmetic the formulas ask for, before the
// compiler contracts it into FMAs.
#pragma once

#include <cstddef>
#include <string>

#include "tframe/detail/kinematics.hpp"

namespace tframe::bench {

namespace flops_detail {

inline std::size_t& counter() {
    static std::size_t n = 0;
    return n;
}

/// A lane that counts the arithmetic done on it.
struct Counted {
    Counted() = default;
    Counted(float) {}  // the formulas' constants: S one(1.0f)
    friend Counted operator+(Counted, Counted) { return ++counter(), Counted(); }
    friend Counted operator-(Counted, Counted) { return ++counter(), Counted(); }
    friend Counted operator*(Counted, Counted) { return ++counter(), Counted(); }
    friend Counted operator-(Counted) { return {}; }
};

template <class F>
std::size_t count(F&& f) {
    counter() = 0;
    f();
    return counter();
}

}  // namespace flops_detail

/// FLOPs per output element of an operation, by its benchmark name (the first part of a
/// row name: "transform", "compose_moving", ...); 0 for one that is not listed.
inline double flop_per_item(const std::string& op) {
    using namespace tframe::detail;
    using S = flops_detail::Counted;
    using flops_detail::count;
    const V3<S> v{};
    const Q4<S> q{};
    const M3<S> R{};
    const Pose<S> pose{v, q};
    const MovingState<S> ms{{v, v, v}, {q, q, q}};
    const PointState<S> pt{v, v, v};
    // one rigid frame (its matrix hoisted) × points
    if (op == "transform" || op == "transform_inplace" || op == "chain8" || op == "points_through_moving_frame" ||
        op == "outer" || op == "peer_points")
        return double(count([&] { point_to_parent(v, v, R); }));
    if (op == "points_through_frames") return double(count([&] { point_to_parent(v, v, rotmat(q)); }));
    if (op == "compose_rigid") return double(count([&] { compose(pose, pose, rotmat(q)); }));
    if (op == "compose_moving")
        return double(count([&] {
            moving_point_to_parent(pt, ms, rotmat(q));
            compose_rotation(ms.rot, ms.rot);
        }));
    // the kernel evaluates the (broadcast) frame's matrix, ω and α per register
    if (op == "moving_points_through_moving_frame" || op == "moving_points_through_moving_frames")
        return double(count([&] { moving_point_to_parent(pt, ms, rotmat(q)); }));
    if (op == "invert_moving") return double(count([&] { invert(ms, rotmat(q)); }));
    if (op == "relative_moving") return double(count([&] { relative(ms, ms, rotmat(q)); }));
    return 0.0;
}

}  // namespace tframe::bench
