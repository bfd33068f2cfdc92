// Group properties of the T algebra (paper §3), typed over float and double, on random
// frames and on the regimes where quaternion code breaks: near identity, near 180°,
// negated quaternions; each check's largest error is printed at exit. The same axioms
// for every kind of frame, batches included, are tests/group_axioms_test.cpp.
#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "support/compare.hpp"
#include "support/random.hpp"
#include "tframe/tframe.hpp"

namespace tframe::test {
namespace {

constexpr int kCases = 200;

template <class T>
class GroupProperties : public ::testing::Test {
protected:
    /// For results of two or three operations on inputs in ±2 (positions) and ±3 (rates).
    static constexpr double tol = std::is_same_v<T, float> ? 1e-4 : 1e-12;
    RandomFrames<T> rnd;
    std::string log(const std::string& what) const { return std::string(Tol<T>::name) + " property " + what; }
};
TYPED_TEST_SUITE(GroupProperties, Scalars);

TYPED_TEST(GroupProperties, IdentityOnBothSides) {
    using T = TypeParam;
    const MovingFrame<T> id;
    const Frame<T> fid;
    for (int i = 0; i < kCases; ++i) {
        const auto a = this->rnd.moving_frame();
        const std::string at = "case " + std::to_string(i);
        EXPECT_TRUE(close_frame(a >> id, a, this->tol, at + " a >> I", this->log("identity")));
        EXPECT_TRUE(close_frame(id >> a, a, this->tol, at + " I >> a", this->log("identity")));
        EXPECT_TRUE(close_frame(a >> fid, a, this->tol, at + " a >> Frame I", this->log("identity")));
        EXPECT_TRUE(close_frame(fid >> a, a, this->tol, at + " Frame I >> a", this->log("identity")));
        EXPECT_TRUE(close_frame(a << id, a, this->tol, at + " a << I", this->log("identity")));
    }
}

TYPED_TEST(GroupProperties, InverseOnBothSides) {
    using T = TypeParam;
    const MovingFrame<T> id;
    for (int i = 0; i < kCases; ++i) {
        const auto a = this->rnd.moving_frame();
        const std::string at = "case " + std::to_string(i);
        EXPECT_TRUE(close_frame(a >> !a, id, this->tol, at + " a >> !a", this->log("inverse")));
        EXPECT_TRUE(close_frame(!a >> a, id, this->tol, at + " !a >> a", this->log("inverse")));
        EXPECT_TRUE(close_frame(a << a, id, this->tol, at + " a << a", this->log("inverse")));
        EXPECT_TRUE(close_frame(!!a, a, this->tol, at + " !!a", this->log("inverse")));
        EXPECT_TRUE(close_frame(id << a, !a, this->tol, at + " I << a", this->log("inverse")));
        const Frame<T> f = a.frame();
        EXPECT_TRUE(approx_equal(f >> !f, Frame<T>(), T(this->tol))) << at;
        EXPECT_TRUE(approx_equal(!f >> f, Frame<T>(), T(this->tol))) << at;
    }
}

TYPED_TEST(GroupProperties, Associativity) {
    for (int i = 0; i < kCases; ++i) {
        const auto a = this->rnd.moving_frame(), b = this->rnd.moving_frame(), c = this->rnd.moving_frame();
        EXPECT_TRUE(close_frame((a >> b) >> c, a >> (b >> c), this->tol, "case " + std::to_string(i),
                                this->log("associativity")));
        EXPECT_TRUE(approx_equal((a.frame() >> b.frame()) >> c.frame(), a.frame() >> (b.frame() >> c.frame()),
                                 TypeParam(this->tol)));
    }
}

TYPED_TEST(GroupProperties, NotCommutative) {
    int differ = 0;
    for (int i = 0; i < kCases; ++i) {
        const auto a = this->rnd.moving_frame(), b = this->rnd.moving_frame();
        differ += !approx_equal(a >> b, b >> a, TypeParam(1e-3));
    }
    EXPECT_EQ(differ, kCases);
}

TYPED_TEST(GroupProperties, InverseOfAProduct) {
    for (int i = 0; i < kCases; ++i) {
        const auto a = this->rnd.moving_frame(), b = this->rnd.moving_frame();
        EXPECT_TRUE(close_frame(!(a >> b), !b >> !a, this->tol, "case " + std::to_string(i),
                                this->log("!(a >> b) = !b >> !a")));
    }
}

TYPED_TEST(GroupProperties, LeftShiftIsComposeWithInverse) {
    for (int i = 0; i < kCases; ++i) {
        const auto a = this->rnd.moving_frame(), b = this->rnd.moving_frame();
        const std::string at = "case " + std::to_string(i);
        EXPECT_TRUE(close_frame(a << b, a >> !b, this->tol, at, this->log("a << b = a >> !b")));
        // and it undoes >>: (a >> b) << b = a
        EXPECT_TRUE(close_frame((a >> b) << b, a, this->tol, at, this->log("(a >> b) << b = a")));
        EXPECT_TRUE(approx_equal(a.frame() << b.frame(), a.frame() >> !b.frame(), TypeParam(this->tol))) << at;
    }
}

TYPED_TEST(GroupProperties, MixedFrameAndMovingFrame) {
    using T = TypeParam;
    for (int i = 0; i < kCases; ++i) {
        const auto a = this->rnd.moving_frame();
        const Frame<T> f = this->rnd.frame();
        const MovingFrame<T> fm(f);
        const std::string at = "case " + std::to_string(i);
        EXPECT_TRUE(close_frame(f >> a, fm >> a, 0.0, at + " Frame >> MovingFrame"));
        EXPECT_TRUE(close_frame(a >> f, a >> fm, 0.0, at + " MovingFrame >> Frame"));
        EXPECT_TRUE(close_frame(f << a, fm << a, 0.0, at + " Frame << MovingFrame"));
        EXPECT_TRUE(close_frame(a << f, a << fm, 0.0, at + " MovingFrame << Frame"));
        // The position part of a moving composition is the Frame composition.
        EXPECT_TRUE(approx_equal((a >> fm).frame(), a.frame() >> f, T(this->tol))) << at;
    }
}

TYPED_TEST(GroupProperties, PointsThroughChains) {
    using T = TypeParam;
    for (int i = 0; i < kCases; ++i) {
        const auto a = this->rnd.moving_frame(), b = this->rnd.moving_frame();
        const Vec3<T> p = this->rnd.vec(2);
        const auto mp = this->rnd.moving_point();
        const std::string at = "case " + std::to_string(i);
        const auto log = this->log("points");
        EXPECT_TRUE(close_vec(Vec3<T>(p >> a >> b), Vec3<T>(p >> (a >> b)), this->tol, at + " p >> a >> b", log));
        EXPECT_TRUE(close_vec(Vec3<T>((p >> a) << a), p, this->tol, at + " (p >> a) << a", log));
        EXPECT_TRUE(close_vec(Vec3<T>(p << a), Vec3<T>(p >> !a), this->tol, at + " p << a", log));
        const auto chained = mp >> a >> b, folded = mp >> (a >> b);
        EXPECT_TRUE(approx_equal(chained, folded, T(this->tol))) << at << ": " << chained << " vs " << folded;
        EXPECT_TRUE(approx_equal((mp >> a) << a, mp, T(this->tol))) << at;
        EXPECT_TRUE(approx_equal(mp << a, mp >> !a, T(this->tol))) << at;
        // A moving point is the origin of a moving frame with any rotation.
        const MovingFrame<T> as_frame(mp.pos(), this->rnd.rotation(), mp.vel(), Vec3<T>::Zero(), mp.acc());
        const auto through = as_frame >> a;
        const auto mpa = mp >> a;
        EXPECT_TRUE(close_vec(mpa.pos(), through.pos(), this->tol, at + " point as frame pos", log));
        EXPECT_TRUE(close_vec(mpa.vel(), through.vel(), this->tol, at + " point as frame vel", log));
        EXPECT_TRUE(close_vec(mpa.acc(), through.acc(), this->tol, at + " point as frame acc", log));
    }
}

/// A rotation of `angle` about a random axis.
template <class T>
Quat<T> rotation_by(RandomFrames<T>& rnd, double angle) {
    const Vec3<double> axis = rnd.vec(1).template cast<double>().normalized();
    return Quat<double>(Eigen::AngleAxisd(angle, axis)).template cast<T>();
}

TYPED_TEST(GroupProperties, NearIdentityAndNear180Degrees) {
    using T = TypeParam;
    for (double angle : {1e-12, 1e-7, 1e-4, std::numbers::pi - 1e-4, std::numbers::pi - 1e-7, std::numbers::pi - 1e-9, std::numbers::pi}) {
        for (int i = 0; i < 20; ++i) {
            MovingFrame<T> a = this->rnd.moving_frame(), b = this->rnd.moving_frame();
            a.set_rot(rotation_by(this->rnd, angle));
            b.set_rot(rotation_by(this->rnd, angle));
            const std::string at = "angle " + std::to_string(angle) + " case " + std::to_string(i);
            const auto log = this->log("near identity / 180");
            EXPECT_TRUE(close_frame(a >> !a, MovingFrame<T>(), this->tol, at + " a >> !a", log));
            EXPECT_TRUE(close_frame(!(a >> b), !b >> !a, this->tol, at + " !(a >> b)", log));
            EXPECT_TRUE(close_frame(a << b, a >> !b, this->tol, at + " a << b", log));
            EXPECT_TRUE(close_frame((a >> b) << b, a, this->tol, at + " (a >> b) << b", log));
            EXPECT_TRUE(close_vec(a.ang_vel_local(), Vec3<T>(a.rotmat().transpose() * a.ang_vel_parent()),
                                  this->tol, at + " ω_local = Rᵀ ω_parent", log));
        }
    }
}

TYPED_TEST(GroupProperties, NegatedQuaternionsAreTheSameFrame) {
    using T = TypeParam;
    for (int i = 0; i < kCases; ++i) {
        const auto a = this->rnd.moving_frame(), b = this->rnd.moving_frame();
        const Quat<T> neg(-a.rot().w(), -a.rot().x(), -a.rot().y(), -a.rot().z());
        const MovingFrame<T> an(a.pos(), neg, a.vel(), a.ang_vel_local(), a.acc(), a.ang_acc_local());
        const std::string at = "case " + std::to_string(i);
        // Same ω and α, opposite q, q̇, q̈.
        EXPECT_TRUE(close_vec(an.ang_vel_local(), a.ang_vel_local(), this->tol, at + " ω", this->log("negated")));
        EXPECT_TRUE(close_quat(an.rot_dt(), Quat<T>(-a.rot_dt().coeffs()), this->tol, at + " q̇"));
        EXPECT_TRUE(approx_equal(an, a, T(this->tol))) << at;
        EXPECT_TRUE(approx_equal(an >> b, a >> b, T(this->tol))) << at;
        EXPECT_TRUE(approx_equal(b >> an, b >> a, T(this->tol))) << at;
        EXPECT_TRUE(approx_equal(!an, !a, T(this->tol))) << at;
        EXPECT_TRUE(approx_equal(an << b, a << b, T(this->tol))) << at;
        EXPECT_TRUE(approx_equal(b << an, b << a, T(this->tol))) << at;
        const auto mp = this->rnd.moving_point();
        EXPECT_TRUE(approx_equal(mp >> an, mp >> a, T(this->tol))) << at;
    }
}

}  // namespace
}  // namespace tframe::test
