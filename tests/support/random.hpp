// tests/support/random.hpp - reproducible random frames and points (fixed seeds).
#pragma once

#include <cmath>
#include <numbers>
#include <random>

#include "tframe/tframe.hpp"

namespace tframe::test {

/// The seed every suite starts from; failures print the case index.
inline constexpr unsigned long long kSeed = 20261213;

template <class T>
class RandomFrames {
public:
    explicit RandomFrames(unsigned long long seed = kSeed) : rng_(seed) {}

    T uniform(double lo, double hi) { return T(std::uniform_real_distribution<double>(lo, hi)(rng_)); }
    Vec3<T> vec(double range) { return {uniform(-range, range), uniform(-range, range), uniform(-range, range)}; }

    /// A uniformly distributed unit quaternion (Shoemake), w of either sign.
    Quat<T> rotation() {
        const double u1 = uniform01(), u2 = 2 * std::numbers::pi * uniform01(), u3 = 2 * std::numbers::pi * uniform01();
        const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
        return Quat<T>(T(a * std::sin(u2)), T(a * std::cos(u2)), T(b * std::sin(u3)), T(b * std::cos(u3)));
    }

    Frame<T> frame(double pos_range = 2) { return Frame<T>(vec(pos_range), rotation()); }

    /// Positions in ±pos_range, every rate and acceleration in ±rate_range.
    MovingFrame<T> moving_frame(double pos_range = 2, double rate_range = 3) {
        return MovingFrame<T>(vec(pos_range), rotation(), vec(rate_range), vec(rate_range), vec(rate_range),
                              vec(rate_range));
    }

    MovingPoint<T> moving_point(double pos_range = 2, double rate_range = 3) {
        return MovingPoint<T>(vec(pos_range), vec(rate_range), vec(rate_range));
    }

private:
    double uniform01() { return std::uniform_real_distribution<double>(0, 1)(rng_); }
    std::mt19937_64 rng_;
};

}  // namespace tframe::test
