// bench/graph_bench.cpp - the frame graph (frame_graph.hpp, issue 25). Registered at
// static initialization. The path: a LiDAR on a UR5's tool on a mobile base, 10 edges,
// χ_{lidar,(world)} = lidar→tool0 (static) >> tool0→wrist_3_link (fixed joint) >> 6
// revolute joints (a cubic joint table of 1000 rows) >> base_link→base (the mount) >>
// base→world (a cubic TUM trajectory of 1000 poses), at N = 10⁵ times over 10 s, 1 thread:
//   pair/graph_lookup_of_tf2/double/N:100000        ratio = t(tf2 lookupTransform, N calls)
//                                                   / t(g.lookup with rates): target ≥ 20
//   pair/graph_lookup_poses_of_tf2/double/N:100000  ratio = the same, poses only: target ≥ 30
//   pair/graph_lookup_over_parts/T/N:100000         ratio = t(g.lookup) / t(the parts alone:
//                                                   traj.eval + joints.eval + forward + the
//                                                   chain of the four pieces): target ≤ 1.5
// tf2 is given the same edges as samples (each joint's link frame at the table's 1000
// times, the base's 1000 poses) and interpolates them linearly, as it does.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench/paired.hpp"
#include "bench/tf2_peer.hpp"
#include "tframe/frame_graph.hpp"

namespace tframe::bench {
namespace {

constexpr double kT0 = 100;  // (tf2's time 0 means "the latest")

template <class T>
struct GraphSetup {
    std::shared_ptr<const Trajectory<T>> traj;
    std::shared_ptr<const Robot<T>> robot;
    std::shared_ptr<const JointTrajectory<T>> joints;
    Frame<T> mount, lidar;
    FrameGraph<T> graph;
    std::vector<double> times;

    explicit GraphSetup(std::size_t n) {
        std::mt19937_64 rng(25);
        std::normal_distribution<double> g(0, 1);
        std::vector<double> tt;
        std::vector<Frame<T>> poses;
        Quat<double> q = Quat<double>::Identity();
        Vec3<double> p(12, -3, 0.1);
        for (int i = 0; i < 1000; ++i) {
            tt.push_back(kT0 + 0.01 * i);
            q = q * Quat<double>(Eigen::AngleAxisd(0.02 * g(rng), Vec3<double>(g(rng), g(rng), g(rng)).normalized()));
            p += 0.01 * Vec3<double>(g(rng), g(rng), 0.1 * g(rng));
            poses.push_back(Frame<double>(p, q).template cast<T>());
        }
        traj = std::make_shared<const Trajectory<T>>(tt, poses, Interp::cubic);
        robot = std::make_shared<const Robot<T>>(load_urdf<T>(TFRAME_BENCH_ROBOTS "/ur5.urdf"));
        std::vector<typename JointTrajectory<T>::Column> cols;
        for (std::size_t j = 0; j < robot->joint_count(); ++j) {
            typename JointTrajectory<T>::Column c{robot->joint_names()[j], {}, {}, {}};
            for (int i = 0; i < 1000; ++i) c.pos.push_back(std::sin(0.3 * double(j + 1) * 0.01 * i + double(j)));
            cols.push_back(std::move(c));
        }
        joints = std::make_shared<const JointTrajectory<T>>(tt, cols, Interp::cubic);
        mount = Frame<T>(Vec3<T>(T(0.3), T(0), T(0.5)), Quat<T>(Eigen::AngleAxis<T>(T(0.1), Vec3<T>::UnitZ())));
        lidar = Frame<T>(Vec3<T>(T(0.01), T(0.05), T(0.07)), Quat<T>(Eigen::AngleAxis<T>(T(0.4), Vec3<T>::UnitX())));
        graph.add_trajectory("base", "world", traj);
        graph.add_robot(robot, "base", joints, mount);
        graph.add_static("lidar", "tool0", lidar);
        std::uniform_real_distribution<double> u(kT0, kT0 + 9.99);
        times.resize(n);
        for (auto& t : times) t = u(rng);
        std::sort(times.begin(), times.end());
    }

    /// The same edges as samples, for tf2.
    std::vector<Tf2Edge> tf2_edges() const {
        const auto pose7 = [](const Frame<T>& f) {
            return std::array<double, 7>{double(f.pos().x()), double(f.pos().y()), double(f.pos().z()),
                                         double(f.rot().w()), double(f.rot().x()), double(f.rot().y()),
                                         double(f.rot().z())};
        };
        std::vector<Tf2Edge> e;
        e.push_back({"base", "world", traj->times(), {}});
        for (std::size_t i = 0; i < traj->size(); ++i) e.back().poses.push_back(pose7(traj->pose(i)));
        e.push_back({"base_link", "base", {}, {pose7(mount)}});
        e.push_back({"lidar", "tool0", {}, {pose7(lidar)}});
        JointStates<T> s(*robot, joints->size());
        joints->eval(joints->times(), s);
        const auto links = robot->frame_names();
        for (FrameId l = 0; l < FrameId(links.size()); ++l) {
            const auto p = robot->parent(l);
            if (!p) continue;
            const MovingFrameBatch<T> f = robot->forward(s, links[l], links[*p]);
            Tf2Edge x{links[l], links[*p], joints->times(), {}};
            for (std::size_t i = 0; i < f.size(); ++i) x.poses.push_back(pose7(f.get(i).frame()));
            e.push_back(std::move(x));
        }
        return e;
    }
};

template <class T>
std::string tname() {
    return std::is_same_v<T, float> ? "float" : "double";
}

template <class T>
void register_parts() {
    benchmark::RegisterBenchmark(("pair/graph_lookup_over_parts/" + tname<T>() + "/N:100000").c_str(),
                                 [](benchmark::State& st) {
                                     tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
                                     GraphSetup<T> x(100'000);
                                     const std::size_t n = x.times.size();
                                     MovingFrameBatch<T> out(n), base(n), arm(n), parts(n);
                                     JointStates<T> s(*x.robot, n);
                                     x.graph.lookup("lidar", "world", x.times, out);
                                     paired(
                                         st, n, 1.0, [&] { x.graph.lookup("lidar", "world", x.times, out); },
                                         [&] {
                                             x.traj->eval(x.times, base);
                                             x.joints->eval(x.times, s);
                                             x.robot->forward(s, "tool0", "base_link", arm);
                                             parts = x.lidar >> arm >> x.mount >> base;
                                         });
                                     st.counters["max_diff"] = [&] {
                                         double d = 0;
                                         for (std::size_t i = 0; i < n; i += 97)
                                             d = std::max(d, double((out.get(i).pos() - parts.get(i).pos()).norm()));
                                         return d;
                                     }();
                                 })
        ->Iterations(15)
        ->UseRealTime();
}

const bool registered = [] {
    register_parts<float>();
    register_parts<double>();
    for (const bool poses : {false, true}) {
        const std::string name =
            std::string("pair/graph_lookup") + (poses ? "_poses" : "") + "_of_tf2/double/N:100000";
        benchmark::RegisterBenchmark(name.c_str(), [poses](benchmark::State& st) {
            if (!Tf2Peer::available()) {
                st.SkipWithError("tf2 was not found (Debian libtf2-dev)");
                for (auto _ : st) {
                }
                return;
            }
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
            GraphSetup<double> x(100'000);
            const Tf2Peer tf2(x.tf2_edges());
            const std::size_t n = x.times.size();
            std::vector<double> tf_out(7 * n);
            MovingFrameBatch<double> out(n);
            FrameBatch<double> pout(n);
            // The work is large (N lookups in tf2): one call per side per round.
            paired(
                st, std::size_t(1) << 21, 1.0, [&] { tf2.lookup("lidar", "world", x.times, tf_out.data()); },
                [&] {
                    if (poses)
                        x.graph.lookup_poses("lidar", "world", x.times, pout);
                    else
                        x.graph.lookup("lidar", "world", x.times, out);
                });
            // How far tf2's linear interpolation is from the cubic path (a sanity check: small).
            x.graph.lookup("lidar", "world", x.times, out);
            double d = 0;
            for (std::size_t i = 0; i < n; i += 97)
                d = std::max(d, (out.get(i).pos() - Vec3<double>(tf_out[7 * i], tf_out[7 * i + 1], tf_out[7 * i + 2]))
                                    .norm());
            st.counters["max_pos_diff_mm"] = 1e3 * d;
        })
            ->Iterations(7)
            ->UseRealTime();
    }
    return true;
}();

}  // namespace
}  // namespace tframe::bench
