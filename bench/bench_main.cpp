// bench/bench_main.cpp - tframe's performance study (docs/performance.md).
//
// Every operation at N ∈ {10³, 10⁵, 10⁶, 10⁷}: tframe on each ISA path (1 thread) and on
// the best path with 2 threads, the idioms a user would write today (Eigen, a scalar
// loop), and a same-binary memory probe with the kernel's access pattern (arrays read
// and written). Names: <operation>/<variant>/<type>/N:<n>. Ratios between rows of one
// run are what to quote: the machine is shared.
//
//   build/bench/tframe_bench --benchmark_format=json --benchmark_out=bench.json
//   python3 bench/report.py bench.json > table.md
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench/flops.hpp"
#include "bench/paired.hpp"
#include "bench/probes.hpp"
#include "src/kernel_table.hpp"
#include "tframe/batch.hpp"
#include "tframe/checked.hpp"
#include "tframe/tframe.hpp"

namespace tframe::bench {
namespace {

const std::vector<std::size_t> kSizes = {1'000, 100'000, 1'000'000, 10'000'000};

template <class T>
Frame<T> some_frame(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    return Frame<T>(Vec3<T>(T(u(rng)), T(u(rng)), T(u(rng))),
                    Quat<T>(T(u(rng)), T(u(rng)), T(u(rng)), T(u(rng) + 2)));
}
template <class T>
MovingFrame<T> some_moving_frame(unsigned seed) {
    std::mt19937 rng(seed + 1000);
    std::uniform_real_distribution<double> u(-1, 1);
    const auto v = [&] { return Vec3<T>(T(u(rng)), T(u(rng)), T(u(rng))); };
    return MovingFrame<T>(v(), some_frame<T>(seed).rot(), v(), v(), v(), v());
}

/// Batches are built once per (kind, N) and kept: setting up 10⁷ moving frames takes
/// longer than measuring them.
template <class B>
B& cached(const std::string& key, std::size_t n, unsigned seed) {
    static std::map<std::string, std::unique_ptr<B>> cache;
    auto& slot = cache[key + "/" + std::to_string(n) + "/" + std::to_string(seed)];
    if (!slot) {
        slot = std::make_unique<B>(n);
        using E = typename B::Element;
        std::vector<E> pattern;
        for (unsigned s = 0; s < 64; ++s) {
            if constexpr (std::is_same_v<E, Vec3<typename B::Scalar>>)
                pattern.push_back(some_frame<typename B::Scalar>(seed * 97 + s).pos());
            else if constexpr (std::is_same_v<E, MovingPoint<typename B::Scalar>>)
                pattern.push_back(MovingPoint<typename B::Scalar>(some_moving_frame<typename B::Scalar>(seed * 97 + s).pos(),
                                                                  some_moving_frame<typename B::Scalar>(seed * 97 + s).vel(),
                                                                  some_moving_frame<typename B::Scalar>(seed * 97 + s).acc()));
            else if constexpr (std::is_same_v<E, Frame<typename B::Scalar>>)
                pattern.push_back(some_frame<typename B::Scalar>(seed * 97 + s));
            else
                pattern.push_back(some_moving_frame<typename B::Scalar>(seed * 97 + s));
        }
        for (std::size_t i = 0; i < n; ++i) slot->set(i, pattern[i % 64]);
    }
    return *slot;
}

void rates(benchmark::State& st, std::size_t n, std::size_t bytes_per_item) {
    st.SetItemsProcessed(std::int64_t(st.iterations()) * std::int64_t(n));
    st.SetBytesProcessed(std::int64_t(st.iterations()) * std::int64_t(n * bytes_per_item));
}

/// Registers a row <operation>/<variant>/... and gives it the work counters the roofline
/// needs (bench/plot.py): flop_per_item (bench/flops.hpp; 0 for a probe, whose additions
/// are not the operation's) and bytes_per_item (every array read or written).
template <class Fn>
void row(const std::string& name, Fn fn) {
    const double flops = name.find("/probe_") != std::string::npos ? 0.0 : flop_per_item(name.substr(0, name.find('/')));
    benchmark::RegisterBenchmark(name.c_str(), [fn, flops](benchmark::State& st) {
        fn(st);
        if (st.items_processed() <= 0) return;
        st.counters["flop_per_item"] = flops;
        st.counters["bytes_per_item"] = double(st.bytes_processed()) / double(st.items_processed());
    });
}

/// Runs body with the ISA forced and the thread count capped.
template <class Body>
void with(benchmark::State& st, Isa isa, int threads, Body&& body) {
    set_isa(isa);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    for (auto _ : st) {
        body();
        benchmark::ClobberMemory();
    }
}

/// One probe pass: reads n_in and writes n_out arrays of n elements, split over
/// `threads` like the kernels split them.
template <class T>
void probe_pass(const std::vector<const T*>& in, const std::vector<T*>& out, std::size_t n, int threads) {
    if (threads == 1) return probe_stream(in.data(), in.size(), out.data(), out.size(), n);
    const std::size_t chunk = (n / std::size_t(threads) + 15) / 16 * 16;
    tbb::parallel_for(0, threads, [&](int t) {
        const std::size_t b = std::size_t(t) * chunk, e = std::min(n, b + chunk);
        if (b >= e) return;
        std::vector<const T*> i2(in);
        std::vector<T*> o2(out);
        for (auto& p : i2) p += b;
        for (auto& p : o2) p += b;
        probe_stream(i2.data(), i2.size(), o2.data(), o2.size(), e - b);
    });
}

/// A probe benchmark: probe_pass with the thread count capped.
template <class T>
void probe(benchmark::State& st, std::vector<const T*> in, std::vector<T*> out, std::size_t n, int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    for (auto _ : st) {
        probe_pass(in, out, n, threads);
        benchmark::ClobberMemory();
    }
}

template <class T, std::size_t K>
std::vector<const T*> in_arrays(const SoaRef<T, K>& b) {
    return std::vector<const T*>(b.components(), b.components() + K);
}
template <class T, std::size_t K>
std::vector<T*> out_arrays(SoaRef<T, K>& b) {
    return std::vector<T*>(b.components(), b.components() + K);
}

using detail::rigid_transform;  // {R row-major, t}: the argument of the point-transform kernel

std::string tname(float) { return "float"; }
std::string tname(double) { return "double"; }

template <class T>
void register_transform() {
    const std::string ty = tname(T());
    const Frame<T> f = some_frame<T>(1);
    for (std::size_t n : kSizes) {
        const std::string sfx = "/" + ty + "/N:" + std::to_string(n);
        const auto reg = [&](const std::string& name, auto fn) { row(name, fn); };
        for (Isa isa : available_isas())
            reg("transform/tframe_" + std::string(isa_name(isa)) + "_t1" + sfx, [=](benchmark::State& st) {
                auto& in = cached<Points<T>>("pts", n, 1);
                auto& out = cached<Points<T>>("out", n, 2);
                with(st, isa, 1, [&] { out = in >> f; });
                rates(st, n, 6 * sizeof(T));
            });
        const Isa best = available_isas().back();
        reg("transform/tframe_" + std::string(isa_name(best)) + "_t2" + sfx, [=](benchmark::State& st) {
            auto& in = cached<Points<T>>("pts", n, 1);
            auto& out = cached<Points<T>>("out", n, 2);
            with(st, best, 2, [&] { out = in >> f; });
            rates(st, n, 6 * sizeof(T));
        });
        for (int threads : {1, 2})
            reg("transform/probe_copy3_t" + std::to_string(threads) + sfx, [=](benchmark::State& st) {
                auto& in = cached<Points<T>>("pts", n, 1);
                auto& out = cached<Points<T>>("out", n, 2);
                probe<T>(st, in_arrays(in), out_arrays(out), n, threads);
                rates(st, n, 6 * sizeof(T));
            });
        reg("transform_inplace/tframe_" + std::string(isa_name(best)) + "_t1" + sfx, [=](benchmark::State& st) {
            auto& pts = cached<Points<T>>("inplace", n, 3);
            const Frame<T> g = Frame<T>(Vec3<T>(T(1e-3), 0, 0), Quat<T>::Identity());  // keeps values bounded
            with(st, best, 1, [&] { pts >>= g; });
            rates(st, n, 6 * sizeof(T));
        });
        reg("transform_inplace/tframe_" + std::string(isa_name(best)) + "_t2" + sfx, [=](benchmark::State& st) {
            auto& pts = cached<Points<T>>("inplace", n, 3);
            const Frame<T> g = Frame<T>(Vec3<T>(T(1e-3), 0, 0), Quat<T>::Identity());
            with(st, best, 2, [&] { pts >>= g; });
            rates(st, n, 6 * sizeof(T));
        });
        for (int threads : {1, 2})
            reg("transform_inplace/probe_rw3_t" + std::to_string(threads) + sfx, [=](benchmark::State& st) {
                auto& pts = cached<Points<T>>("inplace", n, 3);
                probe<T>(st, in_arrays(pts), out_arrays(pts), n, threads);
                rates(st, n, 6 * sizeof(T));
            });
        reg("transform/eigen_colwise_t1" + sfx, [=](benchmark::State& st) {
            Eigen::Matrix<T, 3, Eigen::Dynamic> P = export_matrix(cached<Points<T>>("pts", n, 1)), Q(3, Eigen::Index(n));
            const Mat3<T> R = f.rotmat();
            const Vec3<T> t = f.pos();
            Eigen::setNbThreads(1);
            for (auto _ : st) {
                Q = (R * P).colwise() + t;  // the idiom: a temporary per call
                benchmark::ClobberMemory();
            }
            rates(st, n, 6 * sizeof(T));
        });
        reg("transform/eigen_noalias_t1" + sfx, [=](benchmark::State& st) {
            Eigen::Matrix<T, 3, Eigen::Dynamic> P = export_matrix(cached<Points<T>>("pts", n, 1)), Q(3, Eigen::Index(n));
            const Mat3<T> R = f.rotmat();
            const Vec3<T> t = f.pos();
            for (auto _ : st) {
                Q.noalias() = R * P;  // the careful idiom: no temporary, two passes
                Q.colwise() += t;
                benchmark::ClobberMemory();
            }
            rates(st, n, 6 * sizeof(T));
        });
        reg("transform/scalar_api_loop_t1" + sfx, [=](benchmark::State& st) {
            const std::vector<Vec3<T>> in = cached<Points<T>>("pts", n, 1).to_vector();
            std::vector<Vec3<T>> out(n);
            for (auto _ : st) {
                for (std::size_t i = 0; i < n; ++i) out[i] = in[i] >> f;
                benchmark::ClobberMemory();
            }
            rates(st, n, 6 * sizeof(T));
        });
        if constexpr (std::is_same_v<T, float>) {
            if (isa_available(Isa::avx512)) {
                for (bool native : {false, true})
                    reg(std::string("transform/kernel_avx512_") + (native ? "native" : "portable") + "_t1" + sfx,
                        [=](benchmark::State& st) {
                            auto& in = cached<Points<T>>("pts", n, 1);
                            auto& out = cached<Points<T>>("out", n, 2);
                            const auto rt = rigid_transform(f);
                            const auto& portable = detail::batch_kernels<float>(Isa::avx512);
                            for (auto _ : st) {
                                if (native)
                                    native_transform_points(rt.data(), in.components(), out.components(), n);
                                else
                                    portable.transform_points(rt.data(), in.components(), out.components(), 0, n);
                                benchmark::ClobberMemory();
                            }
                            rates(st, n, 6 * sizeof(T));
                        });
            }
        }
        if (n <= 1'000'000)
            reg("chain8/tframe_" + std::string(isa_name(best)) + "_t1" + sfx, [=](benchmark::State& st) {
                auto& in = cached<Points<T>>("pts", n, 1);
                auto& out = cached<Points<T>>("out", n, 2);
                Frame<T> g[8];
                for (unsigned k = 0; k < 8; ++k) g[k] = some_frame<T>(10 + k);
                with(st, best, 1, [&] { out = in >> g[0] >> g[1] >> g[2] >> g[3] >> g[4] >> g[5] >> g[6] >> g[7]; });
                rates(st, n, 6 * sizeof(T));
            });
    }
}

template <class T, std::size_t K>
void register_compose(const std::string& op) {
    const std::string ty = tname(T());
    constexpr bool moving = K == 21;
    for (std::size_t n : kSizes) {
        if (moving && n > 1'000'000 && std::is_same_v<T, double>) continue;  // 5 GB of batches
        const std::string sfx = "/" + ty + "/N:" + std::to_string(n);
        const auto reg = [&](const std::string& name, auto fn) { row(name, fn); };
        const std::size_t bytes = 3 * K * sizeof(T);
        std::vector<std::pair<Isa, int>> configs;
        for (Isa isa : available_isas()) configs.push_back({isa, 1});
        configs.push_back({available_isas().back(), 2});
        for (const auto& config : configs) {
            const Isa isa = config.first;  // (clang 14 cannot capture structured bindings)
            const int threads = config.second;
            reg(op + "/tframe_" + std::string(isa_name(isa)) + "_t" + std::to_string(threads) + sfx,
                [=](benchmark::State& st) {
                    auto& a = cached<Soa<T, K>>("a", n, 4);
                    auto& b = cached<Soa<T, K>>("b", n, 5);
                    auto& c = cached<Soa<T, K>>("c", n, 6);
                    with(st, isa, threads, [&] { c = a >> b; });
                    rates(st, n, bytes);
                });
        }
        for (int threads : {1, 2})
            reg(op + "/probe_" + std::to_string(2 * K) + "to" + std::to_string(K) + "_t" + std::to_string(threads) + sfx,
                [=](benchmark::State& st) {
                    auto& a = cached<Soa<T, K>>("a", n, 4);
                    auto& b = cached<Soa<T, K>>("b", n, 5);
                    auto& c = cached<Soa<T, K>>("c", n, 6);
                    auto in = in_arrays(a);
                    for (auto p : in_arrays(b)) in.push_back(p);
                    probe<T>(st, in, out_arrays(c), n, threads);
                    rates(st, n, bytes);
                });
        if (n <= 1'000'000)
            reg(op + "/scalar_api_loop_t1" + sfx, [=](benchmark::State& st) {
                const auto a = cached<Soa<T, K>>("a", n, 4).to_vector();
                const auto b = cached<Soa<T, K>>("b", n, 5).to_vector();
                auto c = a;
                for (auto _ : st) {
                    for (std::size_t i = 0; i < n; ++i) c[i] = a[i] >> b[i];
                    benchmark::ClobberMemory();
                }
                rates(st, n, bytes);
            });
        if constexpr (moving && std::is_same_v<T, float>) {
            if (isa_available(Isa::avx512))
                for (bool native : {false, true})
                    reg(op + "/kernel_avx512_" + (native ? "native" : "portable") + "_t1" + sfx,
                        [=](benchmark::State& st) {
                            auto& a = cached<Soa<T, K>>("a", n, 4);
                            auto& b = cached<Soa<T, K>>("b", n, 5);
                            auto& c = cached<Soa<T, K>>("c", n, 6);
                            detail::Operand<float> ops[2] = {};
                            for (std::size_t k = 0; k < 21; ++k) ops[0].comp[k] = a.component(k), ops[1].comp[k] = b.component(k);
                            ops[0].moving = ops[1].moving = true;
                            ops[0].index_mask = ops[1].index_mask = ~std::size_t(0);
                            const auto& portable = detail::batch_kernels<float>(Isa::avx512);
                            for (auto _ : st) {
                                if (native)
                                    native_compose_moving(a.components(), b.components(), c.components(), n);
                                else
                                    portable.chain_moving_frames(ops, 2, c.components(), 0, n);
                                benchmark::ClobberMemory();
                            }
                            rates(st, n, bytes);
                        });
        }
    }
}

/// One more operation, each row set up outside its timing:
/// - `call()` gives the timed body (tframe through the API, into an existing container),
///   run on each ISA path with 1 thread and on the best with 2;
/// - a probe with the kernel's access pattern, 1 and 2 threads (`probe_io.arrays()`
///   gives the arrays one pass reads and writes; rows named probe_<read>to<written>);
/// - to N = 10⁶, `loop()`: a loop over tframe's scalar classes.
/// Items are output elements; bytes count every array touched.
template <class T, class Call, class ProbeIo, class Loop>
void register_op(const std::string& op, std::size_t n, std::size_t bytes, Call call, ProbeIo probe_io, Loop loop) {
    const std::string sfx = "/" + tname(T()) + "/N:" + std::to_string(n);
    const auto reg = [&](const std::string& name, auto fn) { row(name, fn); };
    const Isa best = available_isas().back();
    for (Isa isa : available_isas())
        reg(op + "/tframe_" + std::string(isa_name(isa)) + "_t1" + sfx, [=](benchmark::State& st) {
            with(st, isa, 1, call());
            rates(st, n, bytes);
        });
    reg(op + "/tframe_" + std::string(isa_name(best)) + "_t2" + sfx, [=](benchmark::State& st) {
        with(st, best, 2, call());
        rates(st, n, bytes);
    });
    if (isa_available(Isa::avx512))
        for (int threads : {1, 2})
            reg(op + "/probe_" + probe_io.name + "_t" + std::to_string(threads) + sfx, [=](benchmark::State& st) {
                const auto io = probe_io.arrays();
                if (probe_io.blocks == 1) {
                    probe<T>(st, io.first, io.second, n, threads);
                    rates(st, n, bytes);
                    return;
                }
                // The outer product: block b of the output from the same inputs; with 2
                // threads one contiguous range of blocks each, as the kernels split it.
                std::vector<std::vector<T*>> outs(probe_io.blocks, io.second);
                for (std::size_t b = 0; b < probe_io.blocks; ++b)
                    for (auto& p : outs[b]) p += b * probe_io.block;
                const auto blocks = [&](std::size_t b0, std::size_t b1) {
                    for (std::size_t b = b0; b < b1; ++b)
                        probe_stream(io.first.data(), io.first.size(), outs[b].data(), outs[b].size(), probe_io.block);
                };
                tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
                for (auto _ : st) {
                    if (threads == 1)
                        blocks(0, probe_io.blocks);
                    else
                        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, probe_io.blocks),
                                          [&](const tbb::blocked_range<std::size_t>& r) { blocks(r.begin(), r.end()); },
                                          tbb::static_partitioner());
                    benchmark::ClobberMemory();
                }
                rates(st, n, bytes);
            });
    if (n <= 1'000'000)
        reg(op + "/scalar_api_loop_t1" + sfx, [=](benchmark::State& st) {
            auto body = loop();
            for (auto _ : st) {
                body();
                benchmark::ClobberMemory();
            }
            rates(st, n, bytes);
        });
}

/// The probe of an element-wise operation: one pass over n elements reading the arrays
/// of the inputs and writing those of the output; or `blocks` passes of `block`
/// elements reading the same inputs, each writing the next block of the output.
template <class Arrays>
struct ProbeIo {
    std::string name;
    Arrays arrays;  // () -> {arrays read, arrays written}
    std::size_t block, blocks = 1;
};

/// The arrays an element-wise operation reads (`in`, in order) and writes (`out`).
template <class T, std::size_t KO, class... In>
std::pair<std::vector<const T*>, std::vector<T*>> reads_writes(SoaRef<T, KO>& out, const In&... in) {
    std::vector<const T*> r;
    (..., [&] { for (auto p : in_arrays(in)) r.push_back(p); }());
    return {r, out_arrays(out)};
}
template <class F>
ProbeIo<F> probe_of(std::size_t n, std::size_t n_in, std::size_t n_out, F arrays) {
    return {std::to_string(n_in) + "to" + std::to_string(n_out), arrays, n};
}
template <class F>
ProbeIo<F> probe_of_blocks(const std::string& name, std::size_t block, std::size_t blocks, F arrays) {
    return {name, arrays, block, blocks};
}

/// The operations not measured above, each against its probe (issue 3: every operation).
template <class T>
void register_operations() {
    const MovingFrame<T> mf = some_moving_frame<T>(7);
    for (std::size_t n : kSizes) {
        const bool moving_fits = std::is_same_v<T, float> || n <= 1'000'000;  // (5 GB of double batches)
        const auto pts = [n]() -> Points<T>& { return cached<Points<T>>("pts", n, 1); };
        const auto out = [n]() -> Points<T>& { return cached<Points<T>>("out", n, 2); };
        const auto fb = [n]() -> FrameBatch<T>& { return cached<FrameBatch<T>>("a", n, 4); };
        // Points through a batch of frames, element-wise (deskewing a scan): 10 → 3 arrays.
        register_op<T>(
            "points_through_frames", n, 13 * sizeof(T), [=] { return [&o = out(), &p = pts(), &f = fb()] { o = p >> f; }; },
            probe_of(n, 10, 3, [=] { return reads_writes(out(), pts(), fb()); }),
            [=] {
                return [p = pts().to_vector(), f = fb().to_vector(), o = std::vector<Vec3<T>>(n)]() mutable {
                    for (std::size_t i = 0; i < p.size(); ++i) o[i] = p[i] >> f[i];
                };
            });
        // Points through one moving frame (positions only): 3 → 3.
        register_op<T>(
            "points_through_moving_frame", n, 6 * sizeof(T), [=] { return [&o = out(), &p = pts(), mf] { o = p >> mf; }; },
            probe_of(n, 3, 3, [=] { return reads_writes(out(), pts()); }),
            [=] {
                return [p = pts().to_vector(), o = std::vector<Vec3<T>>(n), mf]() mutable {
                    for (std::size_t i = 0; i < p.size(); ++i) o[i] = p[i] >> mf;
                };
            });
        // Every frame of a trajectory × every point of a cloud: 10 frames × n/10 points.
        const std::size_t m = 10, np = n / m;
        register_op<T>(
            "outer", n, 6 * sizeof(T),
            [=] {
                return [&f = cached<FrameBatch<T>>("poses", m, 11), &p = cached<Points<T>>("cloud", np, 12), &o = out()] {
                    outer(f, p, o);
                };
            },
            // the probe: the cloud copied into each frame's block of the output
            probe_of_blocks("3to3x10", np, m, [=] { return reads_writes(out(), cached<Points<T>>("cloud", np, 12)); }),
            [=] {
                return [p = cached<Points<T>>("cloud", np, 12).to_vector(), f = cached<FrameBatch<T>>("poses", m, 11).to_vector(),
                        o = std::vector<Vec3<T>>(n)]() mutable {
                    for (std::size_t j = 0; j < f.size(); ++j)
                        for (std::size_t i = 0; i < p.size(); ++i) o[j * p.size() + i] = p[i] >> f[j];
                };
            });
        if (!moving_fits) continue;
        const auto mpts = [n]() -> MovingPoints<T>& { return cached<MovingPoints<T>>("mpts", n, 8); };
        const auto mout = [n]() -> MovingPoints<T>& { return cached<MovingPoints<T>>("mout", n, 9); };
        const auto ma = [n]() -> MovingFrameBatch<T>& { return cached<MovingFrameBatch<T>>("a", n, 4); };
        const auto mb = [n]() -> MovingFrameBatch<T>& { return cached<MovingFrameBatch<T>>("b", n, 5); };
        const auto mc = [n]() -> MovingFrameBatch<T>& { return cached<MovingFrameBatch<T>>("c", n, 6); };
        // Moving points on one moving body (absolute velocity and acceleration): 9 → 9.
        register_op<T>(
            "moving_points_through_moving_frame", n, 18 * sizeof(T), [=] { return [&o = mout(), &p = mpts(), mf] { o = p >> mf; }; },
            probe_of(n, 9, 9, [=] { return reads_writes(mout(), mpts()); }),
            [=] {
                return [p = mpts().to_vector(), o = std::vector<MovingPoint<T>>(n), mf]() mutable {
                    for (std::size_t i = 0; i < p.size(); ++i) o[i] = p[i] >> mf;
                };
            });
        // Moving points through a batch of moving frames: 30 → 9.
        register_op<T>(
            "moving_points_through_moving_frames", n, 39 * sizeof(T), [=] { return [&o = mout(), &p = mpts(), &f = ma()] { o = p >> f; }; },
            probe_of(n, 30, 9, [=] { return reads_writes(mout(), mpts(), ma()); }),
            [=] {
                return [p = mpts().to_vector(), f = ma().to_vector(), o = std::vector<MovingPoint<T>>(n)]() mutable {
                    for (std::size_t i = 0; i < p.size(); ++i) o[i] = p[i] >> f[i];
                };
            });
        // The inverse of a batch of moving frames: 21 → 21.
        register_op<T>(
            "invert_moving", n, 42 * sizeof(T), [=] { return [&c = mc(), &a = ma()] { c = !a; }; },
            probe_of(n, 21, 21, [=] { return reads_writes(mc(), ma()); }),
            [=] {
                return [a = ma().to_vector(), c = ma().to_vector()]() mutable {
                    for (std::size_t i = 0; i < a.size(); ++i) c[i] = !a[i];
                };
            });
        // a << b (a >> !b without building !b), moving frames: 42 → 21.
        register_op<T>(
            "relative_moving", n, 63 * sizeof(T), [=] { return [&c = mc(), &a = ma(), &b = mb()] { c = a << b; }; },
            probe_of(n, 42, 21, [=] { return reads_writes(mc(), ma(), mb()); }),
            [=] {
                return [a = ma().to_vector(), b = mb().to_vector(), c = ma().to_vector()]() mutable {
                    for (std::size_t i = 0; i < a.size(); ++i) c[i] = a[i] << b[i];
                };
            });
    }
}

TFRAME_FRAME_TAG(Lidar);
TFRAME_FRAME_TAG(Base);
TFRAME_FRAME_TAG(World);

/// Checked frames against the unwrapped operations, paired (see paired() below): Typed
/// must cost nothing; Named costs one integer compare per operation (and the name
/// bookkeeping). ratio = wrapped speed / unwrapped speed.

void register_checked() {
    constexpr std::size_t n = 100'000;
    const auto reg = [](const std::string& name, auto fn) {
        benchmark::RegisterBenchmark(("pair/" + name).c_str(), fn)->MinTime(0.3);
    };
    reg("typed_of_raw/scalar_moving_compose/N:100000", [](benchmark::State& st) {
        using A = Typed<MovingFrame<float>, Lidar, Base>;
        using B = Typed<MovingFrame<float>, Base, World>;
        using C = Typed<MovingFrame<float>, Lidar, World>;
        const auto a = cached<MovingFrameBatch<float>>("a", n, 4).to_vector();
        const auto b = cached<MovingFrameBatch<float>>("b", n, 5).to_vector();
        auto c = a;
        std::vector<A> ta;
        std::vector<B> tb;
        std::vector<C> tc;
        for (const auto& f : a) ta.emplace_back(f), tc.emplace_back(f);
        for (const auto& f : b) tb.emplace_back(f);
        paired(st, 10 * n, 1.0, [&] { for (std::size_t i = 0; i < n; ++i) c[i] = a[i] >> b[i]; },
               [&] { for (std::size_t i = 0; i < n; ++i) tc[i] = ta[i] >> tb[i]; });
    });
    reg("typed_of_raw/batch_transform/N:100000", [](benchmark::State& st) {
        auto& in = cached<Points<float>>("pts", n, 1);
        Points<float> out(n);
        const Frame<float> f = some_frame<float>(1);
        const Typed<PointsView<float>, Lidar> tin(PointsView<float>(cached<Points<float>>("pts", n, 1)));
        Typed<Points<float>, Base> tout{Points<float>(n)};
        const Typed<Frame<float>, Lidar, Base> tf(f);
        paired(st, n, 1.0, [&] { out = in >> f; }, [&] { tout = tin >> tf; });
    });
    reg("named_of_raw/batch_transform/N:100000", [](benchmark::State& st) {
        auto& in = cached<Points<float>>("pts", n, 1);
        Points<float> out(n);
        const Frame<float> f = some_frame<float>(1);
        const Named nin(PointsView<float>(cached<Points<float>>("pts", n, 1)), "lidar");
        Named nout(Points<float>(n), "base");
        const Named nf(f, "lidar", "base");
        paired(st, n, 1.0, [&] { out = in >> f; }, [&] { nout = nin >> nf; });
    });
}

/// Moving-frame composition of 1024 float frames through views whose 21 arrays are
/// `stride` floats apart: 1024 floats = 4 KiB puts every array at the same offset in a
/// page (the L1 sets they map to collide); containers pad to an odd number of lines.
void register_stride_study() {
    constexpr std::size_t n = 1024;
    for (std::size_t stride : {std::size_t(1024), std::size_t(1040)})
        benchmark::RegisterBenchmark(("stride/compose_moving_views/float/N:1024/stride:" + std::to_string(stride)).c_str(),
                                     [=](benchmark::State& st) {
                                         std::vector<float> mem[3];
                                         std::array<float*, 21> c[3];
                                         for (int m = 0; m < 3; ++m) {
                                             mem[m].assign(21 * stride + 16, 0.0f);
                                             // 64-byte aligned start, like a container
                                             float* base = mem[m].data();
                                             while (reinterpret_cast<std::uintptr_t>(base) % 64 != 0) ++base;
                                             for (std::size_t k = 0; k < 21; ++k) c[m][k] = base + k * stride;
                                         }
                                         MovingFrameBatchView<float> a(c[0], n), b(c[1], n), out(c[2], n);
                                         a = cached<MovingFrameBatch<float>>("a", n, 4);
                                         b = cached<MovingFrameBatch<float>>("b", n, 5);
                                         set_isa(available_isas().back());
                                         for (auto _ : st) {
                                             out = a >> b;
                                             benchmark::ClobberMemory();
                                         }
                                         rates(st, n, 63 * sizeof(float));
                                     });
}

// ---- paired measurements: the ratios the targets are stated in (bench/paired.hpp) ----

void register_paired() {
    using T = float;
    const Isa best = available_isas().back();
    const bool avx512 = isa_available(Isa::avx512);
    const auto reg = [](const std::string& name, auto fn) {
        benchmark::RegisterBenchmark(("pair/" + name).c_str(), fn)->MinTime(0.3);
    };
    const Frame<T> f = some_frame<T>(1);
    const auto sz = [](std::size_t n) { return "/N:" + std::to_string(n); };
    // (10⁴ too: where the cost of folding the frames stops showing)
    for (std::size_t n : {std::size_t(1'000), std::size_t(10'000), std::size_t(100'000), std::size_t(1'000'000)})
        reg("chain8_of_one" + sz(n), [=](benchmark::State& st) {
            auto& in = cached<Points<T>>("pts", n, 1);
            auto& out = cached<Points<T>>("out", n, 2);
            Frame<T> g[8];
            for (unsigned k = 0; k < 8; ++k) g[k] = some_frame<T>(10 + k);
            set_isa(best);
            paired(st, n, 1.0, [&] { out = in >> g[0]; },
                   [&] { out = in >> g[0] >> g[1] >> g[2] >> g[3] >> g[4] >> g[5] >> g[6] >> g[7]; });
        });
    for (std::size_t n : kSizes) {
        for (int threads : {1, 2}) {
            if (threads == 2 && n != 10'000'000) continue;
            const std::string t = "/t" + std::to_string(threads);
            reg("points_of_copy" + t + sz(n), [=](benchmark::State& st) {
                auto& in = cached<Points<T>>("pts", n, 1);
                auto& out = cached<Points<T>>("out", n, 2);
                const auto pin = in_arrays(in);
                const auto pout = out_arrays(out);
                set_isa(best);
                tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
                paired(st, n, 1.0, [&] { probe_pass(pin, pout, n, threads); }, [&] { out = in >> f; });
            });
            reg("points_inplace_of_rw" + t + sz(n), [=](benchmark::State& st) {
                auto& pts = cached<Points<T>>("inplace", n, 3);
                const Frame<T> g = Frame<T>(Vec3<T>(T(1e-3), 0, 0), Quat<T>::Identity());
                const auto pin = in_arrays(pts);
                const auto pout = out_arrays(pts);
                set_isa(best);
                tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
                paired(st, n, 1.0, [&] { probe_pass(pin, pout, n, threads); }, [&] { pts >>= g; });
            });
        }
        if (n == 1000 && avx512)
            reg("points_of_fma_ceiling/t1" + sz(n), [=](benchmark::State& st) {
                auto& in = cached<Points<T>>("pts", n, 1);
                auto& out = cached<Points<T>>("out", n, 2);
                set_isa(best);
                // base: fma_peak(100) = 25 600 FMAs; the subject needs 9 per point.
                paired(st, n, 9.0 * double(n) / 25'600.0, [] { benchmark::DoNotOptimize(fma_peak(100)); },
                       [&] { out = in >> f; });
            });
        for (std::size_t k : {std::size_t(7), std::size_t(21)}) {
            const std::string op = k == 7 ? "compose_rigid" : "compose_moving";
            const auto batches = [n, k](auto&& body) {
                if (k == 7)
                    body(cached<FrameBatch<T>>("a", n, 4), cached<FrameBatch<T>>("b", n, 5), cached<FrameBatch<T>>("c", n, 6));
                else
                    body(cached<MovingFrameBatch<T>>("a", n, 4), cached<MovingFrameBatch<T>>("b", n, 5),
                         cached<MovingFrameBatch<T>>("c", n, 6));
            };
            if (n >= 100'000)
                reg(op + "_of_probe/t1" + sz(n), [=](benchmark::State& st) {
                    set_isa(best);
                    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
                    batches([&](auto& a, auto& b, auto& c) {
                        auto in = in_arrays(a);
                        for (auto p : in_arrays(b)) in.push_back(p);
                        const auto out = out_arrays(c);
                        paired(st, 3 * k * n / 7, 1.0, [&] { probe_pass(in, out, n, 1); }, [&] { c = a >> b; });
                    });
                });
            if (n == 1000)
                reg(op + "_of_scalar_loop/t1" + sz(n), [=](benchmark::State& st) {
                    set_isa(best);
                    batches([&](auto& a, auto& b, auto& c) {
                        const auto va = a.to_vector(), vb = b.to_vector();
                        auto vc = va;
                        paired(st, 10 * n, 1.0, [&] { for (std::size_t i = 0; i < n; ++i) vc[i] = va[i] >> vb[i]; },
                               [&] { c = a >> b; });
                    });
                });
        }
        if (avx512 && n == 1000) {
            // The composition target's base (issue 15): the scalar algebra, one frame at a
            // time, compiled with -march=native (bench/native_kernel.cpp); also at N = 128,
            // where a, b and c (32 KB) fit in L1 (not a target row).
            for (std::size_t m : {std::size_t(128), n})
                reg("compose_moving_of_native_scalar_loop/t1" + sz(m), [=](benchmark::State& st) {
                    auto& a = cached<MovingFrameBatch<T>>("a", m, 4);
                    auto& b = cached<MovingFrameBatch<T>>("b", m, 5);
                    auto& c = cached<MovingFrameBatch<T>>("c", m, 6);
                    std::vector<float> ra(kNativeRecord * m), rb(kNativeRecord * m), rc(kNativeRecord * m);
                    for (std::size_t i = 0; i < m; ++i)
                        for (std::size_t k = 0; k < 21; ++k)
                            ra[kNativeRecord * i + k] = a.component(k)[i], rb[kNativeRecord * i + k] = b.component(k)[i];
                    for (std::size_t i = 0; i < m; ++i) {
                        const Mat3<float> Ra = a.get(i).rotmat(), Rb = b.get(i).rotmat();
                        for (Eigen::Index k = 0; k < 9; ++k)
                            ra[kNativeRecord * i + 21 + std::size_t(k)] = Ra(k / 3, k % 3),
                                                           rb[kNativeRecord * i + 21 + std::size_t(k)] = Rb(k / 3, k % 3);
                    }
                    set_isa(best);
                    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
                    paired(st, 10 * m, 1.0, [&] { native_scalar_compose_moving(ra.data(), rb.data(), rc.data(), m); },
                           [&] { c = a >> b; });
                    benchmark::DoNotOptimize(rc.data());
                });
        }
        if (avx512) {
            reg("points_portable_of_native" + sz(n), [=](benchmark::State& st) {
                auto& in = cached<Points<T>>("pts", n, 1);
                auto& out = cached<Points<T>>("out", n, 2);
                const auto rt = rigid_transform(f);
                const auto& portable = detail::batch_kernels<float>(Isa::avx512);
                paired(st, n, 1.0, [&] { native_transform_points(rt.data(), in.components(), out.components(), n); },
                       [&] { portable.transform_points(rt.data(), in.components(), out.components(), 0, n); });
            });
            if (n <= 1'000'000)
                reg("moving_portable_of_native" + sz(n), [=](benchmark::State& st) {
                    auto& a = cached<MovingFrameBatch<T>>("a", n, 4);
                    auto& b = cached<MovingFrameBatch<T>>("b", n, 5);
                    auto& c = cached<MovingFrameBatch<T>>("c", n, 6);
                    detail::Operand<float> ops[2] = {};
                    for (std::size_t k = 0; k < 21; ++k) ops[0].comp[k] = a.component(k), ops[1].comp[k] = b.component(k);
                    ops[0].moving = ops[1].moving = true;
                    ops[0].index_mask = ops[1].index_mask = ~std::size_t(0);
                    const auto& portable = detail::batch_kernels<float>(Isa::avx512);
                    paired(st, 10 * n, 1.0, [&] { native_compose_moving(a.components(), b.components(), c.components(), n); },
                           [&] { portable.chain_moving_frames(ops, 2, c.components(), 0, n); });
                });
        }
    }
}

void register_fma_peak() {
    if (!isa_available(Isa::avx512)) return;
    benchmark::RegisterBenchmark("fma_peak/avx512_float", [](benchmark::State& st) {
        const std::size_t iters = 100'000;
        float sink = 0;
        for (auto _ : st) sink += fma_peak(iters);
        benchmark::DoNotOptimize(sink);
        st.counters["fma_per_s"] = benchmark::Counter(double(iters) * 256.0 * double(st.iterations()),
                                                      benchmark::Counter::kIsRate);
    });
}

/// The first line of a small file, or "" when it cannot be read.
std::string first_line(const std::string& path) {
    std::ifstream f(path);
    std::string line;
    std::getline(f, line);
    return line;
}

/// What the figures need to know about the measuring machine, in the JSON context:
/// cache_<level><type> = bytes of each cache of CPU 0 (sysfs; Google Benchmark 1.7
/// leaves its own "caches" empty in this VM), cpu_model, best_isa, and each peer's
/// version or why it is absent.
void add_machine_context() {
    for (int index = 0; index < 16; ++index) {
        const std::string dir = "/sys/devices/system/cpu/cpu0/cache/index" + std::to_string(index) + "/";
        const std::string level = first_line(dir + "level"), type = first_line(dir + "type"), size = first_line(dir + "size");
        if (level.empty() || size.empty()) continue;
        if (type == "Instruction") continue;
        // "48K", "2048K", "32M"
        double bytes = std::atof(size.c_str());
        if (size.back() == 'K') bytes *= 1024;
        if (size.back() == 'M') bytes *= 1024 * 1024;
        benchmark::AddCustomContext("cache_L" + level + (type == "Data" ? "d" : ""), std::to_string(std::int64_t(bytes)));
    }
    std::ifstream cpuinfo("/proc/cpuinfo");
    for (std::string line; std::getline(cpuinfo, line);)
        if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
            benchmark::AddCustomContext("cpu_model", line.substr(line.find(':') + 2));
            break;
        }
    benchmark::AddCustomContext("best_isa", std::string(isa_name(available_isas().back())));
    for (const auto& [peer, version] : peer_versions()) benchmark::AddCustomContext("peer_" + peer, version);
}

}  // namespace
}  // namespace tframe::bench

int main(int argc, char** argv) {
    using namespace tframe::bench;
    add_machine_context();
    register_fma_peak();
    register_io();
    register_robots();
    register_checked();
    register_stride_study();
    register_paired();
    register_transform<float>();
    register_transform<double>();
    register_compose<float, 7>("compose_rigid");
    register_compose<double, 7>("compose_rigid");
    register_compose<float, 21>("compose_moving");
    register_compose<double, 21>("compose_moving");
    register_operations<float>();
    register_operations<double>();
    register_peers();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
