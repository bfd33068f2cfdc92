// The batch engine against the scalar algebra: every operation × every ISA path this
// CPU can run (forced with set_isa) × float and double × sizes around the register
// width and beyond a million × 1 and 2 threads, through containers, unaligned views and
// in place. Errors are measured in ulp of max(1, |scalar result|) and the largest seen
// per operation is printed at exit; the budget below is the documented bound.
#include "tframe/batch.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "support/compare.hpp"
#include "support/random.hpp"
#include "support/refdata.hpp"
#include "tframe/tframe.hpp"

namespace tframe::test {
namespace {

/// The ulp budget: SIMD paths fuse multiply-adds (the scalar path does not) and
/// evaluate the same formulas; a chain of k operations accumulates about k times more.
constexpr double kUlpPerOperation = 64;
/// Accelerations sum several terms of size |ω|²|r| that cancel to a smaller result, so
/// the moving-frame outputs, measured against the result, get a wider budget.
constexpr double kUlpPerMovingOperation = 256;

template <class T>
double ulp_error(T got, T want) {
    return std::abs(double(got) - double(want)) /
           (double(std::numeric_limits<T>::epsilon()) * std::max(1.0, std::abs(double(want))));
}

/// Compares every component of every element; records the worst error under `log`.
template <class T, std::size_t K>
::testing::AssertionResult matches(const SoaRef<T, K>& got, const Soa<T, K>& want, double budget,
                                   const std::string& log) {
    if (got.size() != want.size())
        return ::testing::AssertionFailure() << "size " << got.size() << ", want " << want.size();
    double worst = 0;
    for (std::size_t k = 0; k < K; ++k)
        for (std::size_t i = 0; i < want.size(); ++i) {
            const double e = ulp_error(got.component(k)[i], want.component(k)[i]);
            if (!(e <= budget))
                return ::testing::AssertionFailure()
                       << log << ": element " << i << " component " << k << ": got " << got.component(k)[i] << ", want "
                       << want.component(k)[i] << " (" << e << " ulp > " << budget << ")";
            worst = std::max(worst, e);
        }
    ErrorLog::instance().record(log + " [ulp]", worst);
    return ::testing::AssertionSuccess();
}

TEST(BatchCompare, UlpComparisonCanFail) {
    Points<double> a(3), b(3);
    EXPECT_TRUE(matches(a, b, 0, "self-test"));
    b.set(2, Vec3<double>(0, 0, 1e-13));  // ~450 ulp of 1
    EXPECT_FALSE(matches(a, b, 64, "self-test"));
    a.set(2, Vec3<double>(0, 0, std::numeric_limits<double>::quiet_NaN()));
    EXPECT_FALSE(matches(a, b, 1e300, "self-test"));
    EXPECT_FALSE(matches(Points<double>(2), b, 1e300, "self-test"));
}

/// Runs f for every ISA path this CPU has and for 1 and 2 threads.
template <class F>
void for_each_config(const F& f) {
    const Isa before = active_isa();
    for (Isa isa : available_isas()) {
        set_isa(isa);
        for (int threads : {1, 2}) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
            SCOPED_TRACE(std::string("isa ") + std::string(isa_name(isa)) + ", " + std::to_string(threads) +
                         " thread(s)");
            f(isa);
        }
    }
    set_isa(before);
}

/// Whether to include the sizes beyond a million (TFRAME_TEST_LARGE=0 skips them, for
/// the runs under CPU emulation in CI).
bool large_sizes() {
    const char* env = std::getenv("TFRAME_TEST_LARGE");
    return env == nullptr || std::string(env) != "0";
}

/// 0, 1, L−1, L, L+1 for the register width L of every path, 1000 + odd, and beyond a
/// million.
template <class T>
std::vector<std::size_t> all_sizes() {
    std::vector<std::size_t> s = {0, 1};
    for (std::size_t bytes : {std::size_t(16), std::size_t(32), std::size_t(64)})
        for (std::size_t n : {bytes / sizeof(T) - 1, bytes / sizeof(T), bytes / sizeof(T) + 1})
            if (std::find(s.begin(), s.end(), n) == s.end()) s.push_back(n);
    s.push_back(1003);
    s.push_back(4099);  // several kernel blocks (1 KiB and 4 KiB per array) and a tail
    if (large_sizes()) s.push_back(1'000'003);
    return s;
}

template <class T, std::size_t K>
Soa<T, K> random_batch(RandomFrames<T>& rnd, std::size_t n) {
    Soa<T, K> b(n);
    for (std::size_t i = 0; i < n; ++i) {
        if constexpr (K == 3) b.set(i, rnd.vec(2));
        if constexpr (K == 9) b.set(i, rnd.moving_point());
        if constexpr (K == 7) b.set(i, rnd.frame());
        if constexpr (K == 21) b.set(i, rnd.moving_frame());
    }
    return b;
}

/// The same values in storage shifted by one element: every array misaligned by
/// sizeof(T) from 64 bytes. The returned view borrows `storage`.
template <class T, std::size_t K>
SoaView<T, K> unaligned_copy(const SoaRef<T, K>& b, Soa<T, K>& storage) {
    storage = Soa<T, K>(b.size() + 1);
    std::array<T*, K> c;
    for (std::size_t k = 0; k < K; ++k) {
        c[k] = storage.component(k) + 1;
        if (b.size() > 0) std::memcpy(c[k], b.component(k), b.size() * sizeof(T));
    }
    return SoaView<T, K>(c, b.size());
}

template <class T>
class Batch : public ::testing::Test {
protected:
    RandomFrames<T> rnd;
    std::string log(const std::string& op) const { return std::string(Tol<T>::name) + " batch " + op; }
};
TYPED_TEST_SUITE(Batch, Scalars);

// ---- points through single frames (the point-cloud case) ----

TYPED_TEST(Batch, PointsThroughOneFrame) {
    using T = TypeParam;
    const Frame<T> f = this->rnd.frame();
    const MovingFrame<T> mf = this->rnd.moving_frame();
    const Frame<T> g = this->rnd.frame(), h = this->rnd.frame();
    for (std::size_t n : all_sizes<T>()) {
        SCOPED_TRACE("n = " + std::to_string(n));
        const auto pts = random_batch<T, 3>(this->rnd, n);
        Points<T> want_shr(n), want_shl(n), want_chain(n), want_moving(n);
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3<T> p = pts.get(i);
            want_shr.set(i, p >> f);
            want_shl.set(i, p << f);
            want_chain.set(i, p >> f << g >> h);
            want_moving.set(i, p >> mf);
        }
        for_each_config([&](Isa) {
            const double b = kUlpPerOperation;
            Points<T> out = pts >> f;
            EXPECT_TRUE(matches(out, want_shr, b, this->log("pts >> f")));
            out = pts << f;  // into existing storage
            EXPECT_TRUE(matches(out, want_shl, b, this->log("pts << f")));
            out = pts >> mf;
            EXPECT_TRUE(matches(out, want_moving, b, this->log("pts >> moving f")));
            out = pts >> f << g >> h;
            EXPECT_TRUE(matches(out, want_chain, 3 * b, this->log("pts >> f << g >> h")));
            // Unaligned view in, unaligned view out.
            Points<T> s_in, s_out;
            auto in_view = unaligned_copy(pts, s_in);
            auto out_view = unaligned_copy(Points<T>(n), s_out);
            out_view = in_view >> f;
            EXPECT_TRUE(matches(out_view, want_shr, b, this->log("pts >> f")));
            // In place, on a container and on an unaligned view.
            Points<T> inplace(pts);
            inplace >>= f;
            EXPECT_TRUE(matches(inplace, want_shr, b, this->log("pts >>= f")));
            in_view <<= f;
            EXPECT_TRUE(matches(in_view, want_shl, b, this->log("pts <<= f")));
        });
    }
}

// ---- points through batches of frames (e.g. deskewing) ----

TYPED_TEST(Batch, PointsThroughFrameBatches) {
    using T = TypeParam;
    const Frame<T> f = this->rnd.frame();
    for (std::size_t n : all_sizes<T>()) {
        SCOPED_TRACE("n = " + std::to_string(n));
        const auto pts = random_batch<T, 3>(this->rnd, n);
        const auto fb = random_batch<T, 7>(this->rnd, n);
        const auto mfb = random_batch<T, 21>(this->rnd, n);
        const Vec3<T> p0 = this->rnd.vec(2);
        Points<T> w1(n), w2(n), w3(n), w4(n), w5(n);
        for (std::size_t i = 0; i < n; ++i) {
            w1.set(i, pts.get(i) >> fb.get(i));
            w2.set(i, pts.get(i) << fb.get(i));
            w3.set(i, pts.get(i) >> mfb.get(i));
            w4.set(i, pts.get(i) >> fb.get(i) >> f << mfb.get(i));
            w5.set(i, p0 >> fb.get(i));
        }
        for_each_config([&](Isa) {
            const double b = kUlpPerOperation;
            Points<T> out = pts >> fb;
            EXPECT_TRUE(matches(out, w1, b, this->log("pts >> frames")));
            out = pts << fb;
            EXPECT_TRUE(matches(out, w2, b, this->log("pts << frames")));
            out = pts >> mfb;
            EXPECT_TRUE(matches(out, w3, b, this->log("pts >> moving frames")));
            out = pts >> fb >> f << mfb;
            EXPECT_TRUE(matches(out, w4, 3 * b, this->log("pts >> frames >> f << moving frames")));
            out = p0 >> fb;
            EXPECT_TRUE(matches(out, w5, b, this->log("point >> frames")));
            FrameBatch<T> s_fb;
            const auto fb_view = unaligned_copy(fb, s_fb);
            Points<T> inplace(pts);
            inplace >>= fb_view;
            EXPECT_TRUE(matches(inplace, w1, b, this->log("pts >>= frames")));
        });
    }
}

// ---- rigid frames, element-wise and broadcast ----

TYPED_TEST(Batch, FrameBatches) {
    using T = TypeParam;
    const Frame<T> f = this->rnd.frame();
    for (std::size_t n : all_sizes<T>()) {
        SCOPED_TRACE("n = " + std::to_string(n));
        std::vector<FrameBatch<T>> l;
        for (int k = 0; k < 6; ++k) l.push_back(random_batch<T, 7>(this->rnd, n));
        FrameBatch<T> w_ab(n), w_fa(n), w_af(n), w_inv(n), w_shl(n), w_chain(n);
        for (std::size_t i = 0; i < n; ++i) {
            const Frame<T> a = l[0].get(i), b = l[1].get(i);
            w_ab.set(i, a >> b);
            w_fa.set(i, f >> a);
            w_af.set(i, a << f);
            w_inv.set(i, !a);
            w_shl.set(i, a << b);
            w_chain.set(i, l[5].get(i) >> l[4].get(i) >> !l[3].get(i) >> l[2].get(i) << b >> a);
        }
        for_each_config([&](Isa) {
            const double b = kUlpPerOperation;
            FrameBatch<T> out = l[0] >> l[1];
            EXPECT_TRUE(matches(out, w_ab, b, this->log("frames >> frames")));
            out = f >> l[0];
            EXPECT_TRUE(matches(out, w_fa, b, this->log("f >> frames")));
            out = l[0] << f;
            EXPECT_TRUE(matches(out, w_af, b, this->log("frames << f")));
            out = !l[0];
            EXPECT_TRUE(matches(out, w_inv, b, this->log("!frames")));
            out = l[0] << l[1];
            EXPECT_TRUE(matches(out, w_shl, b, this->log("frames << frames")));
            out = l[5] >> l[4] >> !l[3] >> l[2] << l[1] >> l[0];
            EXPECT_TRUE(matches(out, w_chain, 6 * b, this->log("6-batch chain")));
            // In place, the output being the first operand.
            FrameBatch<T> inplace(l[0]);
            inplace >>= l[1];
            EXPECT_TRUE(matches(inplace, w_ab, b, this->log("frames >>= frames")));
            // Unaligned views.
            FrameBatch<T> s0, s1;
            const auto v0 = unaligned_copy(l[0], s0);
            auto v1 = unaligned_copy(l[1], s1);
            v1 = v0 >> v1;  // the output aliases the second operand exactly
            EXPECT_TRUE(matches(v1, w_ab, b, this->log("frames >> frames")));
        });
    }
}

// ---- moving frames, with every velocity and acceleration term ----

TYPED_TEST(Batch, MovingFrameBatches) {
    using T = TypeParam;
    const MovingFrame<T> mf = this->rnd.moving_frame();
    const Frame<T> f = this->rnd.frame();
    for (std::size_t n : all_sizes<T>()) {
        SCOPED_TRACE("n = " + std::to_string(n));
        const auto a = random_batch<T, 21>(this->rnd, n), b = random_batch<T, 21>(this->rnd, n);
        const auto r = random_batch<T, 7>(this->rnd, n);
        MovingFrameBatch<T> w_ab(n), w_inv(n), w_shl(n), w_mixed(n), w_single(n), w_chain(n);
        for (std::size_t i = 0; i < n; ++i) {
            const MovingFrame<T> ai = a.get(i), bi = b.get(i);
            w_ab.set(i, ai >> bi);
            w_inv.set(i, !ai);
            w_shl.set(i, ai << bi);
            w_mixed.set(i, r.get(i) >> ai);
            w_single.set(i, mf >> ai << f);
            w_chain.set(i, ai >> bi << r.get(i) >> mf >> !ai);
        }
        for_each_config([&](Isa) {
            const double u = kUlpPerMovingOperation;
            MovingFrameBatch<T> out = a >> b;
            EXPECT_TRUE(matches(out, w_ab, u, this->log("moving >> moving")));
            out = !a;
            EXPECT_TRUE(matches(out, w_inv, u, this->log("!moving")));
            out = a << b;
            EXPECT_TRUE(matches(out, w_shl, u, this->log("moving << moving")));
            out = r >> a;
            EXPECT_TRUE(matches(out, w_mixed, u, this->log("frames >> moving")));
            out = mf >> a << f;
            EXPECT_TRUE(matches(out, w_single, 2 * u, this->log("mf >> moving << f")));
            out = a >> b << r >> mf >> !a;
            EXPECT_TRUE(matches(out, w_chain, 5 * u, this->log("moving 5-chain")));
            MovingFrameBatch<T> inplace(a);
            inplace >>= b;
            EXPECT_TRUE(matches(inplace, w_ab, u, this->log("moving >>= moving")));
            MovingFrameBatch<T> sa;
            auto va = unaligned_copy(a, sa);
            va <<= b;
            EXPECT_TRUE(matches(va, w_shl, u, this->log("moving <<= moving")));
        });
    }
}

// ---- moving points on moving bodies ----

TYPED_TEST(Batch, MovingPoints) {
    using T = TypeParam;
    const MovingFrame<T> mf = this->rnd.moving_frame();
    for (std::size_t n : all_sizes<T>()) {
        SCOPED_TRACE("n = " + std::to_string(n));
        const auto p = random_batch<T, 9>(this->rnd, n);
        const auto fb = random_batch<T, 21>(this->rnd, n);
        const MovingPoint<T> p0 = this->rnd.moving_point();
        MovingPoints<T> w1(n), w2(n), w3(n), w4(n);
        for (std::size_t i = 0; i < n; ++i) {
            w1.set(i, p.get(i) >> mf);
            w2.set(i, p.get(i) >> fb.get(i));
            w3.set(i, p.get(i) << fb.get(i) >> mf);
            w4.set(i, p0 >> fb.get(i));
        }
        for_each_config([&](Isa) {
            const double u = kUlpPerMovingOperation;
            MovingPoints<T> out = p >> mf;
            EXPECT_TRUE(matches(out, w1, u, this->log("moving pts >> mf")));
            out = p >> fb;
            EXPECT_TRUE(matches(out, w2, u, this->log("moving pts >> moving frames")));
            out = p << fb >> mf;
            EXPECT_TRUE(matches(out, w3, 2 * u, this->log("moving pts << moving frames >> mf")));
            out = p0 >> fb;
            EXPECT_TRUE(matches(out, w4, u, this->log("moving point >> moving frames")));
            MovingPoints<T> inplace(p);
            inplace >>= fb;
            EXPECT_TRUE(matches(inplace, w2, u, this->log("moving pts >>= moving frames")));
        });
    }
}

TYPED_TEST(Batch, OuterProduct) {
    using T = TypeParam;
    for_each_config([&](Isa) {
        for (auto [m, n] :
             {std::pair<std::size_t, std::size_t>{0, 5}, {3, 0}, {1, 1}, {7, 1003}, {500, 17}, {2, 100'003}}) {
            SCOPED_TRACE("M = " + std::to_string(m) + ", N = " + std::to_string(n));
            const auto frames = random_batch<T, 7>(this->rnd, m);
            const auto pts = random_batch<T, 3>(this->rnd, n);
            Points<T> want(m * n);
            for (std::size_t f = 0; f < m; ++f)
                for (std::size_t i = 0; i < n; ++i) want.set(f * n + i, pts.get(i) >> frames.get(f));
            EXPECT_TRUE(matches(outer(frames, pts), want, kUlpPerOperation, this->log("outer")));
        }
    });
}

// ---- single frames fold as they are appended, mixed with batches and expressions ----

TYPED_TEST(Batch, SingleFramesFoldAnywhereInAChain) {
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

TYPED_TEST(Batch, AnExpressionHoldsItsSingleFramesByValue) {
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

TYPED_TEST(Batch, AChainHoldsAtMostSixteenOperands) {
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

// ---- the Chrono reference vectors through the batch path ----

TYPED_TEST(Batch, ChronoReferenceThroughBatches) {
    using T = TypeParam;
    const RefTable compose("frames_compose.csv"), shift("frames_lshift.csv"), inv("frame_inverse.csv");
    const RefTable kin("point_kinematics.csv");
    const std::size_t n = compose.rows();
    MovingFrameBatch<T> a(n), b(n), ia(n), sa(n), sb(n), kb(n);
    MovingPoints<T> kp(n);
    for (std::size_t i = 0; i < n; ++i) {
        a.set(i, compose.in_frame<T>(i, "A"));
        b.set(i, compose.in_frame<T>(i, "B"));
        ia.set(i, inv.in_frame<T>(i, "A"));
        sa.set(i, shift.in_frame<T>(i, "A"));
        sb.set(i, shift.in_frame<T>(i, "B"));
        kb.set(i, kin.in_frame<T>(i, "B"));
        kp.set(i,
               MovingPoint<T>(kin.vec3(i, "p").cast<T>(), kin.vec3(i, "pdt").cast<T>(), kin.vec3(i, "pdt2").cast<T>()));
    }
    const double tol = Tol<T>::ref;
    for_each_config([&](Isa) {
        const MovingFrameBatch<T> c = a >> b, ai = !ia, d = sa << sb;
        const MovingPoints<T> abs = kp >> kb, rel = kp << kb;
        for (std::size_t i = 0; i < n; ++i) {
            const auto at = compose.where(i);
            const auto want = [&](const RefTable& t, const std::string& p) {
                return MovingFrame<double>(t.vec3(i, p + "_pos"), t.quat(i, p + "_rot"), t.vec3(i, p + "_posdt"),
                                           t.vec3(i, p + "_angvel_loc"), t.vec3(i, p + "_posdt2"),
                                           t.vec3(i, p + "_angacc_loc"));
            };
            EXPECT_TRUE(close_frame(c.get(i), want(compose, "C"), tol, at + " A >> B", this->log("refdata")));
            EXPECT_TRUE(close_frame(ai.get(i), want(inv, "Ainv"), tol, at + " !A", this->log("refdata")));
            EXPECT_TRUE(close_frame(d.get(i), want(shift, "D"), tol, at + " A << B", this->log("refdata")));
            EXPECT_TRUE(
                close_vec(abs.get(i).vel(), kin.vec3(i, "spd_moving_l2p"), tol, at + " point vel", this->log("refdata")));
            EXPECT_TRUE(
                close_vec(abs.get(i).acc(), kin.vec3(i, "acc_moving_l2p"), tol, at + " point acc", this->log("refdata")));
            EXPECT_TRUE(close_vec(rel.get(i).vel(), kin.vec3(i, "spd_p2l"), tol, at + " p2l vel", this->log("refdata")));
            EXPECT_TRUE(close_vec(rel.get(i).acc(), kin.vec3(i, "acc_p2l"), tol, at + " p2l acc", this->log("refdata")));
        }
    });
}

// ---- containers, views, import/export ----

TYPED_TEST(Batch, ContainersHoldScalarValues) {
    using T = TypeParam;
    const std::vector<MovingFrame<T>> frames = {this->rnd.moving_frame(), this->rnd.moving_frame()};
    MovingFrameBatch<T> mfb(frames);
    ASSERT_EQ(mfb.size(), 2u);
    EXPECT_TRUE(close_frame(mfb.get(1), frames[1], 0.0, "get"));
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(mfb.component(5)) % 64, 0u);
    EXPECT_EQ(mfb.stride() * sizeof(T) % 64, 0u);
    // No two arrays a multiple of 4 KiB apart (they would share L1 sets), even when the
    // size is a power of two.
    for (std::size_t n : {std::size_t(1024), std::size_t(1) << 20, std::size_t(3000)}) {
        const Points<T> p(n);
        EXPECT_EQ(p.stride() * sizeof(T) % 64, 0u);
        EXPECT_EQ(p.stride() * sizeof(T) / 64 % 2, 1u) << n;
        EXPECT_GE(p.stride(), n);
    }
    FrameBatch<T> fresh(3);
    EXPECT_TRUE(approx_equal(fresh.get(2), Frame<T>(), T(0)));  // identity
    MovingFrameBatch<T> fresh_m(1);
    EXPECT_TRUE(close_frame(fresh_m.get(0), MovingFrame<T>(), 0.0, "identity at rest"));
    EXPECT_THROW((void)mfb.get(2), std::out_of_range);
    EXPECT_THROW(mfb.set(7, frames[0]), std::out_of_range);
    auto copy = mfb;
    copy.set(0, frames[1]);
    EXPECT_TRUE(close_frame(mfb.get(0), frames[0], 0.0, "copies are deep"));
    copy.resize(5);
    EXPECT_TRUE(close_frame(copy.get(1), frames[1], 0.0, "resize keeps"));
    EXPECT_TRUE(close_frame(copy.get(4), MovingFrame<T>(), 0.0, "resize adds identities"));
    EXPECT_EQ(MovingPoints<T>(std::vector<MovingPoint<T>>(4)).size(), 4u);
    EXPECT_EQ(Points<T>(0).size(), 0u);
    EXPECT_EQ(mfb.to_vector().size(), 2u);
}

TYPED_TEST(Batch, ViewsAndArrayOfStructs) {
    using T = TypeParam;
    const std::size_t n = 37;
    std::vector<Vec3<T>> aos;
    for (std::size_t i = 0; i < n; ++i) aos.push_back(this->rnd.vec(2));
    const Points<T> pts(aos);
    const Frame<T> f = this->rnd.frame();
    // An N×3 column-major Eigen matrix, transformed in place through a view.
    Eigen::Matrix<T, Eigen::Dynamic, 3> m(n, 3);
    for (std::size_t i = 0; i < n; ++i) m.row(Eigen::Index(i)) = aos[i].transpose();
    auto mv = view_points(m);
    mv >>= f;
    for (std::size_t i = 0; i < n; ++i)
        EXPECT_TRUE(close_vec(Vec3<T>(m.row(Eigen::Index(i)).transpose()), Vec3<T>(aos[i] >> f), 1e-6, "eigen view"));
    // A (3, N) row-major array.
    std::vector<T> rows(3 * n);
    auto rv = view_points_rows(rows.data(), n);
    rv = pts >> f;
    EXPECT_TRUE(close_vec(Vec3<T>(rows[5], rows[n + 5], rows[2 * n + 5]), Vec3<T>(aos[5] >> f), 1e-6, "rows"));
    // PCL-like padded records (x, y, z, pad), and a 3×N matrix.
    struct Rec {
        T x, y, z, pad;
    };
    std::vector<Rec> recs(n, Rec{0, 0, 0, T(42)});
    export_strided(pts, &recs[0].x, sizeof(Rec));
    EXPECT_EQ(recs[3].y, aos[3].y());
    EXPECT_EQ(recs[3].pad, T(42));
    const Points<T> back = import_strided(&recs[0].x, n, sizeof(Rec));
    EXPECT_EQ(back.get(10), aos[10]);
    const Eigen::Matrix<T, 3, Eigen::Dynamic> m3 = export_matrix(pts);
    EXPECT_EQ(Vec3<T>(m3.col(7)), aos[7]);
    EXPECT_EQ(import_matrix(m3).get(7), aos[7]);
    EXPECT_EQ(pts.to_vector()[9], aos[9]);
}

TYPED_TEST(Batch, MismatchedSizesThrowNamingBothAndWriteNothing) {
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

TYPED_TEST(Batch, PartialOverlapIsRejected) {
    using T = TypeParam;
    Points<T> p = random_batch<T, 3>(this->rnd, 40);
    const Points<T> before(p);
    auto shifted = view_points(p.component(0) + 1, p.component(1) + 1, p.component(2) + 1, 39);
    auto head = view_points(p.component(0), p.component(1), p.component(2), 39);
    EXPECT_THROW(shifted = head >> this->rnd.frame(), std::invalid_argument);
    EXPECT_TRUE(matches(p, before, 0, "untouched"));
}

TEST(Isa, NamesParseAndUnavailablePathsAreErrors) {
    for (Isa isa : {Isa::scalar, Isa::sse2, Isa::avx2, Isa::avx512}) EXPECT_EQ(parse_isa(isa_name(isa)), isa);
    EXPECT_THROW(parse_isa("neon"), std::invalid_argument);
    EXPECT_TRUE(isa_available(Isa::scalar));
    const auto all = available_isas();
    ASSERT_FALSE(all.empty());
    EXPECT_EQ(all.front(), Isa::scalar);
    for (Isa isa : {Isa::scalar, Isa::sse2, Isa::avx2, Isa::avx512})
        if (!isa_available(isa)) {
            EXPECT_THROW(set_isa(isa), std::invalid_argument);
        }
    std::printf("tframe batch paths available here:");
    for (Isa isa : all) std::printf(" %s", std::string(isa_name(isa)).c_str());
    std::printf(" (active: %s)\n", std::string(isa_name(active_isa())).c_str());
}

TEST(Threads, ResultsAreBitIdenticalWhateverTheThreadCount) {
    RandomFrames<float> rnd;
    const auto a = random_batch<float, 21>(rnd, 300'007), b = random_batch<float, 21>(rnd, 300'007);
    MovingFrameBatch<float> one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = a >> b;
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = a >> b;
    }
    for (std::size_t k = 0; k < 21; ++k)
        EXPECT_EQ(std::memcmp(one.component(k), two.component(k), one.size() * sizeof(float)), 0) << k;
    // And the parallel path against the scalar algebra (under the sanitizers the sizes
    // beyond a million, which also run in parallel, are skipped).
    MovingFrameBatch<float> want(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) want.set(i, a.get(i) >> b.get(i));
    EXPECT_TRUE(matches(two, want, kUlpPerMovingOperation, "float 2-thread moving >> moving"));
    const auto pts = random_batch<float, 3>(rnd, 300'007);
    const Frame<float> f = rnd.frame(), g = rnd.frame();
    Points<float> want_pts(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) want_pts.set(i, pts.get(i) >> f << g);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    const Points<float> got = pts >> f << g;
    EXPECT_TRUE(matches(got, want_pts, 2 * kUlpPerOperation, "float 2-thread pts >> f << g"));
}

}  // namespace
}  // namespace tframe::test

namespace tframe::test {
namespace {

// Regressions found in review.

TEST(BatchReview, SinglePointBroadcastAgainstBatches) {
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

TEST(BatchReview, AssigningAnExpressionOfAnotherSizeThatReadsTheTarget) {
    RandomFrames<float> rnd;
    Points<float> p = random_batch<float, 3>(rnd, 100);
    const Points<float> before(p);
    const Frame<float> f = rnd.frame();
    auto head = view_points(p.component(0), p.component(1), p.component(2), 10);
    p = head >> f;  // reads p's old storage while p gets new storage
    ASSERT_EQ(p.size(), 10u);
    for (std::size_t i = 0; i < 10; ++i) EXPECT_TRUE(approx_equal(p.get(i), Vec3<float>(before.get(i) >> f), 1e-5f));
}

TEST(BatchReview, HugeSizesAreRefusedNotWrapped) {
    EXPECT_THROW(FrameBatch<float>(std::size_t(658812288346769697)), std::bad_alloc);
    EXPECT_THROW(Points<double>(std::size_t(-1) / 2), std::bad_alloc);
}

TEST(BatchReview, AnOutputArrayAliasingAnotherComponentIsRejected) {
    RandomFrames<float> rnd;
    Points<float> p = random_batch<float, 3>(rnd, 50);
    const Points<float> before(p);
    SoaView<float, 3> v({p.component(0), p.component(0), p.component(2)}, 50);
    EXPECT_THROW(v >>= rnd.frame(), std::invalid_argument);
    SoaView<float, 3> swapped({p.component(1), p.component(0), p.component(2)}, 50);
    EXPECT_THROW(swapped = PointsView<float>(p), std::invalid_argument);
    EXPECT_TRUE(matches(p, before, 0, "untouched"));
}

TEST(BatchReview, ContainersAreAssignedFromViews) {
    RandomFrames<double> rnd;
    Points<double> src = random_batch<double, 3>(rnd, 20);
    const PointsView<double> v(src);
    Points<double> a(3);
    a = v;
    EXPECT_TRUE(matches(a, src, 0, "copy"));
    const Points<double> b(v);
    EXPECT_TRUE(matches(b, src, 0, "copy"));
}

}  // namespace
}  // namespace tframe::test
