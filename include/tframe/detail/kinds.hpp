// tframe/detail/kinds.hpp - what kind of operand a type is (a point, a moving point, a
// frame or a moving frame; single or batch), by its number of scalar components: 3, 9,
// 7 or 21 (the batch layouts of docs/batch.md). Declares the batch templates without
// defining them, so that checked.hpp can classify its operands without the batch
// engine.
#pragma once

#include <cstddef>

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

namespace detail {

template <class T, std::size_t K>
class Expr;
template <class T>
class RigidPointsExpr;

template <class X>
struct BatchKind {
    static constexpr std::size_t k = 0;  // not a batch
    static constexpr bool expr = false;
};
template <class T, std::size_t K>
struct BatchKind<SoaRef<T, K>> {
    using scalar = T;
    static constexpr std::size_t k = K;
    static constexpr bool expr = false;
};
template <class T, std::size_t K>
struct BatchKind<Soa<T, K>> : BatchKind<SoaRef<T, K>> {};
template <class T, std::size_t K>
struct BatchKind<SoaView<T, K>> : BatchKind<SoaRef<T, K>> {};
template <class T, std::size_t K>
struct BatchKind<Expr<T, K>> : BatchKind<SoaRef<T, K>> {
    static constexpr bool expr = true;
};
template <class T>
struct BatchKind<RigidPointsExpr<T>> : BatchKind<Expr<T, 3>> {};

template <class X>
struct SingleKind {
    static constexpr int kind = 0;
};
template <class T>
struct SingleKind<Frame<T>> {
    using scalar = T;
    static constexpr int kind = 7;
};
template <class T>
struct SingleKind<MovingFrame<T>> {
    using scalar = T;
    static constexpr int kind = 21;
};
template <class T>
struct SingleKind<Eigen::Matrix<T, 3, 1>> {
    using scalar = T;
    static constexpr int kind = 3;
};
template <class T>
struct SingleKind<MovingPoint<T>> {
    using scalar = T;
    static constexpr int kind = 9;
};

/// 3, 9, 7 or 21 for a batch, batch expression or single value of that kind; else 0.
template <class X>
inline constexpr std::size_t kind_of = BatchKind<X>::k != 0 ? BatchKind<X>::k : std::size_t(SingleKind<X>::kind);
template <class X>
inline constexpr bool is_batch = BatchKind<X>::k != 0;

}  // namespace detail
}  // namespace tframe
