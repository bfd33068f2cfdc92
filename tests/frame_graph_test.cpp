// The frame graph and joint tables: each rule of frame_graph.hpp and joint_trajectory.hpp.
// Lookups are checked against an independent composition (the scalar algebra per time:
// MovingFrame >> sample by sample, each joint's moving frame built from the robot's
// description, each trajectory edge by Trajectory::at), joint tables against SciPy's
// CubicSpline(bc_type="natural") (tests/data/graph/make_reference.py), rates against
// finite differences, and every error rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/errors.hpp"
#include "support/random.hpp"
#include "tframe/frame_graph.hpp"

namespace tframe::test {
namespace {

namespace fs = std::filesystem;

/// A fresh folder for the files of one test.
fs::path temp_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("tframe_graph_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

void write(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}

const std::string kRobots = TFRAME_ROBOT_DATA_DIR;
const std::string kGraphData = TFRAME_GRAPH_DATA_DIR;

template <class T>
class JointTableTest : public ::testing::Test {};
template <class T>
class FrameGraphTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(JointTableTest, Scalars);
TYPED_TEST_SUITE(FrameGraphTest, Scalars);

template <class T>
T tol(double d, double f) {
    return T(std::is_same_v<T, float> ? f : d);
}

// ---------------------------------------------------------------------------------
// Joint tables
// ---------------------------------------------------------------------------------

std::vector<std::vector<double>> read_table(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line)) {
        std::vector<double> r;
        std::stringstream s(line);
        std::string cell;
        while (std::getline(s, cell, ',')) r.push_back(std::stod(cell));
        rows.push_back(r);
    }
    return rows;
}

TYPED_TEST(JointTableTest, CubicEqualsScipysNaturalSplineAndItsDerivatives) {
    using T = TypeParam;
    const auto j = JointTrajectory<T>::read_csv(kGraphData + "/joints.csv", Interp::cubic);
    ASSERT_EQ(j.names(), (std::vector<std::string>{"a", "b", "c"}));
    EXPECT_FALSE(j.has_velocity(0));
    EXPECT_TRUE(j.has_velocity(2));
    const auto ref = read_table(kGraphData + "/joints_ref.csv");
    std::vector<double> t;
    for (const auto& r : ref) t.push_back(r[0]);
    double worst = 0;
    for (std::size_t c = 0; c < 3; ++c) {
        std::vector<T> q(t.size()), qd(t.size()), qdd(t.size());
        j.eval(t, c, q, qd, qdd);
        for (std::size_t i = 0; i < t.size(); ++i)
            for (std::size_t k = 0; k < 3; ++k) {
                const double got = double((k == 0 ? q : k == 1 ? qd : qdd)[i]), want = ref[i][1 + 3 * c + k];
                worst = std::max(worst, std::abs(got - want) / (1 + std::abs(want)));
                EXPECT_NEAR(got, want, tol<T>(1e-11, 2e-6) * (1 + std::abs(want)))
                    << "coordinate " << c << " quantity " << k << " at t = " << t[i];
            }
    }
    std::cout << "  worst relative difference to SciPy: " << worst << "\n";
}

TYPED_TEST(JointTableTest, LinearIsTheChordWithItsSlopeAndNoAcceleration) {
    using T = TypeParam;
    std::istringstream in("t,x\n0,1\n2,5\n3,2\n");
    const auto j = JointTrajectory<T>::parse_csv(in, "lin.csv", Interp::linear);
    const std::vector<double> t{0, 0.5, 2, 2.25, 3};
    std::vector<T> q(5), qd(5), qdd(5);
    j.eval(t, 0, q, qd, qdd);
    const double wq[] = {1, 2, 5, 4.25, 2}, wqd[] = {2, 2, -3, -3, -3};
    for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_NEAR(double(q[i]), wq[i], 1e-6) << i;
        EXPECT_NEAR(double(qd[i]), wqd[i], 1e-6) << i;
        EXPECT_EQ(qdd[i], T(0)) << i;
    }
}

TYPED_TEST(JointTableTest, RatesMatchFiniteDifferencesOfThePositions) {
    const auto j = JointTrajectory<double>::read_csv(kGraphData + "/joints.csv", Interp::cubic);
    const long double h = 1e-5L;
    for (double t = j.start_time() + 0.01; t < j.end_time() - 0.01; t += 0.0371) {
        const std::vector<double> ts{double(t - h), t, double(t + h)};
        std::vector<double> q(3), qd(3), qdd(3);
        j.eval(ts, 0, q, qd, qdd);
        EXPECT_NEAR(double((q[2] - q[0]) / (2 * h)), qd[1], 1e-6) << t;
        EXPECT_NEAR(double((qd[2] - qd[0]) / (2 * h)), qdd[1], 1e-5) << t;
    }
    (void)sizeof(TypeParam);
}

TYPED_TEST(JointTableTest, ExtrapolationNoneClampExtend) {
    using T = TypeParam;
    std::istringstream in("t,x\n0,0\n1,1\n2,4\n");
    auto j = JointTrajectory<T>::parse_csv(in, "ex.csv", Interp::cubic);
    std::vector<T> q(1), qd(1), qdd(1);
    const std::vector<double> late{2.5}, early{-1};
    EXPECT_CONTAINS(error_of<TrajectoryError>([&] { j.eval(late, 0, q, qd, qdd); }),
                    "ex.csv: time 2.5 (index 0) is outside the joint table's time range [0, 2]");
    j.set_extrapolation(Extrapolation::clamp);
    j.eval(late, 0, q, qd, qdd);
    EXPECT_NEAR(double(q[0]), 4, 1e-6);
    EXPECT_EQ(qd[0], T(0));
    EXPECT_EQ(qdd[0], T(0));
    j.set_extrapolation(Extrapolation::extend);
    j.eval(early, 0, q, qd, qdd);  // the first segment's cubic continued: continuous at t_0
    const std::vector<double> just_before{-1e-7};
    std::vector<T> q0(1), qd0(1), qdd0(1);
    j.eval(just_before, 0, q0, qd0, qdd0);
    EXPECT_NEAR(double(q0[0]), 0, 1e-6);
    EXPECT_NEAR(double(qdd0[0]), 0, 1e-5);  // natural: q''(t_0) = 0
    EXPECT_NE(double(qdd[0]), 0);           // and a cubic, not a line, before it
    std::istringstream lin("t,x\n0,0\n1,1\n2,4\n");
    const auto l = JointTrajectory<T>::parse_csv(lin, "lin.csv", Interp::linear, Extrapolation::extend);
    l.eval(late, 0, q, qd, qdd);
    EXPECT_NEAR(double(q[0]), 5.5, 1e-5);  // constant velocity
    EXPECT_NEAR(double(qd[0]), 3, 1e-5);
    const std::vector<double> nan{std::nan("")};
    EXPECT_CONTAINS(error_of<TrajectoryError>([&] { j.eval(nan, 0, q, qd, qdd); }), "is NaN");
}

TEST(JointTableErrors, EachNamesTheFileLineAndColumn) {
    const auto err = [](const std::string& text) {
        return error_of<std::runtime_error>([&] {
            std::istringstream in(text);
            (void)JointTrajectory<double>::parse_csv(in, "arm.csv");
        });
    };
    EXPECT_EQ(err(""), "arm.csv: no header line (expected 't,<joint>,...')");
    EXPECT_EQ(err("time,a\n0,1\n1,2\n"), "arm.csv:1: the first column must be 't' (got 'time')");
    EXPECT_EQ(err("t,a,a\n0,1,1\n1,2,2\n"), "arm.csv:1: the column 'a' appears twice");
    EXPECT_EQ(err("t,a.vel\n0,1\n1,2\n"), "arm.csv:1: 'a.vel' or '.acc' without the position column 'a'");
    EXPECT_EQ(err("t,a\n0,1\n1,x\n"), "arm.csv:3: column 'a': 'x' is not a number");
    EXPECT_EQ(err("t,a\n0,1\n1\n"), "arm.csv:3: 1 values (the header has 2 columns)");
    EXPECT_EQ(err("t,a\n1,1\n0.5,2\n"), "arm.csv:3: column 't': time 0.5 is not greater than the one before (1)");
    EXPECT_EQ(err("t,a\n0,inf\n1,2\n"), "arm.csv:2: column 'a': a value that is not finite");
    EXPECT_EQ(err("t,a\n0,1\n"), "arm.csv: 1 rows of joint values (at least 2)");
    EXPECT_EQ(err("t,a\n0,1e999\n1,2\n"), "arm.csv:2: column 'a': '1e999' is not within the range of a double");
    // Comments, blank lines, CRLF and blanks around values are fine.
    std::istringstream ok("# log\r\nt , a\r\n\r\n0, 1\r\n# pause\n1 ,2\n");
    EXPECT_EQ(JointTrajectory<double>::parse_csv(ok, "ok.csv").size(), 2u);
}

// ---------------------------------------------------------------------------------
// The graph: a mobile manipulator (world -> base by a cubic trajectory, a UR5 on it, a
// wrist LiDAR, a second UR5 as "left/") and an independent reference.
// ---------------------------------------------------------------------------------

/// A smooth TUM trajectory of n poses over [0, 10].
std::string tum_text(std::size_t n) {
    std::string s = "# test base\n";
    for (std::size_t i = 0; i < n; ++i) {
        const double t = 10.0 * double(i) / double(n - 1);
        const double yaw = 0.3 * t + 0.2 * std::sin(t), pitch = 0.05 * std::sin(2 * t);
        const Quat<double> q = Quat<double>(Eigen::AngleAxisd(yaw, Vec3<double>::UnitZ())) *
                               Quat<double>(Eigen::AngleAxisd(pitch, Vec3<double>::UnitY()));
        char line[256];
        std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, 2 * std::cos(0.4 * t),
                      std::sin(0.3 * t), 0.1 * t, q.x(), q.y(), q.z(), q.w());
        s += line;
    }
    return s;
}

/// A joint table of the UR5's six joints over [0, 10].
std::string joints_text(std::size_t n, double phase) {
    const char* names[] = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                           "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
    std::string s = "t";
    for (const char* j : names) s += std::string(",") + j;
    s += "\n";
    for (std::size_t i = 0; i < n; ++i) {
        const double t = 10.0 * double(i) / double(n - 1);
        char cell[64];
        std::snprintf(cell, sizeof cell, "%.17g", t);
        s += cell;
        for (int k = 0; k < 6; ++k) {
            std::snprintf(cell, sizeof cell, ",%.17g", std::sin(0.5 * t * (k + 1) + phase + k));
            s += cell;
        }
        s += "\n";
    }
    return s;
}

const char* kGraphJson = R"({
  "comment": "a mobile manipulator with a wrist LiDAR and a second arm",
  "frames": [
    {"name": "arm_mount", "parent": "base", "pos": [0.3, 0, 0.5], "rpy": [0, 0, 0.1]},
    {"name": "wrist_bracket", "parent": "tool0", "pos": [0, 0.05, 0.02], "axis_angle_deg": [1, 0, 0, 30]},
    {"name": "lidar", "parent": "wrist_bracket", "pos": [0.01, 0, 0.07], "rpy": [0.1, 0.2, 0.3]},
    {"name": "map", "parent": "world", "pos": [100, -50, 0], "rpy": [0, 0, 1.0]},
    {"name": "left_mount", "parent": "base", "pos": [-0.3, 0.2, 0.5]}
  ],
  "robots": [
    {"urdf": "ur5.urdf", "parent": "arm_mount", "joints": "arm.csv", "interp": "cubic"},
    {"urdf": "ur5.urdf", "parent": "left_mount", "joints": "left.csv", "interp": "linear", "prefix": "left/",
     "rpy": [0, 0, 3.14159]}
  ],
  "trajectories": [
    {"tum": "odom.tum", "frame": "base", "parent": "world", "interp": "cubic"}
  ],
  "from": "lidar", "to": "world"
})";

fs::path write_graph(const std::string& name) {
    const fs::path d = temp_dir(name);
    write(d / "graph.json", kGraphJson);
    fs::copy_file(kRobots + "/ur5.urdf", d / "ur5.urdf");
    write(d / "arm.csv", joints_text(201, 0));
    write(d / "left.csv", joints_text(101, 0.7));
    write(d / "odom.tum", tum_text(101));
    return d;
}

/// χ_{n,(parent of n)}(t) by the scalar algebra alone.
template <class T>
MovingFrame<T> reference_edge(const FrameGraph<T>& g, FrameId n, double t) {
    const std::string& name = g.name(n);
    switch (g.edge_kind(name)) {
        case EdgeKind::root: return MovingFrame<T>();
        case EdgeKind::fixed: return MovingFrame<T>(g.tree().edge(n));
        case EdgeKind::trajectory: {
            for (std::size_t i = 0; i < g.trajectory_count(); ++i)
                if (name == g.trajectory_frame(i)) return g.trajectory(i).at(t);
            ADD_FAILURE() << "no trajectory for " << name;
            return MovingFrame<T>();
        }
        case EdgeKind::robot: break;
    }
    std::size_t r = 0;  // the robot whose prefix the name has (the longest)
    for (std::size_t i = 0; i < g.robot_count(); ++i)
        if (name.rfind(g.robot_prefix(i), 0) == 0 && g.robot_prefix(i).size() >= g.robot_prefix(r).size()) r = i;
    const Robot<T>& robot = g.robot(r);
    const JointTrajectory<T>& j = g.joints(r);
    const FrameId l = robot.frame_id(name.substr(g.robot_prefix(r).size()));
    const auto& e = robot.edge(l);
    if (!e.moving) return MovingFrame<T>(e.origin);
    // The joint's value from the table, one coordinate at a time.
    const std::size_t c = j.index(e.joint);
    T q, qd, qdd;
    const std::vector<double> ts{t};
    j.eval(ts, c, std::span<T>(&q, 1), std::span<T>(&qd, 1), std::span<T>(&qdd, 1));
    const Vec3<T> n_ = e.axis;
    MovingFrame<T> J;
    if (e.type == JointType::prismatic) {
        const Vec3<T> d = e.origin.rot() * n_;
        J = MovingFrame<T>(e.origin.pos() + q * d, e.origin.rot(), qd * d, Vec3<T>::Zero(), qdd * d, Vec3<T>::Zero());
    } else {
        const Quat<T> turn(std::cos(q / 2), std::sin(q / 2) * n_.x(), std::sin(q / 2) * n_.y(), std::sin(q / 2) * n_.z());
        J = MovingFrame<T>(e.origin.pos(), e.origin.rot() * turn, Vec3<T>::Zero(), qd * n_, Vec3<T>::Zero(), qdd * n_);
    }
    return e.has_tip ? MovingFrame<T>(e.tip) >> J : J;
}

/// χ_{a,(b)}(t): the path's edges composed one by one with the scalar MovingFrame algebra.
template <class T>
MovingFrame<T> reference_lookup(const FrameGraph<T>& g, const std::string& a, const std::string& b, double t) {
    const FramePath p = g.tree().path(g.id(a), g.id(b));
    MovingFrame<T> x;
    for (const FrameId n : p.up) x = x >> reference_edge(g, n, t);
    for (const FrameId n : p.down) x = x >> !reference_edge(g, n, t);
    return x;
}

template <class T>
void expect_close(const MovingFrame<T>& got, const MovingFrame<T>& want, double tol, const std::string& what) {
    const auto near = [&](const Vec3<T>& x, const Vec3<T>& y, const char* q) {
        EXPECT_LE(double((x - y).norm()), tol * (1 + double(y.norm()))) << what << " " << q << ": " << x.transpose()
                                                                         << " vs " << y.transpose();
    };
    near(got.pos(), want.pos(), "position");
    EXPECT_LE(double(std::min((got.rot().coeffs() - want.rot().coeffs()).norm(),
                              (got.rot().coeffs() + want.rot().coeffs()).norm())),
              tol)
        << what << " rotation";
    near(got.vel(), want.vel(), "velocity");
    near(got.ang_vel_local(), want.ang_vel_local(), "angular velocity");
    near(got.acc(), want.acc(), "acceleration");
    near(got.ang_acc_local(), want.ang_acc_local(), "angular acceleration");
}

const std::vector<std::pair<std::string, std::string>> kPairs = {
    {"lidar", "world"},          {"world", "lidar"},         {"lidar", "left/tool0"},
    {"left/wrist_2_link", "lidar"}, {"wrist_2_link", "shoulder_link"}, {"shoulder_link", "wrist_3_link"},
    {"lidar", "map"},            {"base", "world"},          {"world", "base"},
    {"arm_mount", "world"},      {"lidar", "tool0"},         {"lidar", "lidar"},
    {"tool0", "base_link"},      {"map", "world"},
};

TYPED_TEST(FrameGraphTest, LookupEqualsTheScalarCompositionTimeByTime) {
    using T = TypeParam;
    const fs::path d = write_graph(std::string("ref_") + (sizeof(T) == 4 ? "f" : "d"));
    const auto g = FrameGraph<T>::load((d / "graph.json").string());
    std::vector<double> times;
    for (int i = 0; i <= 300; ++i) times.push_back(10.0 * std::pow(double(i) / 300, 1.3));
    times.push_back(3.3), times.push_back(0.1);  // any order
    for (const auto& [a, b] : kPairs) {
        const MovingFrameBatch<T> m = g.lookup(a, b, times);
        ASSERT_EQ(m.size(), times.size());
        const FrameBatch<T> p = g.lookup_poses(a, b, times);
        for (std::size_t i = 0; i < times.size(); i += 7) {
            const MovingFrame<T> want = reference_lookup(g, a, b, times[i]);
            const std::string what = a + " in " + b + " at t = " + std::to_string(times[i]) + " (" + g.describe(a, b) + ")";
            expect_close(m.get(i), want, tol<T>(1e-9, 2e-3), what);
            expect_close(MovingFrame<T>(p.get(i)), MovingFrame<T>(want.frame()), tol<T>(1e-9, 2e-3), what + " poses");
        }
    }
}

TYPED_TEST(FrameGraphTest, PlansFoldStaticRunsAndMergeRobotRuns) {
    using T = TypeParam;
    const fs::path d = write_graph(std::string("plan_") + (sizeof(T) == 4 ? "f" : "d"));
    const auto g = FrameGraph<T>::load((d / "graph.json").string());
    EXPECT_EQ(g.describe("lidar", "world"), "static >> robot(ur5: tool0 -> base_link) >> static >> trajectory(base)");
    EXPECT_EQ(g.describe("world", "lidar"), "! trajectory(base) >> static >> robot(ur5: base_link -> tool0) >> static");
    EXPECT_EQ(g.describe("wrist_2_link", "shoulder_link"), "robot(ur5: wrist_2_link -> shoulder_link)");
    EXPECT_EQ(g.describe("lidar", "left/tool0"),
              "static >> robot(ur5: tool0 -> base_link) >> static >> robot(left/ur5: base_link -> tool0)");
    EXPECT_EQ(g.describe("map", "world"), "static");
    EXPECT_EQ(g.describe("lidar", "lidar"), "identity");
    EXPECT_EQ(g.edge_kind("base"), EdgeKind::trajectory);
    EXPECT_EQ(g.edge_kind("base_link"), EdgeKind::fixed);
    EXPECT_EQ(g.edge_kind("left/wrist_1_link"), EdgeKind::robot);
    EXPECT_EQ(g.edge_kind("world"), EdgeKind::root);
    EXPECT_EQ(g.parent("left/base_link"), "left_mount");
    EXPECT_EQ(*g.default_from(), "lidar");
    const auto f = g.frames();
    EXPECT_NE(std::find(f.begin(), f.end(), "left/tool0"), f.end());
    EXPECT_EQ(f.size(), 7u + 2 * 8u);  // world, base + 5 static; two UR5s of 8 links (the URDF's)
}

TYPED_TEST(FrameGraphTest, RatesMatchFiniteDifferencesOfThePoses) {
    using T = TypeParam;
    if constexpr (std::is_same_v<T, double>) {
        const fs::path d = write_graph("fd");
        const auto g = FrameGraph<double>::load((d / "graph.json").string());
        const double h = 1e-5;
        for (const auto& [a, b] : kPairs) {
            for (double t = 0.517; t < 9.5; t += 1.13) {  // (not at a knot: left/ is linear)
                const std::vector<double> ts{t - h, t, t + h};
                const MovingFrameBatch<double> m = g.lookup(a, b, ts);
                const MovingFrame<double> f0 = m.get(0), f1 = m.get(1), f2 = m.get(2);
                const Vec3<double> v = (f2.pos() - f0.pos()) / (2 * h), acc = (f2.vel() - f0.vel()) / (2 * h);
                EXPECT_LE((v - f1.vel()).norm(), 1e-5 * (1 + v.norm())) << a << " in " << b << " at " << t;
                EXPECT_LE((acc - f1.acc()).norm(), 1e-4 * (1 + acc.norm())) << a << " in " << b << " at " << t;
                // ω_par from the rotations: R(t+h) R(t−h)ᵀ ≈ Exp(2h ω_par).
                const Eigen::AngleAxisd aa(f2.rot() * f0.rot().conjugate());
                const Vec3<double> w = aa.axis() * aa.angle() / (2 * h);
                EXPECT_LE((w - f1.ang_vel_parent()).norm(), 1e-5 * (1 + w.norm())) << a << " in " << b << " at " << t;
                const Vec3<double> alpha = (f2.ang_vel_parent() - f0.ang_vel_parent()) / (2 * h);
                EXPECT_LE((alpha - f1.ang_acc_parent()).norm(), 1e-4 * (1 + alpha.norm()))
                    << a << " in " << b << " at " << t;
            }
        }
    }
}

TYPED_TEST(FrameGraphTest, IntoExistingStorageAndAnySize) {
    using T = TypeParam;
    const fs::path d = write_graph(std::string("into_") + (sizeof(T) == 4 ? "f" : "d"));
    const auto g = FrameGraph<T>::load((d / "graph.json").string());
    for (const std::size_t n : {0u, 1u, 7u, 8u, 9u, 255u, 256u, 257u, 1000u}) {
        std::vector<double> ts(n);
        for (std::size_t i = 0; i < n; ++i) ts[i] = 10.0 * double(i) / double(std::max<std::size_t>(n, 2) - 1);
        MovingFrameBatch<T> out(n);
        const T* before = out.component(0);
        g.lookup("lidar", "world", ts, out);
        EXPECT_EQ(out.component(0), before) << n;
        const MovingFrameBatch<T> fresh = g.lookup("lidar", "world", ts);
        for (std::size_t i = 0; i < n; ++i) EXPECT_TRUE(approx_equal(out.get(i), fresh.get(i))) << i;
        MovingFrameBatch<T> wrong(3);
        g.lookup("lidar", "world", ts, wrong);
        EXPECT_EQ(wrong.size(), n);
        if (n > 0) {
            EXPECT_TRUE(approx_equal(g.lookup("lidar", "world", ts[n / 2]), fresh.get(n / 2)));
        }
    }
}

TYPED_TEST(FrameGraphTest, ALongPathOfManyBatchesIsEvaluatedInParts) {
    using T = TypeParam;
    // 20 trajectories in a row, each a static frame apart: more operands than one chain holds.
    FrameGraph<T> g;
    RandomFrames<T> rnd;
    std::vector<Frame<T>> poses;
    for (int i = 0; i < 5; ++i) poses.push_back(rnd.frame(1));
    const auto traj = std::make_shared<const Trajectory<T>>(std::vector<double>{0, 1, 2, 3, 4}, poses, Interp::cubic);
    std::string parent = "f0";
    for (int i = 1; i <= 20; ++i) {
        std::string mid = std::to_string(i), f = mid;  // (not "m" + …: GCC 12's false -Wrestrict)
        mid.insert(0, 1, 'm'), f.insert(0, 1, 'f');
        g.add_trajectory(mid, parent, traj);
        g.add_static(f, mid, rnd.frame(1));
        parent = f;
    }
    const std::vector<double> ts{0.5, 1.7, 3.9};
    const MovingFrameBatch<T> m = g.lookup("f20", "f0", ts);
    for (std::size_t i = 0; i < ts.size(); ++i)
        expect_close(m.get(i), reference_lookup(g, "f20", "f0", ts[i]), tol<T>(1e-8, 5e-2), "f20 in f0");
    const MovingFrameBatch<T> back = g.lookup("f0", "f20", ts);
    for (std::size_t i = 0; i < ts.size(); ++i)
        expect_close(back.get(i), reference_lookup(g, "f0", "f20", ts[i]), tol<T>(1e-8, 5e-2), "f0 in f20");
}

// ---------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------

TEST(FrameGraphErrors, BuildingByHand) {
    FrameGraph<double> g("rig");
    g.add_static("a", "world", Frame<double>());
    EXPECT_EQ(error_of<FrameGraphError>([&] { g.add_static("a", "other", Frame<double>()); }),
              "rig: frame 'a' is defined twice (its parent is already 'world')");
    EXPECT_EQ(error_of<FrameGraphError>([&] { g.add_static("world", "a", Frame<double>()); }),
              "rig: frame 'world' with parent 'a' closes a cycle: 'world' -> 'a' -> 'world'");
    EXPECT_EQ(error_of<FrameGraphError>([&] { (void)g.lookup("nope", "world", 0.0); }),
              "rig: no frame 'nope' in the frame graph");
    g.add_static("b", "elsewhere", Frame<double>());
    EXPECT_CONTAINS(error_of<FrameGraphError>([&] { (void)g.lookup("a", "b", 0.0); }),
                    "does not connect 'a' to 'b'");
    auto robot = std::make_shared<const Robot<double>>(load_urdf<double>(kRobots + "/ur5.urdf"));
    std::istringstream five("t,shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint\n0,0,0,0,0,0\n1,0,0,0,0,0\n");
    auto missing = std::make_shared<const JointTrajectory<double>>(JointTrajectory<double>::parse_csv(five, "five.csv"));
    EXPECT_CONTAINS(error_of<FrameGraphError>([&] { g.add_robot(robot, "a", missing); }),
                    "rig: five.csv: no column for the joint 'wrist_3_joint' of the robot");
    std::istringstream extra(
        "t,shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint,gripper\n"
        "0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0\n");
    auto extra_j = std::make_shared<const JointTrajectory<double>>(JointTrajectory<double>::parse_csv(extra, "x.csv"));
    EXPECT_CONTAINS(error_of<FrameGraphError>([&] { g.add_robot(robot, "a", extra_j); }),
                    "rig: x.csv: the column 'gripper' is not a moving joint of the robot");
    std::istringstream six_ok(
        "t,shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint\n"
        "0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n");
    auto j = std::make_shared<const JointTrajectory<double>>(JointTrajectory<double>::parse_csv(six_ok, "six.csv"));
    g.add_robot(robot, "a", j);
    const std::size_t before = g.size();
    // The same robot again without a prefix: its links clash; the graph is left as it was.
    EXPECT_CONTAINS(error_of<FrameGraphError>([&] { g.add_robot(robot, "b", j); }),
                    "frame 'base_link' is defined twice (its parent is already 'a') (adding the robot 'ur5'");
    EXPECT_EQ(g.size(), before);
    g.add_robot(robot, "b", j, Frame<double>(), "two/");
    EXPECT_EQ(*g.parent("two/base_link"), "b");
}

TEST(FrameGraphErrors, ACycleThroughARobot) {
    FrameGraph<double> g("rig");
    g.add_static("world", "wrist_3_link", Frame<double>());
    auto robot = std::make_shared<const Robot<double>>(load_urdf<double>(kRobots + "/ur5.urdf"));
    std::istringstream six(
        "t,shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint\n"
        "0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n");
    auto j = std::make_shared<const JointTrajectory<double>>(JointTrajectory<double>::parse_csv(six, "six.csv"));
    EXPECT_CONTAINS(error_of<FrameGraphError>([&] { g.add_robot(robot, "world", j); }), "closes a cycle");
}

TEST(FrameGraphErrors, TimesOutsideAnEdgeNameTheFrameAndTheFile) {
    const fs::path d = write_graph("times");
    const auto g = FrameGraph<double>::load((d / "graph.json").string());
    const std::vector<double> late{11};
    const std::string msg = error_of<TrajectoryError>([&] { (void)g.lookup("lidar", "world", late); });
    EXPECT_CONTAINS(msg, "graph.json: ");
    EXPECT_CONTAINS(msg, "outside");
    const std::string arm = error_of<TrajectoryError>([&] { (void)g.lookup("lidar", "base", late); });
    EXPECT_CONTAINS(arm, "arm.csv: time 11 (index 0) is outside the joint table's time range [0, 10]");
    const std::string traj = error_of<TrajectoryError>([&] { (void)g.lookup("base", "world", late); });
    EXPECT_CONTAINS(traj, "the trajectory of frame 'base'");
    // Every time is checked once, before any chunk is evaluated: a NaN in a later chunk
    // names its index, and nothing is written.
    std::vector<double> times(1000, 5.0);
    times[700] = std::numeric_limits<double>::quiet_NaN();
    MovingFrameBatch<double> out(times.size());
    FrameBatch<double> poses(times.size());
    const MovingFrameBatch<double> out_before = out;
    const FrameBatch<double> poses_before = poses;
    EXPECT_CONTAINS(error_of<TrajectoryError>([&] { g.lookup("lidar", "base", times, out); }),
                    "arm.csv: time 700 is NaN");
    EXPECT_CONTAINS(error_of<TrajectoryError>([&] { g.lookup_poses("lidar", "world", times, poses); }),
                    "time 700 is NaN");
    for (std::size_t k = 0; k < 21; ++k)
        EXPECT_TRUE(std::equal(out.component(k), out.component(k) + out.size(), out_before.component(k))) << k;
    for (std::size_t k = 0; k < 7; ++k)
        EXPECT_TRUE(std::equal(poses.component(k), poses.component(k) + poses.size(), poses_before.component(k))) << k;
}

TEST(FrameGraphErrors, TheFile) {
    const fs::path d = write_graph("file");
    const auto err = [&](const std::string& json) {
        write(d / "bad.json", json);
        return error_of<FrameTreeError>([&] { (void)FrameGraph<double>::load((d / "bad.json").string()); });
    };
    const std::string bad = (d / "bad.json").string();
    EXPECT_EQ(err(R"({"robots": [{"urdf": "ur5.urdf", "parent": "x", "joints": "arm.csv", "speed": 1}]})"),
              bad + ": robots[0]: unknown key 'speed' (expected \"urdf\", \"parent\", \"joints\", \"interp\", "
                    "\"extrapolation\", \"prefix\", \"pos\", \"quat_wxyz\", \"quat_xyzw\", \"rpy\", \"axis_angle_rad\", "
                    "\"axis_angle_deg\", \"comment\")");
    EXPECT_EQ(err(R"({"robots": [{"urdf": "ur5.urdf", "parent": "x", "joints": "arm.csv", "axis_angle": [0, 0, 1, 9]}]})"),
              bad + ": robots[0]: the key \"axis_angle\" is no longer read: the angle's unit is in its name: "
                    "\"axis_angle_deg\": [x, y, z, degrees] or \"axis_angle_rad\": [x, y, z, radians]");
    EXPECT_EQ(err(R"({"robots": [{"urdf": "ur5.urdf", "parent": "x"}]})"),
              bad + ": robots[0]: expected \"joints\" (a string)");
    EXPECT_EQ(err(R"({"robots": [{"urdf": "ur5.urdf", "parent": "x", "joints": "arm.csv", "interp": "quintic"}]})"),
              bad + ": robots[0]: \"interp\" is 'quintic' (expected \"linear\" or \"cubic\")");
    EXPECT_EQ(err(R"({"trajectories": [{"tum": "odom.tum", "frame": "b", "parent": "w", "extrapolation": "far"}]})"),
              bad + ": trajectories[0]: \"extrapolation\" is 'far' (expected \"none\", \"clamp\" or \"extend\")");
    EXPECT_EQ(err(R"({"trajectories": {"tum": "odom.tum"}})"), bad + ": \"trajectories\" must be an array of objects");
    EXPECT_EQ(err(R"({"trajectories": [{"tum": "none.tum", "frame": "b", "parent": "w"}]})"),
              bad + ": trajectories[0]: cannot open a TUM trajectory " + (d / "none.tum").string());
    EXPECT_CONTAINS(err(R"({"trajectories": [{"tum": "arm.csv", "frame": "b", "parent": "w"}]})"),
                    bad + ": trajectories[0] (" + (d / "arm.csv").string() + "): ");
    EXPECT_CONTAINS(err(R"({"frames": [{"name": "base", "parent": "world"}],
                            "trajectories": [{"tum": "odom.tum", "frame": "base", "parent": "world"}]})"),
                    bad + ": trajectories[0] (" + (d / "odom.tum").string() +
                        "): frame 'base' is defined twice (its parent is already 'world')");
    EXPECT_CONTAINS(err(R"({"robots": [{"urdf": "odom.tum", "parent": "x", "joints": "arm.csv"}]})"),
                    bad + ": robots[0]: ");
    EXPECT_CONTAINS(err(R"({"robots": [{"urdf": "ur5.urdf", "parent": "x", "joints": "left.csv", "prefix": "l/"},
                                       {"urdf": "ur5.urdf", "parent": "l/tool0", "joints": "arm.csv", "prefix": "l/"}]})"),
                    bad + ": robots[1]: frame 'l/base_link' is defined twice (its parent is already 'x')");
    EXPECT_CONTAINS(err(R"({"frames": [{"name": "a", "parent": "b"}], "robots": [], "extra": 1})"),
                    "unknown key 'extra'");
    // A plain chain file is a graph file; a chain file holds no robots.
    EXPECT_EQ(FrameGraph<double>::load(TFRAME_DATA_DIR "/scanner_chain.json").robot_count(), 0u);
    EXPECT_CONTAINS(error_of<FrameTreeError>([] { (void)parse_chain(R"({"frames": [], "robots": []})", "c.json"); }),
                    "c.json: unknown key 'robots'");
}

TYPED_TEST(FrameGraphTest, APlainChainFileLooksUpAsItsTreeResolves) {
    using T = TypeParam;
    const auto g = FrameGraph<T>::load(TFRAME_DATA_DIR "/scanner_chain.json");
    const ChainFile c = load_chain(TFRAME_DATA_DIR "/scanner_chain.json");
    const Frame<double> want = c.tree.resolve(*c.from, *c.to).value();
    const MovingFrame<T> got = g.lookup(*c.from, *c.to, 0.0);
    expect_close(got, MovingFrame<T>(want.template cast<T>()), tol<T>(1e-12, 1e-5), "chain");
}

TYPED_TEST(FrameGraphTest, FromSourcesRebuildsTheSameGraph) {
    using T = TypeParam;
    const fs::path d = write_graph(std::string("src_") + (sizeof(T) == 4 ? "f" : "d"));
    const auto g = FrameGraph<T>::load((d / "graph.json").string());
    GraphSources s = g.sources();
    EXPECT_EQ(s.files.size(), 4u);
    fs::remove_all(d);  // the texts are all it needs
    const auto h = FrameGraph<T>::from_sources(s);
    EXPECT_EQ(h.frames(), g.frames());
    const std::vector<double> ts{0.25, 5, 9.75};
    const MovingFrameBatch<T> a = g.lookup("lidar", "left/tool0", ts), b = h.lookup("lidar", "left/tool0", ts);
    for (std::size_t i = 0; i < ts.size(); ++i) EXPECT_TRUE(approx_equal(a.get(i), b.get(i), T(0)));
}


// ---------------------------------------------------------------------------------
// Joints of several coordinates: a floating base (a pose trajectory of its seven
// columns), a planar joint (three coordinates), a revolute one.
// ---------------------------------------------------------------------------------

const std::string kMobileUrdf = R"(<?xml version="1.0"?><robot name="mobile">
  <link name="world"/><link name="body"/><link name="carriage"/><link name="tip"/>
  <joint name="base" type="floating"><parent link="world"/><child link="body"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.2 0.1 -0.4"/></joint>
  <joint name="slider" type="planar"><parent link="body"/><child link="carriage"/>
    <origin xyz="0 0.1 0.05" rpy="0.3 0 0.2"/><axis xyz="0 1 1"/></joint>
  <joint name="arm" type="revolute"><parent link="carriage"/><child link="tip"/>
    <origin xyz="0.4 0 0.1" rpy="0 0.5 0"/><axis xyz="1 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)";

/// The floating joint's pose at t (a smooth motion; the quaternion's sign as it comes).
Frame<double> base_pose(double t) {
    const Quat<double> q = Quat<double>(Eigen::AngleAxisd(0.7 * t + 0.3 * std::sin(t), Vec3<double>::UnitZ())) *
                           Quat<double>(Eigen::AngleAxisd(0.4 * std::sin(1.3 * t), Vec3<double>::UnitX()));
    return Frame<double>(Vec3<double>(std::cos(t), 0.5 * std::sin(2 * t), 0.2 * t), q);
}

/// A table for kMobileUrdf over [0, 4] with n rows; with `theta_rate` the planar joint's
/// θ̇ is a column of its own (the exact derivative, not the spline's).
std::string mobile_table(std::size_t n, bool theta_rate = true) {
    std::string s = "t,base.px,base.py,base.pz,base.qw,base.qx,base.qy,base.qz,slider.x,slider.y,slider.theta,"
                    "slider.theta.vel,arm\n";
    for (std::size_t i = 0; i < n; ++i) {
        const double t = 4.0 * double(i) / double(n - 1);
        const Frame<double> f = base_pose(t);
        char line[512];
        std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", t,
                      f.pos().x(), f.pos().y(), f.pos().z(), f.rot().w(), f.rot().x(), f.rot().y(), f.rot().z(),
                      0.3 * std::sin(t), 0.2 * t * t, std::cos(1.5 * t), -1.5 * std::sin(1.5 * t), 0.8 * std::sin(0.9 * t));
        s += line;
        s += "\n";
    }
    if (!theta_rate) {  // (the column dropped from every line)
        std::string out;
        std::istringstream in(s);
        for (std::string line; std::getline(in, line);) {
            std::size_t c = 0;
            for (int k = 0; k < 11; ++k) c = line.find(',', c) + 1;
            const std::size_t e = line.find(',', c);
            out += line.substr(0, c) + line.substr(e + 1) + "\n";
        }
        s = out;
    }
    return s;
}

template <class T>
FrameGraph<T> mobile_graph(const std::string& table, Interp interp = Interp::cubic) {
    FrameGraph<T> g("mobile.json");
    g.add_static("map", "earth", Frame<T>(Vec3<T>(T(1), T(2), T(0)), Quat<T>(T(0.9), T(0), T(0), T(0.1))));
    auto robot = std::make_shared<const Robot<T>>(parse_urdf<T>(kMobileUrdf, "mobile.urdf"));
    std::istringstream in(table);
    auto j = std::make_shared<const JointTrajectory<T>>(JointTrajectory<T>::parse_csv(in, "mobile.csv", interp));
    g.add_robot(robot, "map", j, Frame<T>(Vec3<T>(T(0.5), T(0), T(0)), Quat<T>::Identity()), "r/");
    return g;
}

/// The robot's joint states at the times filled by hand: the floating joint by the
/// Trajectory of its seven columns, every other coordinate by its own column.
template <class T>
JointStates<T> states_by_hand(const Robot<T>& r, const JointTrajectory<T>& j, const std::vector<double>& ts) {
    JointStates<T> s(r, ts.size());
    std::vector<Frame<T>> poses;
    std::vector<std::vector<T>> cols(7, std::vector<T>(j.size()));
    for (std::size_t k = 0; k < 7; ++k) {
        const char* sfx[] = {"px", "py", "pz", "qw", "qx", "qy", "qz"};
        j.eval(j.times(), j.index(std::string("base.") + sfx[k]), cols[k]);
    }
    for (std::size_t i = 0; i < j.size(); ++i)
        poses.push_back(Frame<T>(Vec3<T>(cols[0][i], cols[1][i], cols[2][i]), Quat<T>(cols[3][i], cols[4][i], cols[5][i], cols[6][i])));
    const Trajectory<T> base(j.times(), poses, j.interp());
    for (std::size_t i = 0; i < ts.size(); ++i) s.frame("base").set(i, base.at(ts[i]));
    const std::size_t slider = s.index("slider");
    const char* coord[] = {"slider.x", "slider.y", "slider.theta"};
    for (std::size_t k = 0; k < 3; ++k) j.eval(ts, j.index(coord[k]), s.q(slider, k), s.qd(slider, k), s.qdd(slider, k));
    j.eval(ts, j.index("arm"), s.q("arm"), s.qd("arm"), s.qdd("arm"));
    return s;
}

TYPED_TEST(FrameGraphTest, FloatingAndPlanarJointsEqualTheRobotsForwardOfTheSameStates) {
    using T = TypeParam;
    for (const Interp interp : {Interp::cubic, Interp::linear}) {
        const FrameGraph<T> g = mobile_graph<T>(mobile_table(41), interp);
        const Robot<T>& r = g.robot(0);
        const JointTrajectory<T>& j = g.joints(0);
        ASSERT_EQ(j.frame_groups(), 1u);
        EXPECT_EQ(j.frame_group_name(0), "base");
        std::vector<double> ts;
        for (int i = 0; i <= 200; ++i) ts.push_back(4.0 * std::pow(double(i) / 200, 1.2));
        const JointStates<T> s = states_by_hand(r, j, ts);
        for (const char* link : {"body", "carriage", "tip"}) {
            const MovingFrameBatch<T> want = r.forward(s, link);
            const MovingFrameBatch<T> got = g.lookup(std::string("r/") + link, "r/world", ts);
            const MovingFrameBatch<T> in_earth = g.lookup(std::string("r/") + link, "earth", ts);
            const FrameBatch<T> poses = g.lookup_poses(std::string("r/") + link, "r/world", ts);
            const Frame<T> mount = g.tree().resolve("r/world", "earth").value();
            for (std::size_t i = 0; i < ts.size(); ++i) {
                const std::string what = std::string(link) + " (" + interp_name(interp) + ") at t = " + std::to_string(ts[i]);
                expect_close(got.get(i), want.get(i), tol<T>(1e-12, 1e-4), what);
                expect_close(in_earth.get(i), want.get(i) >> MovingFrame<T>(mount), tol<T>(1e-12, 1e-4), what + " in earth");
                expect_close(MovingFrame<T>(poses.get(i)), MovingFrame<T>(want.get(i).frame()), tol<T>(1e-12, 1e-4),
                             what + " poses");
            }
        }
        // At the rows the floating joint is the row's pose; between them (linear) the
        // position's chord and the rotation's arc on the sphere.
        const MovingFrameBatch<T> body = g.lookup("r/body", "r/world", j.times());
        const Frame<double> origin = r.edge(r.frame_id("body")).origin.template cast<double>();
        for (std::size_t i = 0; i < j.size(); i += 5) {
            const Frame<double> want = base_pose(j.times()[i]) >> origin;
            expect_close(MovingFrame<T>(body.get(i).frame()), MovingFrame<T>(want.template cast<T>()), tol<T>(1e-12, 1e-5),
                         "row " + std::to_string(i));
        }
        if (interp == Interp::linear) {
            const double t0 = j.times()[7], t1 = j.times()[8], t = t0 + 0.3 * (t1 - t0);
            const Frame<double> a = base_pose(t0), b = base_pose(t1);
            const Frame<double> want(a.pos() + 0.3 * (b.pos() - a.pos()), a.rot().slerp(0.3, b.rot()));
            const std::vector<double> one{t};
            JointStates<T> st(r, 1);
            j.eval(one, st);
            expect_close(MovingFrame<T>(st.frame("base").get(0).frame()), MovingFrame<T>(want.template cast<T>()),
                         tol<T>(1e-12, 1e-5), "slerp");
        }
    }
}

TEST(FrameGraphMultiCoordinate, RatesMatchLongDoubleFiniteDifferences) {
    const FrameGraph<double> g = mobile_graph<double>(mobile_table(41, false));  // (rates of the splines alone)
    const long double h = 1e-5L;
    double worst_v = 0, worst_w = 0;
    for (const char* link : {"r/body", "r/carriage", "r/tip"})
        for (double t = 0.213; t < 3.8; t += 0.377) {
            const std::vector<double> ts{double(t - h), t, double(t + h)};
            const MovingFrameBatch<double> m = g.lookup(link, "earth", ts);
            const MovingFrame<double> a = m.get(0), f = m.get(1), b = m.get(2);
            for (int k = 0; k < 3; ++k) {
                const long double v = ((long double)b.pos()[k] - a.pos()[k]) / (2 * h);
                const long double acc = ((long double)b.vel()[k] - a.vel()[k]) / (2 * h);
                const long double al = ((long double)b.ang_vel_parent()[k] - a.ang_vel_parent()[k]) / (2 * h);
                EXPECT_NEAR(double(v), f.vel()[k], 1e-7 * (1 + std::abs(f.vel()[k]))) << link << " t " << t;
                EXPECT_NEAR(double(acc), f.acc()[k], 1e-6 * (1 + std::abs(f.acc()[k]))) << link << " t " << t;
                EXPECT_NEAR(double(al), f.ang_acc_parent()[k], 1e-6 * (1 + std::abs(f.ang_acc_parent()[k])))
                    << link << " t " << t;
                worst_v = std::max(worst_v, double(std::abs(v - f.vel()[k])));
            }
            // ω_par: the vector part of q(t+h) q(t−h)* over h (long double Hamilton product).
            const auto qa = a.rot(), qb = b.rot();
            const long double w = (long double)qb.w() * qa.w() + (long double)qb.x() * qa.x() +
                                  (long double)qb.y() * qa.y() + (long double)qb.z() * qa.z();
            const long double vx = -(long double)qb.w() * qa.x() + (long double)qb.x() * qa.w() -
                                   (long double)qb.y() * qa.z() + (long double)qb.z() * qa.y();
            const long double vy = -(long double)qb.w() * qa.y() + (long double)qb.x() * qa.z() +
                                   (long double)qb.y() * qa.w() - (long double)qb.z() * qa.x();
            const long double vz = -(long double)qb.w() * qa.z() - (long double)qb.x() * qa.y() +
                                   (long double)qb.y() * qa.x() + (long double)qb.z() * qa.w();
            const long double sgn = w < 0 ? -1 : 1;
            const long double wd[3] = {sgn * vx / h, sgn * vy / h, sgn * vz / h};
            for (int k = 0; k < 3; ++k) {
                EXPECT_NEAR(double(wd[k]), f.ang_vel_parent()[k], 1e-7 * (1 + std::abs(f.ang_vel_parent()[k])))
                    << link << " t " << t;
                worst_w = std::max(worst_w, double(std::abs(wd[k] - f.ang_vel_parent()[k])));
            }
        }
    std::cout << "  worst |ṙ − Δr/Δt| " << worst_v << ", |ω − Δq| " << worst_w << "\n";
}

TYPED_TEST(FrameGraphTest, AFloatingJointsGivenRatesAreUsedInstead) {
    using T = TypeParam;
    // A motion whose rates are linear in t (the spline reproduces them): r = (t, t², 0),
    // a turn about z by t²/2: ṙ = (1, 2t, 0), r̈ = (0, 2, 0), ω = (0, 0, t), α = (0, 0, 1).
    std::string table = "t,j.px,j.py,j.pz,j.qw,j.qx,j.qy,j.qz,j.vx,j.vy,j.vz,j.wx,j.wy,j.wz\n";
    for (int i = 0; i <= 10; ++i) {
        const double t = 0.2 * i, a = t * t / 2;
        char line[256];
        std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,0,%.17g,0,0,%.17g,1,%.17g,0,0,0,%.17g\n", t, t, t * t,
                      std::cos(a / 2), std::sin(a / 2), 2 * t, t);
        table += line;
    }
    const std::string urdf = R"(<robot name="f"><link name="w"/><link name="b"/>
      <joint name="j" type="floating"><parent link="w"/><child link="b"/></joint></robot>)";
    FrameGraph<T> g;
    std::istringstream in(table);
    g.add_robot(std::make_shared<const Robot<T>>(parse_urdf<T>(urdf, "f.urdf")), "world",
                std::make_shared<const JointTrajectory<T>>(JointTrajectory<T>::parse_csv(in, "f.csv")));
    const std::vector<double> ts{0.1, 0.55, 1.0, 1.37, 2.0};
    const MovingFrameBatch<T> m = g.lookup("b", "world", ts);
    for (std::size_t i = 0; i < ts.size(); ++i) {
        const double t = ts[i];
        const MovingFrame<T> f = m.get(i);
        const std::string what = "at t = " + std::to_string(t);
        EXPECT_LE(double((f.vel() - Vec3<T>(T(1), T(2 * t), T(0))).norm()), tol<T>(1e-12, 1e-5)) << what;
        EXPECT_LE(double((f.acc() - Vec3<T>(T(0), T(2), T(0))).norm()), tol<T>(1e-11, 1e-4)) << what;
        EXPECT_LE(double((f.ang_vel_parent() - Vec3<T>(T(0), T(0), T(t))).norm()), tol<T>(1e-12, 1e-5)) << what;
        EXPECT_LE(double((f.ang_acc_parent() - Vec3<T>(T(0), T(0), T(1))).norm()), tol<T>(1e-11, 1e-4)) << what;
    }
}

TEST(FrameGraphMultiCoordinate, ErrorsNameTheTableTheColumnAndTheJoint) {
    const auto robot = std::make_shared<const Robot<double>>(parse_urdf<double>(kMobileUrdf, "mobile.urdf"));
    const auto add = [&](const std::string& table) {
        return error_of<std::runtime_error>([&] {
            std::istringstream in(table);
            FrameGraph<double> g("rig.json");
            g.add_robot(robot, "map",
                        std::make_shared<const JointTrajectory<double>>(JointTrajectory<double>::parse_csv(in, "m.csv")));
        });
    };
    const std::string row = "0,0,0,0,1,0,0,0,0,0,0,0\n1,0,0,0,1,0,0,0,0,0,0,0\n";
    EXPECT_EQ(add("t,base.px,base.py,base.pz,base.qw,base.qx,base.qy,slider.x,slider.y,slider.theta,arm,x\n" + row),
              "rig.json: m.csv: no column 'base.qz' for the floating joint 'base' of the robot 'mobile' (mobile.urdf) "
              "(its pose: base.px, .py, .pz, .qw, .qx, .qy, .qz)");
    EXPECT_EQ(add("t,base.px,base.py,base.pz,base.qw,base.qx,base.qy,base.qz,slider.x,slider.y,arm\n" +
                  std::string("0,0,0,0,1,0,0,0,0,0,0\n1,0,0,0,1,0,0,0,0,0,0\n")),
              "rig.json: m.csv: no column 'slider.theta' for the planar joint 'slider' of the robot 'mobile' (mobile.urdf)");
    EXPECT_EQ(add("t,base.px,base.py,base.pz,base.qw,base.qx,base.qy,base.qz,slider.x,slider.y,slider,arm\n" + row),
              "rig.json: m.csv: no column 'slider.theta' for the planar joint 'slider' of the robot 'mobile' (mobile.urdf)");
    EXPECT_EQ(add("t,base.px,base.py,base.pz,base.qw,base.qx,base.qy,base.qz,slider.x,slider.y,slider.theta,arm,base.vx\n" +
                  std::string("0,0,0,0,1,0,0,0,0,0,0,0,0\n1,0,0,0,1,0,0,0,0,0,0,0,0\n")),
              "m.csv: the pose 'base': its velocity needs the three columns base.vx, .vy, .vz");
    EXPECT_EQ(add("t,base.px,base.py,base.pz,base.qw,base.qx,base.qy,base.qz,slider.x,slider.y,slider.theta,base.qw.vel\n" +
                  row),
              "m.csv: the pose 'base': its column 'base.qw' has rates (a floating joint's rates are "
              "the columns base.vx … base.alphaz)");
    EXPECT_EQ(add("t,base.px,base.py,base.pz,base.qw,base.qx,base.qy,base.qz,slider.x,slider.y,slider.theta,arm\n"
                  "0,0,0,0,1,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0,0,0,0,0\n"),
              "m.csv: the pose 'base': the quaternion at time 1 (1) is zero");
    EXPECT_EQ(add("t,base.px,base.py,base.pz,base.qw,base.qx,base.qy,base.qz,slider.x,slider.y,slider.theta,arm,slider.z\n" +
                  std::string("0,0,0,0,1,0,0,0,0,0,0,0,0\n1,0,0,0,1,0,0,0,0,0,0,0,0\n")),
              "rig.json: m.csv: the column 'slider.z' is not a moving joint of the robot 'mobile' (mobile.urdf)");
}

TEST(FrameGraphMultiCoordinate, AGraphFileDrivesThemFromAJointCsv) {
    const fs::path d = temp_dir("multi");
    write(d / "mobile.urdf", kMobileUrdf);
    write(d / "mobile.csv", mobile_table(21));
    write(d / "g.json", R"({"frames": [{"name": "map", "parent": "earth"}],
      "robots": [{"urdf": "mobile.urdf", "parent": "map", "joints": "mobile.csv", "interp": "cubic"}]})");
    const auto g = FrameGraph<double>::load((d / "g.json").string());
    EXPECT_EQ(g.describe("tip", "earth"), "robot(mobile: tip -> world) >> static");
    const std::vector<double> ts{0.5, 1.5, 3.5};
    const JointStates<double> s = states_by_hand(g.robot(0), g.joints(0), ts);
    const MovingFrameBatch<double> want = g.robot(0).forward(s, "tip");
    const MovingFrameBatch<double> got = g.lookup("tip", "map", ts);
    for (std::size_t i = 0; i < ts.size(); ++i) expect_close(got.get(i), want.get(i), 1e-12, "file");
}

}  // namespace
}  // namespace tframe::test
