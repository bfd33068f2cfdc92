// tframe/batch/evaluate.hpp - evaluating a chain value (batch/expr.hpp): the checks
// (size, aliasing: batch/output_span.hpp), then one call into the kernels
// (detail/batch_kernels.hpp) with every operand as pointers.
#pragma once

#include <cstddef>

#include "tframe/batch/expr.hpp"
#include "tframe/batch/output_span.hpp"

namespace tframe {

template <class T, std::size_t K>
template <std::size_t KO>
bool BatchExpr<T, K>::check_aliasing(SoaRef<T, KO>& out) const {
    const detail::OutputSpan<T, KO> span(out.components(), n_, out.extent());
    bool bad = false, apart = true;
    const auto input = [&](const T* const* arrays, std::size_t count, const detail::Extent& e) {
        bad = bad || span.overlaps(arrays, count, e);
        apart = apart && !e.meets(out.extent());
    };
    if constexpr (is_points)
        if (!src_single_) input(src_ptr_, K, src_extent_);
    for (std::size_t s = 0; s < count_; ++s)
        if (!steps_[s].single) input(steps_[s].comp, components(steps_[s].kind), steps_[s].extent);
    if (bad) detail::throw_bad_aliasing();
    return apart;
}

template <class T, std::size_t K>
template <std::size_t KO>
void BatchExpr<T, K>::eval_into(SoaRef<T, KO>& out) const {
    static_assert(KO == K, "the result kind differs from the batch assigned to");
    if (out.size() != n_) detail::throw_size_mismatch("evaluation into a batch", out.size(), n_);
    const bool apart = check_aliasing(out);
    if (n_ == 0) return;
    T* const* o = out.components();
    detail::Operand<T> ops[kMaxSteps];
    for (std::size_t k = 0; k < count_; ++k) ops[k] = detail::to_operand(steps_[k]);
    const detail::Step<T> tail = tail_step();  // (ops[count_] points into it)
    if (has_tail_) ops[count_] = detail::to_operand(tail);
    const std::size_t count = count_ + (has_tail_ ? 1 : 0);
    if constexpr (is_points) {
        detail::Operand<T> src{};
        for (std::size_t k = 0; k < kSourceComponents; ++k) src.comp[k] = src_single_ ? &src_value_[k] : src_ptr_[k];
        src.broadcast = src_single_;
        src.index_mask = src_single_ ? 0 : ~std::size_t(0);
        if constexpr (kind == Kind::point)
            detail::run_chain_points(src, ops, count, o, n_, apart);
        else
            detail::run_chain_moving_points(src, ops, count, o, n_, apart);
    } else if constexpr (kind == Kind::frame) {
        detail::run_chain_frames(ops, count, o, n_, apart);
    } else {
        detail::run_chain_moving_frames(ops, count, o, n_, apart);
    }
}

}  // namespace tframe
