// tests/data/archives/samples.hpp - the values stored in the sample archives of this
// directory, built the same way by the program that wrote them (make_archives.cpp) and
// by the tests that read them back (serialize_test.cpp), so a load is compared bit for
// bit with the value that was saved.
#pragma once

#include "tframe/batch.hpp"
#include "tframe/checked.hpp"
#include "tframe/tframe.hpp"

namespace tframe::samples {

inline Frame<double> frame() { return Frame<double>(Vec3<double>(1, -2, 3.5), Quat<double>(1, 2, 3, 4)); }

inline MovingFrame<double> moving_frame_double() {
    return MovingFrame<double>(Vec3<double>(0.5, 1, -1), Quat<double>(0.5, -0.5, 0.5, 0.5), Vec3<double>(1, 2, 3),
                               Vec3<double>(0.25, -3, 2), Vec3<double>(-1, 0.125, 4), Vec3<double>(7, -0.5, 1));
}

inline MovingFrame<float> moving_frame_float() {
    return MovingFrame<float>(Vec3<float>(2, 0, -1), Quat<float>(3, 0, -4, 0), Vec3<float>(0, 1, 0),
                              Vec3<float>(1.5f, 0, -2), Vec3<float>(0, 0, 9.75f), Vec3<float>(-3, 1, 0.5f));
}

inline MovingPoint<double> moving_point() {
    return MovingPoint<double>(Vec3<double>(1e-300, -0.0, 1e300), Vec3<double>(1, 2, 3), Vec3<double>(-4, 5, -6));
}

inline Points<float> points() {
    Points<float> p(3);
    for (std::size_t i = 0; i < 3; ++i) p.set(i, Vec3<float>(float(i), -float(i) / 3, 0.1f * float(i * i)));
    return p;
}

inline MovingFrameBatch<double> moving_frames() {
    MovingFrameBatch<double> b(2);
    b.set(0, moving_frame_double());
    b.set(1, moving_frame_float().cast<double>() >> moving_frame_double());
    return b;
}

inline FrameBatch<float> frames() {
    FrameBatch<float> b(2);
    b.set(0, frame().cast<float>());
    b.set(1, moving_frame_float().frame());
    return b;
}

inline Named<Frame<double>> named_frame() { return Named<Frame<double>>(frame(), "scanner", "tripod"); }

inline Named<MovingFrame<double>> named() { return Named<MovingFrame<double>>(moving_frame_double(), "tool", "flange"); }

}  // namespace tframe::samples
