// tframe/approx.hpp - approx_equal for every scalar type of the T algebra.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "tframe/frame.hpp"
#include "tframe/moving_frame.hpp"
#include "tframe/moving_point.hpp"
#include "tframe/types.hpp"

namespace tframe {

/// The default tolerance of approx_equal: 1000 ulp of 1 (about 2.2e-13 for double,
/// 1.2e-4 for float).
template <class T>
constexpr T default_tolerance() {
    return T(1000) * std::numeric_limits<T>::epsilon();
}

namespace detail {
/// |a − b| ≤ tol · max(1, |a|, |b|); false when either is NaN.
template <class T>
inline bool close(T a, T b, T tol) {
    return std::abs(a - b) <= tol * std::max({T(1), std::abs(a), std::abs(b)});
}
template <class T>
inline bool close(const Vec3<T>& a, const Vec3<T>& b, T tol) {
    return close(a.x(), b.x(), tol) && close(a.y(), b.y(), tol) && close(a.z(), b.z(), tol);
}
/// Compares s·b with a, s = ±1.
template <class T>
inline bool close(const Quat<T>& a, const Quat<T>& b, T s, T tol) {
    return close(a.w(), s * b.w(), tol) && close(a.x(), s * b.x(), tol) && close(a.y(), s * b.y(), tol) &&
           close(a.z(), s * b.z(), tol);
}
/// +1 or −1: the sign that brings b nearest to a (q and −q are the same rotation).
template <class T>
inline T cover_sign(const Quat<T>& a, const Quat<T>& b) {
    return a.coeffs().dot(b.coeffs()) < T(0) ? T(-1) : T(1);
}
}  // namespace detail

// Each component is compared relative to max(1, |a|, |b|): absolute near zero, relative
// for large values. Rotations compare equal when q_a ≈ q_b or q_a ≈ −q_b (for a moving
// frame the same sign then applies to q̇ and q̈, which flip with q).

template <class T>
bool approx_equal(const Vec3<T>& a, const Vec3<T>& b, std::type_identity_t<T> tol = default_tolerance<T>()) {
    return detail::close(a, b, tol);
}
template <class T>
bool approx_equal(const Quat<T>& a, const Quat<T>& b, std::type_identity_t<T> tol = default_tolerance<T>()) {
    return detail::close(a, b, detail::cover_sign(a, b), tol);
}
template <class T>
bool approx_equal(const Frame<T>& a, const Frame<T>& b, std::type_identity_t<T> tol = default_tolerance<T>()) {
    return detail::close(a.pos(), b.pos(), tol) && approx_equal(a.rot(), b.rot(), tol);
}
template <class T>
bool approx_equal(const MovingFrame<T>& a, const MovingFrame<T>& b,
                  std::type_identity_t<T> tol = default_tolerance<T>()) {
    const T s = detail::cover_sign(a.rot(), b.rot());
    return detail::close(a.pos(), b.pos(), tol) && detail::close(a.rot(), b.rot(), s, tol) &&
           detail::close(a.vel(), b.vel(), tol) && detail::close(a.rot_dt(), b.rot_dt(), s, tol) &&
           detail::close(a.acc(), b.acc(), tol) && detail::close(a.rot_dtdt(), b.rot_dtdt(), s, tol);
}
template <class T>
bool approx_equal(const MovingPoint<T>& a, const MovingPoint<T>& b,
                  std::type_identity_t<T> tol = default_tolerance<T>()) {
    return detail::close(a.pos(), b.pos(), tol) && detail::close(a.vel(), b.vel(), tol) && detail::close(a.acc(), b.acc(), tol);
}

}  // namespace tframe
