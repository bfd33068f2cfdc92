// tframe/detail/eigen_bridge.hpp - conversions between the public Eigen types and the
// plain lane structs that the formulas of detail/kinematics.hpp work on.
#pragma once

#include "tframe/detail/kinematics.hpp"
#include "tframe/types.hpp"

namespace tframe::detail {

template <class T>
inline V3<T> lanes(const Vec3<T>& v) {
    return {v.x(), v.y(), v.z()};
}
template <class T>
inline Q4<T> lanes(const Quat<T>& q) {
    return {q.w(), q.x(), q.y(), q.z()};
}
template <class T>
inline M3<T> lanes(const Mat3<T>& R) {
    return {{{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}}};
}
template <class T>
inline Vec3<T> eigen(const V3<T>& v) {
    return Vec3<T>(v.x, v.y, v.z);
}
template <class T>
inline Quat<T> eigen(const Q4<T>& q) {
    return Quat<T>(q.w, q.x, q.y, q.z);
}
template <class T>
inline Mat3<T> eigen(const M3<T>& R) {
    Mat3<T> out;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) out(i, j) = R.m[i][j];
    return out;
}

}  // namespace tframe::detail
