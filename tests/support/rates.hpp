// Helpers of the tests of the rates form (Operand::rates, detail/batch_kernels.hpp): a
// batch of moving frames written in rates form, and a batch as an operand of the chain
// kernel.
#pragma once

#include <cstddef>
#include <limits>

#include "tframe/batch.hpp"
#include "tframe/detail/batch_kernels.hpp"

namespace tframe::test {

/// The frames of b in rates form: ω, α (parent axes) where q̇, q̈ were, NaN in the two
/// slots the form leaves unused (q̇'s and q̈'s fourth), so reading them would show.
template <class T>
MovingFrameBatch<T> rates_form(const MovingFrameBatch<T>& b) {
    using namespace detail::layout;
    MovingFrameBatch<T> r(b);
    for (std::size_t i = 0; i < b.size(); ++i) {
        const MovingFrame<T> f = b.get(i);
        const Vec3<T> w = f.ang_vel_parent(), a = f.ang_acc_parent();
        for (std::size_t k = 0; k < 3; ++k)
            r.component(rot_dt + k)[i] = w[Eigen::Index(k)], r.component(rot_dtdt + k)[i] = a[Eigen::Index(k)];
        r.component(rot_dt + 3)[i] = r.component(rot_dtdt + 3)[i] = std::numeric_limits<T>::quiet_NaN();
    }
    return r;
}

/// An operand of the chain kernel: a batch (rates form if `rates`), applied with << if
/// `inverted` (the first: its inverse).
template <class T>
detail::Operand<T> operand(const SoaRef<T, 21>& b, bool rates, bool inverted = false) {
    detail::Operand<T> op = detail::to_operand(detail::step_of(b));
    op.rates = rates;
    op.inverted = inverted;
    return op;
}

}  // namespace tframe::test
