// tframe/moving_point.hpp - MovingPoint<T>: a point with velocity and acceleration, and
// its transforms through frames (paper Eq. 5, 7, 10).
#pragma once

#include <ostream>

#include "tframe/detail/eigen_bridge.hpp"
#include "tframe/detail/validate.hpp"
#include "tframe/frame.hpp"
#include "tframe/moving_frame.hpp"
#include "tframe/types.hpp"

namespace tframe {

/// A point P moving in some frame a: pos(), vel() and acc() are P's position, velocity
/// and acceleration measured in a (from a's origin, derivatives taken in a) and
/// expressed in a coordinates — the same accessors as MovingFrame's origin. The
/// constructor and the setters check their arguments (std::invalid_argument naming a
/// value that is not finite), as the frames' do; from_parts, cast() and the operators'
/// results check nothing.
template <class T>
class MovingPoint {
public:
    using Scalar = T;

    MovingPoint() = default;
    explicit MovingPoint(const Vec3<T>& p, const Vec3<T>& v = Vec3<T>::Zero(), const Vec3<T>& a = Vec3<T>::Zero())
        : pos_(detail::checked_finite(p, "tframe::MovingPoint", "position")),
          vel_(detail::checked_finite(v, "tframe::MovingPoint", "velocity")),
          acc_(detail::checked_finite(a, "tframe::MovingPoint", "acceleration")) {}

    /// Position of P, measured from a's origin, in a.
    const Vec3<T>& pos() const { return pos_; }
    /// Velocity of P relative to a, in a.
    const Vec3<T>& vel() const { return vel_; }
    /// Acceleration of P relative to a, in a.
    const Vec3<T>& acc() const { return acc_; }
    void set_pos(const Vec3<T>& p) { pos_ = detail::checked_finite(p, "tframe::MovingPoint::set_pos", "position"); }
    void set_vel(const Vec3<T>& v) { vel_ = detail::checked_finite(v, "tframe::MovingPoint::set_vel", "velocity"); }
    void set_acc(const Vec3<T>& a) {
        acc_ = detail::checked_finite(a, "tframe::MovingPoint::set_acc", "acceleration");
    }

    /// Assembles a point without checks (for the operators and the batch containers).
    static MovingPoint from_parts(detail::Unchecked, const Vec3<T>& p, const Vec3<T>& v, const Vec3<T>& a) {
        MovingPoint m;
        m.pos_ = p, m.vel_ = v, m.acc_ = a;
        return m;
    }

    template <class U>
    MovingPoint<U> cast() const {
        return MovingPoint<U>::from_parts(detail::Unchecked{}, pos_.template cast<U>(), vel_.template cast<U>(),
                                          acc_.template cast<U>());
    }

private:
    Vec3<T> pos_ = Vec3<T>::Zero();
    Vec3<T> vel_ = Vec3<T>::Zero();
    Vec3<T> acc_ = Vec3<T>::Zero();
};

namespace detail {
template <class T>
inline PointState<T> lanes(const MovingPoint<T>& p) {
    return {lanes(p.pos()), lanes(p.vel()), lanes(p.acc())};
}
template <class T>
inline MovingPoint<T> eigen(const PointState<T>& p) {
    return MovingPoint<T>::from_parts(Unchecked{}, eigen(p.p), eigen(p.v), eigen(p.a));
}
}  // namespace detail

/// P moving in a >> χ_{a,(b)}: P's absolute position, velocity and acceleration in b,
/// expressed in b, with the transport, Coriolis and centripetal terms (Eq. 5, 7, 10).
template <class T>
MovingPoint<T> operator>>(const MovingPoint<T>& p_a, const MovingFrame<T>& ab) {
    using namespace detail;
    return eigen(moving_point_to_parent(lanes(p_a), state(ab), lanes(ab.rotmat())));
}
/// P moving in b << χ_{a,(b)}: P's position, velocity and acceleration relative to a,
/// expressed in a.
template <class T>
MovingPoint<T> operator<<(const MovingPoint<T>& p_b, const MovingFrame<T>& ab) {
    using namespace detail;
    return eigen(moving_point_to_local(lanes(p_b), state(ab), lanes(ab.rotmat())));
}
/// Through a frame at rest.
template <class T>
MovingPoint<T> operator>>(const MovingPoint<T>& p_a, const Frame<T>& ab) {
    return p_a >> MovingFrame<T>(ab);
}
template <class T>
MovingPoint<T> operator<<(const MovingPoint<T>& p_b, const Frame<T>& ab) {
    return p_b << MovingFrame<T>(ab);
}
template <class T>
MovingPoint<T>& operator>>=(MovingPoint<T>& p, const MovingFrame<T>& f) {
    return p = p >> f;
}
template <class T>
MovingPoint<T>& operator>>=(MovingPoint<T>& p, const Frame<T>& f) {
    return p = p >> f;
}
template <class T>
MovingPoint<T>& operator<<=(MovingPoint<T>& p, const MovingFrame<T>& f) {
    return p = p << f;
}
template <class T>
MovingPoint<T>& operator<<=(MovingPoint<T>& p, const Frame<T>& f) {
    return p = p << f;
}

/// Prints "MovingPoint{pos=(…), vel=(…), acc=(…)}".
template <class T>
std::ostream& operator<<(std::ostream& os, const MovingPoint<T>& p) {
    const auto v = [](const Vec3<T>& x) { return detail::VecText{double(x.x()), double(x.y()), double(x.z())}; };
    return os << "MovingPoint{pos=" << v(p.pos()) << ", vel=" << v(p.vel()) << ", acc=" << v(p.acc()) << '}';
}

}  // namespace tframe
