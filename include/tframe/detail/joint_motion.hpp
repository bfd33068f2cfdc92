// tframe/detail/joint_motion.hpp - the motion of each joint kind (tframe/joint_kind.hpp)
// as one lane-generic formula: J = χ_{moved joint frame,(parent)} in rates form (ω, α in
// the parent's axes), from the joint's coordinates. Templated on the lane type S like
// detail/kinematics.hpp (plain T or an xsimd batch): the robots' sweep evaluates it on
// every ISA path, its poses (joint_pose, floating_pose) for the Jacobian and the
// poses-only sweep. Private to the library.
#pragma once

#include "tframe/detail/kinematics.hpp"
#include "tframe/joint_kind.hpp"

namespace tframe::detail {

/// The constants of one joint, in its parent's axes: o = {r, q} = χ_{joint frame,(parent)},
/// qn = q_o ⊗ (0, n), and R_o n, R_o u, R_o v (n the unit axis; u, v the plane's axes).
template <class S>
struct JointConstants {
    V3<S> r;
    Q4<S> q, qn;
    V3<S> n, u, v;
};

/// The rotation q_o ⊗ (cos θ/2, sin θ/2 n) = cos θ/2 · q_o + sin θ/2 · qn.
template <class S>
TFRAME_DETAIL_FORCE_INLINE Q4<S> joint_rotation(const JointConstants<S>& g, const S& sin_half, const S& cos_half) {
    return cos_half * g.q + sin_half * g.qn;
}

/// J for the kinds with coordinates (not floating): c[3k + d] is the d-th time derivative
/// of coordinate k (revolute, continuous, prismatic: k = 0, θ; planar: x, y, θ), and
/// sin_half, cos_half the sine and cosine of θ/2 (θ the rotation's coordinate):
///   revolute, continuous  {r_o, 0, 0;  q_o ⊗ (cos θ/2, sin θ/2 n), θ̇ R_o n, θ̈ R_o n}
///   prismatic             {r_o + θ R_o n, θ̇ R_o n, θ̈ R_o n;  q_o, 0, 0}
///   planar                {r_o + x R_o u + y R_o v, ẋ R_o u + ẏ R_o v, ẍ R_o u + ÿ R_o v;
///                          q_o ⊗ (cos θ/2, sin θ/2 n), θ̇ R_o n, θ̈ R_o n}
///   fixed                 {r_o, 0, 0;  q_o, 0, 0}
/// (a rotation about n keeps n: ω = θ̇ n in the moved frame is θ̇ R_o n in the parent).
template <class S>
TFRAME_DETAIL_FORCE_INLINE MovingRates<S> joint_motion(JointType type, const JointConstants<S>& g, const S* c,
                                                       const S& sin_half, const S& cos_half) {
    const S z(0.0f);
    const V3<S> zero{z, z, z};
    switch (type) {
        case JointType::revolute:
        case JointType::continuous:
            return {{g.r, zero, zero}, {joint_rotation(g, sin_half, cos_half), c[1] * g.n, c[2] * g.n}};
        case JointType::prismatic: return {{g.r + c[0] * g.n, c[1] * g.n, c[2] * g.n}, {g.q, zero, zero}};
        case JointType::planar:
            return {{g.r + c[0] * g.u + c[3] * g.v, c[1] * g.u + c[4] * g.v, c[2] * g.u + c[5] * g.v},
                    {joint_rotation(g, sin_half, cos_half), c[7] * g.n, c[8] * g.n}};
        case JointType::fixed:
        case JointType::floating: break;
    }
    return {{g.r, zero, zero}, {g.q, zero, zero}};
}

/// J's pose {r, q}: joint_motion's, its rates unused (so, inlined, never computed). The
/// rate entries c[3k + 1], c[3k + 2] are read but only feed the rates: zeros will do.
template <class S>
TFRAME_DETAIL_FORCE_INLINE Pose<S> joint_pose(JointType type, const JointConstants<S>& g, const S* c,
                                              const S& sin_half, const S& cos_half) {
    const MovingRates<S> m = joint_motion(type, g, c, sin_half, cos_half);
    return {m.origin.p, m.rot.q};
}

/// J of a floating joint: its state F = χ_{moved joint frame,(joint frame)} (rates form)
/// after the origin, F >> o (F itself when o is the identity).
template <class S>
TFRAME_DETAIL_FORCE_INLINE MovingRates<S> floating_motion(const JointConstants<S>& g, const MovingRates<S>& F,
                                                          bool origin_is_identity) {
    if (origin_is_identity) return F;
    const S z(0.0f);
    const V3<S> zero{z, z, z};
    return compose(F, MovingRates<S>{{g.r, zero, zero}, {g.q, zero, zero}}, rotmat(g.q));
}
/// Its pose: floating_motion's {r, q} for F's pose (F at rest: the rates unused, so,
/// inlined, never computed).
template <class S>
TFRAME_DETAIL_FORCE_INLINE Pose<S> floating_pose(const JointConstants<S>& g, const Pose<S>& F, bool origin_is_identity) {
    const S z(0.0f);
    const V3<S> zero{z, z, z};
    const MovingRates<S> m = floating_motion(g, MovingRates<S>{{F.r, zero, zero}, {F.q, zero, zero}}, origin_is_identity);
    return {m.origin.p, m.rot.q};
}

/// The index of the coordinate whose sine and cosine of half joint_motion takes: θ's
/// position in c (0, or 6 for planar), or -1 for the kinds without a rotation coordinate.
constexpr int rotation_coordinate(JointType type) {
    return type == JointType::revolute || type == JointType::continuous ? 0 : type == JointType::planar ? 6 : -1;
}

}  // namespace tframe::detail
