// tframe/batch/rigid_points.hpp - the small chain value of a point cloud through single
// frames (`pts >> f1 << f2 >> ...`): the points' arrays and the one pose the frames fold
// into (batch/fold.hpp) as they are appended.
#pragma once

#include <cstddef>

#include "tframe/batch/evaluate.hpp"
#include "tframe/batch/expr.hpp"
#include "tframe/batch/fold.hpp"
#include "tframe/batch/operand.hpp"
#include "tframe/batch/output_span.hpp"

namespace tframe {

/// `pts >> f`, `pts << f` for a batch of points and one frame (rigid, or moving: points
/// carry positions only), and the chains of single frames that continue it
/// (`pts >> f1 >> ... >> f8`). It is kept apart from BatchExpr because it is small (three
/// pointers, a size, a pose): returned by value from each (inlined) operator, it stays
/// in registers, where a BatchExpr is copied through memory (docs/performance.md,
/// "What moved the numbers": folding single frames). Anything else appended (a batch, an expression)
/// continues the chain as a BatchExpr.
template <class T>
class RigidPointsExpr {
public:
    static constexpr Kind kind = Kind::point;
    static constexpr bool is_points = true;
    static constexpr std::size_t K = components(kind);

    /// pts >> f, or pts << f when inverted.
    template <class U>
    TFRAME_DETAIL_FORCE_INLINE static RigidPointsExpr start(const SoaRef<U, K>& pts, const Frame<T>& f,
                                                              bool inverted) {
        const T* xyz[3] = {pts.component(0), pts.component(1), pts.component(2)};
        return {xyz, pts.size(), detail::fold_first(detail::pose(f), detail::lanes(f.rotmat()), inverted)};
    }
    /// This chain continued by >> f, or by << f when inverted.
    TFRAME_DETAIL_FORCE_INLINE RigidPointsExpr then(const Frame<T>& f, bool inverted) const {
        return {src_, n_, detail::fold(pose_, detail::pose(f), detail::lanes(f.rotmat()), inverted)};
    }

    std::size_t size() const { return n_; }
    /// The result in a new container.
    Points<T> eval() const { return Points<T>(*this); }
    /// Writes the result into out, which must have size() elements (the checks of
    /// BatchExpr::eval_into, without building one).
    template <std::size_t KO>
    void eval_into(SoaRef<T, KO>& out) const {
        static_assert(KO == K, "the result kind differs from the batch assigned to");
        if (out.size() != n_) detail::throw_size_mismatch("evaluation into a batch", out.size(), n_);
        const detail::Extent src = detail::extent_of(src_, K, n_);
        if (detail::OutputSpan<T, K>(out.components(), n_, out.extent()).overlaps(src_, K, src))
            detail::throw_bad_aliasing();
        if (n_ > 0)
            detail::run_transform_points(detail::rigid_transform(pose_).data(), src_, out.components(), n_,
                                         !src.meets(out.extent()));
    }
    /// The same chain as a general expression (to append batches or moving frames to).
    BatchExpr<T, K> expr() const { return BatchExpr<T, K>::from_points_through(src_, n_, pose_); }

private:
    TFRAME_DETAIL_FORCE_INLINE RigidPointsExpr(const T* const* xyz, std::size_t n, const detail::Pose<T>& p)
        : src_{xyz[0], xyz[1], xyz[2]}, n_(n), pose_(p) {}

    const T* src_[K];
    std::size_t n_;
    detail::Pose<T> pose_;
};

}  // namespace tframe
