// tframe/detail/kinds.hpp - what kind of operand a type is (a point, a moving point, a
// frame or a moving frame; single or batch). A kind is named by the enum Kind; its value
// is the number of scalar components a batch of it holds (3, 9, 7 or 21, the layouts of
// docs/batch.md), which is also the K of the containers Soa<T, K>. Declares the batch
// templates without defining them, so that checked.hpp can classify its operands
// without the batch engine.
#pragma once

#include <cstddef>
#include <type_traits>

#include <Eigen/Core>

namespace tframe {

template <class T>
class Frame;
template <class T>
class MovingFrame;
template <class T>
class MovingPoint;
template <class T, std::size_t K>
class SoaRef;
template <class T, std::size_t K>
class Soa;
template <class T, std::size_t K>
class SoaView;
template <class T, std::size_t K>
class BatchExpr;
template <class T>
class RigidPointsExpr;

/// The four kinds of operand; the value is the number of scalar components of one element.
enum class Kind : std::size_t { point = 3, moving_point = 9, frame = 7, moving_frame = 21 };

/// Scalar components of one element of kind k (the K of Soa<T, K>).
constexpr std::size_t components(Kind k) { return static_cast<std::size_t>(k); }
constexpr bool is_frame_kind(Kind k) { return k == Kind::frame || k == Kind::moving_frame; }
constexpr bool is_moving_kind(Kind k) { return k == Kind::moving_point || k == Kind::moving_frame; }

namespace detail {

/// Whether K is the component count of a kind (3, 9, 7 or 21).
template <std::size_t K>
inline constexpr bool counts_a_kind = K == components(Kind::point) || K == components(Kind::moving_point) ||
                                      K == components(Kind::frame) || K == components(Kind::moving_frame);

/// The kind whose elements have K components.
template <std::size_t K>
    requires counts_a_kind<K>
inline constexpr Kind kind_with = static_cast<Kind>(K);

// The names the expressions had before they were public.
template <class T, std::size_t K>
using Expr = BatchExpr<T, K>;
template <class T>
using RigidPointsExpr = tframe::RigidPointsExpr<T>;

template <class X>
struct BatchKind {
    static constexpr std::size_t k = 0;  // not a batch
    static constexpr bool expr = false;
};
template <class T, std::size_t K>
struct BatchKind<SoaRef<T, K>> {
    using scalar = std::remove_const_t<T>;  // a read-only view's elements are T too
    static constexpr std::size_t k = K;
    static constexpr bool expr = false;
};
template <class T, std::size_t K>
struct BatchKind<Soa<T, K>> : BatchKind<SoaRef<T, K>> {};
template <class T, std::size_t K>
struct BatchKind<SoaView<T, K>> : BatchKind<SoaRef<T, K>> {};
template <class T, std::size_t K>
struct BatchKind<BatchExpr<T, K>> : BatchKind<SoaRef<T, K>> {
    static constexpr bool expr = true;
};
template <class T>
struct BatchKind<RigidPointsExpr<T>> : BatchKind<BatchExpr<T, 3>> {};

template <class X>
struct SingleKind {
    static constexpr std::size_t kind = 0;  // not a single value of a kind
};
template <class T>
struct SingleKind<Frame<T>> {
    using scalar = T;
    static constexpr std::size_t kind = components(Kind::frame);
};
template <class T>
struct SingleKind<MovingFrame<T>> {
    using scalar = T;
    static constexpr std::size_t kind = components(Kind::moving_frame);
};
template <class T>
struct SingleKind<Eigen::Matrix<T, 3, 1>> {
    using scalar = T;
    static constexpr std::size_t kind = components(Kind::point);
};
template <class T>
struct SingleKind<MovingPoint<T>> {
    using scalar = T;
    static constexpr std::size_t kind = components(Kind::moving_point);
};

/// 3, 9, 7 or 21 for a batch, batch expression or single value of that kind; else 0.
template <class X>
inline constexpr std::size_t kind_of = BatchKind<X>::k != 0 ? BatchKind<X>::k : SingleKind<X>::kind;
template <class X>
inline constexpr bool is_batch = BatchKind<X>::k != 0;

}  // namespace detail

/// What users hold in `auto e = pts >> f;`: a lazy batch expression (BatchExpr or
/// RigidPointsExpr). It has size(), eval() (a new container) and eval_into(out), and
/// is assigned to a container or a writable view of its result kind (docs/batch.md).
template <class E>
concept BatchExpression = detail::BatchKind<E>::expr;
}  // namespace tframe
