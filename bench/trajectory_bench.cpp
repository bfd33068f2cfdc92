// bench/trajectory_bench.cpp - trajectories and deskew (issue 13). Registered at static
// initialization (no line in bench_main.cpp):
//   traj/eval/T/{sorted,unsorted}/N/threads     cubic trajectory of 1000 poses evaluated
//                                               at N times into existing storage
//   traj/deskew/T/N/threads                     N float (or double) points with distinct
//                                               times over a 0.1 s sweep, to the sensor at mid
//   pair/traj_eval_of_scalar_loop/float/N:1e5   (paired, 1 thread) ratio = t(loop of
//                                               traj.at(t) into out.set) / t(traj.eval):
//                                               target ≥ 8
//   pair/deskew_time_over_transform/T/N         (paired) ratio = t(deskew) / t(pts >> frames
//                                               with the frames given): target ≤ 3
// Items per second are samples (points) per second; a 128-beam sensor delivers 1.3 M/s.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench/flops.hpp"
#include "bench/paired.hpp"
#include "tframe/trajectory.hpp"

namespace tframe::bench {
namespace {

template <class T>
const Trajectory<T>& cubic_trajectory() {
    static const Trajectory<T> traj = [] {
        std::mt19937_64 rng(1);
        std::normal_distribution<double> g(0, 1);
        std::vector<double> times;
        std::vector<Frame<T>> poses;
        Quat<double> q = Quat<double>::Identity();
        Vec3<double> p(4.2e5, -3.1e5, 80);
        for (int i = 0; i < 1000; ++i) {
            times.push_back(1.7e9 + 0.01 * i + 0.002 * g(rng));
            q = q * Quat<double>(Eigen::AngleAxisd(0.05 * g(rng), Vec3<double>(g(rng), g(rng), g(rng)).normalized()));
            p += 0.1 * Vec3<double>(g(rng), g(rng), 0.1 * g(rng));
            poses.push_back(Frame<double>(p, q).template cast<T>());
        }
        std::sort(times.begin(), times.end());
        return Trajectory<T>(times, poses, Interp::cubic);
    }();
    return traj;
}

std::vector<double> sample_times(double t0, double t1, std::size_t n, bool sorted) {
    std::mt19937_64 rng(n);
    std::uniform_real_distribution<double> u(t0, t1);
    std::vector<double> t(n);
    for (auto& x : t) x = u(rng);
    if (sorted) std::sort(t.begin(), t.end());
    return t;
}

template <class T>
Points<T> scan_points(std::size_t n) {
    std::mt19937_64 rng(n + 1);
    std::normal_distribution<T> g(0, 20);
    Points<T> p(n);
    for (std::size_t k = 0; k < 3; ++k)
        for (std::size_t i = 0; i < n; ++i) p.component(k)[i] = g(rng);
    return p;
}

/// Items (samples), and what the roofline needs (docs/performance.md): FLOPs per sample
/// (bench/flops.hpp) and bytes per sample: its double time read, then 21 components
/// written (eval) or a point read and written (deskew).
template <class T>
void work_counters(benchmark::State& st, std::size_t n, bool deskew) {
    st.SetItemsProcessed(std::int64_t(st.iterations()) * std::int64_t(n));
    st.counters["flop_per_item"] = traj_flop_per_sample<T>(deskew);
    st.counters["bytes_per_item"] = double(sizeof(double) + (deskew ? 6 : 21) * sizeof(T));
}

template <class T>
void eval_bench(benchmark::State& st, std::size_t n, bool sorted, int threads) {
    const auto& traj = cubic_trajectory<T>();
    const std::vector<double> t = sample_times(traj.start_time(), traj.end_time(), n, sorted);
    MovingFrameBatch<T> out(n);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    for (auto _ : st) {
        traj.eval(t, out);
        benchmark::ClobberMemory();
    }
    work_counters<T>(st, n, false);
}

template <class T>
void deskew_bench(benchmark::State& st, std::size_t n, int threads) {
    const auto& traj = cubic_trajectory<T>();
    const double t0 = traj.start_time() + 1;
    std::vector<double> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = t0 + 0.1 * double(i) / double(n);  // a spinning sensor's sweep
    const Points<T> pts = scan_points<T>(n);
    Points<T> out(n);
    const Frame<T> sb(Vec3<T>(T(0.1), T(0.2), T(1.5)), Quat<T>(T(0.9), T(0.1), T(0.2), T(0.3)));
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    for (auto _ : st) {
        deskew(pts, t, traj, sb, t0 + 0.05, out);
        benchmark::ClobberMemory();
    }
    work_counters<T>(st, n, true);
}

const char* tn(bool is_float) { return is_float ? "float" : "double"; }

struct Registrar {
    Registrar() {
        for (std::size_t n : {std::size_t(1'000), std::size_t(10'000), std::size_t(100'000), std::size_t(1'000'000),
                              std::size_t(10'000'000)}) {
            const std::string ns = "/N:" + std::to_string(n);
            for (int threads : {1, 2}) {
                const std::string ts = "/threads:" + std::to_string(threads);
                for (bool sorted : {true, false}) {
                    const std::string o = sorted ? "/sorted" : "/unsorted";
                    benchmark::RegisterBenchmark(("traj/eval/float" + o + ns + ts).c_str(),
                                                 [=](benchmark::State& st) { eval_bench<float>(st, n, sorted, threads); })
                        ->MinTime(0.2)->UseRealTime();
                    benchmark::RegisterBenchmark(("traj/eval/double" + o + ns + ts).c_str(),
                                                 [=](benchmark::State& st) { eval_bench<double>(st, n, sorted, threads); })
                        ->MinTime(0.2)->UseRealTime();
                }
                benchmark::RegisterBenchmark(("traj/deskew/float" + ns + ts).c_str(),
                                             [=](benchmark::State& st) { deskew_bench<float>(st, n, threads); })
                    ->MinTime(0.2)->UseRealTime();
                benchmark::RegisterBenchmark(("traj/deskew/double" + ns + ts).c_str(),
                                             [=](benchmark::State& st) { deskew_bench<double>(st, n, threads); })
                    ->MinTime(0.2)->UseRealTime();
            }
        }
        // eval against a loop of scalar evaluations (what a user writes without it)
        benchmark::RegisterBenchmark("pair/traj_eval_of_scalar_loop/float/N:100000", [](benchmark::State& st) {
            const auto& traj = cubic_trajectory<float>();
            const std::size_t n = 100'000;
            const std::vector<double> t = sample_times(traj.start_time(), traj.end_time(), n, false);
            MovingFrameBatch<float> a(n), b(n);
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
            paired(st, n, 1.0, [&] { for (std::size_t i = 0; i < n; ++i) a.set(i, traj.at(t[i])); },
                   [&] { traj.eval(t, b); });
        })->MinTime(0.5);
        // deskew against the transform with the frames given: evaluating the trajectory
        // costs what it adds
        for (bool is_float : {true, false})
            for (std::size_t n : {std::size_t(100'000), std::size_t(1'000'000), std::size_t(10'000'000)})
                for (int threads : {1, 2})
                    benchmark::RegisterBenchmark(
                        ("pair/deskew_time_over_transform/" + std::string(tn(is_float)) + "/N:" + std::to_string(n) +
                         "/threads:" + std::to_string(threads))
                            .c_str(),
                        [=](benchmark::State& st) {
                            const auto run = [&](auto zero) {
                                using T = decltype(zero);
                                const auto& traj = cubic_trajectory<T>();
                                const double t0 = traj.start_time() + 1;
                                std::vector<double> t(n);
                                for (std::size_t i = 0; i < n; ++i) t[i] = t0 + 0.1 * double(i) / double(n);
                                const Points<T> pts = scan_points<T>(n);
                                Points<T> out(n), out2(n);
                                const Frame<T> sb(Vec3<T>(T(0.1), T(0.2), T(1.5)), Quat<T>(T(0.9), T(0.1), T(0.2), T(0.3)));
                                const FrameBatch<T> frames = traj.eval_poses(t);
                                tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
                                paired(st, n, 1.0, [&] { deskew(pts, t, traj, sb, t0 + 0.05, out); },
                                       [&] { out2 = pts >> frames; });
                            };
                            if (is_float) run(float{});
                            else run(double{});
                        })
                        ->MinTime(0.3);
    }
};
const Registrar registrar;

}  // namespace
}  // namespace tframe::bench
