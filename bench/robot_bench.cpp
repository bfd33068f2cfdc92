// bench/robot_bench.cpp - robots (robot.hpp): the UR5's tool frame with velocity and
// acceleration over M samples, paired (bench/paired.hpp) against
//   - Orocos KDL's ChainFkSolverVel_recursive, one call per sample (pose and velocity
//     only: KDL has no acceleration solver), on the chain of the same DH table;
//   - a loop of tframe's scalar algebra per sample (each joint's MovingFrame, composed);
// and every link against the tool frame alone. Names:
//   pair/robot_ur5_tool_of_kdl/<type>/t<threads>/M:<m>        ratio = t_KDL / t_tframe
//                                               (also M = 1 and 16 on 1 thread: a call's
//                                               fixed cost, a control loop's tick)
//   pair/robot_ur5_jacobian_of_kdl/<type>/t1/M:<m>      ratio = t_KDL / t_tframe: the tool
//                                               frame's 6 × 6 Jacobian into existing
//                                               storage against ChainJntToJacSolver
//   pair/robot_ur5_jacobian_stores_per_jacobian/<type>/t1/M:<m> ratio = t(the Jacobian's 36
//                                               arrays rewritten in place by the memory
//                                               probe) / t_jacobian: its store roof
//   pair/robot_floating_ur5_tool_of_kdl_fixed/<type>/t1/M:<m> ratio = t_KDL(fixed arm) /
//                                               t_tframe(the arm under a floating joint)
//   pair/robot_ur5_tool_of_scalar_loop/<type>/t<threads>/M:<m> ratio = t_loop / t_tframe
//   pair/robot_ur5_all_links_per_tool/<type>/t1/M:<m>          ratio = t_all / t_tool
//   pair/robot_ur5_all_links_stores_per_tool/<type>/t1/M:<m>   ratio = t(the 8 links' 168
//                                               output arrays rewritten in place by the
//                                               memory probe, no arithmetic) / t_tool: the
//                                               store roof of the row above (AVX-512 only)
// Counters: base_ns, subject_ns, ratio, samples_per_s of the subject, and on the rows of
// KDL and all links flop_per_sample (bench/flops.hpp: the subject's; all links also
// base_flop_per_sample) and gflop_per_s = flop_per_sample × samples_per_s, for the roof.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolvervel_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarrayvel.hpp>
#include <kdl/segment.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "bench/flops.hpp"
#include "bench/paired.hpp"
#include "bench/probes.hpp"
#include "tframe/robot.hpp"

namespace tframe::bench {
namespace {

constexpr double pi = std::numbers::pi;
const std::vector<DhRow> kUr5 = {{0, pi / 2, 0.089159, 0}, {-0.425, 0, 0, 0},        {-0.39225, 0, 0, 0},
                                 {0, pi / 2, 0.10915, 0},  {0, -pi / 2, 0.09465, 0}, {0, 0, 0.0823, 0}};

KDL::Chain kdl_ur5() {
    KDL::Chain c;
    for (const DhRow& r : kUr5) c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(r.a, r.alpha, r.d, r.theta)));
    return c;
}

/// The UR5 as URDF joints (origin Tx(a_{i−1}) Rx(α_{i−1}) Tz(d_i), axis z) and a tool0.
RobotDescription ur5() {
    RobotDescription d;
    d.name = "ur5";
    d.links = {"base_link", "l1", "l2", "l3", "l4", "l5", "l6", "tool0"};
    for (std::size_t i = 0; i < 6; ++i) {
        const double a = i == 0 ? 0 : kUr5[i - 1].a, al = i == 0 ? 0 : kUr5[i - 1].alpha, dd = kUr5[i].d;
        JointDescription j;
        j.name = "j" + std::to_string(i + 1);
        j.type = JointType::revolute;
        j.parent = d.links[i], j.child = d.links[i + 1];
        j.origin = Frame<double>(Vec3<double>(a, -std::sin(al) * dd, std::cos(al) * dd),
                                 Quat<double>(std::cos(al / 2), std::sin(al / 2), 0, 0));
        d.joints.push_back(j);
    }
    JointDescription t;
    t.name = "tool", t.type = JointType::fixed, t.parent = "l6", t.child = "tool0";
    t.origin = Frame<double>(Vec3<double>(0, 0, 0.05), Quat<double>::Identity());
    d.joints.push_back(t);
    return d;
}

/// The UR5 under a floating joint "base_joint" from a new root "world" (origin the
/// identity): a mobile base carrying the arm.
RobotDescription floating_ur5() {
    RobotDescription d = ur5();
    d.links.push_back("world");
    JointDescription f;
    f.name = "base_joint", f.type = JointType::floating, f.parent = "world", f.child = "base_link";
    d.joints.push_back(f);
    return d;
}

template <class T>
struct Setup {
    Robot<T> robot{ur5()};
    JointStates<T> s;
    MovingFrameBatch<T> out;
    std::vector<MovingFrameBatch<T>> all;
    explicit Setup(std::size_t m) : s(robot, m), out(m) {
        std::mt19937_64 rng(17);
        std::uniform_real_distribution<double> u(-1, 1);
        for (std::size_t j = 0; j < 6; ++j)
            for (std::size_t i = 0; i < m; ++i)
                s.q(j)[i] = T(pi * u(rng)), s.qd(j)[i] = T(2 * u(rng)), s.qdd(j)[i] = T(5 * u(rng));
        robot.forward_all(s, all);
    }
};

template <class T>
std::string tname() {
    return std::is_same_v<T, float> ? "float" : "double";
}

template <class T>
void register_type() {
    const auto reg = [](const std::string& name, auto fn) {
        benchmark::RegisterBenchmark(("pair/" + name).c_str(), fn)->MinTime(0.3)->UseRealTime();
    };
    for (const std::size_t m : {std::size_t(1), std::size_t(16), std::size_t(1'000), std::size_t(10'000), std::size_t(100'000), std::size_t(1'000'000)})
        for (const int threads : {1, 2}) {
            // A few samples a call (a control loop's tick): the call's fixed cost, against KDL only.
            const bool few = m < 1'000;
            if (few && threads == 2) continue;
            const std::string tag = tname<T>() + "/t" + std::to_string(threads) + "/M:" + std::to_string(m);
            reg("robot_ur5_tool_of_kdl/" + tag, [=](benchmark::State& st) {
                Setup<T> x(m);
                const KDL::Chain chain = kdl_ur5();
                KDL::ChainFkSolverVel_recursive fk(chain);
                KDL::JntArrayVel q(6);
                KDL::FrameVel f;
                double sink = 0;
                tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
                paired(st, 20 * m, 1.0,
                       [&] {
                           for (std::size_t i = 0; i < m; ++i) {
                               for (unsigned j = 0; j < 6; ++j)
                                   q.q(j) = double(x.s.q(j)[i]), q.qdot(j) = double(x.s.qd(j)[i]);
                               fk.JntToCart(q, f);
                               sink += f.p.p.x();
                           }
                       },
                       [&] { x.robot.forward(x.s, "tool0", x.out); });
                benchmark::DoNotOptimize(sink);
                st.counters["samples_per_s"] = double(m) / (st.counters["subject_ns"] * 1e-9);
                st.counters["flop_per_sample"] = robot_flop_per_sample(6, false);
                st.counters["gflop_per_s"] = st.counters["flop_per_sample"] * st.counters["samples_per_s"] * 1e-9;
            });
            if (threads == 1)
                reg("robot_ur5_jacobian_of_kdl/" + tag, [=](benchmark::State& st) {
                    Setup<T> x(m);
                    const KDL::Chain chain = kdl_ur5();
                    KDL::ChainJntToJacSolver solver(chain);
                    KDL::JntArray q(6);
                    KDL::Jacobian jk(6);
                    JacobianBatch<T> J;
                    x.robot.jacobian(x.s, "tool0", {}, J);
                    double sink = 0;
                    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
                    paired(st, 20 * m, 1.0,
                           [&] {
                               for (std::size_t i = 0; i < m; ++i) {
                                   for (unsigned j = 0; j < 6; ++j) q(j) = double(x.s.q(j)[i]);
                                   solver.JntToJac(q, jk);
                                   sink += jk(0, 0);
                               }
                           },
                           [&] { x.robot.jacobian(x.s, "tool0", {}, J); });
                    benchmark::DoNotOptimize(sink);
                    st.counters["samples_per_s"] = double(m) / (st.counters["subject_ns"] * 1e-9);
                    st.counters["flop_per_sample"] = jacobian_flop_per_sample(6);
                    st.counters["gflop_per_s"] = st.counters["flop_per_sample"] * st.counters["samples_per_s"] * 1e-9;
                });
            // The store roof of the Jacobian: its 36 arrays rewritten in place by the
            // AVX-512 memory probe (no arithmetic), against the Jacobian.
            if (threads == 1 && isa_available(Isa::avx512))
                reg("robot_ur5_jacobian_stores_per_jacobian/" + tag, [=](benchmark::State& st) {
                    Setup<T> x(m);
                    JacobianBatch<T> J;
                    x.robot.jacobian(x.s, "tool0", {}, J);
                    std::vector<T*> arrays;
                    for (std::size_t r = 0; r < 6; ++r)
                        for (std::size_t c = 0; c < 6; ++c) arrays.push_back(J.entry(r, c).data());
                    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
                    paired(st, 20 * m, 1.0,
                           [&] { probe_stream(arrays.data(), arrays.size(), arrays.data(), arrays.size(), m); },
                           [&] { x.robot.jacobian(x.s, "tool0", {}, J); });
                });
            // A floating-base UR5's tool frame (the base's frame a state of 21 arrays)
            // against KDL's fixed arm.
            if (threads == 1)
                reg("robot_floating_ur5_tool_of_kdl_fixed/" + tag, [=](benchmark::State& st) {
                    Setup<T> x(m);
                    const Robot<T> robot(floating_ur5());
                    JointStates<T> s(robot, m);
                    std::mt19937_64 rng(5);
                    std::uniform_real_distribution<double> u(-1, 1);
                    for (std::size_t j = 0; j < 6; ++j) {
                        const std::size_t k = robot.joint_index(x.robot.joint_names()[j]);
                        std::copy_n(x.s.q(j).begin(), m, s.q(k).begin());
                        std::copy_n(x.s.qd(j).begin(), m, s.qd(k).begin());
                        std::copy_n(x.s.qdd(j).begin(), m, s.qdd(k).begin());
                    }
                    for (std::size_t i = 0; i < m; ++i) {
                        const auto v = [&] { return Vec3<T>(T(u(rng)), T(u(rng)), T(u(rng))); };
                        s.frame("base_joint").set(
                            i, MovingFrame<T>(v(), Quat<T>(T(u(rng)), T(u(rng)), T(u(rng)), T(1)).normalized(), v(), v(), v(), v()));
                    }
                    const KDL::Chain chain = kdl_ur5();
                    KDL::ChainFkSolverVel_recursive fk(chain);
                    KDL::JntArrayVel q(6);
                    KDL::FrameVel f;
                    double sink = 0;
                    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
                    paired(st, 20 * m, 1.0,
                           [&] {
                               for (std::size_t i = 0; i < m; ++i) {
                                   for (unsigned j = 0; j < 6; ++j)
                                       q.q(j) = double(x.s.q(j)[i]), q.qdot(j) = double(x.s.qd(j)[i]);
                                   fk.JntToCart(q, f);
                                   sink += f.p.p.x();
                               }
                           },
                           [&] { robot.forward(s, "tool0", x.out); });
                    benchmark::DoNotOptimize(sink);
                    st.counters["samples_per_s"] = double(m) / (st.counters["subject_ns"] * 1e-9);
                });
            if (few) continue;
            reg("robot_ur5_tool_of_scalar_loop/" + tag, [=](benchmark::State& st) {
                Setup<T> x(m);
                std::vector<MovingFrame<T>> loop(m);
                std::vector<typename Robot<T>::Edge> e;
                for (FrameId n = 1; n <= 7; ++n) e.push_back(x.robot.edge(x.robot.frame_id(x.robot.description().links[n])));
                tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
                paired(st, 20 * m, 1.0,
                       [&] {
                           // What a user writes with the scalar algebra: each joint's frame
                           // built from (q, q̇, q̈), composed from the tool down.
                           for (std::size_t i = 0; i < m; ++i) {
                               MovingFrame<T> acc;
                               for (std::size_t j = 0; j < 6; ++j) {
                                   const T th = x.s.q(j)[i], h = th / 2;
                                   const Vec3<T>& n = e[j].axis;
                                   const MovingFrame<T> jf(e[j].origin.pos(),
                                                           e[j].origin.rot() * Quat<T>(std::cos(h), std::sin(h) * n.x(),
                                                                                       std::sin(h) * n.y(), std::sin(h) * n.z()),
                                                           Vec3<T>::Zero(), x.s.qd(j)[i] * n, Vec3<T>::Zero(),
                                                           x.s.qdd(j)[i] * n);
                                   acc = j == 0 ? jf : jf >> acc;
                               }
                               loop[i] = e[6].origin >> acc;
                           }
                       },
                       [&] { x.robot.forward(x.s, "tool0", x.out); });
                benchmark::DoNotOptimize(loop.data());
                st.counters["samples_per_s"] = double(m) / (st.counters["subject_ns"] * 1e-9);
            });
            if (threads == 1)
                reg("robot_ur5_all_links_per_tool/" + tag, [=](benchmark::State& st) {
                    Setup<T> x(m);
                    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
                    paired(st, 20 * m, 1.0, [&] { x.robot.forward_all(x.s, x.all); },
                           [&] { x.robot.forward(x.s, "tool0", x.out); });
                    st.counters["samples_per_s"] = double(m) / (st.counters["subject_ns"] * 1e-9);
                    st.counters["flop_per_sample"] = robot_flop_per_sample(6, false);
                    st.counters["base_flop_per_sample"] = robot_flop_per_sample(6, true);
                });
            // The store roof of all links: the 8 links' 168 arrays rewritten in place
            // by the AVX-512 memory probe (no arithmetic), against the tool frame.
            if (threads == 1 && isa_available(Isa::avx512))
                reg("robot_ur5_all_links_stores_per_tool/" + tag, [=](benchmark::State& st) {
                    Setup<T> x(m);
                    std::vector<T*> arrays;
                    for (MovingFrameBatch<T>& b : x.all)
                        for (std::size_t k = 0; k < 21; ++k) arrays.push_back(b.component(k));
                    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
                    paired(st, 20 * m, 1.0,
                           [&] { probe_stream(arrays.data(), arrays.size(), arrays.data(), arrays.size(), m); },
                           [&] { x.robot.forward(x.s, "tool0", x.out); });
                });
        }
}

}  // namespace

void register_robots() {
    register_type<float>();
    register_type<double>();
}

}  // namespace tframe::bench
