// A points-only user of the installed library (tframe::core): a cloud through a frame
// and a trajectory's pose, in batch, checked against the scalar algebra.
#include <tframe/batch.hpp>
#include <tframe/tframe.hpp>
#include <tframe/trajectory.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

int main() {
    using tframe::Frame;
    using tframe::Quat;
    using tframe::Vec3;
    const Frame<float> f(Vec3<float>(1, 2, 3), Quat<float>(0.5f, 0.5f, 0.5f, 0.5f));
    tframe::Points<float> cloud(1000);
    for (std::size_t i = 0; i < cloud.size(); ++i)
        cloud.set(i, Vec3<float>(float(i), float(i % 7), -float(i % 13)));
    const tframe::Points<float> moved = cloud >> f;
    int failures = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i)
        if ((moved.get(i) - (cloud.get(i) >> f)).norm() > 1e-3f) ++failures;
    const tframe::Trajectory<double> t({0.0, 1.0}, {Frame<double>(), Frame<double>(Vec3<double>(2, 0, 0), Quat<double>::Identity())},
                                       tframe::Interp::linear);
    if (std::abs(t.at(0.5).pos().x() - 1.0) > 1e-12) ++failures;
    std::printf("points consumer: %zu points, %d failures\n", cloud.size(), failures);
    return failures == 0 ? 0 : 1;
}
