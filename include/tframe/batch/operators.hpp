// tframe/batch/operators.hpp - the operators on batches: which operands they take (the
// kinds of detail/kinds.hpp; at least one batch, one scalar type) and which chain value
// each builds (RigidPointsExpr or BatchExpr).
//
// Points:  pts >> f, pts << f for f a Frame, MovingFrame, FrameBatch, MovingFrameBatch or
//          frame expression (position only for Points; full kinematics for MovingPoints);
//          a single Vec3 / MovingPoint against a batch of frames broadcasts.
// Frames:  a >> b, a << b, !a with at least one batch; the result is moving when either
//          side is.
#pragma once

#include <cstddef>
#include <type_traits>
#include <utility>

#include "tframe/batch/evaluate.hpp"
#include "tframe/batch/expr.hpp"
#include "tframe/batch/rigid_points.hpp"

namespace tframe {

namespace detail {

template <class X>
struct ScalarOf {
    using type = typename SingleKind<X>::scalar;
};
template <class X>
    requires(BatchKind<X>::k != 0)
struct ScalarOf<X> {
    using type = typename BatchKind<X>::scalar;
};

template <class X>
concept FrameSide = kind_of<X> != 0 && is_frame_kind(Kind(kind_of<X>));
template <class X>
concept PointSide = kind_of<X> != 0 && !is_frame_kind(Kind(kind_of<X>));

/// Operands of a batch operator: at least one batch, the same scalar type.
template <class A, class B>
concept BatchPair = (is_batch<A> || is_batch<B>) && std::is_same_v<typename ScalarOf<A>::type, typename ScalarOf<B>::type>;

template <class P, class T>
inline BatchExpr<T, kind_of<P>> points_source(const P& p) {
    constexpr std::size_t K = kind_of<P>;
    if constexpr (std::is_same_v<P, RigidPointsExpr<T>>) return p.expr();
    else if constexpr (BatchKind<P>::expr) return p;
    else if constexpr (is_batch<P>) return BatchExpr<T, K>::from_points(p);
    else return BatchExpr<T, K>::from_point(p);
}

/// Points (positions only) and one frame: a RigidPointsExpr (started, or continued). A
/// moving frame moves positions as its pose does (p >> χ = p >> χ.frame(), as for one
/// point), so it folds in too.
template <class P, class F>
concept RigidPointsStep = (std::is_same_v<F, Frame<typename ScalarOf<P>::type>> ||
                           std::is_same_v<F, MovingFrame<typename ScalarOf<P>::type>>) &&
                          (std::is_same_v<P, RigidPointsExpr<typename ScalarOf<P>::type>> ||
                           (kind_of<P> == components(Kind::point) && is_batch<P> && !BatchKind<P>::expr));

template <class P, class F>
TFRAME_DETAIL_FORCE_INLINE RigidPointsExpr<typename ScalarOf<P>::type> rigid_points(const P& p, const F& f,
                                                                                    bool inverted) {
    using T = typename ScalarOf<P>::type;
    const Frame<T>& pose_of_f = [&]() -> const Frame<T>& {
        if constexpr (std::is_same_v<F, MovingFrame<T>>) return f.frame();
        else return f;
    }();
    if constexpr (std::is_same_v<P, RigidPointsExpr<T>>) return p.then(pose_of_f, inverted);
    else return RigidPointsExpr<T>::start(p, pose_of_f, inverted);
}

/// p >> f, or p << f when inverted (`op` names the operator in error messages).
template <class P, class F>
TFRAME_DETAIL_FORCE_INLINE auto points_through(const P& p, const F& f, bool inverted, const char* op) {
    if constexpr (RigidPointsStep<P, F>) {
        return rigid_points(p, f, inverted);
    } else {
        auto e = points_source<P, typename ScalarOf<P>::type>(p);
        e.append(f, inverted, op);
        return e;
    }
}

template <class A, class B, class T = typename ScalarOf<A>::type>
inline auto frames_chain(const A& a, bool invert_a, const B* b, bool invert_b, const char* op) {
    constexpr bool moving = kind_of<A> == components(Kind::moving_frame) ||
                            kind_of<B> == components(Kind::moving_frame);  // B = A for !a
    BatchExpr<T, components(moving ? Kind::moving_frame : Kind::frame)> e;
    e.append(a, invert_a, op);
    if (b != nullptr) e.append(*b, invert_b, op);
    return e;
}

}  // namespace detail

template <class P, class F>
    requires detail::PointSide<P> && detail::FrameSide<F> && detail::BatchPair<P, F>
TFRAME_DETAIL_FORCE_INLINE auto operator>>(const P& p, const F& f) {  // (inlined: see RigidPointsExpr)
    return detail::points_through(p, f, false, ">>");
}

template <class P, class F>
    requires detail::PointSide<P> && detail::FrameSide<F> && detail::BatchPair<P, F>
TFRAME_DETAIL_FORCE_INLINE auto operator<<(const P& p, const F& f) {  // (inlined: see RigidPointsExpr)
    return detail::points_through(p, f, true, "<<");
}

// A temporary expression is extended in place (`pts >> f1 >> f2`, `a >> b >> f`) rather
// than re-pushed step by step into a new one, whenever the result is of the same kind:
// always for points, and for frames unless a rigid chain meets a moving operand. (The
// result is then returned by value, a copy of its used steps.)
namespace detail {
template <class T, std::size_t K, class F>
concept ExtendsInPlace = FrameSide<F> && BatchPair<BatchExpr<T, K>, F> &&
                         (kind_with<K> != Kind::frame || kind_of<F> == components(Kind::frame));
}  // namespace detail

template <class T, std::size_t K, class F>
    requires detail::ExtendsInPlace<T, K, F>
BatchExpr<T, K> operator>>(BatchExpr<T, K>&& e, const F& f) {
    e.append(f, false, ">>");
    return std::move(e);
}
template <class T, std::size_t K, class F>
    requires detail::ExtendsInPlace<T, K, F>
BatchExpr<T, K> operator<<(BatchExpr<T, K>&& e, const F& f) {
    e.append(f, true, "<<");
    return std::move(e);
}

template <class A, class B>
    requires detail::FrameSide<A> && detail::FrameSide<B> && detail::BatchPair<A, B>
auto operator>>(const A& a, const B& b) {
    return detail::frames_chain(a, false, &b, false, ">>");
}

template <class A, class B>
    requires detail::FrameSide<A> && detail::FrameSide<B> && detail::BatchPair<A, B>
auto operator<<(const A& a, const B& b) {
    return detail::frames_chain(a, false, &b, true, "<<");
}

template <class A>
    requires detail::FrameSide<A> && detail::is_batch<A>
auto operator!(const A& a) {
    return detail::frames_chain<A, A>(a, true, nullptr, false, "!");
}

// A batch meeting a frame, a point or a batch of the other precision: one readable error
// instead of the overload set's (a single frame converts with f.cast<float>()).
namespace detail {
template <class A, class B>
concept MixedPrecision = kind_of<A> != 0 && kind_of<B> != 0 && (is_batch<A> || is_batch<B>) &&
                         !std::is_same_v<typename ScalarOf<A>::type, typename ScalarOf<B>::type>;
template <class A, class B>
inline constexpr bool mixed_precision = false;
}  // namespace detail

template <class A, class B>
    requires detail::MixedPrecision<A, B>
void operator>>(const A&, const B&) {
    static_assert(detail::mixed_precision<A, B>,
                  "tframe: the operands of a batch operator must have the same scalar type (float or double): "
                  "convert a single frame with f.cast<float>() or f.cast<double>()");
}
template <class A, class B>
    requires detail::MixedPrecision<A, B>
void operator<<(const A&, const B&) {
    static_assert(detail::mixed_precision<A, B>,
                  "tframe: the operands of a batch operator must have the same scalar type (float or double): "
                  "convert a single frame with f.cast<float>() or f.cast<double>()");
}

/// In place: x = x >> f, writing into x's storage (x and f may share storage exactly).
/// A read-only view is not a candidate.
template <class T, std::size_t K, class F>
    requires(detail::kind_of<F> != 0 && !std::is_const_v<T>)
SoaRef<T, K>& operator>>=(SoaRef<T, K>& x, const F& f) {
    (x >> f).eval_into(x);
    return x;
}
template <class T, std::size_t K, class F>
    requires(detail::kind_of<F> != 0 && !std::is_const_v<T>)
SoaRef<T, K>& operator<<=(SoaRef<T, K>& x, const F& f) {
    (x << f).eval_into(x);
    return x;
}

}  // namespace tframe
