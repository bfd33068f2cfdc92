// The group axioms (tests/support/group_axioms.hpp) for every kind of frame: Frame and
// MovingFrame, one at a time and in batches (on the active ISA path), over float and
// double, on random frames (positions ±2, rates ±3).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/group_axioms.hpp"
#include "support/random.hpp"
#include "tframe/batch.hpp"
#include "tframe/tframe.hpp"

namespace tframe::test {
namespace {

constexpr int kCases = 100;
constexpr std::size_t kBatch = 37;  // not a multiple of any register width

template <class T>
Frame<T> random_of(RandomFrames<T>& rnd, const Frame<T>*) {
    return rnd.frame();
}
template <class T>
MovingFrame<T> random_of(RandomFrames<T>& rnd, const MovingFrame<T>*) {
    return rnd.moving_frame();
}
template <class T, std::size_t K>
Soa<T, K> random_of(RandomFrames<T>& rnd, const Soa<T, K>*) {
    using E = typename Soa<T, K>::Element;
    std::vector<E> v;
    for (std::size_t i = 0; i < kBatch; ++i) v.push_back(random_of(rnd, static_cast<const E*>(nullptr)));
    return Soa<T, K>(v);
}

template <class G>
G identity_of() {
    if constexpr (requires { G(kBatch); }) return G(kBatch);
    else return G();
}

template <class G>
class GroupAxiomsOf : public ::testing::Test {};
using Groups = ::testing::Types<Frame<float>, Frame<double>, MovingFrame<float>, MovingFrame<double>, FrameBatch<float>,
                                FrameBatch<double>, MovingFrameBatch<float>, MovingFrameBatch<double>>;
TYPED_TEST_SUITE(GroupAxiomsOf, Groups);

TYPED_TEST(GroupAxiomsOf, HoldOnRandomFrames) {
    using G = TypeParam;
    using T = typename G::Scalar;
    RandomFrames<T> rnd;
    const GroupAxioms<G> axioms{identity_of<G>(), std::is_same_v<T, float> ? T(1e-4) : T(1e-12)};
    int commuting = 0;
    for (int i = 0; i < kCases; ++i) {
        const G a = random_of(rnd, static_cast<const G*>(nullptr));
        const G b = random_of(rnd, static_cast<const G*>(nullptr));
        const G c = random_of(rnd, static_cast<const G*>(nullptr));
        axioms.check(a, b, c, "case " + std::to_string(i));
        commuting += axioms.commutes(a, b);
    }
    EXPECT_EQ(commuting, 0) << "random frames do not commute; a check that finds they do cannot fail";
}

}  // namespace
}  // namespace tframe::test
