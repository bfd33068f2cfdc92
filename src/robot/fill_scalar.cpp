// src/robot/fill_scalar.cpp - the joint fill on the scalar path (std::sin, std::cos).
#include <cmath>

#include "src/robot/fill_impl.hpp"

namespace tframe::detail {
namespace {
template <class T>
struct ScalarFillOps {
    static constexpr std::size_t width = 1;
    static T load(const T* p) { return *p; }
    static void store(T* p, T v) { *p = v; }
    static void sincos(T x, T& s, T& c) { s = std::sin(x), c = std::cos(x); }
};
}  // namespace

void fill_joint_scalar(const JointFill<float>& j, const float* q, const float* qd, const float* qdd, std::size_t n,
                       float* const* o) {
    fill_impl<float, float, ScalarFillOps<float>>(j, q, qd, qdd, n, o);
}
void fill_joint_scalar(const JointFill<double>& j, const double* q, const double* qd, const double* qdd,
                       std::size_t n, double* const* o) {
    fill_impl<double, double, ScalarFillOps<double>>(j, q, qd, qdd, n, o);
}

}  // namespace tframe::detail
