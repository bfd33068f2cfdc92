// examples/ur5_trajectory.cpp - a UR5 (tests/data/robots/ur5.urdf) along a joint
// trajectory of 10⁵ samples: the tool's position, velocity and classical acceleration
// relative to the base for every sample in one call, and the same frame relative to a
// moving link, checked by the algebra (χ_{tool0,(base)} = χ_{tool0,(forearm)} >> χ_{forearm,(base)}).
#include <tframe/robot.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
    const std::string urdf = argc > 1 ? argv[1] : TFRAME_UR5_URDF;
    const tframe::Robot<double> robot = tframe::load_urdf<double>(urdf);
    std::printf("robot '%s' from %s: %zu links, %zu moving joints, root '%s'\n", robot.name().c_str(), urdf.c_str(),
                robot.frame_count(), robot.joint_count(), robot.root_name().c_str());

    // q_j(t) = a_j sin(ω_j t): positions, velocities and accelerations at M samples.
    const std::size_t M = 100'000;
    const double dt = 1e-3;
    tframe::JointStates<double> s(robot, M);
    for (std::size_t j = 0; j < robot.joint_count(); ++j) {
        const double a = 0.5 + 0.1 * double(j), w = 0.7 + 0.3 * double(j);
        for (std::size_t i = 0; i < M; ++i) {
            const double t = double(i) * dt;
            s.q(j)[i] = a * std::sin(w * t);
            s.qd(j)[i] = a * w * std::cos(w * t);
            s.qdd(j)[i] = -a * w * w * std::sin(w * t);
        }
    }

    const auto t0 = std::chrono::steady_clock::now();
    tframe::MovingFrameBatch<double> tool = robot.forward(s, "tool0");  // χ_{tool0,(base_link)}
    const auto t1 = std::chrono::steady_clock::now();
    robot.forward(s, "tool0", tool);  // again, into the same storage
    const auto t2 = std::chrono::steady_clock::now();
    const double first = std::chrono::duration<double>(t1 - t0).count(), again = std::chrono::duration<double>(t2 - t1).count();
    std::printf("chi_{tool0,(base_link)} for %zu samples: %.2f ms (%.1f M samples/s; into existing storage %.2f ms)\n", M,
                1e3 * first, double(M) / first * 1e-6, 1e3 * again);

    std::printf("\n  %8s  %-32s  %-32s  %-32s\n", "t [s]", "position [m]", "velocity [m/s]", "acceleration [m/s2]");
    for (std::size_t i = 0; i < M; i += M / 5) {
        const tframe::MovingFrame<double> f = tool.get(i);
        std::printf("  %8.3f  (%8.4f, %8.4f, %8.4f)  (%8.4f, %8.4f, %8.4f)  (%8.4f, %8.4f, %8.4f)\n", double(i) * dt,
                    f.pos().x(), f.pos().y(), f.pos().z(), f.vel().x(), f.vel().y(), f.vel().z(), f.acc().x(),
                    f.acc().y(), f.acc().z());
    }

    // Relative to a moving link, then composed back with the checked algebra.
    const auto rel = robot.forward_named(s, "tool0", "forearm_link");
    const auto link = robot.forward_named(s, "forearm_link");
    const tframe::Named<tframe::MovingFrameBatch<double>> back = rel >> link;
    std::printf("\n%s composed with %s is chi_{%s,(%s)}\n", "chi_{tool0,(forearm_link)}", "chi_{forearm_link,(base_link)}",
                std::string(back.child()).c_str(), std::string(back.parent()).c_str());
    double err = 0;
    for (std::size_t i = 0; i < M; ++i) {
        const tframe::MovingFrame<double> a = back.value().get(i), b = tool.get(i);
        err = std::max({err, (a.pos() - b.pos()).norm(), (a.vel() - b.vel()).norm(), (a.acc() - b.acc()).norm()});
    }
    std::printf("largest difference from chi_{tool0,(base_link)} over %zu samples: %.1e\n", M, err);
    return err < 1e-12 ? 0 : 1;
}
