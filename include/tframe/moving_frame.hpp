// tframe/moving_frame.hpp - MovingFrame<T>: χ_{a,(b)} = {r, q, ṙ, ω, r̈, α}, a frame a
// moving relative to its parent b (paper §2), and the operators >>, ! and << on it.
#pragma once

#include <ostream>

#include "tframe/detail/eigen_bridge.hpp"
#include "tframe/detail/validate.hpp"
#include "tframe/frame.hpp"
#include "tframe/types.hpp"

namespace tframe {

namespace detail {
/// Tag for the unchecked factory functions the operators and batch containers use.
struct Unchecked {};
}  // namespace detail

/// Frame a moving relative to its parent b, χ_{a,(b)} = {r, q, ṙ, ω, r̈, α}.
///
/// All linear quantities are of a's origin, measured from b, expressed in b:
/// pos() = r, vel() = ṙ = dr/dt, acc() = r̈ = d²r/dt². The rotation q rotates
/// a-coordinates into b-coordinates. Angular velocity and acceleration are of a relative
/// to b: ang_vel_local() = ω expressed in a, ang_vel_parent() = A(q) ω expressed in b,
/// ang_acc_local() = α = dω_local/dt, ang_acc_parent() = A(q) α = dω_parent/dt.
/// Accelerations are classical (second time derivatives), not spatial.
///
/// As in the paper (§4), the frame stores q̇ and q̈ (rot_dt(), rot_dtdt()) rather than ω
/// and α; the getters evaluate Eq. 9 and 12. Invariants: |q| = 1, q̇ = ½ q ⊗ (0,ω),
/// q̈ = q̇ ⊗ q* ⊗ q̇ + ½ q ⊗ (0,α). The setters keep them: setting ω keeps α, setting α
/// keeps ω (so the order of the calls never matters), and set_rot keeps ω and α.
template <class T>
class MovingFrame {
public:
    using Scalar = T;

    /// The identity at rest.
    MovingFrame()
        : vel_(Vec3<T>::Zero()),
          acc_(Vec3<T>::Zero()),
          rot_dt_(0, 0, 0, 0),
          rot_dtdt_(0, 0, 0, 0) {}

    /// χ = {pos, rot, vel, ω_local, acc, α_local}. Throws std::invalid_argument if any
    /// vector is not finite, rot is zero or not finite, or the stored q̇, q̈ they give are
    /// not finite (|ω|² overflows); a non-unit rot is normalized.
    MovingFrame(const Vec3<T>& pos, const Quat<T>& rot, const Vec3<T>& vel = Vec3<T>::Zero(),
                const Vec3<T>& ang_vel_local = Vec3<T>::Zero(), const Vec3<T>& acc = Vec3<T>::Zero(),
                const Vec3<T>& ang_acc_local = Vec3<T>::Zero())
        : pose_(Frame<T>::from_unit(detail::checked_finite(pos, "tframe::MovingFrame", "position"),
                                    detail::checked_unit(rot, "tframe::MovingFrame"))),
          vel_(detail::checked_finite(vel, "tframe::MovingFrame", "velocity")),
          acc_(detail::checked_finite(acc, "tframe::MovingFrame", "acceleration")) {
        set_angular(detail::checked_finite(ang_vel_local, "tframe::MovingFrame", "angular velocity"),
                    detail::checked_finite(ang_acc_local, "tframe::MovingFrame", "angular acceleration"),
                    "tframe::MovingFrame");
    }

    /// The frame f, at rest.
    explicit MovingFrame(const Frame<T>& f) : MovingFrame() { pose_ = f; }

    /// Assembles a frame from parts already known to satisfy the invariants (no checks).
    /// For the operators and the batch containers.
    static MovingFrame from_parts(detail::Unchecked, const Frame<T>& pose, const Vec3<T>& vel,
                                  const Quat<T>& rot_dt, const Vec3<T>& acc, const Quat<T>& rot_dtdt) {
        MovingFrame f;
        f.pose_ = pose;
        f.vel_ = vel;
        f.rot_dt_ = rot_dt;
        f.acc_ = acc;
        f.rot_dtdt_ = rot_dtdt;
        return f;
    }

    /// Position and rotation only.
    const Frame<T>& frame() const { return pose_; }
    const Vec3<T>& pos() const { return pose_.pos(); }
    const Quat<T>& rot() const { return pose_.rot(); }
    const Mat3<T>& rotmat() const { return pose_.rotmat(); }
    /// ṙ, in parent coordinates.
    const Vec3<T>& vel() const { return vel_; }
    /// r̈, in parent coordinates.
    const Vec3<T>& acc() const { return acc_; }
    /// q̇
    const Quat<T>& rot_dt() const { return rot_dt_; }
    /// q̈
    const Quat<T>& rot_dtdt() const { return rot_dtdt_; }

    /// ω in local (a) coordinates: vec(2 q* q̇)   (Eq. 9)
    Vec3<T> ang_vel_local() const { return detail::eigen(detail::ang_vel_local(q(), detail::lanes(rot_dt_))); }
    /// ω in parent (b) coordinates: A(q) ω_local
    Vec3<T> ang_vel_parent() const { return detail::eigen(detail::ang_vel_parent(q(), detail::lanes(rot_dt_))); }
    /// α in local coordinates: vec(2 q̇* q̇ + 2 q* q̈)   (Eq. 12)
    Vec3<T> ang_acc_local() const { return detail::eigen(detail::ang_acc_local(q(), detail::lanes(rot_dtdt_))); }
    /// α in parent coordinates: A(q) α_local = d(ω_parent)/dt
    Vec3<T> ang_acc_parent() const { return detail::eigen(detail::ang_acc_parent(q(), detail::lanes(rot_dtdt_))); }

    void set_pos(const Vec3<T>& pos) {
        pose_ = Frame<T>::from_unit(detail::checked_finite(pos, "tframe::MovingFrame::set_pos", "position"), rot());
    }
    /// Changes q and keeps ω_local and α_local (q̇ and q̈ are recomputed). Normalizes rot.
    void set_rot(const Quat<T>& rot) {
        const Quat<T> unit = detail::checked_unit(rot, "tframe::MovingFrame::set_rot");
        const Vec3<T> w = ang_vel_local(), a = ang_acc_local();
        const detail::Rates<T> r = detail::rates_from(unit, w, a, "tframe::MovingFrame::set_rot");
        pose_ = Frame<T>::from_unit(pos(), unit);
        rot_dt_ = r.rot_dt, rot_dtdt_ = r.rot_dtdt;
    }
    void set_vel(const Vec3<T>& vel) { vel_ = detail::checked_finite(vel, "tframe::MovingFrame::set_vel", "velocity"); }
    void set_acc(const Vec3<T>& acc) { acc_ = detail::checked_finite(acc, "tframe::MovingFrame::set_acc", "acceleration"); }
    /// Keeps α.
    void set_ang_vel_local(const Vec3<T>& w) {
        constexpr const char* where = "tframe::MovingFrame::set_ang_vel_local";
        set_angular(detail::checked_finite(w, where, "angular velocity"), ang_acc_local(), where);
    }
    /// Keeps α.
    void set_ang_vel_parent(const Vec3<T>& w) {
        constexpr const char* where = "tframe::MovingFrame::set_ang_vel_parent";
        set_angular(rotmat().transpose() * detail::checked_finite(w, where, "angular velocity"), ang_acc_local(), where);
    }
    /// Keeps ω.
    void set_ang_acc_local(const Vec3<T>& a) {
        constexpr const char* where = "tframe::MovingFrame::set_ang_acc_local";
        set_angular(ang_vel_local(), detail::checked_finite(a, where, "angular acceleration"), where);
    }
    /// Keeps ω.
    void set_ang_acc_parent(const Vec3<T>& a) {
        constexpr const char* where = "tframe::MovingFrame::set_ang_acc_parent";
        set_angular(ang_vel_local(), rotmat().transpose() * detail::checked_finite(a, where, "angular acceleration"),
                    where);
    }
    /// Sets ω_local = vec(2 q* q̇) and keeps α. The component of q̇ along q (which would
    /// change |q|, not the rotation) is dropped, so the invariants hold.
    void set_rot_dt(const Quat<T>& rot_dt) {
        constexpr const char* where = "tframe::MovingFrame::set_rot_dt";
        set_angular(detail::eigen(detail::ang_vel_local(q(), detail::lanes(detail::checked_finite(rot_dt, where, "rot_dt")))),
                    ang_acc_local(), where);
    }
    /// Sets α_local = vec(2 q* q̈) and keeps ω (the part of q̈ fixed by ω is recomputed).
    void set_rot_dtdt(const Quat<T>& rot_dtdt) {
        constexpr const char* where = "tframe::MovingFrame::set_rot_dtdt";
        set_angular(ang_vel_local(),
                    detail::eigen(detail::ang_acc_local(q(), detail::lanes(detail::checked_finite(rot_dtdt, where, "rot_dtdt")))),
                    where);
    }

    /// The same frame in another floating-point type.
    template <class U>
    MovingFrame<U> cast() const {
        return MovingFrame<U>::from_parts(detail::Unchecked{}, pose_.template cast<U>(), vel_.template cast<U>(),
                                          rot_dt_.template cast<U>(), acc_.template cast<U>(),
                                          rot_dtdt_.template cast<U>());
    }

private:
    detail::Q4<T> q() const { return detail::lanes(pose_.rot()); }
    /// q̇, q̈ from ω_loc, α_loc; nothing changes when they are not finite (rates_from throws).
    void set_angular(const Vec3<T>& w_loc, const Vec3<T>& a_loc, const char* where) {
        const detail::Rates<T> r = detail::rates_from(rot(), w_loc, a_loc, where);
        rot_dt_ = r.rot_dt, rot_dtdt_ = r.rot_dtdt;
    }

    Frame<T> pose_;
    Vec3<T> vel_, acc_;
    Quat<T> rot_dt_, rot_dtdt_;
};

namespace detail {
template <class T>
inline MovingState<T> state(const MovingFrame<T>& f) {
    return {{lanes(f.pos()), lanes(f.vel()), lanes(f.acc())}, {lanes(f.rot()), lanes(f.rot_dt()), lanes(f.rot_dtdt())}};
}
template <class T>
inline MovingFrame<T> to_moving_frame(const MovingState<T>& s) {
    return MovingFrame<T>::from_parts(Unchecked{}, Frame<T>::from_unit(eigen(s.origin.p), eigen(s.rot.q)),
                                      eigen(s.origin.v), eigen(s.rot.q_dt), eigen(s.origin.a), eigen(s.rot.q_dtdt));
}
}  // namespace detail

/// χ_{a,(c)} = χ_{a,(b)} >> χ_{b,(c)}, with every velocity and acceleration term:
/// the origin of a goes through χ_{b,(c)} by Eq. 5, 7 and 10; q, q̇, q̈ by Eq. 6, 8, 11.
template <class T>
MovingFrame<T> operator>>(const MovingFrame<T>& ab, const MovingFrame<T>& bc) {
    using namespace detail;
    return to_moving_frame(compose(state(ab), state(bc), lanes(bc.rotmat())));
}

/// !χ_{a,(b)} = χ_{b,(a)} (Eq. 19–23): the origin of b seen from a, and q* with its
/// derivatives q̇*, q̈*.
template <class T>
MovingFrame<T> operator!(const MovingFrame<T>& ab) {
    using namespace detail;
    return to_moving_frame(invert(state(ab), lanes(ab.rotmat())));
}

/// χ_{a,(b)} = χ_{a,(c)} << χ_{b,(c)} (a and b children of the same c), equal to
/// χ_{a,(c)} >> !χ_{b,(c)} but computed directly, without building the inverse.
template <class T>
MovingFrame<T> operator<<(const MovingFrame<T>& ac, const MovingFrame<T>& bc) {
    using namespace detail;
    return to_moving_frame(relative(state(ac), state(bc), lanes(bc.rotmat())));
}

// Mixed Frame / MovingFrame expressions: a Frame is a MovingFrame at rest, and the
// result keeps every velocity and acceleration term.
template <class T>
MovingFrame<T> operator>>(const Frame<T>& ab, const MovingFrame<T>& bc) {
    return MovingFrame<T>(ab) >> bc;
}
template <class T>
MovingFrame<T> operator>>(const MovingFrame<T>& ab, const Frame<T>& bc) {
    return ab >> MovingFrame<T>(bc);
}
template <class T>
MovingFrame<T> operator<<(const Frame<T>& ac, const MovingFrame<T>& bc) {
    return MovingFrame<T>(ac) << bc;
}
template <class T>
MovingFrame<T> operator<<(const MovingFrame<T>& ac, const Frame<T>& bc) {
    return ac << MovingFrame<T>(bc);
}

/// A point given in a (fixed or at one instant), expressed in b: r + A(q) p (Eq. 5).
template <class D>
    requires Vec3Expression<D>
Vec3<typename D::Scalar> operator>>(const Eigen::MatrixBase<D>& p_a, const MovingFrame<typename D::Scalar>& ab) {
    return p_a >> ab.frame();
}
/// A point given in b, expressed in a: A(q)ᵀ (p − r).
template <class D>
    requires Vec3Expression<D>
Vec3<typename D::Scalar> operator<<(const Eigen::MatrixBase<D>& p_b, const MovingFrame<typename D::Scalar>& ab) {
    return p_b << ab.frame();
}

template <class T>
MovingFrame<T>& operator>>=(MovingFrame<T>& ab, const MovingFrame<T>& bc) {
    return ab = ab >> bc;
}
template <class T>
MovingFrame<T>& operator>>=(MovingFrame<T>& ab, const Frame<T>& bc) {
    return ab = ab >> bc;
}
template <class T>
MovingFrame<T>& operator<<=(MovingFrame<T>& ac, const MovingFrame<T>& bc) {
    return ac = ac << bc;
}
template <class T>
MovingFrame<T>& operator<<=(MovingFrame<T>& ac, const Frame<T>& bc) {
    return ac = ac << bc;
}
template <class T>
Vec3<T>& operator>>=(Vec3<T>& p, const MovingFrame<T>& f) {
    return p = p >> f;
}
template <class T>
Vec3<T>& operator<<=(Vec3<T>& p, const MovingFrame<T>& f) {
    return p = p << f;
}

/// Prints every component: pos, rot (w,x,y,z), vel, ang_vel_local, acc, ang_acc_local,
/// rot_dt and rot_dtdt, with the stream's precision.
template <class T>
std::ostream& operator<<(std::ostream& os, const MovingFrame<T>& f) {
    using detail::QuatText;
    using detail::VecText;
    const auto v = [](const Vec3<T>& x) { return VecText{double(x.x()), double(x.y()), double(x.z())}; };
    const auto q = [](const Quat<T>& x) { return QuatText{double(x.w()), double(x.x()), double(x.y()), double(x.z())}; };
    return os << "MovingFrame{pos=" << v(f.pos()) << ", rot=" << q(f.rot()) << ", vel=" << v(f.vel())
              << ", ang_vel_local=" << v(f.ang_vel_local()) << ", acc=" << v(f.acc())
              << ", ang_acc_local=" << v(f.ang_acc_local()) << ", rot_dt=" << q(f.rot_dt())
              << ", rot_dtdt=" << q(f.rot_dtdt()) << '}';
}

}  // namespace tframe
