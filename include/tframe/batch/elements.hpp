// tframe/batch/elements.hpp - one element of a structure-of-arrays batch read from and
// written to its component arrays: the layouts of detail/batch_kernels.hpp (`layout`)
// turned into the scalar types (Vec3, MovingPoint, Frame, MovingFrame).
#pragma once

#include <cstddef>

#include "tframe/detail/batch_kernels.hpp"
#include "tframe/detail/kinds.hpp"
#include "tframe/frame.hpp"
#include "tframe/moving_frame.hpp"
#include "tframe/moving_point.hpp"
#include "tframe/types.hpp"

namespace tframe::detail {

/// The scalar type one element of a K-component batch is.
template <class T, std::size_t K>
struct ElementOf;
template <class T>
struct ElementOf<T, components(Kind::point)> {
    using type = Vec3<T>;
};
template <class T>
struct ElementOf<T, components(Kind::moving_point)> {
    using type = MovingPoint<T>;
};
template <class T>
struct ElementOf<T, components(Kind::frame)> {
    using type = Frame<T>;
};
template <class T>
struct ElementOf<T, components(Kind::moving_frame)> {
    using type = MovingFrame<T>;
};

template <class T>
inline void put3(T* const* c, std::size_t i, const Vec3<T>& v) {
    c[0][i] = v.x(), c[1][i] = v.y(), c[2][i] = v.z();
}
template <class T>
inline void put4(T* const* c, std::size_t i, const Quat<T>& q) {
    c[0][i] = q.w(), c[1][i] = q.x(), c[2][i] = q.y(), c[3][i] = q.z();
}
template <class T>
inline Vec3<T> get3(const T* const* c, std::size_t i) {
    return {c[0][i], c[1][i], c[2][i]};
}
template <class T>
inline Quat<T> get4(const T* const* c, std::size_t i) {
    return {c[0][i], c[1][i], c[2][i], c[3][i]};
}

/// Writes element i of the arrays c (the layout of the value's kind).
template <class T>
inline void put(T* const* c, std::size_t i, const Vec3<T>& v) {
    put3(c, i, v);
}
template <class T>
inline void put(T* const* c, std::size_t i, const MovingPoint<T>& p) {
    put3(c, i, p.pos()), put3(c + 3, i, p.vel()), put3(c + 6, i, p.acc());
}
template <class T>
inline void put(T* const* c, std::size_t i, const Frame<T>& f) {
    put3(c + layout::pos, i, f.pos()), put4(c + layout::rot, i, f.rot());
}
template <class T>
inline void put(T* const* c, std::size_t i, const MovingFrame<T>& f) {
    put(c, i, f.frame());
    put3(c + layout::vel, i, f.vel()), put4(c + layout::rot_dt, i, f.rot_dt());
    put3(c + layout::acc, i, f.acc()), put4(c + layout::rot_dtdt, i, f.rot_dtdt());
}

/// Element i of the K arrays c, unchecked (the values were checked when they were stored).
template <class T, std::size_t K>
inline typename ElementOf<T, K>::type get(const T* const* c, std::size_t i) {
    constexpr Kind kind = kind_with<K>;
    if constexpr (kind == Kind::point) {
        return get3(c, i);
    } else if constexpr (kind == Kind::moving_point) {
        return MovingPoint<T>::from_parts(Unchecked{}, get3(c, i), get3(c + 3, i), get3(c + 6, i));
    } else if constexpr (kind == Kind::frame) {
        return Frame<T>::from_unit(get3(c + layout::pos, i), get4(c + layout::rot, i));
    } else {
        return MovingFrame<T>::from_parts(Unchecked{}, get<T, components(Kind::frame)>(c, i),
                                          get3(c + layout::vel, i), get4(c + layout::rot_dt, i),
                                          get3(c + layout::acc, i), get4(c + layout::rot_dtdt, i));
    }
}

/// The value a fresh container holds: zero points, identity frames at rest.
template <class T, std::size_t K>
inline T initial_component(std::size_t k) {
    return is_frame_kind(kind_with<K>) && k == layout::rot ? T(1) : T(0);
}

}  // namespace tframe::detail
