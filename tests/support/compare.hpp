// tests/support/compare.hpp - comparison helpers with a tracked worst case.
//
// Every helper compares component-wise with the error measure
//     err = |got − want| / max(1, |want|)
// (absolute near zero, relative for large values) and records the largest err seen
// under a name, so each suite can print its observed maximum and budgets can be
// tightened over time. tests/compare_test.cpp proves that every helper can fail.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "tframe/tframe.hpp"

namespace tframe::test {

/// The largest error recorded per name, printed at program exit.
class ErrorLog {
public:
    static ErrorLog& instance() {
        static ErrorLog log;
        return log;
    }
    void record(const std::string& name, double err) {
        double& m = max_[name];
        if (std::isnan(m)) return;  // a NaN, once seen, is the maximum
        if (!(err <= m)) m = err;
    }
    double max(const std::string& name) const {
        auto it = max_.find(name);
        return it == max_.end() ? 0.0 : it->second;
    }
    ~ErrorLog() {
        if (max_.empty()) return;
        std::printf("\nObserved maximum error, |got - want| / max(1, |want|):\n");
        for (const auto& [name, err] : max_) std::printf("  %-48s %.3g\n", name.c_str(), err);
    }

private:
    std::map<std::string, double> max_;
};

inline double rel_error(double got, double want) {
    return std::abs(got - want) / std::max(1.0, std::abs(want));
}

/// Checks one value against its reference; `what` names it in the failure message.
inline ::testing::AssertionResult close_to(double got, double want, double tol, const std::string& what,
                                           const std::string& log_as = {}) {
    const double err = rel_error(got, want);
    if (!log_as.empty()) ErrorLog::instance().record(log_as, err);
    if (err <= tol) return ::testing::AssertionSuccess();  // NaN fails here
    return ::testing::AssertionFailure() << what << ": got " << got << ", want " << want << " (error " << err
                                         << " > tolerance " << tol << ")";
}

template <class A, class B>
::testing::AssertionResult close_vec(const A& got, const B& want, double tol, const std::string& what,
                                     const std::string& log_as = {}) {
    static const char* axis[] = {"x", "y", "z", "w"};
    for (int i = 0; i < int(want.size()); ++i) {
        auto r = close_to(double(got[i]), double(want[i]), tol, what + "." + axis[i], log_as);
        if (!r) return r;
    }
    return ::testing::AssertionSuccess();
}

template <class TG, class TW>
::testing::AssertionResult close_quat(const Quat<TG>& got, const Quat<TW>& want, double tol, const std::string& what,
                                      const std::string& log_as = {}) {
    const double g[4] = {double(got.w()), double(got.x()), double(got.y()), double(got.z())};
    const double w[4] = {double(want.w()), double(want.x()), double(want.y()), double(want.z())};
    static const char* part[] = {"w", "x", "y", "z"};
    for (int i = 0; i < 4; ++i) {
        auto r = close_to(g[i], w[i], tol, what + "." + part[i], log_as);
        if (!r) return r;
    }
    return ::testing::AssertionSuccess();
}

template <class TG, class TW>
::testing::AssertionResult close_mat(const Mat3<TG>& got, const Mat3<TW>& want, double tol, const std::string& what,
                                     const std::string& log_as = {}) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            auto r = close_to(double(got(i, j)), double(want(i, j)), tol,
                              what + "(" + std::to_string(i) + "," + std::to_string(j) + ")", log_as);
            if (!r) return r;
        }
    return ::testing::AssertionSuccess();
}

/// Every field of a moving frame, quaternions compared as they are (no sign alignment).
template <class TG, class TW>
::testing::AssertionResult close_frame(const MovingFrame<TG>& got, const MovingFrame<TW>& want, double tol,
                                       const std::string& what, const std::string& log_as = {}) {
    ::testing::AssertionResult r = close_vec(got.pos(), want.pos(), tol, what + " pos", log_as);
    if (r) r = close_quat(got.rot(), want.rot(), tol, what + " rot", log_as);
    if (r) r = close_vec(got.vel(), want.vel(), tol, what + " vel", log_as);
    if (r) r = close_vec(got.ang_vel_local(), want.ang_vel_local(), tol, what + " ang_vel_local", log_as);
    if (r) r = close_vec(got.acc(), want.acc(), tol, what + " acc", log_as);
    if (r) r = close_vec(got.ang_acc_local(), want.ang_acc_local(), tol, what + " ang_acc_local", log_as);
    if (r) r = close_quat(got.rot_dt(), want.rot_dt(), tol, what + " rot_dt", log_as);
    if (r) r = close_quat(got.rot_dtdt(), want.rot_dtdt(), tol, what + " rot_dtdt", log_as);
    return r;
}

/// Scalar-type traits for the typed suites: the tolerance for one operation replayed
/// from double reference data (float: the inputs themselves are rounded to 6e-8).
template <class T>
struct Tol;
template <>
struct Tol<double> {
    static constexpr double ref = 1e-12;
    static constexpr const char* name = "double";
};
template <>
struct Tol<float> {
    static constexpr double ref = 2e-5;
    static constexpr const char* name = "float";
};

using Scalars = ::testing::Types<float, double>;

}  // namespace tframe::test
