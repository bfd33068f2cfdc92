// tframe/rotations.hpp - rotation quaternions from an axis and an angle, and from
// roll-pitch-yaw angles, robust for any finite input.
//
//   Quat<double> q = tframe::quat_from_axis_angle(Vec3<double>(1e154, 1e154, 1e154), pi / 2);
//   Quat<double> r = tframe::quat_from_rpy(roll, pitch, yaw);   // R = Rz(yaw) Ry(pitch) Rx(roll)
//
// Both return a unit q (w, x, y, z) in the sense of docs/notation.md §2: if q is the
// rotation of χ_{a,(b)}, frame a is frame b turned by the angle about the axis.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>

#include "tframe/detail/validate.hpp"
#include "tframe/types.hpp"

namespace tframe {

/// q = (cos(θ/2), sin(θ/2) n) with n = axis / |axis|: the rotation by θ radians about
/// `axis`, of any non-zero finite length. The axis is first divided by its largest
/// component magnitude s (so u = axis / s has components in [−1, 1] and one of them is
/// ±1), then normalized: |u| lies in [1, √3], so neither a huge axis (1e300: |axis|²
/// would overflow to inf) nor a tiny or subnormal one (1e-160, 5e-324: |axis|² would
/// underflow to 0) loses anything; axes that differ by a power-of-two factor give
/// bit-identical results. Throws std::invalid_argument naming the values if the axis is
/// zero or not finite, or θ is not finite.
template <class T>
Quat<T> quat_from_axis_angle(const Vec3<T>& axis, T angle) {
    constexpr const char* where = "tframe::quat_from_axis_angle";
    const detail::VecText text{double(axis.x()), double(axis.y()), double(axis.z())};
    if (!axis.allFinite()) detail::throw_invalid(where, "rotation axis", text, "is not finite");
    if (!std::isfinite(angle))
        detail::throw_invalid(where, "rotation angle", double(angle), "(radians) is not finite");
    const T s = axis.cwiseAbs().maxCoeff();
    if (s == T(0)) detail::throw_invalid(where, "rotation axis", text, "is zero: a rotation needs a direction");
    const Vec3<T> u = axis / s;  // exact for power-of-two s; |u|_∞ = 1
    const Vec3<T> n = u / std::sqrt(u.squaredNorm());
    const T h = angle / T(2);
    const T sh = std::sin(h);
    return Quat<T>(std::cos(h), sh * n.x(), sh * n.y(), sh * n.z());
}

/// The same with the angle in degrees (as the chain files and the command line take it):
/// θ = degrees · π / 180, the degrees first reduced exactly modulo 720 (the quaternion's
/// period: 3.6e18° is 10¹⁶ turns, the identity, where the product in radians would keep
/// no digit of the angle). A non-finite angle throws as quat_from_axis_angle does.
template <class T>
Quat<T> quat_from_axis_angle_degrees(const Vec3<T>& axis, T degrees) {
    const T reduced = std::isfinite(degrees) ? std::fmod(degrees, T(720)) : degrees;
    return quat_from_axis_angle(axis, std::isfinite(reduced) ? reduced * std::numbers::pi_v<T> / T(180) : reduced);
}

/// Roll-pitch-yaw (fixed axes x, then y, then z; radians): R = Rz(yaw) Ry(pitch) Rx(roll),
/// the URDF convention, as the product q = q_z(yaw) ⊗ q_y(pitch) ⊗ q_x(roll) of the three
/// half-angle quaternions, in closed form (each component one sum of two products):
///
///   w = cr cp cy + sr sp sy        x = sr cp cy − cr sp sy
///   y = cr sp cy + sr cp sy        z = cr cp sy − sr sp cy
///
/// with cr = cos(roll/2), sr = sin(roll/2) and likewise for pitch and yaw. Throws
/// std::invalid_argument if an angle is not finite.
template <class T>
Quat<T> quat_from_rpy(T roll, T pitch, T yaw) {
    if (!(std::isfinite(roll) && std::isfinite(pitch) && std::isfinite(yaw)))
        detail::throw_invalid("tframe::quat_from_rpy", "angles (roll, pitch, yaw) =",
                              detail::VecText{double(roll), double(pitch), double(yaw)}, "are not finite");
    const T cr = std::cos(roll / 2), sr = std::sin(roll / 2);
    const T cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
    const T cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
    return Quat<T>(cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                   cr * cp * sy - sr * sp * cy);
}

}  // namespace tframe
