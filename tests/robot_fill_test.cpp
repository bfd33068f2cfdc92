// The joint fill's sine and cosine (src/robot/fill_kernels.cpp): a revolute joint's
// q = (cos θ/2, sin θ/2 n) against long double, over the whole range of θ, on every
// instruction set this CPU has. Within ±180° the SIMD paths use a short series and the
// double angle; beyond, xsimd's sincos, lane by lane. Specification: every component
// within 2 ulps (of 1: the values are at most 1) of cosl and sinl of θ/2, |θ| ≤ π and
// beyond; a lane's result does not depend on the other lanes of its register.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "src/robot/fill.hpp"
#include "support/compare.hpp"
#include "tframe/batch.hpp"
#include "tframe/detail/batch_kernels.hpp"
#include "tframe/isa.hpp"

namespace tframe::test {
namespace {

template <class T>
class JointFill : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(JointFill, Scalars);

/// The rotation of a joint about z at angles th (origin identity), on path isa: q.
template <class T>
MovingFrameBatch<T> fill_about_z(Isa isa, const std::vector<T>& th) {
    detail::JointFill<T> j{};
    j.qo[0] = 1, j.axis[2] = 1, j.axis_parent[2] = 1, j.mult = 1, j.off = 0, j.rates = true;
    const std::vector<T> zero(th.size(), T(0));
    MovingFrameBatch<T> out(th.size());
    detail::fill_for<T>(isa)(j, th.data(), zero.data(), zero.data(), th.size(), out.components());
    return out;
}

TYPED_TEST(JointFill, HalfAngleSineAndCosineWithinTwoUlpsOfLongDouble) {
    using T = TypeParam;
    constexpr long double pi = std::numbers::pi_v<long double>;
    std::vector<T> th;
    const int n = 200'001;  // [−π, π], then [−20π, 20π] more sparsely, and the edges
    for (int i = 0; i < n; ++i) th.push_back(T(-pi + 2 * pi * (long double)(i) / (n - 1)));
    for (int i = 0; i < 20'001; ++i) th.push_back(T(-20 * pi + 40 * pi * (long double)(i) / 20'000));
    for (const T e : {T(std::numbers::pi_v<T>), std::nextafter(std::numbers::pi_v<T>, T(0)),
                      std::nextafter(std::numbers::pi_v<T>, T(4)), T(0), T(1e-30), std::numeric_limits<T>::denorm_min()})
        th.push_back(e), th.push_back(-e);
    th.push_back(T(3));  // an odd total: a padded tail
    const double eps = double(std::numeric_limits<T>::epsilon());
    for (const Isa isa : available_isas()) {
        SCOPED_TRACE(std::string("isa ") + std::string(isa_name(isa)));
        const MovingFrameBatch<T> q = fill_about_z<T>(isa, th);
        double worst_in = 0, worst_out = 0;
        for (std::size_t i = 0; i < th.size(); ++i) {
            const long double x = (long double)(th[i]) / 2;
            const double ec = std::abs(double((long double)(q.component(detail::layout::rot)[i]) - cosl(x))) / eps;
            const double es = std::abs(double((long double)(q.component(detail::layout::rot + 3)[i]) - sinl(x))) / eps;
            double& worst = std::abs((long double)(th[i])) <= pi ? worst_in : worst_out;
            worst = std::max({worst, ec, es});
            ASSERT_LE(std::max(ec, es), 2.0) << "θ = " << th[i] << ": cos " << q.component(detail::layout::rot)[i]
                                             << ", sin " << q.component(detail::layout::rot + 3)[i];
        }
        ErrorLog::instance().record(std::string(isa_name(isa)) + (sizeof(T) == 4 ? " float" : " double") +
                                        " fill sin/cos |θ| ≤ π [ulp]", worst_in);
        ErrorLog::instance().record(std::string(isa_name(isa)) + (sizeof(T) == 4 ? " float" : " double") +
                                        " fill sin/cos |θ| > π [ulp]", worst_out);
    }
}

TYPED_TEST(JointFill, ALaneDoesNotDependOnItsNeighbours) {
    using T = TypeParam;
    std::vector<T> near(64), mixed(64);
    for (std::size_t i = 0; i < near.size(); ++i) near[i] = mixed[i] = T(-3.0 + 0.09 * double(i));
    for (std::size_t i = 1; i < mixed.size(); i += 5) mixed[i] = T(7.5);  // beyond π: the other path
    for (const Isa isa : available_isas()) {
        SCOPED_TRACE(std::string("isa ") + std::string(isa_name(isa)));
        const MovingFrameBatch<T> a = fill_about_z<T>(isa, near), b = fill_about_z<T>(isa, mixed);
        for (std::size_t i = 0; i < near.size(); ++i)
            if (near[i] == mixed[i])
                for (const std::size_t k : {detail::layout::rot, detail::layout::rot + 3})
                    EXPECT_EQ(0, std::memcmp(&a.component(k)[i], &b.component(k)[i], sizeof(T)))
                        << "element " << i << " component " << k;
    }
}

}  // namespace
}  // namespace tframe::test
