// tframe/detail/validate.hpp - checks applied to values a user hands to the scalar API.
#pragma once

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tframe/types.hpp"

namespace tframe::detail {

template <class Printable>
[[noreturn]] inline void throw_invalid(const char* where, const char* what, const Printable& value,
                                       const char* why) {
    std::ostringstream msg;
    msg.precision(std::numeric_limits<double>::max_digits10);
    msg << where << ": " << what << ' ' << value << ' ' << why;
    throw std::invalid_argument(msg.str());
}

struct QuatText {
    double w, x, y, z;
};
inline std::ostream& operator<<(std::ostream& os, const QuatText& q) {
    return os << '(' << q.w << ", " << q.x << ", " << q.y << ", " << q.z << ')';
}
struct VecText {
    double x, y, z;
};
inline std::ostream& operator<<(std::ostream& os, const VecText& v) {
    return os << '(' << v.x << ", " << v.y << ", " << v.z << ')';
}

/// Returns q scaled to unit norm. Throws std::invalid_argument naming the value when q
/// is zero or not finite. A q that is already unit to within a few ulp is returned
/// unchanged, so exact inputs stay exact. Tiny and huge q are scaled by their largest
/// component first, so |q|² can neither underflow nor overflow.
template <class T>
inline Quat<T> checked_unit(const Quat<T>& q, const char* where) {
    const QuatText text{double(q.w()), double(q.x()), double(q.y()), double(q.z())};
    if (!q.coeffs().allFinite())
        throw_invalid(where, "rotation quaternion (w, x, y, z) =", text, "is not finite");
    if (std::abs(q.squaredNorm() - T(1)) <= T(4) * std::numeric_limits<T>::epsilon()) return q;
    const T largest = q.coeffs().cwiseAbs().maxCoeff();
    if (largest == T(0))
        throw_invalid(where, "rotation quaternion (w, x, y, z) =", text,
                      "is zero: a rotation needs a non-zero quaternion");
    const Eigen::Matrix<T, 4, 1> scaled = q.coeffs() / largest;  // largest component is ±1
    const Eigen::Matrix<T, 4, 1> unit = scaled / std::sqrt(scaled.squaredNorm());
    return Quat<T>(unit);  // coeffs order x, y, z, w
}

/// Throws std::invalid_argument naming the value when v has a NaN or infinite component.
template <class T>
inline const Vec3<T>& checked_finite(const Vec3<T>& v, const char* where, const char* what) {
    if (!v.allFinite())
        throw_invalid(where, what, VecText{double(v.x()), double(v.y()), double(v.z())},
                      "is not finite");
    return v;
}

/// Same for a quaternion derivative (no normalization).
template <class T>
inline const Quat<T>& checked_finite(const Quat<T>& q, const char* where, const char* what) {
    if (!q.coeffs().allFinite())
        throw_invalid(where, what, QuatText{double(q.w()), double(q.x()), double(q.y()), double(q.z())},
                      "is not finite");
    return q;
}

}  // namespace tframe::detail
