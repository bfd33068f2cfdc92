// Batch expressions: single frames fold as they are appended (batch/fold.hpp), an
// expression holds its single frames by value and at most 16 operands, sizes are
// checked and the aliasing rule (batch/output_span.hpp) refuses before writing.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "support/batch.hpp"
#include "tframe/batch.hpp"

namespace tframe::test {
namespace {

template <class T>
class BatchExpressions : public BatchTest<T> {};
TYPED_TEST_SUITE(BatchExpressions, Scalars);

// ---- single frames fold as they are appended, mixed with batches and expressions ----

TYPED_TEST(BatchExpressions, SingleFramesFoldAnywhereInAChain) {
    using T = TypeParam;
    const Frame<T> f = this->rnd.frame(), g = this->rnd.frame(), h = this->rnd.frame();
    const MovingFrame<T> mf = this->rnd.moving_frame();
    for (std::size_t n : {std::size_t(1), std::size_t(37), std::size_t(1003)}) {
        SCOPED_TRACE("n = " + std::to_string(n));
        const auto pts = random_batch<T, 3>(this->rnd, n);
        const auto fb = random_batch<T, 7>(this->rnd, n);
        const auto mfb = random_batch<T, 21>(this->rnd, n);
        Points<T> w1(n), w2(n), w3(n), w7(n), w10(n), w11(n), w12(n);
        FrameBatch<T> w4(n), w5(n), w8(n), w9(n);
        MovingFrameBatch<T> w6(n);
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3<T> p = pts.get(i);
            const Frame<T> b = fb.get(i);
            w1.set(i, p >> f >> mf >> g << h);  // rigid, then moving, then rigid again
            w2.set(i, p >> (b >> f >> g));      // an expression ending in single frames
            w3.set(i, p << (b >> f << g));      // ... applied inverted
            w4.set(i, b >> f << g >> h);
            w5.set(i, !(b >> f));
            w6.set(i, b >> f >> mfb.get(i));  // a rigid chain meets a moving batch
            w7.set(i, p >> f << (b >> g));      // a tail, then an inverted expression ending in one
            w8.set(i, b >> f >> b >> f);        // an expression appended to itself
            w9.set(i, b >> f << f << b);
            w10.set(i, p >> f << g >> b);           // rigid frames, then a batch
            w11.set(i, p << f >> mfb.get(i) >> g);  // a rigid frame, then a moving batch
            w12.set(i, p << mf >> f);
        }
        for_each_config([&](Isa) {
            const double u = kUlpPerOperation;
            Points<T> out = pts >> f >> mf >> g << h;
            EXPECT_TRUE(matches(out, w1, 4 * kUlpPerMovingOperation, this->log("pts >> f >> mf >> g << h")));
            out = pts >> (fb >> f >> g);
            EXPECT_TRUE(matches(out, w2, 3 * u, this->log("pts >> (frames >> f >> g)")));
            out = pts << (fb >> f << g);
            EXPECT_TRUE(matches(out, w3, 3 * u, this->log("pts << (frames >> f << g)")));
            FrameBatch<T> frames = fb >> f << g >> h;
            EXPECT_TRUE(matches(frames, w4, 3 * u, this->log("frames >> f << g >> h")));
            frames = !(fb >> f);
            EXPECT_TRUE(matches(frames, w5, 2 * u, this->log("!(frames >> f)")));
            const MovingFrameBatch<T> moving = fb >> f >> mfb;
            EXPECT_TRUE(matches(moving, w6, 2 * kUlpPerMovingOperation, this->log("frames >> f >> moving frames")));
            out = pts >> f << (fb >> g);
            EXPECT_TRUE(matches(out, w7, 3 * u, this->log("pts >> f << (frames >> g)")));
            auto e = fb >> f;
            frames = std::move(e) >> e;  // e is read while it is extended
            EXPECT_TRUE(matches(frames, w8, 4 * u, this->log("e >> e")));
            auto e2 = fb >> f;
            frames = std::move(e2) << e2;
            EXPECT_TRUE(matches(frames, w9, 4 * u, this->log("e << e")));
            out = pts >> f << g >> fb;
            EXPECT_TRUE(matches(out, w10, 3 * u, this->log("pts >> f << g >> frames")));
            out = pts << f >> mfb >> g;
            EXPECT_TRUE(matches(out, w11, 3 * kUlpPerMovingOperation, this->log("pts << f >> moving frames >> g")));
            // A moving frame acts on positions by its pose, first or later, >> or <<,
            // in place and into a view.
            out = pts << mf >> f;
            EXPECT_TRUE(matches(out, w12, 2 * u, this->log("pts << mf >> f")));
            Points<T> inplace(pts);
            inplace <<= mf;
            inplace >>= mf;
            EXPECT_TRUE(matches(inplace, pts, 2 * u, this->log("(pts <<= mf) >>= mf")));
            Points<T> storage(n);
            PointsView<T> view(storage);
            view = pts << mf >> f;
            EXPECT_TRUE(matches(view, w12, 2 * u, this->log("view = pts << mf >> f")));
        });
        // A batch of another size appended to the small expression is refused, naming both.
        const auto other = random_batch<T, 7>(this->rnd, n + 1);
        try {
            (void)(pts >> f << g >> other);
            ADD_FAILURE() << "a batch of another size was accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("(" + std::to_string(n) + " and " + std::to_string(n + 1) + ")"),
                      std::string::npos)
                << e.what();
        }
    }
}

TYPED_TEST(BatchExpressions, AnExpressionHoldsItsSingleFramesByValue) {
    using T = TypeParam;
    const auto pts = random_batch<T, 3>(this->rnd, 37);
    const auto mpts = random_batch<T, 9>(this->rnd, 37);
    const Frame<T> f = this->rnd.frame(), g = this->rnd.frame();
    const MovingFrame<T> mf = this->rnd.moving_frame();
    // The frames are temporaries of make(), gone when the expressions are evaluated:
    // the sanitizer stage reports any read of them, and the stack they lived on is
    // overwritten before the evaluation, so a plain build would see wrong values too.
    const auto copy = [](const auto& x) { return std::decay_t<decltype(x)>(x); };
    const auto make = [&] { return std::pair(pts >> copy(f) << copy(mf) >> copy(g), mpts >> copy(mf) >> copy(f)); };
    const auto [rigid, moving] = make();
    [] {
        volatile unsigned char junk[8192];
        for (auto& c : junk) c = 0xA5;
    }();
    Points<T> want_rigid(37);
    MovingPoints<T> want_moving(37);
    for (std::size_t i = 0; i < 37; ++i) {
        want_rigid.set(i, pts.get(i) >> f << mf >> g);
        want_moving.set(i, mpts.get(i) >> mf >> f);
    }
    EXPECT_TRUE(matches(rigid.eval(), want_rigid, 3 * kUlpPerOperation, this->log("kept pts >> f << mf >> g")));
    EXPECT_TRUE(matches(moving.eval(), want_moving, 2 * kUlpPerMovingOperation, this->log("kept mpts >> mf >> f")));
    // A cloud through single frames (positions only: a moving frame acts by its pose)
    // stays the small expression that folds them in registers (bench/: chain8); anything
    // else appended continues as a general one.
    static_assert(std::is_same_v<std::decay_t<decltype(rigid)>, detail::RigidPointsExpr<T>>);
    static_assert(std::is_same_v<decltype(rigid >> FrameBatch<T>(1)), detail::Expr<T, 3>>);
    static_assert(std::is_same_v<std::decay_t<decltype(moving)>, detail::Expr<T, 9>>);
}

TYPED_TEST(BatchExpressions, AChainHoldsAtMostSixteenOperands) {
    using T = TypeParam;
    const auto pts = random_batch<T, 3>(this->rnd, 5);
    const auto fb = random_batch<T, 7>(this->rnd, 5);
    const Frame<T> f = this->rnd.frame();
    const auto chain15 = pts >> fb >> fb >> fb >> fb >> fb >> fb >> fb >> fb >> fb >> fb >> fb >> fb >> fb >> fb >> fb;
    Points<T> want(5);
    for (std::size_t i = 0; i < 5; ++i) {
        Vec3<T> p = pts.get(i);
        for (int k = 0; k < 15; ++k) p = p >> fb.get(i);
        want.set(i, p >> f >> f);
    }
    const Points<T> out = chain15 >> f >> f;  // 16 operands: the two frames fold into one
    EXPECT_TRUE(matches(out, want, 17 * kUlpPerOperation, this->log("16-operand chain")));
    try {
        (void)(chain15 >> f >> fb);
        ADD_FAILURE() << "a 17th operand was accepted";
    } catch (const std::length_error& e) {
        EXPECT_NE(std::string(e.what()).find("at most 16 operands"), std::string::npos) << e.what();
    }
    EXPECT_THROW((void)(chain15 >> fb >> f), std::length_error);
    // However many single frames follow, they fold into the 16th operand.
    const Frame<T> g = this->rnd.frame();
    Points<T> want_many(5);
    for (std::size_t i = 0; i < 5; ++i) want_many.set(i, Vec3<T>(want.get(i)) << f << g >> f >> g << f);
    const Points<T> many = chain15 >> f >> f << f << g >> f >> g << f;
    EXPECT_TRUE(matches(many, want_many, 24 * kUlpPerOperation, this->log("15 batches and 7 frames")));
}

TYPED_TEST(BatchExpressions, MismatchedSizesThrowNamingBothAndWriteNothing) {
    using T = TypeParam;
    const auto a = random_batch<T, 7>(this->rnd, 10), b = random_batch<T, 7>(this->rnd, 11);
    const auto pts = random_batch<T, 3>(this->rnd, 10);
    try {
        (void)(a >> b);
        ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("batch sizes differ (10 and 11)"), std::string::npos) << e.what();
    }
    EXPECT_THROW((void)(pts >> b), std::invalid_argument);
    EXPECT_THROW((void)(a << b), std::invalid_argument);
    // Assigning to a view of the wrong size: nothing is written.
    Points<T> small(9);
    const Points<T> before(small);
    PointsView<T> v(small);
    EXPECT_THROW(v = pts >> a, std::invalid_argument);
    EXPECT_TRUE(matches(small, before, 0, "untouched"));
    // A container of the wrong size is resized instead.
    Points<T> other(3);
    other = pts >> a;
    EXPECT_EQ(other.size(), 10u);
    // outer: the output size must be M·N.
    Points<T> wrong(5);
    EXPECT_THROW(outer(a, pts, wrong), std::invalid_argument);
}

TYPED_TEST(BatchExpressions, PartialOverlapIsRejected) {
    using T = TypeParam;
    Points<T> p = random_batch<T, 3>(this->rnd, 40);
    const Points<T> before(p);
    auto shifted = view_points(p.component(0) + 1, p.component(1) + 1, p.component(2) + 1, 39);
    auto head = view_points(p.component(0), p.component(1), p.component(2), 39);
    EXPECT_THROW(shifted = head >> this->rnd.frame(), std::invalid_argument);
    EXPECT_TRUE(matches(p, before, 0, "untouched"));
}

TEST(BatchBroadcast, ASinglePointBroadcastsAgainstBatches) {
    RandomFrames<double> rnd;
    const auto fb = random_batch<double, 7>(rnd, 37);
    const auto mfb = random_batch<double, 21>(rnd, 37);
    const Vec3<double> p = rnd.vec(1);
    const MovingPoint<double> mp = rnd.moving_point();
    const Points<double> a = p >> fb;
    const MovingPoints<double> b = mp >> mfb;
    for (std::size_t i = 0; i < 37; ++i) {
        EXPECT_TRUE(approx_equal(a.get(i), Vec3<double>(p >> fb.get(i)), 1e-12));
        EXPECT_TRUE(approx_equal(b.get(i), mp >> mfb.get(i), 1e-12));
    }
}

TEST(BatchAssignment, AnExpressionOfAnotherSizeMayReadItsTarget) {
    RandomFrames<float> rnd;
    Points<float> p = random_batch<float, 3>(rnd, 100);
    const Points<float> before(p);
    const Frame<float> f = rnd.frame();
    auto head = view_points(p.component(0), p.component(1), p.component(2), 10);
    p = head >> f;  // reads p's old storage while p gets new storage
    ASSERT_EQ(p.size(), 10u);
    for (std::size_t i = 0; i < 10; ++i) EXPECT_TRUE(approx_equal(p.get(i), Vec3<float>(before.get(i) >> f), 1e-5f));
}

TEST(BatchAliasing, AnOutputArrayAliasingAnotherComponentIsRejected) {
    RandomFrames<float> rnd;
    Points<float> p = random_batch<float, 3>(rnd, 50);
    const Points<float> before(p);
    SoaView<float, 3> v({p.component(0), p.component(0), p.component(2)}, 50);
    EXPECT_THROW(v >>= rnd.frame(), std::invalid_argument);
    SoaView<float, 3> swapped({p.component(1), p.component(0), p.component(2)}, 50);
    EXPECT_THROW(swapped = PointsView<float>(p), std::invalid_argument);
    EXPECT_TRUE(matches(p, before, 0, "untouched"));
}

// ---- the aliasing rule's first comparison: the address ranges of whole batches ----
//
// The check compares an input batch's whole address range with the output's first, and
// looks at the arrays one by one only when the ranges meet (batch/output_span.hpp,
// Extent). These cases sit on the edges of that first comparison; each must give the
// answer of the array-by-array rule.

/// One buffer holding frame batches as K×n rows at chosen element offsets, so that
/// their arrays can touch, overlap or interleave.
template <class T>
struct FrameMemory {
    static constexpr std::size_t K = components(Kind::frame);
    std::size_t n;
    std::vector<T> mem;
    FrameMemory(RandomFrames<T>& rnd, std::size_t n_, std::size_t elements) : n(n_), mem(elements) {
        for (std::size_t e = 0; e + K * n <= elements; e += K * n) {
            const auto b = random_batch<T, K>(rnd, n);
            for (std::size_t k = 0; k < K; ++k) std::copy_n(b.component(k), n, mem.begin() + std::ptrdiff_t(e + k * n));
        }
    }
    /// The batch whose array k starts at element first + k·step.
    FrameBatchView<T> at(std::size_t first, std::size_t step = 0) {
        std::array<T*, K> arrays;
        for (std::size_t k = 0; k < K; ++k) arrays[k] = mem.data() + first + k * (step == 0 ? n : step);
        return FrameBatchView<T>(arrays, n);
    }
};

TYPED_TEST(BatchExpressions, TheAliasingRuleGivesTheSameAnswersAtTheEdgesOfTheAddressRanges) {
    using T = TypeParam;
    constexpr std::size_t K = components(Kind::frame);
    const std::size_t n = 37;
    FrameMemory<T> m(this->rnd, n, 6 * K * n);
    // Whether c = a >> b writes c as the rule says: when allowed, exactly what a fresh
    // container gets; when refused, with the rule's message and nothing written.
    const auto expect = [&](FrameBatchView<T> c, FrameBatchView<T> a, FrameBatchView<T> b, bool allowed,
                            const char* what) {
        SCOPED_TRACE(what);
        const FrameBatch<T> want = a >> b;
        const std::vector<T> before = m.mem;
        if (allowed) {
            c = a >> b;
            EXPECT_TRUE(matches(c, want, 0, what));
            return;
        }
        try {
            c = a >> b;
            ADD_FAILURE() << "not refused";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("overlaps an input other than exactly, component for component"),
                      std::string::npos)
                << e.what();
        }
        EXPECT_TRUE(m.mem == before) << "written although refused";
    };
    const std::size_t row = K * n;  // one batch's rows
    const auto b = m.at(5 * row);
    // Ranges that touch but do not overlap: c right after a, or right before it.
    expect(m.at(row), m.at(0), b, true, "c starts where a ends");
    expect(m.at(0), m.at(row), b, true, "c ends where a starts");
    // Ranges that overlap by one element: refused.
    expect(m.at(row - 1), m.at(0), b, false, "c's first element is a's last");
    expect(m.at(1), m.at(row), b, false, "c's last element is a's first");
    // Ranges that meet, arrays that do not: a's arrays on even rows, c's on odd ones.
    expect(m.at(2 * row + n, 2 * n), m.at(2 * row, 2 * n), b, true, "interleaved arrays");
    // Interleaved, one element too close: c's array k ends inside a's array k + 1.
    expect(m.at(2 * row + n + 1, 2 * n), m.at(2 * row, 2 * n), b, false, "interleaved, one element over");
    // One component shared exactly (the same array as the same component): allowed; as
    // another component: refused.
    auto shared = m.at(3 * row);
    std::array<T*, K> arrays;
    for (std::size_t k = 0; k < K; ++k) arrays[k] = shared.component(k);
    arrays[3] = m.at(0).component(3);
    expect(FrameBatchView<T>(arrays, n), m.at(0), b, true, "c's component 3 is a's");
    arrays[3] = shared.component(3);
    arrays[4] = m.at(0).component(3);
    expect(FrameBatchView<T>(arrays, n), m.at(0), b, false, "c's component 4 is a's component 3");
    // Exactly in place, on either side; and in place with two of c's arrays the same
    // (the output's arrays overlap each other): refused.
    expect(m.at(0), m.at(0), b, true, "c is a");
    expect(b, m.at(0), b, true, "c is b");
    for (std::size_t k = 0; k < K; ++k) arrays[k] = m.at(0).component(k);
    arrays[2] = arrays[1];
    expect(FrameBatchView<T>(arrays, n), m.at(0), b, false, "c is a with two arrays the same");
}

TEST(BatchAliasing, PointSourcesAndCopiesFollowTheRuleAtTheEdgesOfTheAddressRanges) {
    RandomFrames<float> rnd;
    const std::size_t n = 29;
    std::vector<float> mem(9 * n);
    for (float& x : mem) x = rnd.vec(1).x();
    const auto rows = [&](std::size_t first) { return view_points_rows(mem.data() + first, n); };
    const Frame<float> f = rnd.frame();
    const FrameBatch<float> frames = random_batch<float, 7>(rnd, n);
    const std::vector<float> original = mem;
    // Touching ranges: allowed, for a point cloud through one frame (its own small
    // expression), through a batch of frames, and for a copy.
    Points<float> want = rows(0) >> f;
    auto out = rows(3 * n);
    out = rows(0) >> f;
    EXPECT_TRUE(matches(out, want, 0, "pts >> f, touching"));
    want = rows(0) >> frames;
    out = rows(0) >> frames;
    EXPECT_TRUE(matches(out, want, 0, "pts >> frames, touching"));
    out = rows(0);
    EXPECT_TRUE(matches(out, Points<float>(rows(0)), 0, "copy, touching"));
    // Overlapping by one element: refused, nothing written.
    mem = original;
    auto over = rows(3 * n - 1);
    EXPECT_THROW(over = rows(0) >> f, std::invalid_argument);
    EXPECT_THROW(over = rows(0) >> frames, std::invalid_argument);
    EXPECT_THROW(over = rows(0), std::invalid_argument);
    EXPECT_TRUE(mem == original);
}

}  // namespace
}  // namespace tframe::test
