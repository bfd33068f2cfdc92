// Every batch operation against the scalar algebra: every ISA path this CPU can run
// (forced with set_isa) × float and double × sizes around the register width and beyond
// a million × 1 and 2 threads, through containers, unaligned views and in place. Errors
// are measured in ulp of max(1, |scalar result|) and the largest seen per operation is
// printed at exit; the budget (support/batch.hpp) is the documented bound.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "support/batch.hpp"
#include "support/refdata.hpp"
#include "tframe/batch.hpp"

namespace tframe::test {
namespace {

template <class T>
class BatchOperations : public BatchTest<T> {};
TYPED_TEST_SUITE(BatchOperations, Scalars);

TEST(BatchCompare, UlpComparisonCanFail) {
    Points<double> a(3), b(3);
    EXPECT_TRUE(matches(a, b, 0, "self-test"));
    b.set(2, Vec3<double>(0, 0, 1e-13));  // ~450 ulp of 1
    EXPECT_FALSE(matches(a, b, 64, "self-test"));
    a.set(2, Vec3<double>(0, 0, std::numeric_limits<double>::quiet_NaN()));
    EXPECT_FALSE(matches(a, b, 1e300, "self-test"));
    EXPECT_FALSE(matches(Points<double>(2), b, 1e300, "self-test"));
}

// ---- points through single frames (the point-cloud case) ----

TYPED_TEST(BatchOperations, PointsThroughOneFrame) {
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

TYPED_TEST(BatchOperations, PointsThroughFrameBatches) {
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

TYPED_TEST(BatchOperations, FrameBatches) {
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

TYPED_TEST(BatchOperations, MovingFrameBatches) {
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

TYPED_TEST(BatchOperations, MovingPoints) {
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

TYPED_TEST(BatchOperations, OuterProduct) {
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

// ---- the Chrono reference vectors through the batch path ----

TYPED_TEST(BatchOperations, ChronoReferenceThroughBatches) {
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

// The last n mod W elements are computed as part of the last full register: after the
// main pass straight into an output that shares no address with the inputs, before it
// into scratch when the output is an input (in place). Both give every element the bits
// it gets anywhere else, e.g. alone (a batch of one, padded to a register).
template <class T, std::size_t K>
::testing::AssertionResult same_bits(const SoaRef<T, K>& got, const SoaRef<T, K>& want, std::size_t at = 0) {
    for (std::size_t k = 0; k < K; ++k)
        if (std::memcmp(got.component(k), want.component(k) + at, got.size() * sizeof(T)) != 0)
            return ::testing::AssertionFailure() << "component " << k << " differs";
    return ::testing::AssertionSuccess();
}

TYPED_TEST(BatchOperations, TheLastPartialRegisterHasTheBitsOfInPlaceAndOfTheElementAlone) {
    using T = TypeParam;
    const Frame<T> f = this->rnd.frame();
    // (within one block; several blocks, the last few elements short of a register; on
    // 2 threads, in parallel)
    for (std::size_t n : {std::size_t(17), std::size_t(31), std::size_t(33), std::size_t(1000), std::size_t(1003),
                          std::size_t(4099), std::size_t(4149), std::size_t(20011)}) {
        SCOPED_TRACE("n = " + std::to_string(n));
        const auto a = random_batch<T, 21>(this->rnd, n), b = random_batch<T, 21>(this->rnd, n);
        const auto pts = random_batch<T, 3>(this->rnd, n);
        const auto frames = random_batch<T, 7>(this->rnd, n);
        for_each_config([&](Isa) {
            const MovingFrameBatch<T> apart = a >> b;
            MovingFrameBatch<T> in_place(a);
            in_place >>= b;
            EXPECT_TRUE(same_bits(in_place, apart)) << "moving frames";
            const MovingFrameBatch<T> alone = subview(a, n - 1, 1) >> subview(b, n - 1, 1);
            EXPECT_TRUE(same_bits(alone, apart, n - 1)) << "moving frames, the last alone";
            const MovingFrameBatch<T> chain = a >> b << a;  // (through the block buffer)
            MovingFrameBatch<T> chain_in_place(a);
            chain_in_place = chain_in_place >> b << a;
            EXPECT_TRUE(same_bits(chain_in_place, chain)) << "a moving chain";
            const MovingFrameBatch<T> chain_alone = subview(a, n - 1, 1) >> subview(b, n - 1, 1) << subview(a, n - 1, 1);
            EXPECT_TRUE(same_bits(chain_alone, chain, n - 1)) << "a moving chain, the last alone";
            const Points<T> moved = pts >> f;
            Points<T> moved_in_place(pts);
            moved_in_place >>= f;
            EXPECT_TRUE(same_bits(moved_in_place, moved)) << "points through a frame";
            EXPECT_TRUE(same_bits(Points<T>(subview(pts, n - 1, 1) >> f), moved, n - 1)) << "... the last alone";
            const Points<T> through = pts >> frames;
            Points<T> through_in_place(pts);
            through_in_place >>= frames;
            EXPECT_TRUE(same_bits(through_in_place, through)) << "points through frames";
            EXPECT_TRUE(same_bits(Points<T>(subview(pts, n - 1, 1) >> subview(frames, n - 1, 1)), through, n - 1))
                << "... the last alone";
        });
    }
}

TEST(Isa, NamesParseAndUnavailablePathsAreErrors) {
    // Every path of every platform has its name; the other platforms' are unavailable.
    const Isa every[] = {Isa::scalar, Isa::sse2, Isa::avx2, Isa::avx512, Isa::neon};
    for (Isa isa : every) EXPECT_EQ(parse_isa(isa_name(isa)), isa);
    EXPECT_THROW(parse_isa("mmx"), std::invalid_argument);
    EXPECT_THROW(parse_isa(""), std::invalid_argument);
    EXPECT_TRUE(isa_available(Isa::scalar));
    const auto all = available_isas();
    ASSERT_FALSE(all.empty());
    EXPECT_EQ(all.front(), Isa::scalar);
#if defined(__x86_64__)
    EXPECT_FALSE(isa_available(Isa::neon));
#elif defined(__aarch64__)
    EXPECT_TRUE(isa_available(Isa::neon));
    for (Isa isa : {Isa::sse2, Isa::avx2, Isa::avx512}) EXPECT_FALSE(isa_available(isa));
#endif
    for (Isa isa : every)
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
