// tframe/detail/validate.hpp - checks applied to values a user hands to the scalar API,
// and the one rule for the invariants of stored rotations and their derivatives that the
// constructors, the setters and the archive loaders share (docs/notation.md §1,
// "Invariants on load").
#pragma once

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "tframe/detail/eigen_bridge.hpp"
#include "tframe/detail/messages.hpp"
#include "tframe/types.hpp"

namespace tframe::detail {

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

/// Throws Error (std::invalid_argument) naming the value when v has a NaN or infinite
/// component.
template <class T, class Error = std::invalid_argument>
inline const Vec3<T>& checked_finite(const Vec3<T>& v, const char* where, const char* what) {
    if (!v.allFinite())
        throw_invalid<Error>(where, what, VecText{double(v.x()), double(v.y()), double(v.z())}, "is not finite");
    return v;
}

/// Same for a quaternion derivative (no normalization).
template <class T, class Error = std::invalid_argument>
inline const Quat<T>& checked_finite(const Quat<T>& q, const char* where, const char* what) {
    if (!q.coeffs().allFinite())
        throw_invalid<Error>(where, what, QuatText{double(q.w()), double(q.x()), double(q.y()), double(q.z())},
                             "is not finite");
    return q;
}

template <class T>
inline QuatText text(const Quat<T>& q) {
    return {double(q.w()), double(q.x()), double(q.y()), double(q.z())};
}
template <class T>
inline VecText text(const Vec3<T>& v) {
    return {double(v.x()), double(v.y()), double(v.z())};
}

// ---------------------------------------------------------------------------------
// The invariants of a moving frame's stored {q, q̇, q̈} (docs/notation.md §1):
//   |q| = 1,   q·q̇ = Re(q* ⊗ q̇) = 0,   q·q̈ = Re(q* ⊗ q̈) = −¼|ω_loc|²,
// with ω_loc = vec(2 q* ⊗ q̇); the vector parts of q* ⊗ q̇ and q* ⊗ q̈ (ω and α) are free.
// The constructors and setters build q̇, q̈ from ω, α (rates_from) and meet them to
// about 2.5ε (measured on 2·10⁵ random frames, float and double); composed frames drift
// (|q|² by ~50ε after 1000 compositions in double).
// ---------------------------------------------------------------------------------

/// Relative slack within which stored values count as satisfying the invariants and
/// are kept bit for bit: 8ε (the setters' own rounding, 2.5ε, with a margin).
template <class T>
inline constexpr T kInvariantTolerance = T(8) * std::numeric_limits<T>::epsilon();

template <class T>
struct Rates {
    Quat<T> rot_dt, rot_dtdt;
};

/// q̇ = ½ q ⊗ (0, ω_loc) and q̈ = q ⊗ (−¼|ω_loc|², ½ α_loc) on a unit q: the setters'
/// formulas (kinematics.hpp). Throws Error naming ω_loc and α_loc when they, the values
/// they give, or ω and α read back from those, are not finite (|ω_loc|² overflows beyond about 1.3e154 in double,
/// 1.8e19 in float).
template <class T, class Error = std::invalid_argument>
inline Rates<T> rates_from(const Quat<T>& q, const Vec3<T>& w_loc, const Vec3<T>& a_loc, const char* where) {
    checked_finite<T, Error>(w_loc, where, "angular velocity (local)");
    checked_finite<T, Error>(a_loc, where, "angular acceleration (local)");
    const Rates<T> r{eigen(rot_dt_from(lanes(q), lanes(w_loc))), eigen(rot_dtdt_from(lanes(q), lanes(w_loc), lanes(a_loc)))};
    // The getters must be finite too: ω and α read back from q̇, q̈ (near the largest
    // finite values they can round up to infinity).
    if (!r.rot_dt.coeffs().allFinite() || !r.rot_dtdt.coeffs().allFinite() ||
        !eigen(ang_vel_local(lanes(q), lanes(r.rot_dt))).allFinite() ||
        !eigen(ang_acc_local(lanes(q), lanes(r.rot_dtdt))).allFinite()) {
        std::ostringstream value;
        value.precision(std::numeric_limits<double>::max_digits10);
        value << text(w_loc) << " with angular acceleration (local) " << text(a_loc) << " gives rot_dt "
              << text(r.rot_dt) << " and rot_dtdt " << text(r.rot_dtdt);
        throw_invalid<Error>(where, "angular velocity (local)", value.str(),
                             "that are not all finite (the frame stores q̇ = ½ q ⊗ (0, ω) and "
                             "q̈ = q ⊗ (−¼|ω|², ½ α))");
    }
    return r;
}

/// A stored rotation: finite and unit within unit_tolerance (||q|² − 1| ≤ it), else
/// Error naming q and |q|²; then normalized by checked_unit, the constructors' rule (kept
/// bit for bit within 4ε).
template <class T, class Error>
inline Quat<T> stored_unit(const Quat<T>& q, T unit_tolerance, const char* where) {
    checked_finite<T, Error>(q, where, "rotation quaternion (w, x, y, z) =");
    const T n2 = q.squaredNorm();
    if (!(std::abs(n2 - T(1)) <= unit_tolerance)) {
        std::ostringstream why;
        why.precision(std::numeric_limits<double>::max_digits10);
        why << "is not a unit quaternion: |q|² = " << double(n2) << ", more than " << double(unit_tolerance)
            << " from 1";
        throw_invalid<Error>(where, "rotation quaternion (w, x, y, z) =", text(q), why.str().c_str());
    }
    return checked_unit(q, where);
}

/// q·q̇ = 0 within kInvariantTolerance relative to the largest component of q̇.
template <class T>
inline bool rot_dt_is_tangent(const Quat<T>& q, const Quat<T>& rot_dt) {
    const T scale = rot_dt.coeffs().cwiseAbs().maxCoeff();
    return std::abs(q.coeffs().dot(rot_dt.coeffs())) <= kInvariantTolerance<T> * scale;
}
/// q·q̈ = −¼|ω_loc|² within kInvariantTolerance relative to the terms' size (false when
/// anything overflows).
template <class T>
inline bool rot_dtdt_is_consistent(const Quat<T>& q, const Vec3<T>& w_loc, const Quat<T>& rot_dtdt) {
    const T quarter_w2 = T(0.25) * w_loc.squaredNorm();
    const T scale = rot_dtdt.coeffs().cwiseAbs().maxCoeff() + quarter_w2;
    return std::isfinite(scale) && std::abs(q.coeffs().dot(rot_dtdt.coeffs()) + quarter_w2) <= kInvariantTolerance<T> * scale;
}

/// The rule for stored {q, q̇, q̈} (archive loaders, and save before writing):
///   * q as stored_unit (rejected beyond unit_tolerance, normalized beyond 4ε);
///   * q̇ and q̈ must be finite (else Error); each one that meets its invariant on the
///     unit q within kInvariantTolerance is kept bit for bit; one that does not is
///     re-projected exactly as set_rot_dt and set_rot_dtdt do: ω_loc = vec(2 q* ⊗ q̇)
///     and α_loc = vec(2 q* ⊗ q̈) are kept, the rest is rebuilt from them (rates_from).
///     So a stored q̇ with a component along q, or a q̈ whose real part disagrees with
///     ω, loads as the motion its ω and α describe;
///   * derived values that are not finite are an Error naming ω and α.
template <class T, class Error>
inline std::pair<Quat<T>, Rates<T>> stored_motion(const Quat<T>& rot, const Quat<T>& rot_dt, const Quat<T>& rot_dtdt,
                                                  T unit_tolerance, const char* where) {
    const Quat<T> q = stored_unit<T, Error>(rot, unit_tolerance, where);
    checked_finite<T, Error>(rot_dt, where, "rot_dt");
    checked_finite<T, Error>(rot_dtdt, where, "rot_dtdt");
    const Vec3<T> w = eigen(ang_vel_local(lanes(q), lanes(rot_dt)));
    const bool tangent = rot_dt_is_tangent(q, rot_dt);
    const bool consistent = w.allFinite() && rot_dtdt_is_consistent(q, w, rot_dtdt);
    if (tangent && consistent) return {q, {rot_dt, rot_dtdt}};
    const Rates<T> r = rates_from<T, Error>(q, w, eigen(ang_acc_local(lanes(q), lanes(rot_dtdt))), where);
    return {q, {tangent ? rot_dt : r.rot_dt, consistent ? rot_dtdt : r.rot_dtdt}};
}

}  // namespace tframe::detail
