// The default-flags half of the mixed program (mixed.hpp).
#include "mixed.hpp"

#include <cmath>

namespace mixed {

tframe::Frame<double> make_frame(double angle, const tframe::Vec3<double>& pos) {
    return tframe::Frame<double>(pos, tframe::Quat<double>(Eigen::AngleAxisd(angle, tframe::Vec3<double>::UnitZ())));
}

tframe::MovingFrame<double> compose(const tframe::MovingFrame<double>& child, const tframe::MovingFrame<double>& parent) {
    return child >> parent;
}

std::vector<tframe::Frame<double>> make_poses(std::size_t n) {
    std::vector<tframe::Frame<double>> poses;
    for (std::size_t i = 0; i < n; ++i) poses.push_back(make_frame(0.2 * double(i), {double(i), std::cos(double(i)), 1}));
    return poses;
}

tframe::Trajectory<double> make_trajectory(const std::vector<tframe::Frame<double>>& poses) {
    std::vector<double> times;
    for (std::size_t i = 0; i < poses.size(); ++i) times.push_back(0.5 * double(i));
    return tframe::Trajectory<double>(times, poses);
}

tframe::Vec3<double> position_at(const tframe::Trajectory<double>& traj, double t) { return traj.at(t).pos(); }

std::size_t sizeof_frame() { return sizeof(tframe::Frame<double>); }

}  // namespace mixed
