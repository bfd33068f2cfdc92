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

/// A point P moving in some frame a: pos, vel and acc are P's position, velocity and
/// acceleration measured in a (from a's origin, derivatives taken in a) and expressed
/// in a coordinates. The constructor checks its arguments (std::invalid_argument naming
/// a value that is not finite), as the frames' constructors do; the members themselves
/// are plain data, and from_parts, cast() and the operators' results check nothing.
template <class T>
struct MovingPoint {
    using Scalar = T;

    Vec3<T> pos = Vec3<T>::Zero();
    Vec3<T> vel = Vec3<T>::Zero();
    Vec3<T> acc = Vec3<T>::Zero();

    MovingPoint() = default;
    explicit MovingPoint(const Vec3<T>& p, const Vec3<T>& v = Vec3<T>::Zero(), const Vec3<T>& a = Vec3<T>::Zero())
        : pos(detail::checked_finite(p, "tframe::MovingPoint", "position")),
          vel(detail::checked_finite(v, "tframe::MovingPoint", "velocity")),
          acc(detail::checked_finite(a, "tframe::MovingPoint", "acceleration")) {}

    /// Assembles a point without checks (for the operators and the batch containers).
    static MovingPoint from_parts(detail::Unchecked, const Vec3<T>& p, const Vec3<T>& v, const Vec3<T>& a) {
        MovingPoint m;
        m.pos = p, m.vel = v, m.acc = a;
        return m;
    }

    template <class U>
    MovingPoint<U> cast() const {
        return MovingPoint<U>::from_parts(detail::Unchecked{}, pos.template cast<U>(), vel.template cast<U>(),
                                          acc.template cast<U>());
    }
};

namespace detail {
template <class T>
inline PointState<T> lanes(const MovingPoint<T>& p) {
    return {lanes(p.pos), lanes(p.vel), lanes(p.acc)};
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
    return os << "MovingPoint{pos=" << v(p.pos) << ", vel=" << v(p.vel) << ", acc=" << v(p.acc) << '}';
}

}  // namespace tframe
