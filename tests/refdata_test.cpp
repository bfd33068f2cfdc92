// Replays every file and every column of the Chrono reference vectors
// (tests/data/chrono/README.md) through the scalar algebra, in float and double.
#include <gtest/gtest.h>

#include <string>

#include "support/compare.hpp"
#include "support/refdata.hpp"
#include "tframe/detail/eigen_bridge.hpp"
#include "tframe/tframe.hpp"

namespace tframe::test {
namespace {

Mat3<double> skew(const Vec3<double>& w) {
    Mat3<double> m;
    m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    return m;
}

/// Checks all 33 columns of an OUT block `p` against f.
template <class T>
::testing::AssertionResult matches_out(const RefTable& t, std::size_t row, const std::string& p,
                                       const MovingFrame<T>& f, double tol, const std::string& log_as) {
    const std::string at = t.where(row) + " " + p;
    auto r = close_vec(f.pos(), t.vec3(row, p + "_pos"), tol, at + "_pos", log_as);
    if (r) r = close_quat(f.rot(), t.quat(row, p + "_rot"), tol, at + "_rot", log_as);
    if (r) r = close_vec(f.vel(), t.vec3(row, p + "_posdt"), tol, at + "_posdt", log_as);
    if (r) r = close_vec(f.ang_vel_local(), t.vec3(row, p + "_angvel_loc"), tol, at + "_angvel_loc", log_as);
    if (r) r = close_vec(f.ang_vel_parent(), t.vec3(row, p + "_angvel_par"), tol, at + "_angvel_par", log_as);
    if (r) r = close_vec(f.acc(), t.vec3(row, p + "_posdt2"), tol, at + "_posdt2", log_as);
    if (r) r = close_vec(f.ang_acc_local(), t.vec3(row, p + "_angacc_loc"), tol, at + "_angacc_loc", log_as);
    if (r) r = close_vec(f.ang_acc_parent(), t.vec3(row, p + "_angacc_par"), tol, at + "_angacc_par", log_as);
    if (r) r = close_quat(f.rot_dt(), t.quat(row, p + "_rotdt"), tol, at + "_rotdt", log_as);
    if (r) r = close_quat(f.rot_dtdt(), t.quat(row, p + "_rotdt2"), tol, at + "_rotdt2", log_as);
    return r;
}

template <class T>
class ChronoReference : public ::testing::Test {
protected:
    static constexpr double ref_tol = Tol<T>::ref;
    static std::string log(const std::string& what) { return std::string(Tol<T>::name) + " refdata " + what; }
};
TYPED_TEST_SUITE(ChronoReference, Scalars);

TYPED_TEST(ChronoReference, Compose) {
    using T = TypeParam;
    const RefTable t("frames_compose.csv");
    ASSERT_EQ(t.rows(), 261u);
    for (std::size_t i = 0; i < t.rows(); ++i) {
        const auto c = t.in_frame<T>(i, "A") >> t.in_frame<T>(i, "B");
        EXPECT_TRUE(matches_out(t, i, "C", c, this->ref_tol, this->log("A >> B")));
    }
}

TYPED_TEST(ChronoReference, CompoundCompose) {
    using T = TypeParam;
    const RefTable t("frames_compose.csv");
    for (std::size_t i = 0; i < t.rows(); ++i) {
        auto a = t.in_frame<T>(i, "A");
        a >>= t.in_frame<T>(i, "B");
        EXPECT_TRUE(matches_out(t, i, "C", a, this->ref_tol, this->log("A >>= B")));
    }
}

TYPED_TEST(ChronoReference, Inverse) {
    using T = TypeParam;
    const RefTable t("frame_inverse.csv");
    ASSERT_EQ(t.rows(), 261u);
    for (std::size_t i = 0; i < t.rows(); ++i)
        EXPECT_TRUE(matches_out(t, i, "Ainv", !t.in_frame<T>(i, "A"), this->ref_tol, this->log("!A")));
}

TYPED_TEST(ChronoReference, QuaternionDerivativesAndMatrices) {
    using T = TypeParam;
    const double tol = this->ref_tol;
    const RefTable t("frame_quat_derivs.csv");
    ASSERT_EQ(t.rows(), 261u);
    const std::string log = this->log("quaternion derivatives");
    for (std::size_t i = 0; i < t.rows(); ++i) {
        const auto a = t.in_frame<T>(i, "A");
        const std::string at = t.where(i);
        EXPECT_TRUE(close_quat(a.rot_dt(), t.quat(i, "A_rotdt"), tol, at + " rotdt", log));
        EXPECT_TRUE(close_quat(a.rot_dtdt(), t.quat(i, "A_rotdt2"), tol, at + " rotdt2", log));
        EXPECT_TRUE(close_vec(a.ang_vel_local(), t.vec3(i, "A_angvel_loc_rt"), tol, at + " angvel_loc", log));
        EXPECT_TRUE(close_vec(a.ang_vel_parent(), t.vec3(i, "A_angvel_par"), tol, at + " angvel_par", log));
        EXPECT_TRUE(close_vec(a.ang_acc_local(), t.vec3(i, "A_angacc_loc_rt"), tol, at + " angacc_loc", log));
        EXPECT_TRUE(close_vec(a.ang_acc_parent(), t.vec3(i, "A_angacc_par"), tol, at + " angacc_par", log));
        EXPECT_TRUE(close_mat(a.rotmat(), t.mat3(i, "A_R"), tol, at + " R", log));
        // Ṙ = R [ω_loc]×, R̈ = R([α_loc]× + [ω_loc]×²), from our R, ω and α.
        const Mat3<double> R = a.rotmat().template cast<double>();
        const Mat3<double> W = skew(a.ang_vel_local().template cast<double>());
        const Mat3<double> A = skew(a.ang_acc_local().template cast<double>());
        EXPECT_TRUE(close_mat(Mat3<double>(R * W), t.mat3(i, "A_Rdt"), tol, at + " Rdt", log));
        EXPECT_TRUE(close_mat(Mat3<double>(R * (A + W * W)), t.mat3(i, "A_Rdt2"), tol, at + " Rdt2", log));
    }
}

TYPED_TEST(ChronoReference, PointTransform) {
    using T = TypeParam;
    const double tol = this->ref_tol;
    const RefTable t("point_transform.csv");
    ASSERT_EQ(t.rows(), 261u);
    const std::string log = this->log("point transform");
    for (std::size_t i = 0; i < t.rows(); ++i) {
        const Frame<T> b(t.vec3(i, "B_pos").cast<T>(), t.quat(i, "B_rot").cast<T>());
        const MovingFrame<T> mb(b);
        const Vec3<T> p = t.vec3(i, "p").cast<T>();
        const std::string at = t.where(i);
        EXPECT_TRUE(close_vec(p >> b, t.vec3(i, "pt_l2p"), tol, at + " p >> B", log));
        EXPECT_TRUE(close_vec(p >> mb, t.vec3(i, "pt_l2p"), tol, at + " p >> moving B", log));
        EXPECT_TRUE(close_vec(p << b, t.vec3(i, "pt_p2l"), tol, at + " p << B", log));
        EXPECT_TRUE(close_vec(p << mb, t.vec3(i, "pt_p2l"), tol, at + " p << moving B", log));
        Vec3<T> q = p;
        q >>= b;
        EXPECT_TRUE(close_vec(q, t.vec3(i, "pt_l2p"), tol, at + " p >>= B", log));
        q = p;
        q <<= b;
        EXPECT_TRUE(close_vec(q, t.vec3(i, "pt_p2l"), tol, at + " p <<= B", log));
        EXPECT_TRUE(close_vec(Vec3<T>(b.rotmat() * p), t.vec3(i, "dir_l2p"), tol, at + " R p", log));
        EXPECT_TRUE(close_vec(Vec3<T>(b.rotmat().transpose() * p), t.vec3(i, "dir_p2l"), tol, at + " R^T p", log));
    }
}

TYPED_TEST(ChronoReference, PointKinematics) {
    using T = TypeParam;
    const double tol = this->ref_tol;
    const RefTable t("point_kinematics.csv");
    ASSERT_EQ(t.rows(), 261u);
    const std::string log = this->log("point kinematics");
    for (std::size_t i = 0; i < t.rows(); ++i) {
        const auto b = t.in_frame<T>(i, "B");
        const Vec3<T> p = t.vec3(i, "p").cast<T>(), v = t.vec3(i, "pdt").cast<T>(), a = t.vec3(i, "pdt2").cast<T>();
        const std::string at = t.where(i);
        const auto fixed = MovingPoint<T>(p) >> b;
        const auto moving = MovingPoint<T>(p, v, a) >> b;
        const auto rel = MovingPoint<T>(p, v, a) << b;
        EXPECT_TRUE(close_vec(fixed.pos(), Vec3<T>(p >> b.frame()), tol, at + " fixed pos", log));
        EXPECT_TRUE(close_vec(fixed.vel(), t.vec3(i, "spd_fixed_l2p"), tol, at + " spd_fixed_l2p", log));
        EXPECT_TRUE(close_vec(fixed.acc(), t.vec3(i, "acc_fixed_l2p"), tol, at + " acc_fixed_l2p", log));
        EXPECT_TRUE(close_vec((MovingPoint<T>(p, v) >> b).vel(), t.vec3(i, "spd_moving_l2p"), tol,
                              at + " spd_moving_l2p", log));
        EXPECT_TRUE(close_vec(moving.vel(), t.vec3(i, "spd_moving_l2p"), tol, at + " spd_moving_l2p", log));
        EXPECT_TRUE(close_vec(moving.acc(), t.vec3(i, "acc_moving_l2p"), tol, at + " acc_moving_l2p", log));
        EXPECT_TRUE(close_vec(rel.pos(), Vec3<T>(p << b.frame()), tol, at + " p2l pos", log));
        EXPECT_TRUE(close_vec(rel.vel(), t.vec3(i, "spd_p2l"), tol, at + " spd_p2l", log));
        EXPECT_TRUE(close_vec(rel.acc(), t.vec3(i, "acc_p2l"), tol, at + " acc_p2l", log));
    }
}

TYPED_TEST(ChronoReference, LeftShift) {
    using T = TypeParam;
    const RefTable t("frames_lshift.csv");
    ASSERT_EQ(t.rows(), 261u);
    for (std::size_t i = 0; i < t.rows(); ++i) {
        const auto a = t.in_frame<T>(i, "A");
        const auto b = t.in_frame<T>(i, "B");
        EXPECT_TRUE(matches_out(t, i, "D", a << b, this->ref_tol, this->log("A << B")));
        EXPECT_TRUE(matches_out(t, i, "Dvi", a >> !b, this->ref_tol, this->log("A >> !B")));
        auto c = a;
        c <<= b;
        EXPECT_TRUE(matches_out(t, i, "D", c, this->ref_tol, this->log("A <<= B")));
    }
}

TYPED_TEST(ChronoReference, QuaternionOps) {
    using T = TypeParam;
    using namespace detail;
    const double tol = this->ref_tol;
    const RefTable t("quaternion_ops.csv");
    ASSERT_EQ(t.rows(), 261u);
    const std::string log = this->log("quaternion ops");
    for (std::size_t i = 0; i < t.rows(); ++i) {
        const Quat<T> qa = t.quat(i, "qa").cast<T>(), qb = t.quat(i, "qb").cast<T>();
        const Vec3<T> v = t.vec3(i, "v").cast<T>();
        const std::string at = t.where(i);
        EXPECT_TRUE(close_quat(eigen(qmul(lanes(qa), lanes(qb))), t.quat(i, "qa_mul_qb"), tol, at + " qa*qb", log));
        EXPECT_TRUE(close_quat(eigen(qmul(lanes(qb), lanes(qa))), t.quat(i, "qa_shr_qb"), tol, at + " qa>>qb", log));
        EXPECT_TRUE(close_quat(eigen(conj(lanes(qa))), t.quat(i, "conj_qa"), tol, at + " conj", log));
        // The same rotations through the public API: a frame at the origin.
        const Frame<T> fa(Vec3<T>::Zero(), qa), fb(Vec3<T>::Zero(), qb);
        EXPECT_TRUE(close_quat((fb >> fa).rot(), t.quat(i, "qa_mul_qb"), tol, at + " (fb >> fa).rot", log));
        EXPECT_TRUE(close_quat((!fa).rot(), t.quat(i, "conj_qa"), tol, at + " (!fa).rot", log));
        EXPECT_TRUE(close_vec(v >> fa, t.vec3(i, "qa_rotate_v"), tol, at + " rotate", log));
        EXPECT_TRUE(close_vec(v << fa, t.vec3(i, "qa_rotateback_v"), tol, at + " rotate back", log));
        EXPECT_TRUE(close_mat(fa.rotmat(), t.mat3(i, "R_qa"), tol, at + " R(qa)", log));
    }
}

/// Builds slot s of chain case c as the README describes: X_s, or !X_s when inverted.
template <class T>
struct Chain {
    std::vector<MovingFrame<T>> x;  // stored not inverted, slots 0..7
    std::vector<bool> inverted;
};

template <class T>
Chain<T> load_chain(const RefTable& t, std::size_t chain_case) {
    Chain<T> c;
    for (std::size_t s = 0; s < 8; ++s) {
        const std::size_t row = chain_case * 8 + s;
        EXPECT_EQ(t.text(row, "slot"), std::to_string(s));
        c.x.push_back(t.in_frame<T>(row, "X"));
        c.inverted.push_back(t.text(row, "inverted") == "1");
    }
    return c;
}

template <class T>
class ChronoChain : public ChronoReference<T> {};
TYPED_TEST_SUITE(ChronoChain, Scalars);

TYPED_TEST(ChronoChain, CumulativeProducts) {
    using T = TypeParam;
    const RefTable t("chain_frames.csv");
    ASSERT_EQ(t.rows(), 512u);
    // Eight products in a row amplify rounding: float is held to 5x its one-op bound.
    const double tol = std::is_same_v<T, float> ? 5 * this->ref_tol : this->ref_tol;
    for (std::size_t c = 0; c < 64; ++c) {
        const Chain<T> chain = load_chain<T>(t, c);
        MovingFrame<T> cum = chain.x[0];
        EXPECT_TRUE(matches_out(t, c * 8, "cum", cum, tol, this->log("chain cumulative")));
        for (std::size_t s = 1; s < 8; ++s) {
            cum = cum >> (chain.inverted[s] ? !chain.x[s] : chain.x[s]);
            EXPECT_TRUE(matches_out(t, c * 8 + s, "cum", cum, tol, this->log("chain cumulative")));
        }
    }
}

TYPED_TEST(ChronoChain, RobotAndConveyorThreeWays) {
    using T = TypeParam;
    const RefTable frames("chain_frames.csv");
    const RefTable t("chain_result.csv");
    ASSERT_EQ(t.rows(), 64u);
    const double tol = std::is_same_v<T, float> ? 5 * this->ref_tol : this->ref_tol;
    for (std::size_t c = 0; c < 64; ++c) {
        const auto& x = load_chain<T>(frames, c).x;
        const auto &x87 = x[0], &x70 = x[1], &x10 = x[2], &x21 = x[3], &x32 = x[4], &x43 = x[5], &x54 = x[6],
                   &x65 = x[7];
        // χ_86 = χ_87 >> χ_70 >> !χ_10 >> !χ_21 >> !χ_32 >> !χ_43 >> !χ_54 >> !χ_65
        const auto r = x87 >> x70 >> !x10 >> !x21 >> !x32 >> !x43 >> !x54 >> !x65;
        // χ_86 = χ_87 >> χ_70 >> !(χ_65 >> χ_54 >> χ_43 >> χ_32 >> χ_21 >> χ_10)
        const auto rman = x87 >> x70 >> !(x65 >> x54 >> x43 >> x32 >> x21 >> x10);
        // χ_86 = χ_87 >> χ_70 << χ_10 << χ_21 << χ_32 << χ_43 << χ_54 << χ_65
        const auto rls = x87 >> x70 << x10 << x21 << x32 << x43 << x54 << x65;
        const std::string log = this->log("chain result");
        EXPECT_TRUE(matches_out(t, c, "R", r, tol, log));
        EXPECT_TRUE(matches_out(t, c, "Rman", rman, tol, log));
        EXPECT_TRUE(matches_out(t, c, "Rls", rls, tol, log));

        const Vec3<T> p8 = t.vec3(c, "p8").template cast<T>();
        const std::string at = t.where(c);
        const Vec3<T> p6 = p8 >> x87 >> x70 >> !x10 >> !x21 >> !x32 >> !x43 >> !x54 >> !x65;
        EXPECT_TRUE(close_vec(p6, t.vec3(c, "p8_in6_vecchain"), tol, at + " p8 vector chain", log));
        EXPECT_TRUE(close_vec(Vec3<T>(p8 >> r), t.vec3(c, "p8_in6"), tol, at + " p8 >> R", log));
        const auto mp = MovingPoint<T>(p8) >> r;
        EXPECT_TRUE(close_vec(mp.vel(), t.vec3(c, "p8_spd_in6"), tol, at + " p8 speed", log));
        EXPECT_TRUE(close_vec(mp.acc(), t.vec3(c, "p8_acc_in6"), tol, at + " p8 acceleration", log));
    }
}

}  // namespace
}  // namespace tframe::test
