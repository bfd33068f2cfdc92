// tframe/detail/trajectory_math.hpp - the one source of the formulas of trajectories
// (tframe/trajectory.hpp): the SO(3) exponential and logarithm, the right Jacobian of
// the exponential, its inverse and its time derivative, and the evaluation of one
// trajectory segment into a moving frame.
//
// As in detail/kinematics.hpp, the lane functions are templated on the lane type S (a
// plain float/double, or an xsimd::batch in src/trajectory/*.cpp) and on a math policy
// M that supplies what +, -, * do not:
//   M::Scalar                  float or double
//   M::sqrt(S), M::sincos(S, S& sin, S& cos)
//   M::less(S, S) -> mask, M::select(mask, S if_true, S if_false),
//   M::all(mask) -> bool (every lane set: lets a register of small angles skip the
//                  closed forms; each lane's value is the same either way)
// Functions whose name ends in _d are construction-time helpers in double.
//
// Notation. A rotation vector θ (angle |θ| about θ/|θ|) gives the rotation Exp(θ); as a
// quaternion Exp(θ) = (cos(|θ|/2), sin(|θ|/2)/|θ| · θ). [θ]× is the cross-product matrix.
// For R(t) = R₀ Exp(θ(t)) the angular velocity in the rotating (body, "local") frame is
//     ω = J(θ) θ̇,   J(θ) = I − k₁(x)[θ]× + k₂(x)[θ]×²,   x = |θ|,
//     k₁ = (1 − cos x)/x²,  k₂ = (x − sin x)/x³
// (J is the right Jacobian of Exp, e.g. Chirikjian, Stochastic Models, Information
// Theory, and Lie Groups, vol. 2, Eq. 10.86; Sola et al., A micro Lie theory, Eq. 143).
// Its derivative, the local angular acceleration (the derivative of ω's components):
//     α = dω/dt = J(θ) θ̈ + (θ·θ̇)(c₁ θ×θ̇ + c₂ θ×(θ×θ̇)) + k₂ θ̇×(θ×θ̇),
//     c₁ = −k₁'(x)/x = (2(1 − cos x) − x sin x)/x⁴,  c₂ = k₂'(x)/x = (3 sin x − 2x − x cos x)/x⁵,
// from d/dt [θ]× θ̇ = θ̇×θ̇ = 0, d/dt [θ]×² θ̇ = θ̇×(θ×θ̇) + θ×(θ̇×θ̇), dx/dt = θ·θ̇/x.
// The inverse J⁻¹(θ) = I + ½[θ]× + k₃[θ]×², k₃ = (1 − (x/2)cot(x/2))/x² (Sola Eq. 144).
// Below x = 1 every coefficient is its Maclaurin series (10 terms, exact to rounding
// there), where the closed forms lose digits to cancellation.
#pragma once

#include <cmath>
#include <type_traits>

#include "tframe/detail/kinematics.hpp"

namespace tframe::detail::traj {

/// Series coefficients in powers of x² (lowest first), computed from factorials:
///   k₁ = Σ (−1)ⁿ x²ⁿ/(2n+2)!          k₂ = Σ (−1)ⁿ x²ⁿ/(2n+3)!
///   c₁ = Σ (−1)ⁿ (2n+2) x²ⁿ/(2n+4)!   c₂ = Σ (−1)ⁿ⁺¹ (2n+2) x²ⁿ/(2n+5)!
///   h  = sin(x/2)/x = Σ (−1)ⁿ x²ⁿ/(2²ⁿ⁺¹ (2n+1)!)
///   ch = cos(x/2)   = Σ (−1)ⁿ x²ⁿ/(2²ⁿ (2n)!)
inline constexpr int kSeriesTerms = 10;
struct So3Series {
    double k1[kSeriesTerms], k2[kSeriesTerms], c1[kSeriesTerms], c2[kSeriesTerms], h[kSeriesTerms],
        ch[kSeriesTerms];
};
constexpr So3Series so3_series() {
    So3Series s{};
    double fact[32]{};
    fact[0] = 1;
    for (int i = 1; i < 32; ++i) fact[i] = fact[i - 1] * i;
    for (int n = 0; n < kSeriesTerms; ++n) {
        const double sign = n % 2 == 0 ? 1.0 : -1.0;
        s.k1[n] = sign / fact[2 * n + 2];
        s.k2[n] = sign / fact[2 * n + 3];
        s.c1[n] = sign * (2 * n + 2) / fact[2 * n + 4];
        s.c2[n] = -sign * (2 * n + 2) / fact[2 * n + 5];
        double pow2 = 2;
        for (int i = 0; i < n; ++i) pow2 *= 4;
        s.h[n] = sign / (pow2 * fact[2 * n + 1]);
        s.ch[n] = sign / (pow2 / 2 * fact[2 * n]);
    }
    return s;
}
inline constexpr So3Series kSo3Series = so3_series();

/// The series at x² < 1: 10 terms for double, 6 for float (the 7th is below 1e-10 of
/// the first there).
template <class M, class S>
TFRAME_DETAIL_FORCE_INLINE S horner(const double (&c)[kSeriesTerms], const S& x2) {
    using T = typename M::Scalar;
    constexpr int n = std::is_same_v<T, float> ? 6 : kSeriesTerms;
    S r(static_cast<T>(c[n - 1]));
    for (int i = n - 2; i >= 0; --i) r = r * x2 + S(static_cast<T>(c[i]));
    return r;
}

/// The coefficients above at one rotation vector, and the half-angle terms of Exp(θ).
template <class S>
struct So3Coeffs {
    S cos_half;  ///< cos(x/2)
    S sinc_half; ///< sin(x/2)/x
    S k1, k2, c1, c2;
};

/// The coefficients at θ: below x = 1 (x² < 1) the series, above the closed forms. A
/// register whose lanes are all below skips the closed forms (no sqrt, sincos or
/// division: the common case of a trajectory sampled finely enough); a mixed register
/// computes both and selects per lane, so every lane's value is the same either way.
/// The pose kinds use cos_half and sinc_half only (the rest is dead code there).
template <class M, class S>
TFRAME_DETAIL_FORCE_INLINE So3Coeffs<S> so3_coeffs(const V3<S>& th) {
    using T = typename M::Scalar;
    const S one(T(1)), two(T(2)), three(T(3));
    const S x2 = dot(th, th);
    const auto small = M::less(x2, one);
    So3Coeffs<S> c;
    c.cos_half = horner<M>(kSo3Series.ch, x2);
    c.sinc_half = horner<M>(kSo3Series.h, x2);
    c.k1 = horner<M>(kSo3Series.k1, x2);
    c.k2 = horner<M>(kSo3Series.k2, x2);
    c.c1 = horner<M>(kSo3Series.c1, x2);
    c.c2 = horner<M>(kSo3Series.c2, x2);
    if (M::all(small)) return c;
    const S x = M::sqrt(x2);
    S sh, ch;
    M::sincos(S(T(0.5)) * x, sh, ch);
    // Closed forms, used at x ≥ 1 only (the small lanes divide by 1 instead of x).
    const S xs = M::select(small, one, x);
    const S ix = one / xs;
    const S ix2 = ix * ix;
    const S sinx = two * sh * ch;
    const S one_minus_cos = two * sh * sh;
    const S cosx = one - one_minus_cos;
    c.cos_half = M::select(small, c.cos_half, ch);
    c.sinc_half = M::select(small, c.sinc_half, sh * ix);
    c.k1 = M::select(small, c.k1, one_minus_cos * ix2);
    c.k2 = M::select(small, c.k2, (xs - sinx) * ix2 * ix);
    c.c1 = M::select(small, c.c1, (two * one_minus_cos - xs * sinx) * ix2 * ix2);
    c.c2 = M::select(small, c.c2, (three * sinx - two * xs - xs * cosx) * ix2 * ix2 * ix);
    return c;
}

/// J(θ) v = v − k₁ θ×v + k₂ θ×(θ×v)
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> jacobian_apply(const So3Coeffs<S>& c, const V3<S>& th, const V3<S>& v) {
    const V3<S> tv = cross(th, v);
    return v - c.k1 * tv + c.k2 * cross(th, tv);
}

/// The part of α = d(J(θ)θ̇)/dt that is not J(θ)θ̈:
///   (θ·θ̇)(c₁ θ×θ̇ + c₂ θ×(θ×θ̇)) + k₂ θ̇×(θ×θ̇)
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> jacobian_rate_term(const So3Coeffs<S>& c, const V3<S>& th, const V3<S>& thd) {
    const V3<S> tv = cross(th, thd);
    return dot(th, thd) * (c.c1 * tv + c.c2 * cross(th, tv)) + c.k2 * cross(thd, tv);
}

/// The derivative of the rate term in its second argument, applied to δ (θ fixed):
///   (θ·δ)(c₁ θ×v + c₂ θ×(θ×v)) + (θ·v)(c₁ θ×δ + c₂ θ×(θ×δ)) + k₂ (δ×(θ×v) + v×(θ×δ))
/// (the rate term is quadratic in v; the Newton solve of the rotation spline's rates).
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> jacobian_rate_term_derivative(const So3Coeffs<S>& c, const V3<S>& th, const V3<S>& v,
                                                               const V3<S>& delta) {
    const V3<S> tv = cross(th, v), td = cross(th, delta);
    return dot(th, delta) * (c.c1 * tv + c.c2 * cross(th, tv)) + dot(th, v) * (c.c1 * td + c.c2 * cross(th, td)) +
           c.k2 * (cross(delta, tv) + cross(v, td));
}

/// Exp(θ) as a unit quaternion.
template <class S>
TFRAME_DETAIL_FORCE_INLINE Q4<S> exp_quat(const So3Coeffs<S>& c, const V3<S>& th) {
    return {c.cos_half, c.sinc_half * th.x, c.sinc_half * th.y, c.sinc_half * th.z};
}

/// What one segment [t_k, t_k+1] of a trajectory stores, in the normalized segment
/// parameter u = s/h_k ∈ [0, 1] (s = t − t_k, h_k = t_k+1 − t_k):
///   r(u) = p0 + p1 u + p2 u² + p3 u³
///   q(u) = q0 ⊗ Exp(θ(u)),  θ(u) = r1 u + r2 u² + r3 u³
/// and inv_h = 1/h_k. Every coefficient has the size of a position or an angle step,
/// whatever h_k (the coefficients in s, ~Δ/h³, underflow a float on a segment of 10¹⁶ s);
/// the derivatives in t are those in u times inv_h, once per order (ṙ = r'(u)·inv_h,
/// r̈ = (r''(u)·inv_h)·inv_h: no 1/h² that could overflow or underflow on its own).
/// A linear segment has p2 = p3 = r2 = r3 = 0; a clamped end, every term but p0, q0 zero
/// (inv_h = 0 too: u = 0 at any s).
template <class S>
struct Segment {
    V3<S> p0, p1, p2, p3;
    Q4<S> q0;
    V3<S> r1, r2, r3;
    S inv_h;
};
/// Scalars per segment, in the order of Segment's members.
inline constexpr int kSegmentScalars = 26;

/// A segment from its kSegmentScalars scalars v[0..25] (member order), each as S.
template <class S, class Src>
TFRAME_DETAIL_FORCE_INLINE Segment<S> segment_from(const Src* v) {
    const auto e = [&](int j) { return S(v[j]); };
    return {{e(0), e(1), e(2)},    {e(3), e(4), e(5)},     {e(6), e(7), e(8)},
            {e(9), e(10), e(11)},  {e(12), e(13), e(14), e(15)},
            {e(16), e(17), e(18)}, {e(19), e(20), e(21)}, {e(22), e(23), e(24)}, e(25)};
}

/// The scalars of a segment, in member order, rounded to T.
template <class T, class S>
void segment_to(const Segment<S>& g, T* v) {
    const S w[kSegmentScalars] = {g.p0.x, g.p0.y, g.p0.z, g.p1.x, g.p1.y, g.p1.z, g.p2.x, g.p2.y, g.p2.z,
                                  g.p3.x, g.p3.y, g.p3.z, g.q0.w, g.q0.x, g.q0.y, g.q0.z, g.r1.x, g.r1.y,
                                  g.r1.z, g.r2.x, g.r2.y, g.r2.z, g.r3.x, g.r3.y, g.r3.z, g.inv_h};
    for (int j = 0; j < kSegmentScalars; ++j) v[j] = static_cast<T>(w[j]);
}

/// A segment seen through fixed frames on both sides: given the segment of
/// χ_{b,(w)}(s) = (r(s), R_k Exp(θ(s))), that of
///     χ'(s) = χ_{c,(b)} >> χ_{b,(w)}(s) >> χ_{w,(d)},   χ_{c,(b)} = (0, q_r),  χ_{w,(d)} = (r_l, q_l)
/// (a frame c turned by q_r on the body, seen from a frame d). Its rotation is
///     R_l R_k Exp(θ(s)) R_r = (R_l R_k R_r) Exp(R_rᵀ θ(s))      (Exp(θ) R = R Exp(Rᵀθ))
/// and its position R_l r(s) + r_l: the same polynomials with q0' = q_l ⊗ q0 ⊗ q_r, the
/// θ coefficients turned by R_rᵀ, the position coefficients by R_l (and p0 moved by r_l).
/// Deskew evaluates every point's frame from these (once per segment, not per point).
inline Segment<double> fold_segment_d(const Segment<double>& g, const Q4<double>& q_l, const V3<double>& r_l,
                                      const Q4<double>& q_r) {
    const M3<double> L = rotmat(q_l), R = rotmat(q_r);
    return {rotate(L, g.p0) + r_l,       rotate(L, g.p1),      rotate(L, g.p2),      rotate(L, g.p3),
            qmul(qmul(q_l, g.q0), q_r), rotate_back(R, g.r1), rotate_back(R, g.r2), rotate_back(R, g.r3),
            g.inv_h};
}

enum class SampleKind {
    linear_pose,    ///< pose only, θ linear in s
    linear_motion,  ///< with derivatives: ω = r1, α = 0 exactly
    cubic_pose,
    cubic_motion,   ///< ω = J(θ)θ̇, α as above
};

/// χ_{body,(world)} at s on a segment (at u = s·inv_h), with the segment's positions
/// relative to `origin` (added last: r = origin + r(u), so a float trajectory far from the
/// world's origin keeps its digits until the final rounding): r, ṙ, r̈ as the derivatives
/// of r in t; q as above, with ω and α local (docs/notation.md):
///     ω = J(θ) θ'(u) · inv_h,   α = (J(θ) θ''(u) + rate term(θ, θ'(u))) · inv_h · inv_h
/// (the rate term is quadratic in θ̇ = θ'(u)·inv_h), stored as q̇ = ½ q ⊗ (0, ω),
/// q̈ = q ⊗ (−¼|ω|², ½ α) (kinematics.hpp). For the pose kinds only origin.p and rot.q
/// are set.
template <class M, SampleKind Kind, class S>
TFRAME_DETAIL_FORCE_INLINE MovingState<S> eval_segment(const Segment<S>& g, const S& s, const V3<S>& origin) {
    using T = typename M::Scalar;
    constexpr bool cubic = Kind == SampleKind::cubic_pose || Kind == SampleKind::cubic_motion;
    constexpr bool motion = Kind == SampleKind::linear_motion || Kind == SampleKind::cubic_motion;
    const S two(T(2)), three(T(3)), six(T(6));
    const S u = s * g.inv_h;
    MovingState<S> out;
    out.origin.p = origin + (g.p0 + u * (g.p1 + u * (g.p2 + u * g.p3)));
    const V3<S> th = cubic ? u * (g.r1 + u * (g.r2 + u * g.r3)) : u * g.r1;
    const So3Coeffs<S> c = so3_coeffs<M>(th);
    out.rot.q = qmul(g.q0, exp_quat(c, th));
    if constexpr (motion) {
        out.origin.v = g.inv_h * (g.p1 + u * (two * g.p2 + (three * u) * g.p3));
        out.origin.a = g.inv_h * (g.inv_h * (two * g.p2 + (six * u) * g.p3));
        V3<S> w, a;
        if constexpr (cubic) {
            const V3<S> thd = g.r1 + u * (two * g.r2 + (three * u) * g.r3);
            const V3<S> thdd = two * g.r2 + (six * u) * g.r3;
            w = g.inv_h * jacobian_apply(c, th, thd);
            a = g.inv_h * (g.inv_h * (jacobian_apply(c, th, thdd) + jacobian_rate_term(c, th, thd)));
        } else {
            const S zero(T(0));
            w = g.inv_h * g.r1;  // θ ∥ θ̇: J(θ)θ̇ = θ̇ and the rate term vanishes
            a = {zero, zero, zero};
        }
        out.rot.q_dt = rot_dt_from(out.rot.q, w);
        out.rot.q_dtdt = rot_dtdt_from(out.rot.q, w, a);
    }
    return out;
}

/// The scalar math policy (std:: functions, branches as ?:).
template <class T>
struct ScalarMath {
    using Scalar = T;
    static T sqrt(T x) { return std::sqrt(x); }
    static void sincos(T x, T& s, T& c) { s = std::sin(x), c = std::cos(x); }
    static bool less(T a, T b) { return a < b; }
    static T select(bool m, T a, T b) { return m ? a : b; }
    static bool all(bool m) { return m; }
};

// ---- construction-time helpers (double) ----

/// Log(q) of a unit quaternion: the rotation vector of angle in [0, π] (q and −q give
/// the same θ): θ = 2 atan2(|v|, |w|)/|v| · sign(w) v.
inline V3<double> log_quat_d(const Q4<double>& q) {
    const double sign = q.w < 0 ? -1.0 : 1.0;
    const V3<double> v{sign * q.x, sign * q.y, sign * q.z};
    const double n = std::sqrt(dot(v, v));
    const double f = n > 0 ? 2 * std::atan2(n, sign * q.w) / n : 2 / (sign * q.w);
    return f * v;
}

/// J⁻¹(θ) v = v + ½ θ×v + k₃ θ×(θ×v), k₃ = 1/x² − cot(x/2)/(2x) (series
/// 1/12 + x²/720 + x⁴/30240 + x⁶/1209600 below x = 0.1). For |θ| ≤ π (a logarithm).
inline V3<double> jacobian_inverse_apply_d(const V3<double>& th, const V3<double>& v) {
    const double x2 = dot(th, th), x = std::sqrt(x2);
    const double k3 = x < 0.1 ? 1.0 / 12 + x2 * (1.0 / 720 + x2 * (1.0 / 30240 + x2 / 1209600))
                              : 1 / x2 - std::cos(x / 2) / (2 * x * std::sin(x / 2));
    const V3<double> tv = cross(th, v);
    return v + 0.5 * tv + k3 * cross(th, tv);
}

}  // namespace tframe::detail::traj
