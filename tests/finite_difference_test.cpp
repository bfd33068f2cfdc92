// Independent check of every velocity and acceleration formula: the T algebra in long
// double against 7-point central finite differences of position-level compositions
// (Frame, which carries no derivatives) along explicit trajectories
//     r(t) = r + ṙ t + r̈ t²/2,    q(t) = q ⊗ Exp(ω t + α t²/2)   (ω, α local)
// whose derivatives at t = 0 are exactly {ṙ, ω, r̈, α}.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <string>

#include "support/compare.hpp"
#include "support/random.hpp"
#include "tframe/tframe.hpp"

namespace tframe::test {
namespace {

using LD = long double;
using Pose = Frame<LD>;

/// Exp of a rotation vector φ (local): the unit quaternion (cos |φ|/2, sin |φ|/2 φ/|φ|).
Quat<LD> exp_map(const Vec3<LD>& phi) {
    const LD angle = phi.norm();
    if (angle == 0) return Quat<LD>::Identity();
    const Vec3<LD> v = std::sin(angle / 2) / angle * phi;
    return Quat<LD>(std::cos(angle / 2), v.x(), v.y(), v.z());
}

/// The pose of a moving frame at time t along the trajectory above.
Pose pose_at(const MovingFrame<LD>& f, LD t) {
    const Vec3<LD> r = f.pos() + f.vel() * t + f.acc() * (t * t / 2);
    const Vec3<LD> phi = f.ang_vel_local() * t + f.ang_acc_local() * (t * t / 2);
    return Pose(r, f.rot() * exp_map(phi));
}

MovingPoint<LD> point_at(const MovingPoint<LD>& p, LD t) {
    return MovingPoint<LD>(p.pos() + p.vel() * t + p.acc() * (t * t / 2));
}

/// The default step: truncation (h⁶) and rounding (eps/h²) errors both stay below 1e-11
/// for rates to ±3; the wide-range cases (rates to ±10, so h⁶ ω⁷ grows) use a smaller one.
constexpr LD kStep = 1e-3L;
constexpr LD kWideStep = 2e-4L;

/// 7-point central differences of f at 0: first and second derivative.
template <class V>
std::pair<V, V> derivatives(const std::function<V(LD)>& f, LD h = kStep) {
    std::array<V, 7> s;
    for (int k = -3; k <= 3; ++k) s[std::size_t(k + 3)] = f(LD(k) * h);
    const V d1 = (-s[0] + 9 * s[1] - 45 * s[2] + 45 * s[4] - 9 * s[5] + s[6]) / (60 * h);
    const V d2 = (2 * s[0] - 27 * s[1] + 270 * s[2] - 490 * s[3] + 270 * s[4] - 27 * s[5] + 2 * s[6]) /
                 (180 * h * h);
    return {d1, d2};
}

/// Checks ṙ, q̇, q̈, ω, α of `analytic` against finite differences of the pose function.
void expect_matches_differences(const std::function<Pose(LD)>& pose, const MovingFrame<LD>& analytic,
                                const std::string& what, LD h = kStep) {
    const double tol = 2e-10;  // observed maximum 2.7e-11 (wide ranges)
    const std::string log = "long double finite differences " + what.substr(0, what.find(", case"));
    const auto [v, a] = derivatives<Vec3<LD>>([&](LD t) { return pose(t).pos(); }, h);
    const auto [qd, qdd] = derivatives<Eigen::Matrix<LD, 4, 1>>([&](LD t) {
        const Quat<LD> q = pose(t).rot();
        return Eigen::Matrix<LD, 4, 1>(q.w(), q.x(), q.y(), q.z());
    }, h);
    const Quat<LD> q_dt(qd[0], qd[1], qd[2], qd[3]), q_dtdt(qdd[0], qdd[1], qdd[2], qdd[3]);
    const Quat<LD> q = pose(0).rot();
    // ω_loc = vec(2 q* q̇), α_loc = vec(2 q* q̈) (Eq. 9, 12), from the differenced q.
    const Vec3<LD> w = (q.conjugate() * q_dt).vec() * 2, al = (q.conjugate() * q_dtdt).vec() * 2;
    EXPECT_TRUE(close_vec(analytic.pos(), pose(0).pos(), tol, what + " pos", log));
    EXPECT_TRUE(close_quat(analytic.rot(), q, tol, what + " rot", log));
    EXPECT_TRUE(close_vec(analytic.vel(), v, tol, what + " vel", log));
    EXPECT_TRUE(close_vec(analytic.acc(), a, tol, what + " acc", log));
    EXPECT_TRUE(close_quat(analytic.rot_dt(), q_dt, tol, what + " rot_dt", log));
    EXPECT_TRUE(close_quat(analytic.rot_dtdt(), q_dtdt, tol, what + " rot_dtdt", log));
    EXPECT_TRUE(close_vec(analytic.ang_vel_local(), w, tol, what + " ang_vel_local", log));
    EXPECT_TRUE(close_vec(analytic.ang_acc_local(), al, tol, what + " ang_acc_local", log));
    EXPECT_TRUE(close_vec(analytic.ang_vel_parent(), Vec3<LD>(q * w), tol, what + " ang_vel_parent", log));
    EXPECT_TRUE(close_vec(analytic.ang_acc_parent(), Vec3<LD>(q * al), tol, what + " ang_acc_parent", log));
}

void expect_matches_differences(const std::function<Vec3<LD>(LD)>& pos, const MovingPoint<LD>& analytic,
                                const std::string& what) {
    const double tol = 2e-10;  // observed maximum 2.7e-11 (wide ranges)
    const std::string log = "long double finite differences " + what.substr(0, what.find(", case"));
    const auto [v, a] = derivatives<Vec3<LD>>(pos);
    EXPECT_TRUE(close_vec(analytic.pos(), pos(0), tol, what + " pos", log));
    EXPECT_TRUE(close_vec(analytic.vel(), v, tol, what + " vel", log));
    EXPECT_TRUE(close_vec(analytic.acc(), a, tol, what + " acc", log));
}

class FiniteDifferences : public ::testing::Test {
protected:
    RandomFrames<LD> rnd;
};

constexpr int kCases = 50;

TEST_F(FiniteDifferences, TrajectoryReproducesItsFrame) {
    for (int i = 0; i < kCases; ++i) {
        const auto a = rnd.moving_frame();
        expect_matches_differences([&](LD t) { return pose_at(a, t); }, a, "a itself, case " + std::to_string(i));
    }
}

TEST_F(FiniteDifferences, Compose) {
    for (int i = 0; i < kCases; ++i) {
        const auto a = rnd.moving_frame(), b = rnd.moving_frame();
        expect_matches_differences([&](LD t) { return pose_at(a, t) >> pose_at(b, t); }, a >> b,
                                   "a >> b, case " + std::to_string(i));
    }
}

TEST_F(FiniteDifferences, Inverse) {
    for (int i = 0; i < kCases; ++i) {
        const auto a = rnd.moving_frame();
        expect_matches_differences([&](LD t) { return !pose_at(a, t); }, !a, "!a, case " + std::to_string(i));
    }
}

TEST_F(FiniteDifferences, LeftShift) {
    for (int i = 0; i < kCases; ++i) {
        const auto a = rnd.moving_frame(), b = rnd.moving_frame();
        expect_matches_differences([&](LD t) { return pose_at(a, t) >> !pose_at(b, t); }, a << b,
                                   "a << b, case " + std::to_string(i));
    }
}

TEST_F(FiniteDifferences, EightFrameChainWithInverses) {
    for (int i = 0; i < 20; ++i) {
        std::array<MovingFrame<LD>, 8> x;
        for (auto& f : x) f = rnd.moving_frame();
        const auto analytic = x[0] >> x[1] >> !x[2] >> !x[3] >> x[4] << x[5] << x[6] >> x[7];
        expect_matches_differences(
            [&](LD t) {
                return pose_at(x[0], t) >> pose_at(x[1], t) >> !pose_at(x[2], t) >> !pose_at(x[3], t) >>
                       pose_at(x[4], t) >> !pose_at(x[5], t) >> !pose_at(x[6], t) >> pose_at(x[7], t);
            },
            analytic, "chain, case " + std::to_string(i));
    }
}

TEST_F(FiniteDifferences, MovingPointToParent) {
    for (int i = 0; i < kCases; ++i) {
        const auto b = rnd.moving_frame();
        const auto p = rnd.moving_point();
        expect_matches_differences([&](LD t) { return Vec3<LD>(point_at(p, t).pos() >> pose_at(b, t)); }, p >> b,
                                   "point >> b, case " + std::to_string(i));
    }
}

TEST_F(FiniteDifferences, MovingPointToLocal) {
    for (int i = 0; i < kCases; ++i) {
        const auto b = rnd.moving_frame();
        const auto p = rnd.moving_point();
        expect_matches_differences([&](LD t) { return Vec3<LD>(point_at(p, t).pos() << pose_at(b, t)); }, p << b,
                                   "point << b, case " + std::to_string(i));
    }
}

TEST_F(FiniteDifferences, WiderRanges) {
    // Positions to ±20 and rates to ±10 rad/s, as the held-out acceptance vectors use.
    for (int i = 0; i < kCases; ++i) {
        const auto a = rnd.moving_frame(20, 10), b = rnd.moving_frame(20, 10);
        const std::string at = ", case " + std::to_string(i);
        expect_matches_differences([&](LD t) { return pose_at(a, t) >> pose_at(b, t); }, a >> b, "wide a >> b" + at, kWideStep);
        expect_matches_differences([&](LD t) { return !pose_at(a, t); }, !a, "wide !a" + at, kWideStep);
        expect_matches_differences([&](LD t) { return pose_at(a, t) >> !pose_at(b, t); }, a << b, "wide a << b" + at, kWideStep);
    }
}

}  // namespace
}  // namespace tframe::test
