// Uses the installed headers and library the way a user would, with whatever -m flags
// the consumer project compiles this file with (run.cmake builds it with several): every
// call below builds frames on both sides of the library boundary (docs/building.md,
// "Using tframe from your project: compiler flags"). Argument: a directory for the
// small input files it writes.
#include <tframe/frame_tree.hpp>
#include <tframe/ply.hpp>
#include <tframe/robot.hpp>
#include <tframe/tframe.hpp>
#include <tframe/trajectory.hpp>
#ifdef CONSUMER_ARCHIVE  // the default-flags build only: cereal's headers are slow to compile
#include <tframe/serialize.hpp>
#endif

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

int failures = 0;

void check(bool ok, const char* what) {
    if (!ok) {
        std::printf("consumer: FAILED: %s\n", what);
        ++failures;
    }
}

bool near(const tframe::Vec3<double>& a, const tframe::Vec3<double>& b, double tol = 1e-12) {
    return (a - b).norm() <= tol;
}

void write(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace tframe;
    const std::string dir = argc > 1 ? argv[1] : ".";
    const double half_pi = 1.5707963267948966;

    // The Fig. 1 chain χ_{3,(0)} = χ_{3,(2)} >> χ_{2,(1)} >> χ_{1,(0)}, and an archive
    // (the package brings cereal along).
    const MovingFrame<double> f32({1, 0, 0}, Quat<double>::Identity(), {0, 1, 0});
    const MovingFrame<double> f21({0, 2, 0}, Quat<double>(Eigen::AngleAxisd(0.5, Vec3<double>::UnitZ())));
    const MovingFrame<double> f10({0, 0, 3}, Quat<double>::Identity(), Vec3<double>::Zero(), {0, 0, 2});
    const auto f30 = f32 >> f21 >> f10;
    check(approx_equal(f30 >> !f10 >> !f21, f32), "chain does not invert");
#ifdef CONSUMER_ARCHIVE
    std::stringstream archive;
    save_binary(archive, f30);
    MovingFrame<double> loaded;
    load_binary(archive, loaded);
    check(approx_equal(loaded, f30), "archive round trip differs");
#endif

    // load_urdf: joint1 turns about z at height 1, joint2 slides along x, 1 further out.
    // At q = (π/2, 0.5), q̇ = (1, 0.25): r = (0, 1.5, 1), ṙ = ω × (0, 1.5, 0) + q̇2 R x = (−1.5, 0.25, 0).
    write(dir + "/arm.urdf",
          R"(<robot name="arm"><link name="base"/><link name="l1"/><link name="l2"/>
<joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><origin xyz="0 0 1"/><axis xyz="0 0 1"/></joint>
<joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/><origin xyz="1 0 0"/><axis xyz="1 0 0"/>
<limit lower="-2" upper="2" effort="1" velocity="1"/></joint></robot>)");
    const Robot<double> arm = load_urdf<double>(dir + "/arm.urdf");
    JointStates<double> s(arm, 1);
    s.q(arm.joint_index("j1"))[0] = half_pi, s.qd(arm.joint_index("j1"))[0] = 1;
    s.q(arm.joint_index("j2"))[0] = 0.5, s.qd(arm.joint_index("j2"))[0] = 0.25;
    const MovingFrame<double> tip = arm.forward(s, "l2").get(0);
    check(near(tip.pos(), {0, 1.5, 1}), "load_urdf: forward position");
    check(near(tip.vel(), {-1.5, 0.25, 0}), "load_urdf: forward velocity");
    const Robot<float> arm_f = load_urdf<float>(dir + "/arm.urdf");
    check(arm_f.joint_count() == 2 && arm_f.frame_count() == 3, "load_urdf<float>: model");

    // Trajectory::read_tum, linear: halfway between (0,0,0) and (1,2,3).
    write(dir + "/line.tum", "# t x y z qx qy qz qw\n0 0 0 0 0 0 0 1\n1 1 2 3 0 0 0 1\n2 2 4 6 0 0 0.7071067811865476 0.7071067811865476\n");
    const auto tum = Trajectory<double>::read_tum(dir + "/line.tum", Interp::linear);
    check(tum.size() == 3, "read_tum: size");
    check(near(tum.at(0.5).pos(), {0.5, 1, 1.5}), "read_tum: position at 0.5");
    check(near(tum.at(0.5).vel(), {1, 2, 3}), "read_tum: velocity at 0.5");
    const auto tum_f = Trajectory<float>::read_tum(dir + "/line.tum");
    check(std::abs(tum_f.at(1.0).pos().y() - 2.0f) < 1e-6f, "read_tum<float>: position at 1");

    // The Trajectory(times, poses) constructor: a cubic spline through its poses.
    std::vector<double> times{0, 0.5, 1.25, 2};
    std::vector<Frame<double>> poses;
    for (std::size_t i = 0; i < times.size(); ++i)
        poses.emplace_back(Vec3<double>(double(i), std::sin(double(i)), 0.5),
                           Quat<double>(Eigen::AngleAxisd(0.3 * double(i), Vec3<double>(0, 0.6, 0.8))));
    const Trajectory<double> traj(times, poses);
    for (std::size_t i = 0; i < times.size(); ++i) {
        check(near(traj.at(times[i]).pos(), poses[i].pos(), 1e-12), "Trajectory: position at a knot");
        check(traj.at(times[i]).rot().angularDistance(poses[i].rot()) < 1e-12, "Trajectory: rotation at a knot");
        check(approx_equal(traj.pose(i), poses[i]), "Trajectory: pose(i)");
    }
    const MovingFrameBatch<double> along = traj.eval(times);
    check(along.size() == 4 && near(along.get(2).pos(), poses[2].pos()), "Trajectory: eval");

    // ply::read_ply of an ascii file.
    write(dir + "/three.ply",
          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty double z\n"
          "end_header\n1 2 3\n4 5 6\n7 8 9\n");
    const ply::Cloud cloud = ply::read_ply(dir + "/three.ply");
    check(cloud.header.elements.size() == 1 && cloud.elements[0].size == 3, "read_ply: records");
    check(cloud.elements[0].columns[1].as<float>()[2] == 8.0f && cloud.elements[0].columns[2].as<double>()[0] == 3.0,
          "read_ply: values");

    // load_chain: χ_{b,(world)} = χ_{b,(a)} >> χ_{a,(world)}; r = (1,0,0) + Rz(π/2)(0,2,0).
    write(dir + "/rig.json",
          R"({"frames": [{"name": "a", "parent": "world", "pos": [1, 0, 0], "rpy": [0, 0, 1.5707963267948966]},
                         {"name": "b", "parent": "a", "pos": [0, 2, 0]}], "from": "b", "to": "world"})");
    const ChainFile chain = load_chain(dir + "/rig.json");
    check(chain.from == "b" && chain.to == "world", "load_chain: ends");
    check(near(chain.tree.resolve("b", "world").value().pos(), {-1, 0, 0}), "load_chain: resolved position");

    // A batch operator (the library's kernels) against the scalar one (this file's code).
    const Frame<double> f({0.5, -1, 2}, Quat<double>(Eigen::AngleAxisd(0.7, Vec3<double>(1, 2, 2) / 3)));
    std::vector<Vec3<double>> aos;
    for (std::size_t i = 0; i < 37; ++i) aos.emplace_back(double(i), 1.0 / double(i + 1), -0.5 * double(i));
    const Points<double> pts(aos);
    const Points<double> moved = pts >> f;
    for (std::size_t i = 0; i < aos.size(); ++i) check(near(moved.get(i), aos[i] >> f, 1e-12), "points >> frame");
    const Frame<float> ff = f.cast<float>();
    Points<float> pf(aos.size());
    for (std::size_t i = 0; i < aos.size(); ++i) pf.set(i, aos[i].cast<float>());
    const Points<float> movedf = pf >> ff;
    for (std::size_t i = 0; i < aos.size(); ++i)
        check((movedf.get(i) - (aos[i].cast<float>() >> ff)).norm() < 1e-4f, "points >> frame (float)");

    if (failures != 0) return 1;
    std::printf("consumer: all calls agree (EIGEN_MAX_ALIGN_BYTES %d, EIGEN_MAX_STATIC_ALIGN_BYTES %d, sizeof(Frame<double>) %zu)\n",
                EIGEN_MAX_ALIGN_BYTES, EIGEN_MAX_STATIC_ALIGN_BYTES, sizeof(Frame<double>));
    return 0;
}
