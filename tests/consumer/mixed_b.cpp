// The -march=native half of the mixed program (mixed.hpp): objects made here are used
// there and the other way round.
#include "mixed.hpp"

#include <cstdio>

int main() {
    using namespace tframe;
    int failures = 0;
    auto check = [&](bool ok, const char* what) {
        if (!ok) std::printf("mixed: FAILED: %s\n", what), ++failures;
    };
    check(mixed::sizeof_frame() == sizeof(Frame<double>), "sizeof(Frame<double>) differs between the two files");

    // A frame made there, used here; a chain composed there of frames made here.
    const Frame<double> a = mixed::make_frame(0.5, {1, 2, 3});
    const Frame<double> here(Vec3<double>(1, 2, 3), Quat<double>(Eigen::AngleAxisd(0.5, Vec3<double>::UnitZ())));
    check(approx_equal(a, here), "a frame made in the other file");
    const MovingFrame<double> c({0, 1, 0}, Quat<double>::Identity(), {1, 0, 0});
    const MovingFrame<double> p({0, 0, 1}, Quat<double>(Eigen::AngleAxisd(1.0, Vec3<double>::UnitX())), {0, 0, 0}, {0, 0, 0},
                                {0, 0, 2});
    check(approx_equal(mixed::compose(c, p), c >> p), "a moving chain composed in the other file");

    // Poses made there, a trajectory built here (the library's constructor) and
    // evaluated there; one built there and evaluated here.
    const std::vector<Frame<double>> poses = mixed::make_poses(5);
    std::vector<double> times;
    for (std::size_t i = 0; i < poses.size(); ++i) times.push_back(0.5 * double(i));
    const Trajectory<double> mine(times, poses);
    const Trajectory<double> theirs = mixed::make_trajectory(poses);
    for (std::size_t i = 0; i < poses.size(); ++i) {
        check((mixed::position_at(mine, times[i]) - poses[i].pos()).norm() < 1e-12, "a trajectory built here, evaluated there");
        check((theirs.at(times[i]).pos() - poses[i].pos()).norm() < 1e-12, "a trajectory built there, evaluated here");
    }
    const Trajectory<double> copy = theirs;
    check((copy.at(0.75).pos() - mixed::position_at(theirs, 0.75)).norm() < 1e-12, "a copied trajectory");
    if (failures != 0) return 1;
    std::printf("mixed: frames and trajectories cross between the two files (sizeof(Frame<double>) %zu in both)\n",
                sizeof(Frame<double>));
    return 0;
}
