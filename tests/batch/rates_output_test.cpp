// The chain kernel's second output, the rates form (run_chain_moving_frames_rates,
// detail/batch_kernels.hpp): a chain whose result later chains read (a robot's parent
// link) also writes it as {r, q, ṙ, ω, r̈, α} (ω, α in the parent's axes), the form
// Operand::rates reads. Specification, in every position a chain can end (a single
// composition, a rates operand last or inside, a fixed frame first, alone, inverted):
// - the q̇, q̈ output is the plain chain's (run_chain_moving_frames), bit for bit;
// - the rates output is the rates form of that result, to rounding, and so is the rates
//   output written alone (the q̇ output null);
// - read back as a rates operand, it gives what the q̇ output gives as an operand;
// - the two slots the form leaves unused are never written (they keep their NaN).
// Every ISA path, 1 and 2 threads, float and double, sizes around the register widths,
// the kernel's block (1 KiB per array) and the dispatcher's parallel split.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "support/batch.hpp"
#include "support/rates.hpp"
#include "tframe/batch.hpp"
#include "tframe/detail/batch_kernels.hpp"

namespace tframe::test {
namespace {

using detail::layout::rot_dt;
using detail::layout::rot_dtdt;

template <class T>
class RatesOutput : public BatchTest<T> {};
TYPED_TEST_SUITE(RatesOutput, Scalars);

/// Whether every value of every component is the same bits.
template <class T>
::testing::AssertionResult identical(const SoaRef<T, 21>& got, const SoaRef<T, 21>& want) {
    for (std::size_t k = 0; k < 21; ++k)
        for (std::size_t i = 0; i < want.size(); ++i)
            if (std::memcmp(&got.component(k)[i], &want.component(k)[i], sizeof(T)) != 0)
                return ::testing::AssertionFailure() << "element " << i << " component " << k << ": got "
                                                     << got.component(k)[i] << ", want " << want.component(k)[i];
    return ::testing::AssertionSuccess();
}

/// A batch of n elements, every value NaN.
template <class T>
MovingFrameBatch<T> nans(std::size_t n) {
    MovingFrameBatch<T> b(n);
    for (std::size_t k = 0; k < 21; ++k)
        for (std::size_t i = 0; i < n; ++i) b.component(k)[i] = std::numeric_limits<T>::quiet_NaN();
    return b;
}

/// The two unused slots of a rates-form batch still NaN everywhere.
template <class T>
::testing::AssertionResult unused_untouched(const MovingFrameBatch<T>& r) {
    for (const std::size_t k : {rot_dt + 3, rot_dtdt + 3})
        for (std::size_t i = 0; i < r.size(); ++i)
            if (!std::isnan(r.component(k)[i]))
                return ::testing::AssertionFailure() << "unused component " << k << " written at element " << i;
    return ::testing::AssertionSuccess();
}

/// matches() over the 19 components the rates form uses (the unused two set to 0 in copies).
template <class T>
::testing::AssertionResult rates_match(const MovingFrameBatch<T>& got, const MovingFrameBatch<T>& want, double budget,
                                       const std::string& log) {
    MovingFrameBatch<T> g(got), w(want);
    for (const std::size_t k : {rot_dt + 3, rot_dtdt + 3})
        for (std::size_t i = 0; i < got.size(); ++i) g.component(k)[i] = w.component(k)[i] = T(0);
    return matches(g, w, budget, log);
}

/// The 42 output arrays of run_chain_moving_frames_rates: q̇ form (or null), rates form.
template <class T>
std::vector<T*> outputs(MovingFrameBatch<T>* qdot, MovingFrameBatch<T>& rates) {
    std::vector<T*> o(42, nullptr);
    for (std::size_t k = 0; k < 21; ++k) {
        if (qdot != nullptr) o[k] = qdot->component(k);
        o[21 + k] = rates.component(k);
    }
    return o;
}

TYPED_TEST(RatesOutput, GivesThePlainChainAndItsRatesForm) {
    using T = TypeParam;
    using B = MovingFrameBatch<T>;
    using Ops = std::vector<detail::Operand<T>>;
    const detail::Step<T> fixed = detail::step_of(detail::pose(this->rnd.frame()));
    std::vector<std::size_t> sizes = {0, 1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 127, 128, 129, 255, 256, 257, 1003, 4099};
    if (large_sizes()) sizes.push_back(20'011);  // several blocks per thread on 2 threads
    for (const std::size_t n : sizes) {
        SCOPED_TRACE("n = " + std::to_string(n));
        const B a = random_batch<T, 21>(this->rnd, n), b = random_batch<T, 21>(this->rnd, n);
        const B joint = random_batch<T, 21>(this->rnd, n);
        const B j = rates_form(joint);
        // Every way a chain can end: name, operations (for the budget), operands.
        struct Case {
            std::string name;
            std::size_t ops;
            Ops chain;
        };
        const Case cases[] = {
            {"a >> b (a single composition)", 1, {operand(a, false), operand(b, false)}},
            {"a << b", 1, {operand(a, false), operand(b, false, true)}},
            {"fixed >> a", 1, {detail::to_operand(fixed), operand(a, false)}},
            {"J >> b (J in rates form)", 1, {operand(j, true), operand(b, false)}},
            {"a >> J (a rates operand last)", 1, {operand(a, false), operand(j, true)}},
            {"a >> J >> b", 2, {operand(a, false), operand(j, true), operand(b, false)}},
            {"fixed >> J >> J >> J", 3, {detail::to_operand(fixed), operand(j, true), operand(j, true), operand(j, true)}},
            {"a << J", 1, {operand(a, false), operand(j, true, true)}},
            {"!J >> b", 2, {operand(j, true, true), operand(b, false)}},
            {"a alone", 0, {operand(a, false)}},
            {"!a alone", 1, {operand(a, false, true)}},
            {"J alone", 0, {operand(j, true)}},
        };
        for (const Case& c : cases) {
            SCOPED_TRACE(c.name);
            const double u = kUlpPerMovingOperation * double(std::max<std::size_t>(c.ops, 1));
            for_each_config([&](Isa) {
                B plain(n), got(n), rates = nans<T>(n), alone = nans<T>(n);
                detail::run_chain_moving_frames(c.chain.data(), c.chain.size(), plain.components(), n);
                const std::vector<T*> both = outputs(&got, rates), only = outputs<T>(nullptr, alone);
                detail::run_chain_moving_frames_rates(c.chain.data(), c.chain.size(), both.data(), n);
                detail::run_chain_moving_frames_rates(c.chain.data(), c.chain.size(), only.data(), n);
                EXPECT_TRUE(identical<T>(got, plain));
                EXPECT_TRUE(unused_untouched(rates));
                EXPECT_TRUE(unused_untouched(alone));
                const B want = rates_form(plain);
                EXPECT_TRUE(rates_match(rates, want, u, this->log("rates output: " + c.name)));
                EXPECT_TRUE(rates_match(alone, want, u, this->log("rates output alone: " + c.name)));
                // Read back by a later chain, as the robots read a parent. The q̇ operand's
                // reading converts q̈ to α, which loses digits when |ω|² is large
                // (docs/performance.md, "Robots and moving-frame chains"): twice the budget
                // of either reading (one float element in 20011, after 3 random joints: 1792
                // ulp against 1024).
                B later(n), later_qdot(n);
                const Ops next = {operand(b, false), operand(rates, true)}, next_qdot = {operand(b, false), operand(plain, false)};
                detail::run_chain_moving_frames(next.data(), next.size(), later.components(), n);
                detail::run_chain_moving_frames(next_qdot.data(), next_qdot.size(), later_qdot.components(), n);
                EXPECT_TRUE(matches(later, later_qdot, 2 * (u + kUlpPerMovingOperation), this->log("rates output read back: " + c.name)));
            });
        }
        if (n > 0) {  // the comparisons can fail: q̇, q̈ are not ω, α; one changed bit shows
            const B plain = a;
            B changed(a);
            changed.component(rot_dtdt + 1)[n - 1] = std::nextafter(changed.component(rot_dtdt + 1)[n - 1], T(10));
            EXPECT_FALSE(rates_match(plain, rates_form(plain), 1e6, "self-test"));
            EXPECT_FALSE(identical<T>(changed, plain));
            B written = nans<T>(n);
            written.component(rot_dt + 3)[n - 1] = T(0);
            EXPECT_FALSE(unused_untouched(written));
        }
    }
}

}  // namespace
}  // namespace tframe::test
