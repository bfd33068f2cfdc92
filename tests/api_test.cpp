// The public API as a user meets it: construction, validation, setters, conversions,
// printing, and an independent check of the position level against Eigen.
#include <gtest/gtest.h>

#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "support/compare.hpp"
#include "support/random.hpp"
#include "tframe/tframe.hpp"

namespace tframe::test {
namespace {

template <class T>
class Api : public ::testing::Test {
protected:
    static constexpr double tol = std::is_same_v<T, float> ? 1e-5 : 1e-14;
    RandomFrames<T> rnd;
};
TYPED_TEST_SUITE(Api, Scalars);

template <class F>
std::string invalid_argument_message(F&& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "<no exception>";
}

TYPED_TEST(Api, DefaultsAreTheIdentityAtRest) {
    using T = TypeParam;
    const Frame<T> f;
    EXPECT_EQ(f.pos(), Vec3<T>::Zero());
    EXPECT_EQ(f.rot().coeffs(), Quat<T>::Identity().coeffs());
    EXPECT_EQ(f.rotmat(), Mat3<T>::Identity());
    const MovingFrame<T> m;
    EXPECT_EQ(m.pos(), Vec3<T>::Zero());
    EXPECT_EQ(m.vel(), Vec3<T>::Zero());
    EXPECT_EQ(m.acc(), Vec3<T>::Zero());
    EXPECT_TRUE(m.rot_dt().coeffs().isZero(0));
    EXPECT_TRUE(m.rot_dtdt().coeffs().isZero(0));
    const MovingPoint<T> p;
    EXPECT_EQ(p.pos(), Vec3<T>::Zero());
    EXPECT_EQ(p.vel(), Vec3<T>::Zero());
    EXPECT_EQ(p.acc(), Vec3<T>::Zero());
}

TYPED_TEST(Api, NonUnitQuaternionIsNormalizedAndUnitOneKeptExactly) {
    using T = TypeParam;
    const Frame<T> f(Vec3<T>(1, 2, 3), Quat<T>(2, 0, 0, 2));
    EXPECT_TRUE(close_quat(f.rot(), Quat<T>(T(std::sqrt(0.5)), 0, 0, T(std::sqrt(0.5))), this->tol, "rot"));
    const Quat<T> unit = this->rnd.rotation();
    EXPECT_EQ(Frame<T>(Vec3<T>::Zero(), unit).rot().coeffs(), unit.coeffs());
    MovingFrame<T> m(Vec3<T>::Zero(), Quat<T>(0, 0, 3, 0));
    EXPECT_EQ(m.rot().coeffs(), Quat<T>(0, 0, 1, 0).coeffs());
}

TYPED_TEST(Api, ZeroOrNonFiniteInputIsRejectedWithTheValue) {
    using T = TypeParam;
    const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
    const Vec3<T> z = Vec3<T>::Zero();
    std::string msg = invalid_argument_message([&] { Frame<T>(z, Quat<T>(0, 0, 0, 0)); });
    EXPECT_NE(msg.find("tframe::Frame: rotation quaternion (w, x, y, z) = (0, 0, 0, 0) is zero"), std::string::npos)
        << msg;
    msg = invalid_argument_message([&] { Frame<T>(z, Quat<T>(1, nan, 0, 0)); });
    EXPECT_NE(msg.find("(1, nan, 0, 0) is not finite"), std::string::npos) << msg;
    msg = invalid_argument_message([&] { Frame<T>(Vec3<T>(inf, 0, 0), Quat<T>::Identity()); });
    EXPECT_NE(msg.find("position (inf, 0, 0) is not finite"), std::string::npos) << msg;
    msg = invalid_argument_message([&] { MovingFrame<T>(z, Quat<T>::Identity(), Vec3<T>(0, nan, 0)); });
    EXPECT_NE(msg.find("tframe::MovingFrame: velocity (0, nan, 0) is not finite"), std::string::npos) << msg;
    msg = invalid_argument_message(
        [&] { MovingFrame<T>(z, Quat<T>::Identity(), z, z, z, Vec3<T>(0, 0, -inf)); });
    EXPECT_NE(msg.find("angular acceleration (0, 0, -inf) is not finite"), std::string::npos) << msg;

    MovingFrame<T> m = this->rnd.moving_frame();
    const MovingFrame<T> before = m;
    EXPECT_THROW(m.set_rot(Quat<T>(0, 0, 0, 0)), std::invalid_argument);
    EXPECT_THROW(m.set_ang_vel_local(Vec3<T>(nan, 0, 0)), std::invalid_argument);
    EXPECT_THROW(m.set_ang_acc_parent(Vec3<T>(nan, 0, 0)), std::invalid_argument);
    EXPECT_THROW(m.set_rot_dt(Quat<T>(nan, 0, 0, 0)), std::invalid_argument);
    EXPECT_THROW(m.set_pos(Vec3<T>(nan, 0, 0)), std::invalid_argument);
    // A rejected value leaves the frame as it was.
    EXPECT_TRUE(close_frame(m, before, 0.0, "after rejected setters"));
}

TYPED_TEST(Api, MovingPointRejectsNonFiniteInputWithTheValue) {
    using T = TypeParam;
    const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
    const Vec3<T> z = Vec3<T>::Zero();
    EXPECT_EQ(invalid_argument_message([&] { MovingPoint<T>(Vec3<T>(nan, 0, 0)); }),
              "tframe::MovingPoint: position (nan, 0, 0) is not finite");
    EXPECT_EQ(invalid_argument_message([&] { MovingPoint<T>(z, Vec3<T>(0, -inf, 0)); }),
              "tframe::MovingPoint: velocity (0, -inf, 0) is not finite");
    EXPECT_EQ(invalid_argument_message([&] { MovingPoint<T>(z, z, Vec3<T>(0, 0, inf)); }),
              "tframe::MovingPoint: acceleration (0, 0, inf) is not finite");
    // Results of the operators are not checked: a point that overflows still comes out.
    const T big = std::numeric_limits<T>::max();
    const MovingPoint<T> far(Vec3<T>(big, 0, 0));
    const MovingFrame<T> shift(Vec3<T>(big, 0, 0), Quat<T>::Identity());
    EXPECT_FALSE((far >> shift).pos().allFinite());
}

TYPED_TEST(Api, RatesWhoseStoredDerivativesOverflowAreRejectedAndLeaveTheFrame) {
    using T = TypeParam;
    const Vec3<T> z = Vec3<T>::Zero();
    const T max = std::numeric_limits<T>::max();
    const T fast = T(2) * std::sqrt(max);  // ω: finite, but ¼|ω|² in q̈ is not
    const T fine = T(0.5) * std::sqrt(max);
    EXPECT_NO_THROW(MovingFrame<T>(z, Quat<T>::Identity(), z, Vec3<T>(fine, 0, 0)));
    const std::string msg = invalid_argument_message([&] { MovingFrame<T>(z, Quat<T>::Identity(), z, Vec3<T>(fast, 0, 0)); });
    EXPECT_EQ(msg.rfind("tframe::MovingFrame: angular velocity (local) (", 0), 0u) << msg;
    EXPECT_NE(msg.find("that are not all finite"), std::string::npos) << msg;
    EXPECT_NE(msg.find("rot_dtdt (-inf"), std::string::npos) << msg;
    // Every setter that changes q̇ or q̈, named; a failed call changes nothing.
    const Quat<T> turned(T(0.5), T(0.5), T(0.5), T(0.5));
    MovingFrame<T> m(Vec3<T>(1, 2, 3), turned, z, Vec3<T>(1, -1, 2), z, Vec3<T>(0.5, 0, 1));
    const MovingFrame<T> before = m;
    const auto rejected = [&](const char* where, auto&& call) {
        const std::string e = invalid_argument_message(call);
        EXPECT_EQ(e.rfind(std::string(where) + ": ", 0), 0u) << e;
        EXPECT_NE(e.find("finite"), std::string::npos) << e;
        EXPECT_EQ(m.rot_dt().coeffs(), before.rot_dt().coeffs()) << where;
        EXPECT_EQ(m.rot_dtdt().coeffs(), before.rot_dtdt().coeffs()) << where;
        EXPECT_EQ(m.rot().coeffs(), before.rot().coeffs()) << where;
    };
    rejected("tframe::MovingFrame::set_ang_vel_local", [&] { m.set_ang_vel_local(Vec3<T>(0, fast, 0)); });
    rejected("tframe::MovingFrame::set_ang_vel_parent", [&] { m.set_ang_vel_parent(Vec3<T>(0, 0, -fast)); });
    rejected("tframe::MovingFrame::set_ang_vel_parent", [&] { m.set_ang_vel_parent(Vec3<T>(max, max, max)); });
    rejected("tframe::MovingFrame::set_rot_dt", [&] { m.set_rot_dt(Quat<T>(0, fast, 0, 0)); });
    rejected("tframe::MovingFrame::set_rot_dt", [&] { m.set_rot_dt(Quat<T>(0, max, max, max)); });
    // Whatever a setter is given, it either throws or leaves stored values and getters
    // finite; q̈ holds ½α, so the largest α is fine.
    const Vec3<T> hostile[] = {{max, max, max}, {-max, max, -max}, {fast, 0, 0}, {fine, fine, fine}};
    for (const Vec3<T>& v : hostile) {
        const Quat<T> qv(v.x(), v.y(), v.z(), -v.x());
        for (int setter = 0; setter < 6; ++setter) {
            MovingFrame<T> g(Vec3<T>(1, 2, 3), turned, z, Vec3<T>(1, -1, 2), z, Vec3<T>(0.5, 0, 1));
            try {
                switch (setter) {
                    case 0: g.set_ang_vel_local(v); break;
                    case 1: g.set_ang_vel_parent(v); break;
                    case 2: g.set_ang_acc_local(v); break;
                    case 3: g.set_ang_acc_parent(v); break;
                    case 4: g.set_rot_dt(qv); break;
                    default: g.set_rot_dtdt(qv); break;
                }
            } catch (const std::invalid_argument&) {
            }
            EXPECT_TRUE(g.rot_dt().coeffs().allFinite() && g.rot_dtdt().coeffs().allFinite() &&
                        g.ang_vel_local().allFinite() && g.ang_acc_local().allFinite() &&
                        g.ang_vel_parent().allFinite() && g.ang_acc_parent().allFinite())
                << "setter " << setter << ": " << g;
        }
    }
    EXPECT_NO_THROW(m.set_ang_acc_local(Vec3<T>(max, max, max)));
    EXPECT_NO_THROW(m.set_rot(Quat<T>(0, 1, 0, 0)));  // ω and α kept: nothing new can overflow
}

TYPED_TEST(Api, AngularSettersCommuteAndSetRotKeepsRates) {
    using T = TypeParam;
    for (int i = 0; i < 50; ++i) {
        const Vec3<T> pos = this->rnd.vec(2), w = this->rnd.vec(3), al = this->rnd.vec(3);
        const Quat<T> q = this->rnd.rotation(), q2 = this->rnd.rotation();
        MovingFrame<T> a(pos, q), b(pos, q);
        a.set_ang_vel_local(w);
        a.set_ang_acc_local(al);
        b.set_ang_acc_local(al);
        b.set_ang_vel_local(w);
        EXPECT_TRUE(close_frame(a, b, this->tol, "ω then α vs α then ω"));
        EXPECT_TRUE(close_frame(a, MovingFrame<T>(pos, q, Vec3<T>::Zero(), w, Vec3<T>::Zero(), al), this->tol,
                                "setters vs constructor"));
        // Parent-expressed setters, either order.
        MovingFrame<T> c(pos, q), d(pos, q);
        c.set_ang_vel_parent(w);
        c.set_ang_acc_parent(al);
        d.set_ang_acc_parent(al);
        d.set_ang_vel_parent(w);
        EXPECT_TRUE(close_frame(c, d, this->tol, "parent setters, either order"));
        EXPECT_TRUE(close_vec(c.ang_vel_parent(), w, this->tol, "ω_parent round trip"));
        EXPECT_TRUE(close_vec(c.ang_acc_parent(), al, this->tol, "α_parent round trip"));
        // set_rot keeps ω_local and α_local.
        a.set_rot(q2);
        EXPECT_EQ(a.rot().coeffs(), q2.coeffs());
        EXPECT_TRUE(close_vec(a.ang_vel_local(), w, this->tol, "ω after set_rot"));
        EXPECT_TRUE(close_vec(a.ang_acc_local(), al, this->tol, "α after set_rot"));
        EXPECT_TRUE(close_mat(a.rotmat(), a.frame().rotmat(), 0.0, "rotmat"));
        EXPECT_TRUE(close_mat(a.rotmat(), Mat3<T>(q2.toRotationMatrix()), this->tol, "rotmat in sync"));
    }
}

TYPED_TEST(Api, QuaternionDerivativeSetters) {
    using T = TypeParam;
    const auto a = this->rnd.moving_frame();
    MovingFrame<T> b(a.pos(), a.rot(), a.vel(), Vec3<T>::Zero(), a.acc());
    b.set_rot_dtdt(a.rot_dtdt());  // α first: q̈ also holds ω's term, only α is taken
    b.set_rot_dt(a.rot_dt());
    EXPECT_TRUE(close_frame(b, a, this->tol, "set_rot_dt / set_rot_dtdt"));
    // A radial component in q̇ (along q) would change |q|: it is dropped.
    MovingFrame<T> c = a;
    c.set_rot_dt(Quat<T>(a.rot_dt().coeffs() + T(0.25) * a.rot().coeffs()));
    EXPECT_TRUE(close_frame(c, a, this->tol, "radial part of q̇"));
}

TYPED_TEST(Api, FrameToMovingFrameIsAtRestAndCastsRoundTrip) {
    using T = TypeParam;
    const Frame<T> f = this->rnd.frame();
    const MovingFrame<T> m(f);
    EXPECT_EQ(m.pos(), f.pos());
    EXPECT_EQ(m.rot().coeffs(), f.rot().coeffs());
    EXPECT_EQ(m.vel(), Vec3<T>::Zero());
    EXPECT_EQ(m.ang_vel_local(), Vec3<T>::Zero());
    const auto a = this->rnd.moving_frame();
    EXPECT_TRUE(close_frame(a.template cast<double>().template cast<T>(), a, 0.0, "cast round trip"));
    // ω and α are re-derived from q̇, q̈ in the wider type: equal to T's rounding.
    EXPECT_TRUE(close_frame(a.template cast<long double>(), a, 4 * std::numeric_limits<T>::epsilon(),
                            "cast to long double"));
    const auto p = this->rnd.moving_point();
    EXPECT_TRUE(approx_equal(p.template cast<double>().template cast<T>(), p, T(0)));
}

TYPED_TEST(Api, PositionLevelAgreesWithEigenIsometry) {
    using T = TypeParam;
    for (int i = 0; i < 100; ++i) {
        const Frame<T> a = this->rnd.frame(), b = this->rnd.frame();
        const auto iso = [](const Frame<T>& f) {
            Eigen::Transform<T, 3, Eigen::Isometry> x = Eigen::Transform<T, 3, Eigen::Isometry>::Identity();
            x.linear() = f.rot().toRotationMatrix();
            x.translation() = f.pos();
            return x;
        };
        const Vec3<T> p = this->rnd.vec(2);
        // a >> b applies a then b: X_c = X_b X_a in matrix order.
        const auto ab = iso(b) * iso(a);
        EXPECT_TRUE(close_vec((a >> b).pos(), Vec3<T>(ab.translation()), this->tol, "pos"));
        EXPECT_TRUE(close_mat((a >> b).rotmat(), Mat3<T>(ab.linear()), this->tol, "R"));
        EXPECT_TRUE(close_vec(Vec3<T>(p >> a >> b), Vec3<T>(ab * p), this->tol, "p >> a >> b"));
        EXPECT_TRUE(close_vec(Vec3<T>(p << a), Vec3<T>(iso(a).inverse() * p), this->tol, "p << a"));
        EXPECT_TRUE(close_vec((!a).pos(), Vec3<T>(iso(a).inverse().translation()), this->tol, "!a"));
    }
}

TYPED_TEST(Api, PointOperatorsTakeEigenExpressions) {
    using T = TypeParam;
    const auto f = this->rnd.moving_frame();
    const Vec3<T> p = this->rnd.vec(2), dp = this->rnd.vec(1);
    const Vec3<T> sum = p + dp;
    EXPECT_EQ(Vec3<T>((p + dp) >> f), Vec3<T>(sum >> f));
    EXPECT_EQ(Vec3<T>((p + dp) << f.frame()), Vec3<T>(sum << f.frame()));
    EXPECT_EQ(Vec3<T>((T(2) * p) >> f.frame() >> f), Vec3<T>(Vec3<T>(T(2) * p) >> f.frame() >> f));
}

TYPED_TEST(Api, HugeAndTinyQuaternionsNormalize) {
    using T = TypeParam;
    const T big = std::numeric_limits<T>::max() / 4, tiny = std::numeric_limits<T>::denorm_min();
    EXPECT_TRUE(close_quat(Frame<T>(Vec3<T>::Zero(), Quat<T>(big, big, 0, 0)).rot(),
                           Quat<T>(T(std::sqrt(0.5)), T(std::sqrt(0.5)), 0, 0), this->tol, "huge"));
    EXPECT_TRUE(close_quat(Frame<T>(Vec3<T>::Zero(), Quat<T>(0, 0, tiny, 0)).rot(), Quat<T>(0, 0, 1, 0), 0.0, "tiny"));
}

TYPED_TEST(Api, ErrorsNameTheClassTheUserCalled) {
    using T = TypeParam;
    const Vec3<T> z = Vec3<T>::Zero();
    EXPECT_NE(invalid_argument_message([&] { MovingFrame<T>(z, Quat<T>(0, 0, 0, 0)); })
                  .find("tframe::MovingFrame: rotation quaternion"),
              std::string::npos);
    MovingFrame<T> m;
    EXPECT_NE(invalid_argument_message([&] { m.set_rot(Quat<T>(0, 0, 0, 0)); }).find("tframe::MovingFrame::set_rot:"),
              std::string::npos);
    EXPECT_NE(invalid_argument_message([&] { m.set_pos(Vec3<T>(0, 0, std::numeric_limits<T>::quiet_NaN())); })
                  .find("tframe::MovingFrame::set_pos: position (0, 0, nan)"),
              std::string::npos);
}

TYPED_TEST(Api, CompoundAssignment) {
    using T = TypeParam;
    const auto a = this->rnd.moving_frame(), b = this->rnd.moving_frame();
    auto c = a;
    c >>= b;
    EXPECT_TRUE(close_frame(c, a >> b, 0.0, ">>="));
    c <<= b;
    EXPECT_TRUE(close_frame(c, (a >> b) << b, 0.0, "<<="));
    auto mc = a;
    mc >>= b.frame();
    EXPECT_TRUE(close_frame(mc, a >> b.frame(), 0.0, ">>= Frame"));
    Frame<T> f = a.frame();
    f >>= b.frame();
    EXPECT_TRUE(approx_equal(f, a.frame() >> b.frame(), T(0)));
    auto mp = this->rnd.moving_point();
    const auto mp0 = mp;
    mp >>= a;
    EXPECT_TRUE(approx_equal(mp, mp0 >> a, T(0)));
    mp <<= a;
    EXPECT_TRUE(approx_equal(mp, (mp0 >> a) << a, T(0)));
}

TEST(Printing, EveryComponentIsPrinted) {
    const MovingFrame<double> m(Vec3<double>(1, 2, 3), Quat<double>::Identity(), Vec3<double>(4, 5, 6),
                                Vec3<double>(0, 0, 2), Vec3<double>(7, 8, 9), Vec3<double>(0, 1, 0));
    std::ostringstream os;
    os << m;
    EXPECT_EQ(os.str(),
              "MovingFrame{pos=(1, 2, 3), rot=(1, 0, 0, 0), vel=(4, 5, 6), ang_vel_local=(0, 0, 2), "
              "acc=(7, 8, 9), ang_acc_local=(0, 1, 0), rot_dt=(0, 0, 0, 1), rot_dtdt=(-1, 0, 0.5, 0)}");
    std::ostringstream of;
    of << m.frame();
    EXPECT_EQ(of.str(), "Frame{pos=(1, 2, 3), rot=(1, 0, 0, 0)}");
    std::ostringstream op;
    op << MovingPoint<double>(Vec3<double>(1, 2, 3));
    EXPECT_EQ(op.str(), "MovingPoint{pos=(1, 2, 3), vel=(0, 0, 0), acc=(0, 0, 0)}");
}

TEST(PaperExamples, SpinningFrameCarriesAPoint) {
    // README case spin_z: B spins at 2 rad/s about z, A fixed at (1,0,0) in B.
    const MovingFrame<double> b(Vec3<double>::Zero(), Quat<double>::Identity(), Vec3<double>::Zero(),
                                Vec3<double>(0, 0, 2));
    const MovingFrame<double> a(Vec3<double>(1, 0, 0), Quat<double>::Identity());
    const auto c = a >> b;
    EXPECT_TRUE(close_vec(c.vel(), Vec3<double>(0, 2, 0), 1e-15, "v"));
    EXPECT_TRUE(close_vec(c.acc(), Vec3<double>(-4, 0, 0), 1e-15, "a"));
    // A point moving at 1 m/s along B's x, seen from the ground: Coriolis doubles.
    const auto p = MovingPoint<double>(Vec3<double>(1, 0, 0), Vec3<double>(1, 0, 0)) >> b;
    EXPECT_TRUE(close_vec(p.vel(), Vec3<double>(1, 2, 0), 1e-15, "v"));
    EXPECT_TRUE(close_vec(p.acc(), Vec3<double>(-4, 4, 0), 1e-15, "a"));
}

}  // namespace
}  // namespace tframe::test

namespace tframe::test {
namespace {

TEST(PaperExamples, ReadmeExample) {
    // The README's first example, verbatim in substance.
    MovingFrame<double> f10(Vec3<double>(0, 0, 1), Quat<double>::Identity(), Vec3<double>::Zero(),
                            Vec3<double>(0, 0, 2));
    MovingFrame<double> f21(Vec3<double>(1, 0, 0), Quat<double>::Identity(), Vec3<double>(0.5, 0, 0));
    const MovingFrame<double> f20 = f21 >> f10;
    EXPECT_TRUE(close_vec(f20.vel(), Vec3<double>(0.5, 2, 0), 1e-15, "vel"));
    EXPECT_TRUE(close_vec(f20.acc(), Vec3<double>(-4, 2, 0), 1e-15, "acc"));
    EXPECT_TRUE(close_frame(f20 << f10, f21, 1e-15, "f20 << f10"));
    const Vec3<double> p2(0, 1, 0);
    const Vec3<double> p0 = p2 >> f21 >> f10;
    EXPECT_TRUE(close_vec(p0, Vec3<double>(1, 1, 1), 1e-15, "p0"));
    const MovingPoint<double> m0 = MovingPoint<double>(p2) >> f20;
    EXPECT_TRUE(close_vec(m0.vel(), Vec3<double>(0.5 - 2, 2, 0), 1e-15, "m0.vel"));
}

}  // namespace
}  // namespace tframe::test
