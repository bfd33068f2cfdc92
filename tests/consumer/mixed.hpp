// Two translation units of one program, compiled with different -m flags (mixed_a.cpp
// with the default ones, mixed_b.cpp with -march=native), passing tframe objects by
// value and by reference between them.
#pragma once

#include <tframe/tframe.hpp>
#include <tframe/trajectory.hpp>

#include <vector>

namespace mixed {
// In mixed_a.cpp (default flags).
tframe::Frame<double> make_frame(double angle, const tframe::Vec3<double>& pos);
tframe::MovingFrame<double> compose(const tframe::MovingFrame<double>& child, const tframe::MovingFrame<double>& parent);
std::vector<tframe::Frame<double>> make_poses(std::size_t n);
tframe::Trajectory<double> make_trajectory(const std::vector<tframe::Frame<double>>& poses);
tframe::Vec3<double> position_at(const tframe::Trajectory<double>& traj, double t);
std::size_t sizeof_frame();
}  // namespace mixed
