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
#include "tframe/detail/trajectory_math.hpp"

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
    Counted(double) {}
    friend Counted operator+(Counted, Counted) { return ++counter(), Counted(); }
    friend Counted operator-(Counted, Counted) { return ++counter(), Counted(); }
    friend Counted operator*(Counted, Counted) { return ++counter(), Counted(); }
    friend Counted operator/(Counted, Counted) { return ++counter(), Counted(); }  // closed forms only
    friend Counted operator-(Counted) { return {}; }
};

template <class F>
std::size_t count(F&& f) {
    counter() = 0;
    f();
    return counter();
}

/// trajectory_math.hpp's math policy on counted lanes, on the small-angle path (every
/// lane's |θ| < 1: the series alone, as in a finely sampled trajectory).
template <class T>
struct CountedMath {
    using Scalar = T;
    static bool less(Counted, Counted) { return true; }
    static bool all(bool m) { return m; }
    static Counted select(bool, Counted a, Counted) { return a; }
    static Counted sqrt(Counted) { return {}; }
    static void sincos(Counted, Counted&, Counted&) {}
};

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

/// FLOPs per sample of a serial chain of `joints` revolute joints and a fixed tool frame
/// (the UR5 rows of bench/robot_bench.cpp), in the call sequence of the sweep
/// (src/robot/sweep_kernels.cpp); sin and cos of the half angles are not counted (xsimd's
/// polynomials, not formulas of kinematics.hpp). The tool frame alone: X_1 = J_1, then
/// X_k = J_k >> X_{k−1} and tool >> X_n in registers, converted to q̇, q̈ once. `all`:
/// every link written (each converted to q̇, q̈) and read back by its child (converted
/// to ω, α).
inline double robot_flop_per_sample(std::size_t joints, bool all) {
    using namespace tframe::detail;
    using S = flops_detail::Counted;
    using flops_detail::count;
    const S x{};
    const V3<S> v{};
    const Q4<S> q{};
    const PointState<S> pt{v, v, v};
    const MovingRates<S> mr{pt, {q, v, v}};
    const MovingState<S> ms{pt, {q, q, q}};
    // One joint's frame in rates form: θ = m q + o, θ̇ = m q̇, θ̈ = m q̈, θ/2;
    // q = q_o ⊗ (cos, sin n), ω = θ̇ R_o n, α = θ̈ R_o n.
    const auto fill = [&] {
        S th = x * x + x, thd = x * x, thdd = x * x, half = x * th;
        (void)half;
        (void)qmul(q, Q4<S>{x, x * v.x, x * v.y, x * v.z});
        (void)(thd * v), (void)(thdd * v);
    };
    const std::size_t n = joints;
    return double(count([&] {
        fill();  // X_1 = J_1
        if (all) derivatives(mr);
        for (std::size_t k = 1; k <= n; ++k) {  // J_2 … J_n, then the tool (no fill)
            if (k < n) fill();
            if (all) (void)rates(ms);  // the parent read back
            compose(mr, mr, rotmat(q));
            if (all || k == n) derivatives(mr);
        }
    }));
}

/// FLOPs per sample of the trajectory kernels (src/trajectory/kernel_impl.hpp) in T's
/// series length: `eval` of a cubic trajectory (eval_segment with every derivative), or
/// deskew's fused kernel (the pose alone, its rotation matrix, the point through it).
/// The segment lookup (double compares, s = t − t_k) is not counted; in the pose kinds
/// the k₁, k₂, c₁, c₂ series are dead code (the compiler drops them), so not counted.
template <class T>
double traj_flop_per_sample(bool deskew) {
    using namespace tframe::detail;
    using namespace tframe::detail::traj;
    using S = flops_detail::Counted;
    using M = flops_detail::CountedMath<T>;
    using flops_detail::count;
    const Segment<S> g{};
    const S s{};
    const V3<S> v{};
    if (!deskew) return double(count([&] { eval_segment<M, SampleKind::cubic_motion>(g, s, v); }));
    const std::size_t dead = 4 * count([&] { horner<M>(kSo3Series.k1, s); });
    return double(count([&] {
                      const MovingState<S> st = eval_segment<M, SampleKind::cubic_pose>(g, s, v);
                      (void)(v + point_to_parent(v + v, st.origin.p, rotmat(st.rot.q)));
                  }) -
                  dead);
}


/// FLOPs per sample of the Jacobian of a chain of `joints` revolute joints and a fixed
/// tool (src/robot/sweep_kernels.cpp, jacobian_register; sin and cos not counted): per
/// joint θ = m q + o, θ/2, q = cos·q_o + sin·qn, then (after the first) R_B, p_k, a_k
/// and the pose's composition; the tool's composition; per column a_k × (p_f − p_k).
inline double jacobian_flop_per_sample(std::size_t joints) {
    using namespace tframe::detail;
    using S = flops_detail::Counted;
    using flops_detail::count;
    const S x{};
    const V3<S> v{};
    const Q4<S> q{};
    const Pose<S> p{v, q};
    return double(count([&] {
        for (std::size_t k = 0; k < joints; ++k) {
            const S th = x * x + x, half = x * th;
            (void)half;
            (void)(x * q + x * q);
            if (k > 0) {
                const M3<S> R = rotmat(q);
                (void)(v + rotate(R, v)), (void)rotate(R, v);
                (void)compose(p, p, R);
            }
        }
        (void)compose(p, p, rotmat(q));
        for (std::size_t k = 0; k < joints; ++k) (void)cross(v, v - v);
    }));
}

}  // namespace tframe::bench
