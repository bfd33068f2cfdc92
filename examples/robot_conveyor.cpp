// The paper's §6 example (Fig. 2): a 4-DOF robot and a conveyor belt. An item (frame 8)
// moves on the belt (frame 7), which stands in the world (frame 0); the robot's links
// are frames 1..6, each relative to the previous one, 6 being the end effector.
// We want χ_{8,(6)}: the item's position, velocity and acceleration (linear and
// angular) as the end effector sees them, evaluated the three ways of §6.
#include <tframe/tframe.hpp>

#include "robot_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace {

using tframe::MovingFrame;
using Vec3 = tframe::Vec3<double>;

void print_row(const char* name, const Vec3 (&v)[3]) {
    std::printf("  %-22s", name);
    for (const Vec3& x : v) std::printf("  (%8.4f, %8.4f, %8.4f)", x.x(), x.y(), x.z());
    double diff = 0;
    for (int k = 1; k < 3; ++k) diff = std::max(diff, (v[k] - v[0]).cwiseAbs().maxCoeff());
    std::printf("  %8.1e\n", diff);
}

}  // namespace

int main() {
    const RobotAndConveyor m;
    const auto &x10 = m.x10, &x21 = m.x21, &x32 = m.x32, &x43 = m.x43, &x54 = m.x54, &x65 = m.x65, &x70 = m.x70,
               &x87 = m.x87;

    // 1. χ_86 = χ_87 >> χ_70 >> !χ_10 >> !χ_21 >> !χ_32 >> !χ_43 >> !χ_54 >> !χ_65
    const auto way1 = x87 >> x70 >> !x10 >> !x21 >> !x32 >> !x43 >> !x54 >> !x65;
    // 2. χ_86 = χ_87 >> χ_70 >> !(χ_65 >> χ_54 >> χ_43 >> χ_32 >> χ_21 >> χ_10)
    const auto way2 = x87 >> x70 >> !(x65 >> x54 >> x43 >> x32 >> x21 >> x10);
    // 3. χ_86 = χ_80 >> !χ_60, written with << (a << b is a >> !b without the inverse)
    const auto x80 = x87 >> x70;
    const auto x60 = x65 >> x54 >> x43 >> x32 >> x21 >> x10;
    const auto way3 = x80 << x60;

    std::printf("tframe: the paper's Fig. 2 example, a 4-DOF robot and a conveyor belt\n");
    std::printf("The item (frame 8) seen from the end effector (frame 6): chi_{8,(6)}, in frame 6 coordinates\n\n");
    std::printf("  %-22s  %-30s  %-30s  %-30s  %s\n", "quantity", "1: >> !x10 >> ... >> !x65",
                "2: >> !(x65 >> ... >> x10)", "3: x80 << x60", "max diff");
    const MovingFrame<double>* ways[3] = {&way1, &way2, &way3};
    const auto row = [&](const char* name, auto get) {
        const Vec3 v[3] = {get(*ways[0]), get(*ways[1]), get(*ways[2])};
        print_row(name, v);
    };
    row("position [m]", [](const MovingFrame<double>& f) { return f.pos(); });
    row("velocity [m/s]", [](const MovingFrame<double>& f) { return f.vel(); });
    row("acceleration [m/s2]", [](const MovingFrame<double>& f) { return f.acc(); });
    row("ang. velocity [rad/s]", [](const MovingFrame<double>& f) { return f.ang_vel_local(); });
    row("ang. accel. [rad/s2]", [](const MovingFrame<double>& f) { return f.ang_acc_local(); });

    // The item's absolute motion, for reference: χ_{8,(0)}.
    std::printf("\nThe item in the world, chi_{8,(0)}: position (%.4f, %.4f, %.4f) m, velocity (%.4f, %.4f, %.4f) m/s\n",
                x80.pos().x(), x80.pos().y(), x80.pos().z(), x80.vel().x(), x80.vel().y(), x80.vel().z());

    const bool agree = approx_equal(way1, way2, 1e-12) && approx_equal(way1, way3, 1e-12);
    std::printf("The three evaluations %s.\n", agree ? "agree to 1e-12" : "DISAGREE");
    return agree ? 0 : 1;
}
