// examples/deskew_scan.cpp - a spinning LiDAR on a moving, turning vehicle, deskewed
// (what `make demo` runs after the robot example).
//
// The vehicle (body b) drives at 12 m/s and yaws at 0.8 rad/s inside a 60 m × 40 m
// walled yard; the sensor s sits 1.6 m above the body origin and spins at 10 Hz, so one
// scan is a 0.1 s sweep of 16 beams × 2000 azimuths, each point taken at its own time.
// The vehicle's poses come at 100 Hz (as odometry would give them). Each point is
// ray-cast against the walls from the true sensor pose of its instant and measured in
// the sensor frame of that instant. Deskewing brings every point into the sensor frame
// at the sweep's middle:
//     p' = p_i >> χ_{s,(w)}(t_i) << χ_{s,(w)}(t_mid),   χ_{s,(w)}(t) = χ_{s,(b)} >> χ_{b,(w)}(t)
// and the error against the true wall points, seen from the sensor at t_mid, drops from
// metres (the raw scan, as if every point were taken at t_mid) to millimetres.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "tframe/trajectory.hpp"

using namespace tframe;

namespace {

/// The vehicle's true motion: χ_{b,(w)}(t).
Frame<double> body_in_world(double t) {
    const double yaw = 0.8 * t, v = 12.0;
    // straight at first, then curving: x, y integrate v·(cos yaw, sin yaw)
    const Vec3<double> p(v * std::sin(yaw) / 0.8 - 20, v * (1 - std::cos(yaw)) / 0.8 - 10, 0);
    return Frame<double>(p, Quat<double>(Eigen::AngleAxisd(yaw, Vec3<double>::UnitZ())));
}

/// Distance along a ray from o in direction d (unit) to the walls of the yard
/// [-30, 30] × [-20, 20] (vertical walls; the ray always hits one from inside).
double to_wall(const Vec3<double>& o, const Vec3<double>& d) {
    double best = 1e9;
    for (int axis = 0; axis < 2; ++axis) {
        const double half = axis == 0 ? 30 : 20;
        if (std::abs(d[axis]) < 1e-12) continue;
        const double wall = d[axis] > 0 ? half : -half;
        best = std::min(best, (wall - o[axis]) / d[axis]);
    }
    return best;
}

}  // namespace

int main() {
    const double t0 = 1.7e9;  // absolute Unix times: double seconds everywhere
    const Frame<double> sensor_in_body(Vec3<double>(0.3, 0, 1.6), Quat<double>::Identity());

    // Odometry: poses at 100 Hz around the scan.
    std::vector<double> times;
    std::vector<Frame<float>> poses;
    for (int k = -20; k <= 30; ++k) {
        times.push_back(t0 + 0.01 * k);
        poses.push_back(body_in_world(0.01 * k).cast<float>());
    }
    const Trajectory<float> traj(times, poses, Interp::cubic);

    // The sweep: 16 beams (elevations −15°..15°) × 2000 azimuths over 0.1 s.
    const int beams = 16, azimuths = 2000;
    Points<float> scan(std::size_t(beams * azimuths));
    std::vector<double> point_times(scan.size());
    std::vector<Vec3<double>> truth_world(scan.size());
    for (int a = 0; a < azimuths; ++a)
        for (int b = 0; b < beams; ++b) {
            const std::size_t i = std::size_t(a * beams + b);
            const double t = 0.1 * a / azimuths;
            const double az = 2 * std::numbers::pi * a / azimuths, el = (-15 + 2.0 * b) * std::numbers::pi / 180;
            const Vec3<double> dir_s(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
            const Frame<double> s_w = sensor_in_body >> body_in_world(t);  // the true sensor pose
            const Vec3<double> dir_w = s_w.rot() * dir_s;
            const Vec3<double> hit = s_w.pos() + to_wall(s_w.pos(), dir_w) * dir_w;
            truth_world[i] = hit;
            scan.set(i, (hit << s_w).cast<float>());  // measured in the sensor at t
            point_times[i] = t0 + t;
        }

    const double t_mid = t0 + 0.05;
    const Points<float> fixed = deskew(scan, point_times, traj, sensor_in_body.cast<float>(), t_mid);

    // Errors against the truth seen from the sensor at t_mid.
    const Frame<double> s_mid = sensor_in_body >> body_in_world(0.05);
    double raw = 0, deskewed = 0, raw_max = 0, max = 0;
    for (std::size_t i = 0; i < scan.size(); ++i) {
        const Vec3<double> want = truth_world[i] << s_mid;
        const double e0 = (scan.get(i).cast<double>() - want).norm(), e1 = (fixed.get(i).cast<double>() - want).norm();
        raw += e0 * e0, deskewed += e1 * e1, raw_max = std::max(raw_max, e0), max = std::max(max, e1);
    }
    const double n = double(scan.size());
    std::printf("A 0.1 s sweep of %zu points from a sensor on a vehicle at 12 m/s turning at 0.8 rad/s\n", scan.size());
    std::printf("(poses at 100 Hz, cubic trajectory, float points, absolute Unix times):\n");
    std::printf("  raw scan, all points as if taken at t_mid: RMS error %.3f m, max %.3f m\n", std::sqrt(raw / n), raw_max);
    std::printf("  deskewed to the sensor frame at t_mid:     RMS error %.2g m, max %.2g m\n", std::sqrt(deskewed / n), max);
    return std::sqrt(deskewed / n) < 0.005 ? 0 : 1;
}
