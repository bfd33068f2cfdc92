// tframe/detail/kinematics.hpp - the one source of every formula of the T algebra.
//
// Every function here is templated on the lane type S: a plain float/double for the
// scalar classes (Frame, MovingFrame, MovingPoint), or an xsimd::batch for the batch
// kernels, which evaluate exactly these formulas on 4, 8 or 16 elements at once.
// This header therefore uses no Eigen and no xsimd: only +, -, * on S.
//
// Notation (docs/notation.md): a frame χ_{a,(b)} = {r, q, ṙ, q̇, r̈, q̈} is frame a
// relative to its parent b. r, ṙ, r̈ are the position, velocity and acceleration of
// a's origin measured from b and expressed in b coordinates; q rotates a-coordinates
// into b-coordinates (v_b = q ⊗ (0,v_a) ⊗ q* = R v_a); ω, α are the angular velocity
// and acceleration of a relative to b, "local" = expressed in a, "parent" = in b.
// Quaternions are w,x,y,z with Hamilton's product (i j = k).
#pragma once

// Private to the library (not for use outside tframe): forces a formula inline. In the batch
// kernels a call that returns a struct of 21 registers through memory costs more than the
// formula, and GCC otherwise declines to inline the larger ones.
#if defined(__GNUC__)
#define TFRAME_DETAIL_FORCE_INLINE inline __attribute__((always_inline))
#else
#define TFRAME_DETAIL_FORCE_INLINE inline
#endif

namespace tframe::detail {

template <class S>
struct V3 {
    S x, y, z;
};

template <class S>
struct Q4 {
    S w, x, y, z;
};

/// Row-major 3x3 matrix: m[row][col].
template <class S>
struct M3 {
    S m[3][3];
};

template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> operator+(const V3<S>& a, const V3<S>& b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> operator-(const V3<S>& a, const V3<S>& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> operator-(const V3<S>& a) {
    return {-a.x, -a.y, -a.z};
}
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> operator*(const S& s, const V3<S>& a) {
    return {s * a.x, s * a.y, s * a.z};
}
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> cross(const V3<S>& a, const V3<S>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class S>
TFRAME_DETAIL_FORCE_INLINE S dot(const V3<S>& a, const V3<S>& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <class S>
TFRAME_DETAIL_FORCE_INLINE Q4<S> operator+(const Q4<S>& a, const Q4<S>& b) {
    return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class S>
TFRAME_DETAIL_FORCE_INLINE Q4<S> operator*(const S& s, const Q4<S>& a) {
    return {s * a.w, s * a.x, s * a.y, s * a.z};
}
template <class S>
TFRAME_DETAIL_FORCE_INLINE Q4<S> conj(const Q4<S>& q) {
    return {q.w, -q.x, -q.y, -q.z};
}

/// Hamilton product a ⊗ b.
template <class S>
TFRAME_DETAIL_FORCE_INLINE Q4<S> qmul(const Q4<S>& a, const Q4<S>& b) {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

/// Vector part of a ⊗ b*.
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> vec_mul_conj(const Q4<S>& a, const Q4<S>& b) {
    return {a.x * b.w - a.w * b.x - a.y * b.z + a.z * b.y,
            a.y * b.w - a.w * b.y - a.z * b.x + a.x * b.z,
            a.z * b.w - a.w * b.z - a.x * b.y + a.y * b.x};
}

/// Vector part of a* ⊗ b.
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> vec_conj_mul(const Q4<S>& a, const Q4<S>& b) {
    return {a.w * b.x - a.x * b.w - a.y * b.z + a.z * b.y,
            a.w * b.y - a.y * b.w - a.z * b.x + a.x * b.z,
            a.w * b.z - a.z * b.w - a.x * b.y + a.y * b.x};
}

/// Rotation matrix A(q) of a unit quaternion (paper Eq. 5): A(q) v = vec(q ⊗ (0,v) ⊗ q*).
template <class S>
TFRAME_DETAIL_FORCE_INLINE M3<S> rotmat(const Q4<S>& q) {
    const S one(1.0f);
    const S two(2.0f);
    const S xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
    const S xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
    const S wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
    return {{{one - two * (yy + zz), two * (xy - wz), two * (xz + wy)},
             {two * (xy + wz), one - two * (xx + zz), two * (yz - wx)},
             {two * (xz - wy), two * (yz + wx), one - two * (xx + yy)}}};
}

/// Rᵀ
template <class S>
TFRAME_DETAIL_FORCE_INLINE M3<S> transpose(const M3<S>& R) {
    return {{{R.m[0][0], R.m[1][0], R.m[2][0]}, {R.m[0][1], R.m[1][1], R.m[2][1]}, {R.m[0][2], R.m[1][2], R.m[2][2]}}};
}

/// R v
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> rotate(const M3<S>& R, const V3<S>& v) {
    return {R.m[0][0] * v.x + R.m[0][1] * v.y + R.m[0][2] * v.z,
            R.m[1][0] * v.x + R.m[1][1] * v.y + R.m[1][2] * v.z,
            R.m[2][0] * v.x + R.m[2][1] * v.y + R.m[2][2] * v.z};
}

/// Rᵀ v
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> rotate_back(const M3<S>& R, const V3<S>& v) {
    return {R.m[0][0] * v.x + R.m[1][0] * v.y + R.m[2][0] * v.z,
            R.m[0][1] * v.x + R.m[1][1] * v.y + R.m[2][1] * v.z,
            R.m[0][2] * v.x + R.m[1][2] * v.y + R.m[2][2] * v.z};
}

// ---------------------------------------------------------------------------------
// Angular velocity and acceleration <-> quaternion derivatives.
// For a unit q: q̇ = ½ q ⊗ (0,ω_loc) = ½ (0,ω_par) ⊗ q, and the scalar parts of
// q* ⊗ q̇ and q̇* ⊗ q̇ are 0 and |q̇|², so only vector parts carry information.

/// ω_loc = vec(2 q* ⊗ q̇)   (paper Eq. 9)
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> ang_vel_local(const Q4<S>& q, const Q4<S>& q_dt) {
    const S two(2.0f);
    return two * vec_conj_mul(q, q_dt);
}

/// ω_par = vec(2 q̇ ⊗ q*) = R ω_loc
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> ang_vel_parent(const Q4<S>& q, const Q4<S>& q_dt) {
    const S two(2.0f);
    return two * vec_mul_conj(q_dt, q);
}

/// α_loc = vec(2 q̇* ⊗ q̇ + 2 q* ⊗ q̈) = vec(2 q* ⊗ q̈)   (paper Eq. 12; q̇* ⊗ q̇ is real)
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> ang_acc_local(const Q4<S>& q, const Q4<S>& q_dtdt) {
    const S two(2.0f);
    return two * vec_conj_mul(q, q_dtdt);
}

/// α_par = d(ω_par)/dt = vec(2 q̈ ⊗ q* + 2 q̇ ⊗ q̇*) = vec(2 q̈ ⊗ q*) = R α_loc
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> ang_acc_parent(const Q4<S>& q, const Q4<S>& q_dtdt) {
    const S two(2.0f);
    return two * vec_mul_conj(q_dtdt, q);
}

/// q̇ = ½ q ⊗ (0, ω_loc)   (inverse of Eq. 9)
template <class S>
TFRAME_DETAIL_FORCE_INLINE Q4<S> rot_dt_from(const Q4<S>& q, const V3<S>& w_loc) {
    const S half(0.5f);
    const S zero(0.0f);
    return half * qmul(q, Q4<S>{zero, w_loc.x, w_loc.y, w_loc.z});
}

/// q̈ = q̇ ⊗ q* ⊗ q̇ + ½ q ⊗ (0, α_loc) = q ⊗ (−¼|ω_loc|², ½ α_loc)   (inverse of Eq. 12)
template <class S>
TFRAME_DETAIL_FORCE_INLINE Q4<S> rot_dtdt_from(const Q4<S>& q, const V3<S>& w_loc, const V3<S>& a_loc) {
    const S half(0.5f);
    const S quarter(0.25f);
    return qmul(q, Q4<S>{-(quarter * dot(w_loc, w_loc)), half * a_loc.x, half * a_loc.y,
                         half * a_loc.z});
}

/// q̇ = ½ (0, ω_par) ⊗ q   (the parent form of the same relation)
template <class S>
TFRAME_DETAIL_FORCE_INLINE Q4<S> rot_dt_from_parent(const Q4<S>& q, const V3<S>& w_par) {
    const S half(0.5f);
    const S zero(0.0f);
    return half * qmul(Q4<S>{zero, w_par.x, w_par.y, w_par.z}, q);
}

/// q̈ = ½ (0, α_par) ⊗ q + ½ (0, ω_par) ⊗ q̇ = (−¼|ω_par|², ½ α_par) ⊗ q   (ω_par × ω_par = 0)
template <class S>
TFRAME_DETAIL_FORCE_INLINE Q4<S> rot_dtdt_from_parent(const Q4<S>& q, const V3<S>& w_par, const V3<S>& a_par) {
    const S half(0.5f);
    const S quarter(0.25f);
    return qmul(Q4<S>{-(quarter * dot(w_par, w_par)), half * a_par.x, half * a_par.y, half * a_par.z}, q);
}

// ---------------------------------------------------------------------------------
// States. A frame's pose is {r, q}; a moving frame adds {ṙ, q̇, r̈, q̈}. The rotation
// matrix R = rotmat(q) is passed alongside: the scalar classes cache it (paper §4), the
// batch kernels compute it once per element.

template <class S>
struct Pose {
    V3<S> r;
    Q4<S> q;
};

/// Position, velocity and acceleration of a point (or of a child frame's origin).
template <class S>
struct PointState {
    V3<S> p, v, a;
};

/// A rotation and its first two time derivatives.
template <class S>
struct RotationState {
    Q4<S> q, q_dt, q_dtdt;
};

/// A moving frame χ_{b,(c)}: the motion of its origin {r, ṙ, r̈} and of its rotation.
template <class S>
struct MovingState {
    PointState<S> origin;
    RotationState<S> rot;
};

/// A rotation in rates form: q with the angular velocity and acceleration ω, α of the
/// rotating frame, both expressed in the parent (ω_par, α_par). The same information as
/// a RotationState (q̇ = ½ (0,ω) ⊗ q, q̈ = (−¼|ω|², ½ α) ⊗ q for a unit q), with fewer
/// operations to compose (compose_rates): the form of a chain's running result in the
/// batch kernels.
template <class S>
struct RotationRates {
    Q4<S> q;
    V3<S> w, al;
};

/// A moving frame with its rotation in rates form (the running result of a chain).
template <class S>
struct MovingRates {
    PointState<S> origin;
    RotationRates<S> rot;
};

template <class S>
TFRAME_DETAIL_FORCE_INLINE RotationRates<S> rates(const RotationState<S>& r) {
    return {r.q, ang_vel_parent(r.q, r.q_dt), ang_acc_parent(r.q, r.q_dtdt)};
}
template <class S>
TFRAME_DETAIL_FORCE_INLINE MovingRates<S> rates(const MovingState<S>& f) {
    return {f.origin, rates(f.rot)};
}
template <class S>
TFRAME_DETAIL_FORCE_INLINE RotationState<S> derivatives(const RotationRates<S>& r) {
    return {r.q, rot_dt_from_parent(r.q, r.w), rot_dtdt_from_parent(r.q, r.w, r.al)};
}
template <class S>
TFRAME_DETAIL_FORCE_INLINE MovingState<S> derivatives(const MovingRates<S>& f) {
    return {f.origin, derivatives(f.rot)};
}

// ---------------------------------------------------------------------------------
// Points.

/// A point given in b coordinates, expressed in c: r + R p   (paper Eq. 5).
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> point_to_parent(const V3<S>& p, const V3<S>& r, const M3<S>& R) {
    return r + rotate(R, p);
}

/// A point given in c coordinates, expressed in b: Rᵀ (p − r)   (Eq. 5 solved for p).
template <class S>
TFRAME_DETAIL_FORCE_INLINE V3<S> point_to_local(const V3<S>& p, const V3<S>& r, const M3<S>& R) {
    return rotate_back(R, p - r);
}

/// A point moving in frame b (position, velocity, acceleration measured in b, expressed
/// in b), seen from c, where f = χ_{b,(c)} and R = rotmat(f.rot.q): the absolute
/// position, velocity and acceleration in c. These are the vector parts of the paper's
/// Eq. 4, 7 and 10:
///   d = R p
///   p_c = r + d
///   v_c = ṙ + ω×d + R v                           (Eq. 7: vec(2 q̇ p q*) = ω×d)
///   a_c = r̈ + α×d + ω×(ω×d) + 2 ω×(R v) + R a     (Eq. 10)
/// with ω, α the angular velocity and acceleration of b in c, expressed in c.
/// Here the frame is given as the motion of its origin o and its rotation's rates f.
template <class S>
TFRAME_DETAIL_FORCE_INLINE PointState<S> moving_point_to_parent(const PointState<S>& pt, const PointState<S>& o,
                                                                 const RotationRates<S>& f, const M3<S>& R) {
    const V3<S> d = rotate(R, pt.p);
    const V3<S> Rv = rotate(R, pt.v);
    const V3<S> wxd = cross(f.w, d);
    return {o.p + d, o.v + wxd + Rv, o.a + cross(f.al, d) + cross(f.w, wxd + Rv + Rv) + rotate(R, pt.a)};
}
template <class S>
TFRAME_DETAIL_FORCE_INLINE PointState<S> moving_point_to_parent(const PointState<S>& pt, const MovingState<S>& f, const M3<S>& R) {
    return moving_point_to_parent(pt, f.origin, rates(f.rot), R);
}

/// The inverse of moving_point_to_parent: a point moving in c, seen from b (relative
/// position, velocity and acceleration measured in b, expressed in b):
///   d = p − r,   v_rel = v − ṙ − ω×d,   a_rel = a − r̈ − α×d − ω×(ω×d) − 2 ω×v_rel
///   result = {Rᵀ d, Rᵀ v_rel, Rᵀ a_rel}
template <class S>
TFRAME_DETAIL_FORCE_INLINE PointState<S> moving_point_to_local(const PointState<S>& pt, const PointState<S>& o,
                                                                const RotationRates<S>& f, const M3<S>& R) {
    const V3<S> d = pt.p - o.p;
    const V3<S> wxd = cross(f.w, d);
    const V3<S> v_rel = pt.v - o.v - wxd;
    const V3<S> a_rel = pt.a - o.a - cross(f.al, d) - cross(f.w, wxd + v_rel + v_rel);
    return {rotate_back(R, d), rotate_back(R, v_rel), rotate_back(R, a_rel)};
}
template <class S>
TFRAME_DETAIL_FORCE_INLINE PointState<S> moving_point_to_local(const PointState<S>& pt, const MovingState<S>& f, const M3<S>& R) {
    return moving_point_to_local(pt, f.origin, rates(f.rot), R);
}

// ---------------------------------------------------------------------------------
// Rotation parts of composition, inverse and <<.

/// χ_{a,(c)} = χ_{a,(b)} >> χ_{b,(c)}: q_ac = q_bc ⊗ q_ab   (Eq. 6)
/// q̇_ac = q̇_bc ⊗ q_ab + q_bc ⊗ q̇_ab   (Eq. 8)
/// q̈_ac = q̈_bc ⊗ q_ab + 2 q̇_bc ⊗ q̇_ab + q_bc ⊗ q̈_ab   (Eq. 11)
template <class S>
TFRAME_DETAIL_FORCE_INLINE RotationState<S> compose_rotation(const RotationState<S>& ab, const RotationState<S>& bc) {
    const S two(2.0f);
    return {qmul(bc.q, ab.q), qmul(bc.q_dt, ab.q) + qmul(bc.q, ab.q_dt),
            qmul(bc.q_dtdt, ab.q) + two * qmul(bc.q_dt, ab.q_dt) + qmul(bc.q, ab.q_dtdt)};
}

/// The same composition in rates form, R = R_bc, all vectors in c:
///   q_ac = q_bc ⊗ q_ab   (Eq. 6)
///   ω_ac = ω_bc + R ω_ab
///   α_ac = α_bc + R α_ab + ω_bc × R ω_ab   (d/dt of ω_ac: Ṙ v = ω_bc × R v)
/// This is compose_rotation with q̇ = ½ (0,ω) ⊗ q and q̈ = (−¼|ω|², ½ α) ⊗ q substituted
/// (differentiate q_ac = q_bc ⊗ q_ab), in about 45 multiplications and additions against
/// about 100. It is the form of a chain's running result in the batch kernels, which
/// convert once at each end (src/kernels.hpp). A single composition keeps Eq. 8 and 11:
/// converting in (rates, ~30) and out (derivatives, ~38) would cost as much as it saves,
/// and recovering α from q̈ at every step loses digits when |ω|² is large (measured on
/// the Chrono 8-frame chain of tests/refdata_test.cpp composed pairwise in double: 2.5×
/// the error of Eq. 8 and 11 against long double).
template <class S>
TFRAME_DETAIL_FORCE_INLINE RotationRates<S> compose_rates(const RotationRates<S>& ab, const RotationRates<S>& bc, const M3<S>& R_bc) {
    const V3<S> Rw = rotate(R_bc, ab.w);
    return {qmul(bc.q, ab.q), bc.w + Rw, bc.al + rotate(R_bc, ab.al) + cross(bc.w, Rw)};
}

/// χ_{a,(b)} = χ_{a,(c)} << χ_{b,(c)} = χ_{a,(c)} >> !χ_{b,(c)}: q_ab = q_bc* ⊗ q_ac,
/// differentiated as a product (d/dt q* = q̇* for a unit q).
/// !χ_{a,(b)} = χ_{b,(a)}: q' = q*  (Eq. 20). For a unit q, Eq. 22 (−q* q̇ q*) equals q̇*,
/// and the second derivative of q* is q̈* (the paper's Eq. 23 carries a sign typo).
template <class S>
TFRAME_DETAIL_FORCE_INLINE RotationState<S> invert_rotation(const RotationState<S>& ab) {
    return {conj(ab.q), conj(ab.q_dt), conj(ab.q_dtdt)};
}

/// The rotation part of a << b: compose_rotation with the inverted rotation (the same
/// operations in the same order as building !b first, without storing it).
template <class S>
TFRAME_DETAIL_FORCE_INLINE RotationState<S> relative_rotation(const RotationState<S>& ac, const RotationState<S>& bc) {
    return compose_rotation(ac, invert_rotation(bc));
}

// ---------------------------------------------------------------------------------
// The three operations of the algebra, on poses and on moving frames. R is the rotation
// matrix of the right-hand operand (of the only operand for the inverse).

/// χ_{a,(c)} = χ_{a,(b)} >> χ_{b,(c)}: r_ac = r_bc + R_bc r_ab (Eq. 5), q_ac = q_bc q_ab (Eq. 6).
template <class S>
TFRAME_DETAIL_FORCE_INLINE Pose<S> compose(const Pose<S>& ab, const Pose<S>& bc, const M3<S>& R_bc) {
    return {point_to_parent(ab.r, bc.r, R_bc), qmul(bc.q, ab.q)};
}

/// χ_{a,(b)} = χ_{a,(c)} << χ_{b,(c)}: r_ab = R_bcᵀ (r_ac − r_bc), q_ab = q_bc* q_ac.
template <class S>
TFRAME_DETAIL_FORCE_INLINE Pose<S> relative(const Pose<S>& ac, const Pose<S>& bc, const M3<S>& R_bc) {
    return {point_to_local(ac.r, bc.r, R_bc), qmul(conj(bc.q), ac.q)};
}

/// !χ_{a,(b)} = χ_{b,(a)}: r' = −R_abᵀ r (Eq. 19), q' = q* (Eq. 20).
template <class S>
TFRAME_DETAIL_FORCE_INLINE Pose<S> invert(const Pose<S>& ab, const M3<S>& R_ab) {
    const S zero(0.0f);
    return {point_to_local(V3<S>{zero, zero, zero}, ab.r, R_ab), conj(ab.q)};
}

/// χ_{a,(c)} = χ_{a,(b)} >> χ_{b,(c)} with every velocity and acceleration term, the
/// running frame χ_{a,(b)} in rates form (a chain keeps its intermediates so): the
/// origin of a goes through χ_{b,(c)} by Eq. 5, 7 and 10; the rotation by compose_rates.
template <class S>
TFRAME_DETAIL_FORCE_INLINE MovingRates<S> compose(const MovingRates<S>& ab, const MovingState<S>& bc, const M3<S>& R_bc) {
    const RotationRates<S> f = rates(bc.rot);
    return {moving_point_to_parent(ab.origin, bc.origin, f, R_bc), compose_rates(ab.rot, f, R_bc)};
}

/// The same with χ_{b,(c)} in rates form too (a robot's joint frame is given so: ω = θ̇ R_o n).
template <class S>
TFRAME_DETAIL_FORCE_INLINE MovingRates<S> compose(const MovingRates<S>& ab, const MovingRates<S>& bc, const M3<S>& R_bc) {
    return {moving_point_to_parent(ab.origin, bc.origin, bc.rot, R_bc), compose_rates(ab.rot, bc.rot, R_bc)};
}

/// χ_{a,(b)} = χ_{a,(c)} << χ_{b,(c)} = χ_{a,(c)} >> !χ_{b,(c)}, χ_{a,(c)} in rates form:
/// the origin of a seen from b, and the rotation composed with the inverted one
/// (q_bc*, q̇_bc*, q̈_bc*, whose matrix is R_bcᵀ) without building !χ_{b,(c)}.
template <class S>
TFRAME_DETAIL_FORCE_INLINE MovingRates<S> relative(const MovingRates<S>& ac, const MovingState<S>& bc, const M3<S>& R_bc) {
    return {moving_point_to_local(ac.origin, bc.origin, rates(bc.rot), R_bc),
            compose_rates(ac.rot, rates(invert_rotation(bc.rot)), transpose(R_bc))};
}

/// χ_{a,(c)} = χ_{a,(b)} >> χ_{b,(c)} with every velocity and acceleration term: the
/// origin of a goes through χ_{b,(c)} by Eq. 5, 7 and 10; q, q̇, q̈ by Eq. 6, 8 and 11.
template <class S>
TFRAME_DETAIL_FORCE_INLINE MovingState<S> compose(const MovingState<S>& ab, const MovingState<S>& bc, const M3<S>& R_bc) {
    return {moving_point_to_parent(ab.origin, bc, R_bc), compose_rotation(ab.rot, bc.rot)};
}

/// χ_{a,(b)} = χ_{a,(c)} << χ_{b,(c)}: the origin of a seen from b, and q_bc* q_ac
/// differentiated as a product.
template <class S>
TFRAME_DETAIL_FORCE_INLINE MovingState<S> relative(const MovingState<S>& ac, const MovingState<S>& bc, const M3<S>& R_bc) {
    return {moving_point_to_local(ac.origin, bc, R_bc), relative_rotation(ac.rot, bc.rot)};
}

/// !χ_{a,(b)} = χ_{b,(a)} (Eq. 19–23): the motion of b's origin seen from a, and q*
/// with its derivatives q̇*, q̈*.
template <class S>
TFRAME_DETAIL_FORCE_INLINE MovingState<S> invert(const MovingState<S>& ab, const M3<S>& R_ab) {
    const S z(0.0f);
    return {moving_point_to_local(PointState<S>{{z, z, z}, {z, z, z}, {z, z, z}}, ab, R_ab), invert_rotation(ab.rot)};
}

}  // namespace tframe::detail
