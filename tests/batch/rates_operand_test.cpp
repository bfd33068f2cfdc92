// The rates form of a chain operand (Operand::rates, detail/batch_kernels.hpp): a moving
// frame given as {r, q, ṙ, ω, r̈, α} (ω, α relative to its parent, in the parent's axes)
// instead of {…, q̇, …, q̈}, as the robots give their joints to the chain kernel. In every
// position of a chain (first, inside, last, alone, inverted) it must give what the same
// frame in q̇, q̈ form gives, to rounding, and what the scalar algebra gives: every ISA
// path, 1 and 2 threads, float and double, sizes around the register widths and the
// kernel's block. The slots the rates form leaves unused (q̇'s and q̈'s fourth) hold NaN,
// so reading them would show.
#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "support/batch.hpp"
#include "tframe/batch.hpp"
#include "tframe/detail/batch_kernels.hpp"

namespace tframe::test {
namespace {

template <class T>
class RatesOperand : public BatchTest<T> {};
TYPED_TEST_SUITE(RatesOperand, Scalars);

/// The frames of b in rates form: ω, α (parent axes) where q̇, q̈ were, NaN in the rest.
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
detail::Operand<T> operand(const MovingFrameBatch<T>& b, bool rates, bool inverted = false) {
    detail::Operand<T> op = detail::to_operand(detail::step_of(b));
    op.rates = rates;
    op.inverted = inverted;
    return op;
}

TYPED_TEST(RatesOperand, ChainsGiveWhatTheSameFrameInQdotFormGives) {
    using T = TypeParam;
    const Frame<T> fixed = this->rnd.frame();
    const detail::Step<T> fixed_step = detail::step_of(detail::pose(fixed));
    std::vector<std::size_t> sizes = {0, 1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 127, 128, 129, 255, 256, 257, 1003};
    for (std::size_t n : sizes) {
        SCOPED_TRACE("n = " + std::to_string(n));
        const auto lhs = random_batch<T, 21>(this->rnd, n), rhs = random_batch<T, 21>(this->rnd, n);
        const auto joint = random_batch<T, 21>(this->rnd, n);
        const MovingFrameBatch<T> joint_rates = rates_form(joint);
        // The chains, each as the scalar algebra writes it and as operands (J marked by
        // `rates`: the q̇ form j or the rates form jr).
        struct Case {
            std::string name;
            std::size_t ops;  // operations, for the budget
            MovingFrame<T> (*scalar)(const MovingFrame<T>&, const MovingFrame<T>&, const MovingFrame<T>&,
                                     const Frame<T>&);
            std::vector<detail::Operand<T>> (*chain)(const MovingFrameBatch<T>&, bool, const MovingFrameBatch<T>&,
                                                    const MovingFrameBatch<T>&, const detail::Step<T>&);
        };
        using F = MovingFrame<T>;
        using B = MovingFrameBatch<T>;
        using Ops = std::vector<detail::Operand<T>>;
        const Case cases[] = {
            {"a >> J >> b", 2, [](const F& a, const F& J, const F& b, const Frame<T>&) { return a >> J >> b; },
             [](const B& J, bool r, const B& a, const B& b, const detail::Step<T>&) {
                 return Ops{operand(a, false), operand(J, r), operand(b, false)};
             }},
            {"J >> b", 1, [](const F&, const F& J, const F& b, const Frame<T>&) { return J >> b; },
             [](const B& J, bool r, const B&, const B& b, const detail::Step<T>&) {
                 return Ops{operand(J, r), operand(b, false)};
             }},
            {"c >> J >> J", 2, [](const F&, const F& J, const F&, const Frame<T>& c) { return MovingFrame<T>(c) >> J >> J; },
             [](const B& J, bool r, const B&, const B&, const detail::Step<T>& c) {
                 return Ops{detail::to_operand(c), operand(J, r), operand(J, r)};
             }},
            {"a << J", 1, [](const F& a, const F& J, const F&, const Frame<T>&) { return a << J; },
             [](const B& J, bool r, const B& a, const B&, const detail::Step<T>&) {
                 return Ops{operand(a, false), operand(J, r, true)};
             }},
            {"J alone", 0, [](const F&, const F& J, const F&, const Frame<T>&) { return J; },
             [](const B& J, bool r, const B&, const B&, const detail::Step<T>&) { return Ops{operand(J, r)}; }},
            {"!J >> b", 2, [](const F&, const F& J, const F& b, const Frame<T>&) { return !J >> b; },
             [](const B& J, bool r, const B&, const B& b, const detail::Step<T>&) {
                 return Ops{operand(J, r, true), operand(b, false)};
             }},
        };
        if (n > 0) {  // the comparison can fail: the rates form read as q̇, q̈ is wrong
            B misread(n), want(n);
            for (std::size_t i = 0; i < n; ++i) want.set(i, cases[0].scalar(lhs.get(i), joint.get(i), rhs.get(i), fixed));
            const Ops ops = cases[0].chain(joint_rates, false, lhs, rhs, fixed_step);
            detail::run_chain_moving_frames(ops.data(), ops.size(), misread.components(), n);
            EXPECT_FALSE(matches(misread, want, 1e6, "self-test"));
        }
        for (const Case& k : cases) {
            SCOPED_TRACE(k.name);
            B want(n);
            for (std::size_t i = 0; i < n; ++i) want.set(i, k.scalar(lhs.get(i), joint.get(i), rhs.get(i), fixed));
            for_each_config([&](Isa) {
                const double u = kUlpPerMovingOperation * double(std::max<std::size_t>(k.ops, 1));
                B got(n), qdot(n);
                const Ops with_rates = k.chain(joint_rates, true, lhs, rhs, fixed_step),
                          with_qdot = k.chain(joint, false, lhs, rhs, fixed_step);
                detail::run_chain_moving_frames(with_rates.data(), with_rates.size(), got.components(), n);
                detail::run_chain_moving_frames(with_qdot.data(), with_qdot.size(), qdot.components(), n);
                EXPECT_TRUE(matches(got, want, u, this->log("rates operand: " + k.name)));
                EXPECT_TRUE(matches(got, qdot, u, this->log("rates against q̇ operand: " + k.name)));
            });
        }
    }
}

}  // namespace
}  // namespace tframe::test
