// examples/robot_model.hpp - the paper's Fig. 2 scene at one instant: a 4-DOF robot
// (frames 1..6, each relative to the previous one, 0 the world) and a conveyor belt
// (frame 7 in the world) carrying an item (frame 8).
#pragma once

#include <tframe/tframe.hpp>

#include <numbers>

struct RobotAndConveyor {
    using Frame = tframe::Frame<double>;
    using MovingFrame = tframe::MovingFrame<double>;
    using Quat = tframe::Quat<double>;
    using Vec3 = tframe::Vec3<double>;

    /// A revolute joint: a child frame at `offset` in its parent, turned by `angle` about
    /// the parent's `axis` (a unit vector), turning at `rate` and accelerating at `accel`.
    /// The joint axis is the same in parent and child, so ω_local = rate·axis.
    static MovingFrame revolute(const Vec3& offset, const Vec3& axis, double angle, double rate, double accel) {
        return MovingFrame(offset, Quat(Eigen::AngleAxisd(angle, axis)), Vec3::Zero(), rate * axis, Vec3::Zero(),
                           accel * axis);
    }

    static constexpr double deg = std::numbers::pi / 180;
    static inline const Vec3 X = Vec3::UnitX(), Y = Vec3::UnitY(), Z = Vec3::UnitZ();

    // The robot at one instant: joint angles, rates (rad/s) and accelerations (rad/s²).
    const MovingFrame x10 = revolute({0, 0, 0.40}, Z, 30 * deg, 0.8, 0.5);    // base turret
    const MovingFrame x21 = revolute({0, 0, 0.30}, Y, -40 * deg, -0.6, 1.2);  // shoulder
    const MovingFrame x32 = revolute({0.80, 0, 0}, Y, 65 * deg, 1.1, -0.4);   // elbow
    const MovingFrame x43 = revolute({0.70, 0, 0}, Y, -25 * deg, 0.3, 0.9);   // wrist
    const MovingFrame x54 = MovingFrame(Frame({0.10, 0, 0}, Quat::Identity()));                       // flange
    const MovingFrame x65 = MovingFrame(Frame({0.05, 0, -0.12}, Quat(Eigen::AngleAxisd(90 * deg, Y))));  // tool
    // The belt stands in the world; the item slides along the belt's x axis.
    const MovingFrame x70 = MovingFrame(Frame({1.50, -0.50, 0.20}, Quat(Eigen::AngleAxisd(30 * deg, Z))));
    const MovingFrame x87 = MovingFrame({0.35, 0, 0.05}, Quat::Identity(), 0.40 * X, Vec3::Zero(), 0.10 * X);
};
