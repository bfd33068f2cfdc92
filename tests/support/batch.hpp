// Helpers of the batch tests (tests/batch/): the ulp budgets and comparison, every ISA
// path × thread count, the sizes around the register widths, random batches, and
// unaligned copies.
#pragma once

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "support/compare.hpp"
#include "support/random.hpp"
#include "tframe/batch.hpp"
#include "tframe/tframe.hpp"

namespace tframe::test {

/// The ulp budget: SIMD paths fuse multiply-adds (the scalar path does not) and
/// evaluate the same formulas; a chain of k operations accumulates about k times more.
inline constexpr double kUlpPerOperation = 64;
/// Accelerations sum several terms of size |ω|²|r| that cancel to a smaller result, so
/// the moving-frame outputs, measured against the result, get a wider budget.
inline constexpr double kUlpPerMovingOperation = 256;

template <class T>
double ulp_error(T got, T want) {
    return std::abs(double(got) - double(want)) /
           (double(std::numeric_limits<T>::epsilon()) * std::max(1.0, std::abs(double(want))));
}

/// Compares every component of every element; records the worst error under `log`.
template <class T, std::size_t K>
::testing::AssertionResult matches(const SoaRef<T, K>& got, const Soa<T, K>& want, double budget,
                                   const std::string& log) {
    if (got.size() != want.size())
        return ::testing::AssertionFailure() << "size " << got.size() << ", want " << want.size();
    double worst = 0;
    for (std::size_t k = 0; k < K; ++k)
        for (std::size_t i = 0; i < want.size(); ++i) {
            const double e = ulp_error(got.component(k)[i], want.component(k)[i]);
            if (!(e <= budget))
                return ::testing::AssertionFailure()
                       << log << ": element " << i << " component " << k << ": got " << got.component(k)[i] << ", want "
                       << want.component(k)[i] << " (" << e << " ulp > " << budget << ")";
            worst = std::max(worst, e);
        }
    ErrorLog::instance().record(log + " [ulp]", worst);
    return ::testing::AssertionSuccess();
}

/// Runs f for every ISA path this CPU has and for 1 and 2 threads.
template <class F>
void for_each_config(const F& f) {
    const Isa before = active_isa();
    for (Isa isa : available_isas()) {
        set_isa(isa);
        for (int threads : {1, 2}) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
            SCOPED_TRACE(std::string("isa ") + std::string(isa_name(isa)) + ", " + std::to_string(threads) +
                         " thread(s)");
            f(isa);
        }
    }
    set_isa(before);
}

/// Whether to include the sizes beyond a million (TFRAME_TEST_LARGE=0 skips them, for
/// the runs under CPU emulation in CI).
inline bool large_sizes() {
    const char* env = std::getenv("TFRAME_TEST_LARGE");
    return env == nullptr || std::string(env) != "0";
}

/// 0, 1, L−1, L, L+1 for the register width L of every path, 1000 + odd, and beyond a
/// million.
template <class T>
std::vector<std::size_t> all_sizes() {
    std::vector<std::size_t> s = {0, 1};
    for (std::size_t bytes : {std::size_t(16), std::size_t(32), std::size_t(64)})
        for (std::size_t n : {bytes / sizeof(T) - 1, bytes / sizeof(T), bytes / sizeof(T) + 1})
            if (std::find(s.begin(), s.end(), n) == s.end()) s.push_back(n);
    s.push_back(1003);
    s.push_back(4099);  // several kernel blocks (1 KiB and 4 KiB per array) and a tail
    s.push_back(4149);  // a 16 KiB block per array (the single moving composition's), part of another, a tail
    if (large_sizes()) s.push_back(1'000'003);
    return s;
}

template <class T, std::size_t K>
Soa<T, K> random_batch(RandomFrames<T>& rnd, std::size_t n) {
    Soa<T, K> b(n);
    for (std::size_t i = 0; i < n; ++i) {
        if constexpr (K == 3) b.set(i, rnd.vec(2));
        if constexpr (K == 9) b.set(i, rnd.moving_point());
        if constexpr (K == 7) b.set(i, rnd.frame());
        if constexpr (K == 21) b.set(i, rnd.moving_frame());
    }
    return b;
}

/// The same values in storage shifted by one element: every array misaligned by
/// sizeof(T) from 64 bytes. The returned view borrows `storage`.
template <class T, std::size_t K>
SoaView<T, K> unaligned_copy(const SoaRef<T, K>& b, Soa<T, K>& storage) {
    storage = Soa<T, K>(b.size() + 1);
    std::array<T*, K> c;
    for (std::size_t k = 0; k < K; ++k) {
        c[k] = storage.component(k) + 1;
        if (b.size() > 0) std::memcpy(c[k], b.component(k), b.size() * sizeof(T));
    }
    return SoaView<T, K>(c, b.size());
}

/// The fixture of the typed batch suites: a seeded generator and the error-log name.
template <class T>
class BatchTest : public ::testing::Test {
protected:
    RandomFrames<T> rnd;
    std::string log(const std::string& op) const { return std::string(Tol<T>::name) + " batch " + op; }
};

}  // namespace tframe::test
