// tests/trajectory_test.cpp - Trajectory<T> and deskew, as specifications:
//   - cubic against SciPy (tests/data/trajectories, make_reference.py): CubicSpline
//     natural for positions, RotationSpline for rotations, rates and accelerations;
//   - linear against its closed form (long double, Eigen's slerp);
//   - both against 7-point central finite differences, in long double, of the
//     evaluated poses;
//   - the batched path against the scalar one on every ISA, sorted and unsorted, 1 and
//     2 threads bit for bit; hostile inputs (times, TUM lines, evaluation times);
//   - deskew against an independent per-point computation with Eigen isometries.
#include "tframe/trajectory.hpp"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/compare.hpp"
#include "support/errors.hpp"

namespace {

using namespace tframe;
using tframe::test::close_to;
using tframe::test::ErrorLog;

const std::string kData = TFRAME_TRAJ_DATA_DIR;

template <class T>
class TrajectoryTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(TrajectoryTyped, Scalars);

template <class T>
std::string tname() {
    return std::is_same_v<T, float> ? "float" : "double";
}

/// One row of NAME_at.csv: t, then 19 values (see make_reference.py).
struct RefRow {
    double t;
    double v[19];
};

std::vector<RefRow> read_ref(const std::string& name) {
    std::ifstream in(kData + "/" + name + "_at.csv");
    EXPECT_TRUE(in.good()) << name;
    std::string line;
    std::getline(in, line);
    std::vector<RefRow> rows;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        RefRow r{};
        char comma;
        ls >> r.t;
        for (double& x : r.v) ls >> comma >> x;
        rows.push_back(r);
    }
    return rows;
}

std::vector<double> times_of(const std::vector<RefRow>& rows) {
    std::vector<double> t;
    for (const auto& r : rows) t.push_back(r.t);
    return t;
}

/// Tolerances against SciPy, relative to max(1, |value|) (double; float: see below).
/// The references are SciPy's converged spline (make_reference.py explains why); the
/// budgets are about 10x the observed maxima (printed at exit).
struct Tol {
    double pos, vel, acc, rot, rate, ang_acc;
};
template <class T>
Tol scipy_tol() {
    if constexpr (std::is_same_v<T, double>) return {1e-14, 1e-13, 1e-12, 3e-14, 1e-12, 2e-12};
    else return {4e-7, 5e-5, 1e-4, 5e-6, 1e-4, 2e-4};
}

/// The text of tests/data/trajectories/NAME.tum with every second pose's quaternion
/// negated: q and −q are the same rotation, so the curve must be the same (never the long
/// way round from q_k to −q_{k+1}).
std::string tum_with_alternating_signs(const std::string& name) {
    std::ifstream in(kData + "/" + name + ".tum");
    std::ostringstream out;
    out.precision(17);
    std::string line;
    bool flip = false;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') {
            out << line << "\n";
            continue;
        }
        std::istringstream ls(line);
        double v[8];
        for (double& x : v) ls >> x;
        for (int k = 4; k < 8 && flip; ++k) v[k] = -v[k];
        for (int k = 0; k < 8; ++k) out << v[k] << (k == 7 ? "\n" : " ");
        flip = !flip;
    }
    return out.str();
}

template <class T>
Trajectory<T> read_case(const std::string& name, Interp interp, bool alternating_signs) {
    if (!alternating_signs) return Trajectory<T>::read_tum(kData + "/" + name + ".tum", interp);
    std::istringstream in(tum_with_alternating_signs(name));
    return Trajectory<T>::parse_tum(in, name + " (alternating signs)", interp);
}

template <class T>
void compare_with_scipy(const std::string& name, bool alternating_signs = false) {
    const auto rows = read_ref(name);
    ASSERT_FALSE(rows.empty());
    const auto traj = read_case<T>(name, Interp::cubic, alternating_signs);
    const std::vector<double> times = times_of(rows);
    const MovingFrameBatch<T> m = traj.eval(times);
    const Tol tol = scipy_tol<T>();
    const std::string log = "scipy." + name + "." + tname<T>();
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const RefRow& r = rows[i];
        const MovingFrame<T> f = m.get(i);
        const std::string at = name + " t=" + std::to_string(r.t) + " (row " + std::to_string(i) + ")";
        // The same rotation: q or −q.
        const double sign = f.rot().w() * r.v[9] + f.rot().x() * r.v[10] + f.rot().y() * r.v[11] +
                                        f.rot().z() * r.v[12] <
                                    0
                                ? -1.0
                                : 1.0;
        for (int k = 0; k < 3; ++k) {
            EXPECT_TRUE(close_to(f.pos()[k], r.v[k], tol.pos, at + " position", log + ".position"));
            EXPECT_TRUE(close_to(f.vel()[k], r.v[3 + k], tol.vel, at + " velocity", log + ".velocity"));
            EXPECT_TRUE(close_to(f.acc()[k], r.v[6 + k], tol.acc, at + " acceleration", log + ".acceleration"));
            EXPECT_TRUE(close_to(f.ang_vel_local()[k], r.v[13 + k], tol.rate, at + " angular rate (body)",
                                 log + ".angular_rate"));
            EXPECT_TRUE(close_to(f.ang_acc_local()[k], r.v[16 + k], tol.ang_acc, at + " angular acceleration (body)",
                                 log + ".angular_acceleration"));
        }
        const T q[4] = {f.rot().w(), f.rot().x(), f.rot().y(), f.rot().z()};
        for (int k = 0; k < 4; ++k)
            EXPECT_TRUE(close_to(sign * q[k], r.v[9 + k], tol.rot, at + " quaternion", log + ".quaternion"));
    }
}

TYPED_TEST(TrajectoryTyped, CubicMatchesScipyAtAbsoluteUnixTimesFarFromTheOrigin) {
    compare_with_scipy<TypeParam>("unix");
}
TYPED_TEST(TrajectoryTyped, CubicMatchesScipyForTinyRotations) { compare_with_scipy<TypeParam>("small"); }
TYPED_TEST(TrajectoryTyped, CubicMatchesScipyWithTwoPoses) { compare_with_scipy<TypeParam>("two"); }
TYPED_TEST(TrajectoryTyped, CubicMatchesScipyWhenConsecutiveQuaternionsAlternateInSign) {
    compare_with_scipy<TypeParam>("unix", true);
    compare_with_scipy<TypeParam>("small", true);
}

// ---- the poses of a TUM file, read independently ----

struct TumPose {
    double t;
    Eigen::Matrix<long double, 3, 1> p;
    Eigen::Quaternion<long double> q;
};
std::vector<TumPose> read_tum_ld(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::vector<TumPose> out;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream ls(line);
        double v[8];
        for (double& x : v) ls >> x;
        out.push_back({v[0], {v[1], v[2], v[3]}, Eigen::Quaternion<long double>(v[7], v[4], v[5], v[6]).normalized()});
    }
    return out;
}

template <class T>
void expect_linear_closed_form(bool alternating_signs) {
    const std::string path = kData + "/unix.tum";
    const auto poses = read_tum_ld(path);
    const auto traj = read_case<T>("unix", Interp::linear, alternating_signs);
    const std::vector<double> times = times_of(read_ref("unix"));
    const MovingFrameBatch<T> m = traj.eval(times);
    using LD = long double;
    const double tp = std::is_same_v<T, double> ? 1e-12 : 2e-7, tr = std::is_same_v<T, double> ? 1e-12 : 4e-5;
    const std::string log = "linear_closed_form." + tname<T>();
    for (std::size_t i = 0; i < times.size(); ++i) {
        const double t = times[i];
        std::size_t k = std::size_t(std::upper_bound(poses.begin(), poses.end(), t, [](double x, const TumPose& p) {
                                        return x < p.t;
                                    }) - poses.begin()) - 1;
        k = std::min(k, poses.size() - 2);
        const LD h = LD(poses[k + 1].t) - LD(poses[k].t), u = (LD(t) - LD(poses[k].t)) / h;
        const auto p = poses[k].p + u * (poses[k + 1].p - poses[k].p);
        const auto v = (poses[k + 1].p - poses[k].p) / h;
        Eigen::Quaternion<LD> rel = poses[k].q.conjugate() * poses[k + 1].q;
        if (rel.w() < 0) rel.coeffs() = -rel.coeffs();
        const Eigen::AngleAxis<LD> aa(rel);
        const Eigen::Matrix<LD, 3, 1> w = aa.axis() * aa.angle() / h;
        const Eigen::Quaternion<LD> q = poses[k].q * Eigen::Quaternion<LD>(Eigen::AngleAxis<LD>(u * aa.angle(), aa.axis()));
        const MovingFrame<T> f = m.get(i);
        const std::string at = "t=" + std::to_string(t);
        for (int c = 0; c < 3; ++c) {
            EXPECT_TRUE(close_to(f.pos()[c], double(p[c]), tp, at + " position", log + ".position"));
            EXPECT_TRUE(close_to(f.vel()[c], double(v[c]), 64 * tr, at + " velocity", log + ".velocity"));
            EXPECT_TRUE(close_to(f.ang_vel_local()[c], double(w[c]), 64 * tr, at + " angular velocity", log + ".angular_velocity"));
            EXPECT_EQ(f.acc()[c], T(0)) << at;
            // α = 0 is stored as q̈ = q ⊗ (−¼|ω|², 0): read back, rounding of |ω|² size
            const double w2 = f.ang_vel_local().squaredNorm();
            EXPECT_NEAR(f.ang_acc_local()[c], 0.0, 8 * std::numeric_limits<T>::epsilon() * (1 + w2)) << at;
        }
        const double sign = double(q.w()) * f.rot().w() + double(q.vec().dot(f.rot().vec().template cast<LD>())) < 0 ? -1 : 1;
        EXPECT_TRUE(close_to(sign * f.rot().w(), double(q.w()), tr, at + " q.w", log + ".quaternion"));
        for (int c = 0; c < 3; ++c)
            EXPECT_TRUE(close_to(sign * f.rot().vec()[c], double(q.vec()[c]), tr, at + " q.vec", log + ".quaternion"));
    }
}

TYPED_TEST(TrajectoryTyped, LinearIsTheClosedFormSlerp) {
    expect_linear_closed_form<TypeParam>(false);
    expect_linear_closed_form<TypeParam>(true);  // q and −q alternating between the poses
}

// ---- finite differences of the evaluated poses (long double) ----

/// Checks ṙ, r̈, ω, α of eval at t against 7-point central differences of the poses
/// evaluated at t + jδ (δ = 2⁻¹⁰ s: a multiple of the time's ulp at 1.7e9, so every
/// t + jδ is exact). The budgets cover the stencil's truncation (δ⁶ f⁽⁷⁾/140 with rates of
/// up to 100 rad/s here) and the rounding of double poses (ε/δ²).
void check_finite_differences(const Trajectory<double>& traj, double t, const std::string& log) {
    using LD = long double;
    const double delta = std::ldexp(1.0, -10);
    std::vector<double> ts;
    for (int j = -3; j <= 3; ++j) ts.push_back(t + j * delta);
    const MovingFrameBatch<double> m = traj.eval(ts);
    std::vector<Eigen::Matrix<LD, 3, 1>> p;
    std::vector<Eigen::Matrix<LD, 4, 1>> q;
    for (std::size_t j = 0; j < ts.size(); ++j) {
        const MovingFrame<double> f = m.get(j);
        p.push_back(f.pos().cast<LD>());
        Eigen::Matrix<LD, 4, 1> qq(f.rot().w(), f.rot().x(), f.rot().y(), f.rot().z());
        if (!q.empty() && qq.dot(q.front()) < 0) qq = -qq;
        q.push_back(qq);
    }
    const LD d = delta;
    const auto d1 = [&](const auto& x) {
        return ((x[6] - x[0]) / 60 - 3 * (x[5] - x[1]) / 20 + 3 * (x[4] - x[2]) / 4) / d;
    };
    const auto d2 = [&](const auto& x) {
        return ((x[6] + x[0]) / 90 - 3 * (x[5] + x[1]) / 20 + 3 * (x[4] + x[2]) / 2 - 49 * x[3] / 18) / (d * d);
    };
    const MovingFrame<double> f = m.get(3);
    const Eigen::Matrix<LD, 3, 1> v = d1(p), a = d2(p);
    const Eigen::Matrix<LD, 4, 1> qd = d1(q), qdd = d2(q);
    const Eigen::Quaternion<LD> q0(q[3][0], q[3][1], q[3][2], q[3][3]);
    const Eigen::Quaternion<LD> qdq(qd[0], qd[1], qd[2], qd[3]), qddq(qdd[0], qdd[1], qdd[2], qdd[3]);
    const Eigen::Matrix<LD, 3, 1> w = LD(2) * (q0.conjugate() * qdq).vec();      // ω_loc = vec(2 q* q̇)
    const Eigen::Matrix<LD, 3, 1> al = LD(2) * (q0.conjugate() * qddq).vec();    // α_loc = vec(2 q* q̈)
    const std::string at = log + " t=" + std::to_string(t);
    for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(close_to(f.vel()[c], double(v[c]), 5e-9, at + " velocity", log + ".velocity"));
        EXPECT_TRUE(close_to(f.acc()[c], double(a[c]), 2e-8, at + " acceleration", log + ".acceleration"));
        EXPECT_TRUE(close_to(f.ang_vel_local()[c], double(w[c]), 5e-9, at + " angular velocity", log + ".angular_velocity"));
        EXPECT_TRUE(close_to(f.ang_acc_local()[c], double(al[c]), 2e-8, at + " angular acceleration",
                             log + ".angular_acceleration"));
    }
}

TEST(Trajectory, BothInterpolationsMatchFiniteDifferencesOfTheirPoses) {
    // The unix times and rotations; positions moved near the origin, so that the
    // differences of double positions carry the digits.
    const auto poses = read_tum_ld(kData + "/unix.tum");
    std::vector<double> times;
    std::vector<Frame<double>> frames;
    for (const auto& p : poses) {
        times.push_back(p.t);
        const Eigen::Matrix<long double, 3, 1> r = p.p - poses.front().p;
        frames.emplace_back(Vec3<double>(double(r.x()), double(r.y()), double(r.z())),
                            Quat<double>(double(p.q.w()), double(p.q.x()), double(p.q.y()), double(p.q.z())));
    }
    std::mt19937_64 rng(13);
    for (Interp interp : {Interp::linear, Interp::cubic}) {
        const Trajectory<double> traj(times, frames, interp);
        for (std::size_t k = 0; k + 1 < times.size(); ++k) {
            // two times per segment, 4δ from its ends (the stencil stays inside)
            const double margin = 4 * std::ldexp(1.0, -10);
            if (times[k + 1] - times[k] < 3 * margin) continue;
            std::uniform_real_distribution<double> u(times[k] + margin, times[k + 1] - margin);
            for (int j = 0; j < 2; ++j) check_finite_differences(traj, u(rng), std::string("fd.") + interp_name(interp));
        }
    }
}

TEST(Trajectory, CubicIsTwiceContinuouslyDifferentiableAtThePoses) {
    // Large rotations, uneven steps, near t = 0 where 1e-12 s is resolvable.
    std::mt19937_64 rng(7);
    std::normal_distribution<double> g(0, 1);
    std::vector<double> times{0};
    std::vector<Frame<double>> poses;
    Quat<double> q = Quat<double>::Identity();
    for (int i = 0; i < 15; ++i) {
        if (i > 0) times.push_back(times.back() + 0.05 + 0.5 * std::abs(g(rng)));
        const Vec3<double> axis = Vec3<double>(g(rng), g(rng), g(rng)).normalized();
        q = q * Quat<double>(Eigen::AngleAxisd(1.0 + std::abs(g(rng)), axis));
        poses.emplace_back(Vec3<double>(g(rng), g(rng), g(rng)), q);
    }
    const Trajectory<double> traj(times, poses, Interp::cubic);
    for (std::size_t k = 1; k + 1 < times.size(); ++k) {
        const std::vector<double> ts{times[k] - 1e-12, times[k]};
        const MovingFrameBatch<double> m = traj.eval(ts);
        const MovingFrame<double> a = m.get(0), b = m.get(1);
        for (int c = 0; c < 3; ++c) {
            EXPECT_TRUE(close_to(a.ang_vel_local()[c], b.ang_vel_local()[c], 1e-9, "ω at pose " + std::to_string(k), "c2.angular_velocity"));
            EXPECT_TRUE(close_to(a.ang_acc_local()[c], b.ang_acc_local()[c], 1e-7, "α at pose " + std::to_string(k), "c2.angular_acceleration"));
            EXPECT_TRUE(close_to(a.acc()[c], b.acc()[c], 1e-7, "r̈ at pose " + std::to_string(k), "c2.acceleration"));
        }
        EXPECT_TRUE(approx_equal(b.frame(), poses[k]));  // passes through the poses
    }
}

// ---- the rotation spline's rates: solved to a tolerance, or an error naming the pose ----

/// The message of what f throws (a tframe::Error's without "tframe: ", support/errors.hpp).
template <class F>
std::string message_of(F f) {
    try {
        f();
    } catch (const std::exception& e) {
        return tframe::test::message_text(e);
    }
    return "(no exception)";
}


/// The relative jump of α across inner pose k: |α(t_k) − α(t_k − δ)| / max(|α⁻|, |α⁺|),
/// δ = 1e-10 h_k−1 (the jerk's share of the difference: about 1e-10 of α).
double alpha_jump(const Trajectory<double>& traj, std::size_t k) {
    const std::vector<double>& t = traj.times();
    const std::vector<double> ts{t[k] - 1e-10 * (t[k] - t[k - 1]), t[k]};
    const MovingFrameBatch<double> m = traj.eval(ts);
    const Vec3<double> a = m.get(0).ang_acc_local(), b = m.get(1).ang_acc_local();
    return (a - b).norm() / std::max({a.norm(), b.norm(), 1e-300});
}

/// The angle between two rotations (rad).
double angle_between(const Quat<double>& a, const Quat<double>& b) { return a.angularDistance(b); }

/// A TUM text of poses at the origin.
std::string tum_of(const std::vector<double>& t, const std::vector<Quat<double>>& q) {
    std::ostringstream o;
    o << std::setprecision(17);
    for (std::size_t i = 0; i < t.size(); ++i)
        o << t[i] << " 0 0 0 " << q[i].x() << " " << q[i].y() << " " << q[i].z() << " " << q[i].w() << "\n";
    return o.str();
}

// Issue 23's poses: the fixed-point iteration (SciPy's, and this library's former one with
// a stall test) stops 0.27 rad from the spline. The reference is SciPy's RotationSpline
// iterated to convergence (MAX_ITER = 1000, TOL = 1e-15; scalar-last input, body rates).
TEST(Trajectory, TheRotationSplineIsSolvedToItsToleranceWhereTheFixedPointIterationStalls) {
    std::istringstream in(
        "0.0 0 0 0 0 0 0 1\n"
        "1.872 0 0 0 0.546325906191483 -0.08164468586402858 -0.8195121101500906 0.1525190178684772\n"
        "2.682 0 0 0 0.6282358515771748 -0.0717455434321545 -0.7494069744721822 0.19637076769004394\n"
        "2.763 0 0 0 0.4012395333804597 -0.9151625480583535 0.025661590582188414 0.028737262443816407\n");
    const auto traj = Trajectory<double>::parse_tum(in, "issue23.tum", Interp::cubic);
    const double rates[4][3] = {{0.8372690551432621, -0.12512415797263055, -1.255939215709343},
                                {-8.68229661176027, -0.6068715191339821, 0.1443965181446762},
                                {22.803374504821743, 3.6441989858375186, 16.972090213301044},
                                {24.47578562460861, 4.551184774048567, 18.73030626747293}};
    const MovingFrameBatch<double> at_poses = traj.eval(traj.times());
    for (std::size_t k = 0; k < 4; ++k)
        for (int c = 0; c < 3; ++c)
            EXPECT_TRUE(close_to(at_poses.get(k).ang_vel_local()[c], rates[k][c], 1e-9, "ω at pose " + std::to_string(k),
                                 "issue23.angular_velocity"));
    const std::vector<double> ts{0.9, 2.3, 2.72};
    const double quats[3][4] = {{-0.24550417713869832, 0.5342837321894421, -0.6526677816277319, -0.4778005434805476},
                                {0.1129370145314571, -0.3626811008509177, 0.9224877474337734, 0.06873140234893221},
                                {0.14453469510738548, 0.64496076327563, -0.5736837795656848, -0.48375846949522505}};
    const MovingFrameBatch<double> m = traj.eval(ts);
    for (std::size_t i = 0; i < ts.size(); ++i)
        EXPECT_LE(angle_between(m.get(i).rot(), Quat<double>(quats[i][0], quats[i][1], quats[i][2], quats[i][3])), 1e-9)
            << "t = " << ts[i];
    for (std::size_t k = 1; k + 1 < traj.size(); ++k) EXPECT_LE(alpha_jump(traj, k), 1e-6) << "pose " << k;
}

// Random trajectories of 3 to 6 poses with rotations of up to π − 10⁻³ between poses and
// uneven steps: every one is built (no error) and is C² at every inner pose, and passes
// through its poses. (python/tests/test_trajectories.py compares the same kind with
// SciPy's converged spline.)
TEST(Trajectory, CubicIsTwiceContinuouslyDifferentiableWithRotationsUpToPiBetweenPoses) {
    std::mt19937_64 rng(2312);
    std::normal_distribution<double> g(0, 1);
    std::uniform_real_distribution<double> step(0.05, 2), angle(0, 3.14159265358979 - 1e-3);
    std::uniform_int_distribution<int> count(3, 6);
    double worst = 0;
    for (int c = 0; c < 300; ++c) {
        const int n = count(rng);
        std::vector<double> times{0};
        std::vector<Frame<double>> poses{Frame<double>()};
        Quat<double> q = Quat<double>::Identity();
        for (int i = 1; i < n; ++i) {
            times.push_back(times.back() + step(rng));
            q = q * Quat<double>(Eigen::AngleAxisd(angle(rng), Vec3<double>(g(rng), g(rng), g(rng)).normalized()));
            poses.emplace_back(Vec3<double>::Zero(), q);
        }
        const Trajectory<double> traj(times, poses, Interp::cubic);
        for (std::size_t k = 1; k + 1 < times.size(); ++k) {
            const double j = alpha_jump(traj, k);
            worst = std::max(worst, j);
            EXPECT_LE(j, 1e-6) << "case " << c << " pose " << k;
        }
        for (std::size_t k = 0; k < times.size(); ++k)
            EXPECT_LE(angle_between(traj.at(times[k]).rot(), poses[k].rot()), 1e-12) << "case " << c << " pose " << k;
    }
    std::printf("largest relative jump of α at a pose: %.3g\n", worst);
}

// Poses whose rates have no solution that the solve finds (rotations of 3.1 rad between
// poses 6.5 µs and 1.4 s apart): an error naming the pose and its two segments, with the
// jump left; never "overflows", never a time of the evaluation.
TEST(Trajectory, ARotationSplineWithoutASolutionIsAnErrorNamingThePoseAndItsSegments) {
    const std::vector<double> t{0.0,
                                38.65387201539252,
                                68.17984788513496,
                                96.65011683843804,
                                96.6689695604251,
                                98.10631337581661,
                                98.10631987786623,
                                98.10632215803956};
    const double xyzw[8][4] = {{0.0, 0.0, 0.0, 1.0},
                               {-0.39519637698553794, -0.2997561663979186, -0.8681891431827803, 0.014617659986397032},
                               {0.30971223867859354, -0.87182671174997, 0.15004629552196708, -0.3485435741655028},
                               {0.6808096501683459, 0.2342156592252161, 0.6329979928963791, 0.2845255457784197},
                               {-0.1271904129346655, 0.015365488856162013, 0.5235347420507974, -0.8423169679375607},
                               {-0.6338493747999168, 0.39326322952971604, -0.6011340887259826, -0.286734737583703},
                               {-0.24109767063844084, 0.662668105383767, 0.3884271580645831, 0.5931839834298276},
                               {0.6148209492053279, -0.18241775561137677, 0.7665096492528332, -0.03437907006110647}};
    std::vector<Quat<double>> q;
    std::vector<Frame<double>> poses;
    for (const auto& v : xyzw) {
        q.emplace_back(v[3], v[0], v[1], v[2]);
        poses.emplace_back(Vec3<double>::Zero(), q.back());
    }
    const std::string m = message_of([&] { Trajectory<double>(t, poses, Interp::cubic); });
    EXPECT_NE(m.find("Trajectory: the cubic rotation spline has no solution within its tolerance at pose 5 "
                     "(t = 98.106313375816612, between segment 4 from t = 96.668969560425097 and segment 5 to t = "
                     "98.106319877866227): the angular acceleration jumps there by "),
              std::string::npos)
        << m;
    EXPECT_EQ(m.find("overflow"), std::string::npos) << m;
    // From a file: the file's name first (the poses are the cause).
    std::istringstream in(tum_of(t, q));
    const std::string f = message_of([&] { Trajectory<float>::parse_tum(in, "turns.tum", Interp::cubic); });
    EXPECT_EQ(f.rfind("turns.tum: the cubic rotation spline has no solution within its tolerance at pose 5", 0), 0u) << f;
    // Linear interpolation of the same poses needs no solve.
    EXPECT_NO_THROW(Trajectory<double>(t, poses, Interp::linear));
}

// ---- float evaluation on any segment length ----

// Segments of 1 µs to 10¹⁶ s (issue 23: at 2e16 s the float coefficients ~Δ/h³ underflowed
// and px was 0.5333 for 0.5250): float samples within 1e-5 of the double ones, each
// quantity relative to its scale (its largest magnitude over the samples).
TEST(Trajectory, FloatEvaluationOnAnySegmentLengthIsWithinFloatPrecisionOfDouble) {
    for (const double h : {1e-6, 1e-3, 1.0, 1e3, 1e8, 1e12, 1e16}) {
        const std::vector<double> times{0, 2 * h, 5 * h, 6 * h};
        const Quat<double> a(Eigen::AngleAxisd(0.4, Vec3<double>(1, 2, 3).normalized()));
        const Quat<double> b(Eigen::AngleAxisd(-0.7, Vec3<double>(-1, 0, 2).normalized()));
        const std::vector<Frame<float>> poses{Frame<float>(),
                                              Frame<float>(Vec3<float>(1, 0, 0), a.cast<float>()),
                                              Frame<float>(Vec3<float>(2, 0.5f, -1), (a * b).cast<float>()),
                                              Frame<float>(Vec3<float>(2.5f, 1, -1), (a * b * a).cast<float>())};
        std::vector<Frame<double>> posesd;
        for (const auto& p : poses) posesd.push_back(p.cast<double>());
        std::vector<double> ts;
        for (int i = 0; i <= 120; ++i) ts.push_back(times.back() * i / 120);
        ts.push_back(1e-5 * h);
        for (const Interp interp : {Interp::cubic, Interp::linear}) {
            const MovingFrameBatch<float> f = Trajectory<float>(times, poses, interp).eval(ts);
            const MovingFrameBatch<double> d = Trajectory<double>(times, posesd, interp).eval(ts);
            double scale[5] = {0, 0, 0, 0, 0};
            const auto parts = [](const auto& x) {
                return std::array<Vec3<double>, 5>{x.pos().template cast<double>(), x.vel().template cast<double>(),
                                                   x.acc().template cast<double>(),
                                                   x.ang_vel_local().template cast<double>(),
                                                   x.ang_acc_local().template cast<double>()};
            };
            for (std::size_t i = 0; i < ts.size(); ++i) {
                const auto p = parts(d.get(i));
                for (int j = 0; j < 5; ++j) scale[j] = std::max(scale[j], p[std::size_t(j)].norm());
            }
            const char* names[5] = {"position", "velocity", "acceleration", "angular velocity", "angular acceleration"};
            for (std::size_t i = 0; i < ts.size(); ++i) {
                const auto pf = parts(f.get(i)), pd = parts(d.get(i));
                // (Linear: α = 0, read back from q̈ = q ⊗ (−¼|ω|², 0) to rounding of |ω|² size.)
                for (int j = 0; j < (interp == Interp::linear ? 4 : 5); ++j) {
                    if (scale[j] == 0) {
                        EXPECT_EQ(pf[std::size_t(j)].norm(), 0.0) << names[j];
                        continue;
                    }
                    EXPECT_LE((pf[std::size_t(j)] - pd[std::size_t(j)]).norm(), 1e-5 * scale[j])
                        << names[j] << " h = " << h << " t = " << ts[i] << " " << interp_name(interp);
                }
                EXPECT_LE(angle_between(f.get(i).rot().cast<double>(), d.get(i).rot()), 1e-5) << "h = " << h;
            }
        }
    }
    // The numbers.
    const std::vector<Frame<float>> three{Frame<float>(), Frame<float>(Vec3<float>(1, 0, 0), Quat<float>::Identity()),
                                          Frame<float>(Vec3<float>(2, 0, 0), Quat<float>::Identity())};
    const Trajectory<float> traj({0, 2e16, 5e16}, three, Interp::cubic);
    EXPECT_NEAR(traj.at(1e16).pos().x(), 0.525, 1e-6);
}

// ---- the batched path ----

template <class T>
Trajectory<T> random_trajectory(Interp interp, std::size_t n = 50, Extrapolation ex = Extrapolation::none) {
    std::mt19937_64 rng(42);
    std::normal_distribution<double> g(0, 1);
    std::vector<double> times{1.7e9};
    std::vector<Frame<T>> poses;
    Quat<double> q = Quat<double>::Identity();
    for (std::size_t i = 0; i < n; ++i) {
        if (i > 0) times.push_back(times.back() + 0.01 + 0.1 * std::abs(g(rng)));
        q = q * Quat<double>(Eigen::AngleAxisd(0.8 * g(rng), Vec3<double>(g(rng), g(rng), g(rng)).normalized()));
        poses.push_back(Frame<double>(Vec3<double>(5 * g(rng), 5 * g(rng), g(rng)), q).template cast<T>());
    }
    return Trajectory<T>(times, poses, interp, ex);
}

std::vector<double> random_times(const std::vector<double>& knots, std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(knots.front(), knots.back());
    std::vector<double> t(n);
    for (auto& x : t) x = u(rng);
    return t;
}

template <class T>
bool bit_equal(const SoaRef<T, 21>& a, const SoaRef<T, 21>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < 21; ++k)
        if (a.size() > 0 && std::memcmp(a.component(k), b.component(k), a.size() * sizeof(T)) != 0) return false;
    return true;
}

TYPED_TEST(TrajectoryTyped, EveryIsaAgreesWithTheScalarEvaluationInAnyOrder) {
    using T = TypeParam;
    for (Interp interp : {Interp::linear, Interp::cubic}) {
        const auto traj = random_trajectory<T>(interp);
        // sizes around every register width, a few blocks, and many chunks of 4096
        for (std::size_t n : {0u, 1u, 3u, 15u, 16u, 17u, 63u, 64u, 65u, 1000u, 30011u}) {
            const std::vector<double> times = random_times(traj.times(), n, n);
            for (Isa isa : available_isas()) {
                set_isa(isa);
                const MovingFrameBatch<T> m = traj.eval(times);
                ASSERT_EQ(m.size(), n);
                for (std::size_t i = 0; i < n; ++i) {
                    const MovingFrame<T> want = traj.at(times[i]);
                    const MovingFrame<T> got = m.get(i);
                    const T tol = std::is_same_v<T, float> ? T(2e-3) : T(1e-10);
                    EXPECT_TRUE(approx_equal(got, want, tol))
                        << isa_name(isa) << " " << interp_name(interp) << " n=" << n << " i=" << i << "\n"
                        << got << "\n"
                        << want;
                }
            }
            set_isa(available_isas().back());
        }
    }
}

/// A call computes whole registers of a block only up to its last sample (a call for one
/// time costs one register, not a block): each sample's bits are those of the same time
/// in a call of a whole block or more, on every path, sorted times (one segment a block,
/// broadcast) or not (looked up time by time).
TYPED_TEST(TrajectoryTyped, ASamplesBitsDoNotDependOnHowManyAreEvaluatedWithIt) {
    using T = TypeParam;
    const auto traj = random_trajectory<T>(Interp::cubic);
    std::vector<double> scattered = random_times(traj.times(), 200, 21), dense(200);
    for (std::size_t i = 0; i < dense.size(); ++i) dense[i] = traj.times()[1] + 1e-6 * double(i);
    for (Isa isa : available_isas()) {
        set_isa(isa);
        for (const std::vector<double>* times : {&scattered, &dense}) {
            const MovingFrameBatch<T> all = traj.eval(*times);
            for (std::size_t n : {1u, 2u, 7u, 9u, 15u, 17u, 33u, 63u}) {
                const std::vector<double> few(times->begin() + 64, times->begin() + 64 + std::ptrdiff_t(n));
                const MovingFrameBatch<T> part = traj.eval(few);
                for (std::size_t k = 0; k < 21; ++k)
                    EXPECT_EQ(std::memcmp(part.component(k), all.component(k) + 64, n * sizeof(T)), 0)
                        << isa_name(isa) << " n=" << n << " component " << k << (times == &dense ? " dense" : "");
            }
        }
    }
    set_isa(available_isas().back());
}

TYPED_TEST(TrajectoryTyped, SortedAndUnsortedTimesGiveTheSameSamplesBitForBit) {
    using T = TypeParam;
    const auto traj = random_trajectory<T>(Interp::cubic);
    std::vector<double> times = random_times(traj.times(), 20000, 5);
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    const MovingFrameBatch<T> a = traj.eval(times), b = traj.eval(sorted);
    std::vector<std::size_t> order(times.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return times[i] < times[j]; });
    for (std::size_t i = 0; i < times.size(); i += 97) {
        const MovingFrame<T> x = a.get(order[i]), y = b.get(i);
        EXPECT_EQ(x.pos(), y.pos());
        EXPECT_EQ(x.rot().coeffs(), y.rot().coeffs());
        EXPECT_EQ(x.rot_dtdt().coeffs(), y.rot_dtdt().coeffs());
    }
}

TYPED_TEST(TrajectoryTyped, OneAndTwoThreadsGiveTheSameBits) {
    using T = TypeParam;
    const auto traj = random_trajectory<T>(Interp::cubic);
    const std::vector<double> times = random_times(traj.times(), 100003, 9);
    MovingFrameBatch<T> one, two;
    tbb::task_arena(1).execute([&] { one = traj.eval(times); });
    tbb::task_arena(2).execute([&] { two = traj.eval(times); });
    EXPECT_TRUE(bit_equal<T>(one, two));
    // into existing storage, and into a view of it
    MovingFrameBatch<T> again(times.size());
    traj.eval(times, again);
    EXPECT_TRUE(bit_equal<T>(one, again));
    SoaView<T, 21> view(again);
    traj.eval(times, view);
    EXPECT_TRUE(bit_equal<T>(one, again));
    // poses only: the same r and q
    const FrameBatch<T> poses = traj.eval_poses(times);
    for (std::size_t k = 0; k < 7; ++k)
        EXPECT_EQ(std::memcmp(poses.component(k), one.component(k), times.size() * sizeof(T)), 0) << k;
}

// The block lookup (AVX-512: 8 times per register, from one bucket entry each) gives every
// time the segment and s = t − t_k that the time-by-time lookup gives, at the edges too:
// every pose time, the doubles on either side of it, t_0 and t_N, shuffled (so that no
// block lies on one segment). Evenly spread poses with jitter keep every bucket within one
// step of its segment (the block path is taken, not its fallback). A time evaluated alone
// takes the time-by-time lookup; the two must give the same bits on every path.
TYPED_TEST(TrajectoryTyped, TheBlockLookupFindsTheSegmentOfEveryPoseTimeAndItsNeighbours) {
    using T = TypeParam;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<double> t{1.7e9};
    std::vector<Frame<T>> poses;
    for (std::size_t k = 0; k < 300; ++k) {
        if (k > 0) t.push_back(t.back() + 0.01 + 0.002 * u(rng));
        poses.emplace_back(Vec3<T>(T(k), T(0), T(1)), Quat<T>(Eigen::AngleAxis<T>(T(0.01 * double(k)), Vec3<T>::UnitZ())));
    }
    const Trajectory<T> traj(t, poses, Interp::cubic);
    std::vector<double> q;
    for (std::size_t k = 0; k < t.size(); ++k) {
        q.push_back(t[k]);
        if (k > 0) q.push_back(std::nextafter(t[k], 0.0));
        if (k + 1 < t.size()) q.push_back(std::nextafter(t[k], 2 * t[k]));
    }
    std::shuffle(q.begin(), q.end(), rng);
    for (Isa isa : available_isas()) {
        set_isa(isa);
        const MovingFrameBatch<T> all = traj.eval(q);
        for (std::size_t i = 0; i < q.size(); ++i) {
            const MovingFrameBatch<T> one = traj.eval(std::span<const double>(&q[i], 1));
            for (std::size_t c = 0; c < 21; ++c)
                ASSERT_EQ(std::memcmp(all.component(c) + i, one.component(c), sizeof(T)), 0)
                    << isa_name(isa) << " t = " << std::setprecision(17) << q[i] << " component " << c;
        }
    }
    set_isa(available_isas().back());
}

// ---- hostile inputs ----

TYPED_TEST(TrajectoryTyped, RejectsBadPoseTimes) {
    using T = TypeParam;
    const std::vector<Frame<T>> three(3), two(2);
    EXPECT_THROW(Trajectory<T>({0.0, 1.0, 1.0}, three), TrajectoryError);
    const std::string m = message_of([&] { Trajectory<T>({0.0, 2.0, 1.0}, three); });
    EXPECT_NE(m.find("time 2 = 1 follows 2"), std::string::npos) << m;
    EXPECT_THROW(Trajectory<T>({0.0, std::nan(""), 2.0}, three), TrajectoryError);
    EXPECT_THROW(Trajectory<T>({0.0, 1.0}, three), TrajectoryError);
    EXPECT_THROW(Trajectory<T>({0.0}, std::vector<Frame<T>>(1)), TrajectoryError);
    EXPECT_THROW(Trajectory<T>({-1e308, 1e308}, two), TrajectoryError);  // the range overflows
    const FrameBatch<T> batch(2);
    EXPECT_NO_THROW(Trajectory<T>({0.0, 1.0}, batch, Interp::linear));
    // Finite poses whose rates overflow T: an error naming the segment, not NaN samples.
    const T far = std::is_same_v<T, float> ? T(1e30) : T(1e300);
    const std::vector<Frame<T>> apart{Frame<T>(), Frame<T>(Vec3<T>(far, 0, 0), Quat<T>::Identity()), Frame<T>()};
    for (const Interp i : {Interp::linear, Interp::cubic}) {
        const std::string o = message_of([&] { Trajectory<T>({0.0, 1e-300, 2e-300}, apart, i); });
        EXPECT_NE(o.find("the position spline of segment 0 (t = 0 to 1e-300) overflows a " + tname<T>()), std::string::npos) << o;
    }
    // A turn of 1 rad in 1e-20 s (float) or 1e-160 s (double): ω fits T but |ω|², which q̈
    // stores, does not. Linear interpolation's α is 0: the error is the angular velocity's.
    const double fast = std::is_same_v<T, float> ? 1e-20 : 1e-160;
    const std::vector<Frame<T>> turn{Frame<T>(), Frame<T>(Vec3<T>::Zero(), Quat<T>(Eigen::AngleAxis<T>(T(1), Vec3<T>::UnitX())))};
    for (const Interp i : {Interp::linear, Interp::cubic}) {
        const std::string w = message_of([&] { Trajectory<T>({0.0, fast}, turn, i); });
        EXPECT_NE(w.find("the rotation spline of segment 0 (t = 0 to " + std::string(std::is_same_v<T, float> ? "9.9999999999999995e-21" : "9.9999999999999999e-161") +
                         ") overflows a " + tname<T>() + ": its angular velocity reaches 1e+"),
                  std::string::npos)
            << w;
        EXPECT_EQ(w.find("acceleration"), std::string::npos) << w;
    }
    // A constant pose over a segment too short for T's 1/h: no rate, no error.
    const std::vector<Frame<T>> still(2);
    EXPECT_EQ(Trajectory<T>({0.0, 1e-300}, still).at(5e-301).pos(), Vec3<T>::Zero());
}

// A dense stretch of poses beside a long gap (segments from 1 µs to 1000 s): every time
// finds its own segment, in at most log N steps (the lookup falls back to a binary search).
TYPED_TEST(TrajectoryTyped, FindsTheSegmentOfEveryTimeWhateverTheSpacingOfThePoses) {
    using T = TypeParam;
    const std::size_t dense = 4000;
    std::vector<double> t;
    std::vector<Frame<T>> poses;
    for (std::size_t i = 0; i < dense; ++i) t.push_back(double(i) * 1e-6);  // 4 ms of poses
    t.push_back(1000.0);
    for (std::size_t i = 1; i <= dense; ++i) t.push_back(1000.0 + double(i) * 1e-6);  // and 4 ms more
    for (std::size_t k = 0; k < t.size(); ++k) poses.emplace_back(Vec3<T>(T(k), 0, 0), Quat<T>::Identity());
    const Trajectory<T> traj(t, poses, Interp::linear);
    // Every pose time, the midpoint of every segment, and the double just below every pose.
    std::vector<double> q;
    std::vector<double> expected;  // x = k + s/h on segment k
    for (std::size_t k = 0; k + 1 < t.size(); ++k) {
        q.push_back(t[k]), expected.push_back(double(k));
        q.push_back(0.5 * (t[k] + t[k + 1])), expected.push_back(double(k) + 0.5);
        const double below = std::nextafter(t[k + 1], 0.0);
        q.push_back(below), expected.push_back(double(k) + (below - t[k]) / (t[k + 1] - t[k]));
    }
    const MovingFrameBatch<T> m = traj.eval(q);
    const double tol = std::is_same_v<T, float> ? 2e-3 : 1e-6;  // x up to 8000; the gap's 1 µs steps
    for (std::size_t i = 0; i < q.size(); ++i)
        ASSERT_NEAR(double(m.get(i).pos().x()), expected[i], tol) << "t = " << q[i];
}

TYPED_TEST(TrajectoryTyped, OutOfRangeTimesThrowNamingTheFirstAndTheRange) {
    using T = TypeParam;
    const auto traj = Trajectory<T>::read_tum(kData + "/two.tum", Interp::cubic);
    const std::vector<double> times{10.1, 9.5, 11.0, 10.2};
    const std::string m = message_of([&] { traj.eval(times); });
    EXPECT_NE(m.find("time 9.5 (index 1) is outside the trajectory's time range [10, 10.75]"), std::string::npos) << m;
    EXPECT_THROW(traj.eval(times), TrajectoryError);
    EXPECT_THROW(traj.at(10.75000001), TrajectoryError);
    EXPECT_NO_THROW(traj.at(10.75));
    EXPECT_NO_THROW(traj.at(10.0));
    // NaN: always an error, also with a policy
    const std::vector<double> nan{10.1, std::nan("")};
    EXPECT_NE(message_of([&] { traj.eval(nan); }).find("(index 1) is not a number"), std::string::npos);
    auto clamped = traj;
    clamped.set_extrapolation(Extrapolation::clamp);
    EXPECT_THROW(clamped.eval(nan), TrajectoryError);
    // nothing written on error
    MovingFrameBatch<T> out(2);
    const MovingFrameBatch<T> before = out;
    EXPECT_THROW(traj.eval(nan, out), TrajectoryError);
    EXPECT_TRUE(bit_equal<T>(out, before));
    SoaView<T, 21> wrong(out);
    EXPECT_THROW(traj.eval(std::vector<double>{10.1}, wrong), std::invalid_argument);
}

TYPED_TEST(TrajectoryTyped, ClampHoldsTheEndPosesAtRestAndExtendContinuesTheEndSegments) {
    using T = TypeParam;
    auto traj = Trajectory<T>::read_tum(kData + "/two.tum", Interp::linear, Extrapolation::clamp);
    const MovingFrame<T> before = traj.at(9.0), after = traj.at(std::numeric_limits<double>::infinity());
    EXPECT_TRUE(approx_equal(before.frame(), traj.pose(0)));
    EXPECT_TRUE(approx_equal(after.frame(), traj.pose(1)));
    EXPECT_EQ(before.vel(), Vec3<T>::Zero());
    EXPECT_EQ(after.ang_vel_local(), Vec3<T>::Zero());
    EXPECT_EQ(after.ang_acc_local(), Vec3<T>::Zero());
    traj.set_extrapolation(Extrapolation::extend);
    // linear: constant velocity beyond the ends
    const MovingFrame<T> e = traj.at(11.5), end = traj.at(10.75);
    EXPECT_TRUE(approx_equal(e.vel(), end.vel()));
    const Vec3<T> expect = end.pos() + T(0.75) * end.vel();
    EXPECT_TRUE(approx_equal(e.pos(), expect, T(1e-4)));
    EXPECT_THROW(traj.at(std::numeric_limits<double>::infinity()), TrajectoryError);
    // Far enough out the continued segments overflow T (the rotation angle's square first):
    // an error naming the farthest time, never NaN samples; nearer times are fine.
    const std::string far = message_of([&] { traj.eval(std::vector<double>{11.0, -1e300, 1e6}); });
    EXPECT_NE(
        far.find("Trajectory::eval: time -1.0000000000000001e+300 (index 1) cannot be extrapolated: the end "
                 "segment continued that far overflows a " +
                 tname<T>() + " (extrapolation: extend)"),
        std::string::npos)
        << far;
    EXPECT_THROW(traj.at(1e300), TrajectoryError);
    const MovingFrame<T> million = traj.at(1e6);
    EXPECT_TRUE(million.pos().allFinite() && million.rot().coeffs().allFinite()) << million;
    auto cubic = Trajectory<T>::read_tum(kData + "/unix.tum", Interp::cubic, Extrapolation::extend);
    const double beyond = cubic.end_time() + (std::is_same_v<T, float> ? 1e13 : 1e105);  // s³ overflows T
    EXPECT_NE(message_of([&] { (void)cubic.eval(std::vector<double>{beyond}); }).find("cannot be extrapolated"),
              std::string::npos);
    EXPECT_NO_THROW((void)cubic.eval(std::vector<double>{cubic.end_time() + 10, cubic.start_time() - 10}));
}

std::string tum_error(const std::string& text) {
    std::istringstream in(text);
    return message_of([&] { Trajectory<double>::parse_tum(in, "poses.tum"); });
}

TEST(Trajectory, TumFilesAreReadStrictlyWithTheLineOfEveryError) {
    const std::string good = "# comment\n\n  1.0 0 0 0 0 0 0 1\r\n2.5 1 2 3 0 0 0.7071067811865476 0.7071067811865476\n";
    std::istringstream in(good);
    const auto traj = Trajectory<double>::parse_tum(in, "poses.tum", Interp::linear);
    ASSERT_EQ(traj.size(), 2u);
    EXPECT_EQ(traj.times()[1], 2.5);
    EXPECT_TRUE(approx_equal(traj.pose(1).rot(), Quat<double>(0.7071067811865476, 0, 0, 0.7071067811865476)));
    EXPECT_EQ(traj.pose(1).pos(), Vec3<double>(1, 2, 3));
    // Tabs and commas separate values as spaces do.
    std::istringstream apart("1.0\t0\t0\t0\t0\t0\t0\t1\n2.5,1,2,3,0,0,0.7071067811865476,0.7071067811865476\n");
    const auto same = Trajectory<double>::parse_tum(apart, "apart.tum", Interp::linear);
    EXPECT_EQ(same.times(), traj.times());
    EXPECT_EQ(same.pose(1).pos(), traj.pose(1).pos());
    EXPECT_TRUE(approx_equal(same.pose(1).rot(), traj.pose(1).rot()));
    EXPECT_EQ(tum_error("1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n"), "poses.tum:2: 7 values, expected 8 (timestamp tx ty tz qx qy qz qw)");
    EXPECT_EQ(tum_error("1 0 0 0 0 0 0 1\n2 0 0 x 0 0 0 1\n"), "poses.tum:2: 'x' is not a number");
    // One comma (with blanks around it, or none) between values; an empty value would shift the rest.
    std::istringstream spaced("1.0 , 0, 0 ,0,0,0,0,1\n2.5,1,2,3,0,0,0.7071067811865476,0.7071067811865476\n");
    EXPECT_EQ(Trajectory<double>::parse_tum(spaced, "spaced.tum", Interp::linear).times(), traj.times());
    EXPECT_EQ(tum_error("0,1,,0,0,0,0,0,1\n1,1,0,0,0,0,0,1\n"),
              "poses.tum:1: an empty value after value 2 (values are apart by blanks or by one comma)");
    EXPECT_EQ(tum_error("0,1, ,0,0,0,0,1\n1,1,0,0,0,0,0,1\n"),
              "poses.tum:1: an empty value after value 2 (values are apart by blanks or by one comma)");
    EXPECT_EQ(tum_error("0,0,0,0,0,0,0,1,\n1,1,0,0,0,0,0,1\n"),
              "poses.tum:1: an empty value after value 8 (values are apart by blanks or by one comma)");
    EXPECT_EQ(tum_error(",0,0,0,0,0,0,0,1\n1,1,0,0,0,0,0,1\n"),
              "poses.tum:1: an empty value before value 1 (values are apart by blanks or by one comma)");
    EXPECT_EQ(tum_error(",,,,,,,\n"), "poses.tum:1: an empty value before value 1 (values are apart by blanks or by one comma)");
    EXPECT_EQ(tum_error("1 0 0 0 0 0 0 1\n2 +-0 0 0 0 0 0 1\n"), "poses.tum:2: '+-0' is not a number");
    std::istringstream plus("+1.0 +0 0 0 0 0 0 +1\n2.5 1 2 3 0 0 0.7071067811865476 0.7071067811865476\n");
    EXPECT_EQ(Trajectory<double>::parse_tum(plus, "plus.tum", Interp::linear).times(), traj.times());
    EXPECT_EQ(tum_error("1 0 0 0 0 0 0 1\n2 1e-400 0 0 0 0 0 1\n"), "poses.tum:2: '1e-400' is not within the range of a double");
    EXPECT_EQ(tum_error("1 0 0 0 0 0 0 1\n2 1e999 0 0 0 0 0 1\n"), "poses.tum:2: '1e999' is not within the range of a double");
    EXPECT_EQ(tum_error("1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1 9\n"),
              "poses.tum:2: more than 8 values (expected: timestamp tx ty tz qx qy qz qw)");
    EXPECT_EQ(tum_error("1 0 0 0 0 0 0 1\n# c\n1 0 0 0 0 0 0 1\n"), "poses.tum:3: time 1 is not greater than the previous 1");
    // Unix times written to the nanosecond, 1 ns apart: one double (its step there is 2.4e-7 s).
    EXPECT_EQ(tum_error("1700000000.000000001 0 0 0 0 0 0 1\n1700000000.000000002 0 0 0 0 0 0 1\n"),
              "poses.tum:2: time 1700000000 is not greater than the previous 1700000000 (1700000000.000000002 and "
              "1700000000.000000001 are the same double; its step at this time is 2.384185791015625e-07 s)");
    EXPECT_EQ(tum_error("1 0 0 0 0 0 0 1\n2 nan 0 0 0 0 0 1\n"), "poses.tum:2: value 2 is not finite");
    EXPECT_NE(tum_error("1 0 0 0 0 0 0 0\n").find("poses.tum:1: tframe::Frame: rotation quaternion"), std::string::npos);
    EXPECT_EQ(tum_error("# only\n1 0 0 0 0 0 0 1\n"), "poses.tum: 1 poses; a trajectory needs at least 2");
    // A UTF-8 byte-order mark before the first line is read as the CSV readers read it
    // (before a comment too); anywhere else it is text that is not a number.
    for (const char* first : {"1 0 0 0 0 0 0 1\n", "# poses\n1 0 0 0 0 0 0 1\n"}) {
        std::istringstream bom(std::string("\xEF\xBB\xBF") + first + "2 1 0 0 0 0 0 1\n");
        const auto b = Trajectory<double>::parse_tum(bom, "bom.tum", Interp::linear);
        EXPECT_EQ(b.times(), (std::vector<double>{1, 2}));
    }
    EXPECT_EQ(tum_error("1 0 0 0 0 0 0 1\n\xEF\xBB\xBF" "2 1 0 0 0 0 0 1\n").rfind("poses.tum:2: '", 0), 0u);
    EXPECT_EQ(tum_error("0 0 0 0 0 0 0 1\n1e-300 1e300 0 0 0 0 0 1\n"),
              "poses.tum: the position spline of segment 0 (t = 0 to 1e-300) overflows a double: the poses are too far "
              "apart for their time step");
    EXPECT_NE(message_of([] { Trajectory<float>::read_tum("/nonexistent/p.tum"); }).find("/nonexistent/p.tum"),
              std::string::npos);
}

// ---- deskew ----

template <class T>
struct Scan {
    Points<T> pts;
    std::vector<double> times;
};

template <class T>
Scan<T> random_scan(const Trajectory<T>& traj, std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0, 10);
    std::uniform_real_distribution<double> u(traj.start_time(), traj.end_time());
    Scan<T> s{Points<T>(n), std::vector<double>(n)};
    for (std::size_t i = 0; i < n; ++i) {
        s.pts.set(i, Vec3<T>(T(g(rng)), T(g(rng)), T(g(rng))));
        s.times[i] = u(rng);
    }
    return s;
}

/// χ as an Eigen isometry in double (the independent path).
template <class T>
Eigen::Isometry3d iso(const Frame<T>& f) {
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    x.linear() = f.rot().template cast<double>().normalized().toRotationMatrix();
    x.translation() = f.pos().template cast<double>();
    return x;
}

/// What the four deskews give for a scan, computed independently per point: the scalar
/// evaluation `at` and Eigen isometries in double.
struct DeskewOracle {
    std::vector<Eigen::Vector3d> ref, world, dirs, dirs_world;
};

template <class T>
DeskewOracle deskew_oracle(const Trajectory<T>& traj, const Scan<T>& scan, const Frame<T>& sensor_in_body,
                           double t_ref) {
    const Eigen::Isometry3d ref = iso(traj.at(t_ref).frame()) * iso(sensor_in_body);  // sensor at t_ref in world
    DeskewOracle o;
    for (std::size_t i = 0; i < scan.pts.size(); ++i) {
        const Eigen::Isometry3d s_w = iso(traj.at(scan.times[i]).frame()) * iso(sensor_in_body);
        const Eigen::Vector3d p = scan.pts.get(i).template cast<double>();
        o.world.push_back(s_w * p);
        o.ref.push_back(ref.inverse() * o.world.back());
        o.dirs_world.push_back(s_w.linear() * p);
        o.dirs.push_back(ref.linear().transpose() * o.dirs_world.back());
    }
    return o;
}

/// The four deskews of the scan agree with the oracle; returns the first (to the sensor
/// frame at t_ref).
template <class T>
Points<T> expect_deskews_match(const Trajectory<T>& traj, const Scan<T>& scan, const Frame<T>& sensor_in_body,
                               double t_ref, const DeskewOracle& want, const std::string& what) {
    const std::size_t n = scan.pts.size();
    const Points<T> out = deskew(scan.pts, scan.times, traj, sensor_in_body, t_ref);
    const Points<T> world = deskew_to_world(scan.pts, scan.times, traj, sensor_in_body);
    Points<T> dirs(n), dirs_world(n);  // the points taken as directions (normals)
    deskew_directions(scan.pts, scan.times, traj, sensor_in_body, t_ref, dirs);
    deskew_directions_to_world(scan.pts, scan.times, traj, sensor_in_body, dirs_world);
    const double tol = std::is_same_v<T, float> ? 1e-4 : 1e-12;
    for (std::size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            const std::string at = what + " i=" + std::to_string(i);
            EXPECT_TRUE(close_to(out.get(i)[c], want.ref[i][c], tol, "deskew " + at, "deskew.ref." + tname<T>()));
            EXPECT_TRUE(close_to(world.get(i)[c], want.world[i][c], tol, "deskew to world " + at,
                                 "deskew.world." + tname<T>()));
            EXPECT_TRUE(close_to(dirs.get(i)[c], want.dirs[i][c], tol, "direction " + at,
                                 "deskew.directions." + tname<T>()));
            EXPECT_TRUE(close_to(dirs_world.get(i)[c], want.dirs_world[i][c], tol, "direction to world " + at,
                                 "deskew.directions_world." + tname<T>()));
        }
    return out;
}

template <class T>
bool bit_equal3(const SoaRef<T, 3>& a, const SoaRef<T, 3>& b) {
    for (std::size_t k = 0; k < 3; ++k)
        if (a.size() != b.size() || (a.size() > 0 && std::memcmp(a.component(k), b.component(k), a.size() * sizeof(T)) != 0))
            return false;
    return true;
}

TYPED_TEST(TrajectoryTyped, DeskewExpressesEveryPointInTheSensorFrameAtTheReferenceTime) {
    using T = TypeParam;
    const auto traj = random_trajectory<T>(Interp::cubic);
    const Frame<T> sensor_in_body(Vec3<T>(T(0.3), T(-0.1), T(1.2)), Quat<T>(T(0.9), T(0.1), T(-0.3), T(0.2)));
    for (std::size_t n : {0u, 1u, 17u, 5000u, 20001u}) {
        const Scan<T> scan = random_scan(traj, n, n + 1);
        const double t_ref = 0.5 * (traj.start_time() + traj.end_time());
        const Points<T> out = expect_deskews_match(traj, scan, sensor_in_body, t_ref,
                                                   deskew_oracle(traj, scan, sensor_in_body, t_ref), "");
        // in place
        Points<T> inplace = scan.pts;
        deskew(inplace, scan.times, traj, sensor_in_body, t_ref, inplace);
        EXPECT_TRUE(bit_equal3<T>(inplace, out));
    }
}

TYPED_TEST(TrajectoryTyped, DeskewOnEveryIsaAndThreadCountMatchesTheIndependentChain) {
    using T = TypeParam;
    const Frame<T> sensor_in_body(Vec3<T>(T(-0.2), T(0.4), T(0.9)), Quat<T>(T(0.5), T(-0.4), T(0.6), T(0.1)));
    for (Interp interp : {Interp::linear, Interp::cubic})
        for (bool sorted : {false, true}) {  // sorted: a sweep, blocks on one segment (broadcast records)
            const auto traj = random_trajectory<T>(interp);
            Scan<T> scan = random_scan(traj, 8257, 21);  // 2 chunks of 4096 and a short block
            if (sorted) std::sort(scan.times.begin(), scan.times.end());
            const double t_ref = traj.start_time() + 0.7;
            const DeskewOracle want = deskew_oracle(traj, scan, sensor_in_body, t_ref);
            for (Isa isa : available_isas()) {
                set_isa(isa);
                const std::string what = std::string(isa_name(isa)) + " " + interp_name(interp) + (sorted ? " sorted" : "");
                expect_deskews_match(traj, scan, sensor_in_body, t_ref, want, what);
                Points<T> one(scan.pts.size()), two(scan.pts.size());
                tbb::task_arena(1).execute([&] { deskew(scan.pts, scan.times, traj, sensor_in_body, t_ref, one); });
                tbb::task_arena(2).execute([&] { deskew(scan.pts, scan.times, traj, sensor_in_body, t_ref, two); });
                EXPECT_TRUE(bit_equal3<T>(one, two)) << what;
            }
            set_isa(available_isas().back());
        }
}

TYPED_TEST(TrajectoryTyped, DeskewWithVelocitiesMatchesTheScalarChainPerPoint) {
    using T = TypeParam;
    const auto traj = random_trajectory<T>(Interp::cubic);
    const Frame<T> sensor_in_body(Vec3<T>(T(0.3), T(-0.1), T(1.2)), Quat<T>(T(0.9), T(0.1), T(-0.3), T(0.2)));
    const Scan<T> scan = random_scan(traj, 9000, 3);
    const double t_ref = traj.start_time() + 0.3;
    const MovingPoints<T> out = deskew_moving(scan.pts, scan.times, traj, sensor_in_body, t_ref);
    const MovingPoints<T> world = deskew_moving_to_world(scan.pts, scan.times, traj, sensor_in_body);
    const MovingFrame<T> ref = MovingFrame<T>(sensor_in_body) >> traj.at(t_ref);
    const T tol = std::is_same_v<T, float> ? T(1e-5) : T(1e-12);
    for (std::size_t i = 0; i < scan.pts.size(); i += 7) {
        const MovingFrame<T> s_w = MovingFrame<T>(sensor_in_body) >> traj.at(scan.times[i]);
        const MovingPoint<T> p(scan.pts.get(i));
        const MovingPoint<T> pw = p >> s_w, pr = p >> s_w << ref;
        // each vector within tol of its own size (accelerations of 1e4 m/s² carry
        // components of 0.3 m/s² computed from cancelling terms)
        const auto near = [&](const Vec3<T>& a, const Vec3<T>& b) { return (a - b).norm() <= tol * std::max(T(1), b.norm()); };
        EXPECT_TRUE(near(world.get(i).pos(), pw.pos()) && near(world.get(i).vel(), pw.vel()) && near(world.get(i).acc(), pw.acc()))
            << i << "\n" << world.get(i) << "\n" << pw;
        EXPECT_TRUE(near(out.get(i).pos(), pr.pos()) && near(out.get(i).vel(), pr.vel()) && near(out.get(i).acc(), pr.acc()))
            << i << "\n" << out.get(i) << "\n" << pr;
    }
}

TYPED_TEST(TrajectoryTyped, DeskewChecksEverythingBeforeWriting) {
    using T = TypeParam;
    const auto traj = random_trajectory<T>(Interp::linear);
    Scan<T> scan = random_scan(traj, 10000, 4);
    Points<T> out = scan.pts;
    scan.times[9000] = traj.end_time() + 1;
    const std::string m = message_of([&] { deskew(scan.pts, scan.times, traj, Frame<T>(), traj.start_time(), out); });
    EXPECT_NE(m.find("(index 9000) is outside the trajectory's time range"), std::string::npos) << m;
    EXPECT_EQ(m.rfind("deskew: ", 0), 0u) << m;  // named by the call the user made
    scan.times[9000] = std::numeric_limits<double>::quiet_NaN();
    const std::string w = message_of([&] { deskew_to_world(scan.pts, scan.times, traj, Frame<T>(), out); });
    EXPECT_EQ(w.rfind("deskew_to_world: ", 0), 0u) << w;
    for (std::size_t k = 0; k < 3; ++k)
        EXPECT_EQ(std::memcmp(out.component(k), scan.pts.component(k), out.size() * sizeof(T)), 0);
    scan.times.pop_back();
    EXPECT_THROW(deskew(scan.pts, scan.times, traj, Frame<T>(), traj.start_time()), std::invalid_argument);
    EXPECT_THROW(deskew(scan.pts, scan.times, traj, Frame<T>(), traj.end_time() + 1), std::invalid_argument);
    // The reference time is named as such, by the call the user made.
    scan.times.push_back(traj.start_time());
    scan.times[9000] = traj.start_time();
    const std::string r = message_of([&] { deskew(scan.pts, scan.times, traj, Frame<T>(), traj.end_time() + 1, out); });
    EXPECT_EQ(r.rfind("deskew: the reference time t_ref = ", 0), 0u) << r;
    EXPECT_NE(r.find(" is outside the trajectory's time range ["), std::string::npos) << r;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(message_of([&] { deskew_moving(scan.pts, scan.times, traj, Frame<T>(), nan); }),
              "deskew_moving: the reference time t_ref = nan is not a number");
    EXPECT_EQ(message_of([&] { deskew_directions(scan.pts, scan.times, traj, Frame<T>(), nan, out); }),
              "deskew_directions: the reference time t_ref = nan is not a number");
    for (std::size_t k = 0; k < 3; ++k)
        EXPECT_EQ(std::memcmp(out.component(k), scan.pts.component(k), out.size() * sizeof(T)), 0);
}

}  // namespace

namespace {

TEST(Trajectory, FloatDeskewFarFromTheOriginKeepsTheDigitsOfTheSensorFrame) {
    // unix.tum sits at (4.2e5, -3.1e5) m, where a float's step is 3 cm: the float
    // deskew to the sensor frame evaluates relative to origin() and agrees with double.
    const auto tf = Trajectory<float>::read_tum(kData + "/unix.tum");
    const auto td = Trajectory<double>::read_tum(kData + "/unix.tum");
    for (int k = 0; k < 3; ++k) EXPECT_EQ(tf.origin()[k], double(float(td.origin()[k]))) << std::setprecision(17) << tf.origin()[k];
    const std::size_t n = 5000;
    std::mt19937_64 rng(8);
    std::normal_distribution<double> g(0, 20);
    std::uniform_real_distribution<double> u(tf.start_time(), tf.start_time() + 0.1);
    Points<float> pf(n);
    Points<double> pd(n);
    std::vector<double> t(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3<float> p(float(g(rng)), float(g(rng)), float(g(rng)));
        pf.set(i, p), pd.set(i, p.cast<double>()), t[i] = u(rng);
    }
    const Frame<double> sb(Vec3<double>(0.1, 0.2, 0.3), Quat<double>(0.9, 0.1, 0.2, 0.3));
    const double t_ref = tf.start_time() + 0.05;
    const Points<float> f = deskew(pf, t, tf, sb.cast<float>(), t_ref);
    const Points<double> d = deskew(pd, t, td, sb, t_ref);
    const Points<float> fw = deskew_to_world(pf, t, tf, sb.cast<float>());
    const Points<double> dw = deskew_to_world(pd, t, td, sb);
    double worst = 0, worst_world = 0;
    for (std::size_t i = 0; i < n; ++i) {
        worst = std::max(worst, (f.get(i).cast<double>() - d.get(i)).cwiseAbs().maxCoeff());
        worst_world = std::max(worst_world, (fw.get(i).cast<double>() - dw.get(i)).cwiseAbs().maxCoeff());
    }
    ErrorLog::instance().record("deskew.float_far_from_origin.sensor [m]", worst);
    ErrorLog::instance().record("deskew.float_far_from_origin.world [m]", worst_world);
    EXPECT_LT(worst, 1e-4);        // points ~20 m away: float's own rounding there
    EXPECT_LT(worst_world, 0.04);  // world coordinates at 4e5 m: one float step
}

}  // namespace
