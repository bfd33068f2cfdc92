// bench/paired.hpp - paired measurements, shared by the benchmark's parts.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace tframe::bench {

// The ratios the targets are stated in.
//
// Rows of the tables above are measured seconds apart, and on this shared machine the
// memory bandwidth moves by 10–40 % over seconds, so a ratio of two rows carries that
// noise. A paired benchmark alternates its two sides (`base`, then `subject`, then the
// other order) in rounds of about a millisecond and reports the median of the per-round
// ratios: both sides see the same machine. Counters: base_ns and subject_ns (median time
// per call) and ratio = median of scale · t_base / t_subject (for "of probe" targets: the
// subject's speed as a fraction of the probe's).

/// The median (of an even count: the mean of the two middle values, not the upper one,
/// which made a row of two rounds report each side's slower round and its best ratio).
inline double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t h = v.size() / 2;
    return v.size() % 2 == 1 ? v[h] : (v[h - 1] + v[h]) / 2;
}

template <class Base, class Subject>
void paired(benchmark::State& st, std::size_t work, double scale, Base&& base, Subject&& subject) {
    const std::size_t reps = std::max<std::size_t>(1, 1'000'000 / std::max<std::size_t>(work, 1));
    using clock = std::chrono::steady_clock;
    const auto time = [&](auto& fn) {
        const auto t0 = clock::now();
        for (std::size_t k = 0; k < reps; ++k) {
            fn();
            benchmark::ClobberMemory();
        }
        return std::chrono::duration<double>(clock::now() - t0).count() / double(reps);
    };
    base();  // warm both up (first-touch, caches)
    subject();
    std::vector<double> tb, ts, r;
    bool flip = false;
    for (auto _ : st) {
        double b, s;
        if (flip) {
            s = time(subject);
            b = time(base);
        } else {
            b = time(base);
            s = time(subject);
        }
        flip = !flip;
        tb.push_back(b);
        ts.push_back(s);
        r.push_back(scale * b / s);
    }
    st.counters["base_ns"] = median(tb) * 1e9;
    st.counters["subject_ns"] = median(ts) * 1e9;
    st.counters["ratio"] = median(r);
}

/// The file and command-line benchmarks (bench/io_bench.cpp).
void register_io();
/// The robot benchmarks (bench/robot_bench.cpp).
void register_robots();
/// The point-cloud libraries beside tframe, paired on the same data (bench/peer_bench.cpp).
void register_peers();
/// Each peer's name and version, or why it is absent (for the JSON context).
std::vector<std::pair<std::string, std::string>> peer_versions();

}  // namespace tframe::bench
