// Uses the installed headers: the Fig. 1 chain χ_{3,(0)} = χ_{3,(2)} >> χ_{2,(1)} >> χ_{1,(0)},
// and a round trip through an archive (the package brings cereal along).
#include <tframe/serialize.hpp>
#include <tframe/tframe.hpp>

#include <cstdio>
#include <sstream>

int main() {
    using namespace tframe;
    const MovingFrame<double> f32({1, 0, 0}, Quat<double>::Identity(), {0, 1, 0});
    const MovingFrame<double> f21({0, 2, 0}, Quat<double>(Eigen::AngleAxisd(0.5, Vec3<double>::UnitZ())));
    const MovingFrame<double> f10({0, 0, 3}, Quat<double>::Identity(), Vec3<double>::Zero(), {0, 0, 2});
    const auto f30 = f32 >> f21 >> f10;
    const auto back = f30 >> !f10 >> !f21;
    if (!approx_equal(back, f32)) {
        std::puts("consumer: chain does not invert");
        return 1;
    }
    std::stringstream archive;
    save_binary(archive, f30);
    MovingFrame<double> loaded;
    load_binary(archive, loaded);
    if (!approx_equal(loaded, f30)) {
        std::puts("consumer: archive round trip differs");
        return 1;
    }
    std::printf("consumer: r_30 = (%.3f, %.3f, %.3f)\n", f30.pos().x(), f30.pos().y(), f30.pos().z());
    return 0;
}
