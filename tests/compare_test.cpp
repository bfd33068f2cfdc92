// The comparison helpers and approx_equal must be able to fail: a check that cannot
// fail is a defect. Each helper is shown a value that is wrong in exactly one place.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "support/compare.hpp"
#include "support/errors.hpp"
#include "support/random.hpp"
#include "support/refdata.hpp"
#include "tframe/batch.hpp"
#include "tframe/detail/messages.hpp"
#include "tframe/tframe.hpp"

namespace tframe::test {
namespace {

TEST(CompareHelpers, CloseToUsesRelativeErrorAboveOneAndAbsoluteBelow) {
    EXPECT_TRUE(close_to(1000.0, 1000.0 + 1e-10, 1e-12, "x"));   // 1e-13 relative
    EXPECT_FALSE(close_to(1000.0, 1000.0 + 1e-8, 1e-12, "x"));   // 1e-11 relative
    EXPECT_TRUE(close_to(1e-3, 1e-3 + 1e-13, 1e-12, "x"));       // 1e-13 absolute
    EXPECT_FALSE(close_to(1e-3, 2e-3, 1e-12, "x"));
    EXPECT_FALSE(close_to(0.0, 1e-11, 1e-12, "x"));
}

TEST(CompareHelpers, NaNNeverCompares) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(close_to(nan, 1.0, 1e300, "x"));
    EXPECT_FALSE(close_to(1.0, nan, 1e300, "x"));
    EXPECT_FALSE(close_to(nan, nan, 1e300, "x"));
    EXPECT_FALSE(close_vec(Vec3<double>(0, nan, 0), Vec3<double>(0, 0, 0), 1e300, "v"));
}

TEST(CompareHelpers, FailureMessageNamesTheComponent) {
    const auto r = close_vec(Vec3<double>(1, 2, 3), Vec3<double>(1, 2, 4), 1e-12, "pos");
    ASSERT_FALSE(r);
    EXPECT_NE(std::string(r.message()).find("pos.z: got 3, want 4"), std::string::npos) << r.message();
}

TEST(CompareHelpers, EveryVectorAndQuaternionComponentIsChecked) {
    for (int i = 0; i < 3; ++i) {
        Vec3<double> v(1, 2, 3);
        v[i] += 1e-6;
        EXPECT_FALSE(close_vec(v, Vec3<double>(1, 2, 3), 1e-9, "v")) << i;
    }
    const Quat<double> q(0.5, 0.5, 0.5, 0.5);
    for (int i = 0; i < 4; ++i) {
        Quat<double> p = q;
        p.coeffs()[i] += 1e-6;
        EXPECT_FALSE(close_quat(p, q, 1e-9, "q")) << i;
    }
    // close_quat compares as stored: −q is a different quaternion.
    EXPECT_FALSE(close_quat(Quat<double>(-q.coeffs()), q, 1e-9, "q"));
    for (int i = 0; i < 9; ++i) {
        Mat3<double> m = Mat3<double>::Identity();
        m(i / 3, i % 3) += 1e-6;
        EXPECT_FALSE(close_mat(m, Mat3<double>(Mat3<double>::Identity()), 1e-9, "m")) << i;
    }
}

/// `a` with one field changed by `delta`, selected by index 0..5.
MovingFrame<double> perturbed(const MovingFrame<double>& a, int field, double delta) {
    MovingFrame<double> b = a;
    const Vec3<double> d(delta, 0, 0);
    switch (field) {
        case 0: b.set_pos(a.pos() + d); break;
        case 1: b.set_rot(Quat<double>(a.rot().w() + delta, a.rot().x(), a.rot().y(), a.rot().z())); break;
        case 2: b.set_vel(a.vel() + d); break;
        case 3: b.set_ang_vel_local(a.ang_vel_local() + d); break;
        case 4: b.set_acc(a.acc() + d); break;
        case 5: b.set_ang_acc_local(a.ang_acc_local() + d); break;
    }
    return b;
}

TEST(CompareHelpers, CloseFrameAndApproxEqualCatchEveryField) {
    RandomFrames<double> rnd;
    const auto a = rnd.moving_frame();
    EXPECT_TRUE(close_frame(a, a, 0.0, "a"));
    EXPECT_TRUE(approx_equal(a, a, 0.0));
    for (int field = 0; field < 6; ++field) {
        const auto b = perturbed(a, field, 1e-3);
        EXPECT_FALSE(close_frame(b, a, 1e-6, "a")) << "field " << field;
        EXPECT_FALSE(approx_equal(b, a, 1e-6)) << "field " << field;
        EXPECT_TRUE(approx_equal(perturbed(a, field, 1e-9), a, 1e-6)) << "field " << field;
    }
}

TEST(ApproxEqual, NegatedQuaternionIsTheSameRotationButOnlyWithItsDerivatives) {
    RandomFrames<double> rnd;
    const auto a = rnd.moving_frame();
    const Quat<double> neg(-a.rot().coeffs());
    EXPECT_TRUE(approx_equal(neg, a.rot()));
    EXPECT_TRUE(approx_equal(Frame<double>(a.pos(), neg), a.frame()));
    // −q with the same ω, α: q̇ and q̈ flip too, and the frames are equal.
    const MovingFrame<double> same(a.pos(), neg, a.vel(), a.ang_vel_local(), a.acc(), a.ang_acc_local());
    EXPECT_TRUE(approx_equal(same, a));
    // −q with q̇, q̈ not flipped is a frame spinning the other way: not equal.
    const auto other = MovingFrame<double>::from_parts(detail::Unchecked{}, Frame<double>(a.pos(), neg), a.vel(),
                                                       a.rot_dt(), a.acc(), a.rot_dtdt());
    EXPECT_FALSE(approx_equal(other, a));
}

TEST(ApproxEqual, VectorsPointsAndNaN) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(approx_equal(Vec3<double>(1, 2, 3), Vec3<double>(1, 2, 3 + 1e-14)));
    EXPECT_FALSE(approx_equal(Vec3<double>(1, 2, 3), Vec3<double>(1, 2, 3 + 1e-9)));
    EXPECT_FALSE(approx_equal(Vec3<double>(nan, 2, 3), Vec3<double>(nan, 2, 3)));
    const MovingPoint<double> p(Vec3<double>(1, 2, 3), Vec3<double>(4, 5, 6), Vec3<double>(7, 8, 9));
    for (int f = 0; f < 3; ++f) {
        MovingPoint<double> q = p;
        const Vec3<double> dy(0, 1e-6, 0);
        if (f == 0) q.set_pos(q.pos() + dy);
        if (f == 1) q.set_vel(q.vel() + dy);
        if (f == 2) q.set_acc(q.acc() + dy);
        EXPECT_FALSE(approx_equal(q, p, 1e-9)) << f;
    }
    EXPECT_TRUE(approx_equal(p, p, 0.0));
}

TEST(ErrorLogTest, RecordsTheMaximumAndKeepsNaN) {
    auto& log = ErrorLog::instance();
    log.record("self-test", 1e-3);
    log.record("self-test", 1e-5);
    EXPECT_EQ(log.max("self-test"), 1e-3);
    log.record("self-test nan", std::numeric_limits<double>::quiet_NaN());
    log.record("self-test nan", 1.0);
    EXPECT_TRUE(std::isnan(log.max("self-test nan")));
}

TEST(RefTableTest, MissingColumnOrFileIsAnError) {
    EXPECT_THROW(RefTable("no_such_file.csv"), std::runtime_error);
    const RefTable t("frames_compose.csv");
    EXPECT_THROW((void)t.num(0, "no_such_column"), std::runtime_error);
    EXPECT_EQ(t.text(1, "tag"), "spin_z");
}

TEST(ApproxEqual, BatchesDifferInOneElementOrInSize) {
    std::vector<MovingFrame<double>> frames;
    for (int i = 0; i < 37; ++i)
        frames.emplace_back(Vec3<double>(i, 0, 1), Quat<double>(1, 0.1 * i, 0, 0), Vec3<double>(0, 1, 0),
                            Vec3<double>(0, 0, 0.5));
    const MovingFrameBatch<double> a(frames);
    MovingFrameBatch<double> b(frames);
    EXPECT_TRUE(approx_equal(a, b));
    EXPECT_EQ(first_mismatch(a, b), std::nullopt);
    // q and −q are the same rotation, element by element.
    for (std::size_t k = 3; k < 7; ++k) b.component(k)[5] = -b.component(k)[5];
    for (std::size_t k = 10; k < 14; ++k) b.component(k)[5] = -b.component(k)[5];
    for (std::size_t k = 17; k < 21; ++k) b.component(k)[5] = -b.component(k)[5];
    EXPECT_TRUE(approx_equal(a, b));
    // One component of one element off.
    b.component(8)[29] += 1e-9;  // ṙ.y of element 29
    EXPECT_FALSE(approx_equal(a, b));
    EXPECT_EQ(first_mismatch(a, b), std::optional<std::size_t>(29));
    EXPECT_TRUE(approx_equal(a, b, 1e-8));
    // Sizes.
    MovingFrameBatch<double> shorter(frames);
    shorter.resize(36);
    EXPECT_FALSE(approx_equal(a, shorter));
    EXPECT_EQ(first_mismatch(a, shorter), std::optional<std::size_t>(36));
    Points<float> p(std::vector<Vec3<float>>{{1, 2, 3}}), q(std::vector<Vec3<float>>{{1, 2, 3.001f}});
    EXPECT_FALSE(approx_equal(p, q));
    EXPECT_TRUE(approx_equal(p, q, 1e-3f));
}

// Input text in a message: short, printable, one line.
TEST(Excerpt, CutsLongTextAndEscapesEveryByteOutsidePrintableAscii) {
    EXPECT_EQ(detail::excerpt("1.5e3"), "1.5e3");
    EXPECT_EQ(detail::excerpt(std::string(70, '9')), std::string(64, '9') + "...");
    EXPECT_EQ(detail::excerpt(std::string(64, '9')), std::string(64, '9'));
    EXPECT_EQ(detail::excerpt(std::string("a\x00\xff\n\x7f b", 7)), "a\\x00\\xff\\x0a\\x7f b");
    EXPECT_EQ(detail::excerpt("abcdef", 3), "abc...");
}

// error_of reports what happened instead of the expected exception, so a comparison of
// its result with the expected message cannot pass by accident.
TEST(ErrorOf, ReturnsTheMessageOfTheExpectedExceptionAndNamesEveryOtherOutcome) {
    EXPECT_EQ(error_of<std::invalid_argument>([] { throw std::invalid_argument("bad frame"); }), "bad frame");
    EXPECT_EQ(error_of<std::invalid_argument>([] { throw std::out_of_range("far"); }), "wrong exception type: far");
    EXPECT_EQ(error_of<std::invalid_argument>([] {}), "no exception");
}

TEST(ExpectContains, FailsWhenThePartIsMissing) {
    EXPECT_CONTAINS("no frame 'x' in the tree", "frame 'x'");
    EXPECT_NONFATAL_FAILURE(EXPECT_CONTAINS("no frame 'x' in the tree", "frame 'y'"), "no frame 'x' in the tree");
}

}  // namespace
}  // namespace tframe::test
