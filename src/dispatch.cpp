// src/dispatch.cpp - picks the kernel path once, and runs kernels over a batch on it:
// whole registers, split into blocks across TBB threads above a size cutoff, and the
// remainder as part of the last full register (see run() below); batches shorter than
// one register run as one register of padded copies.
//
// Results are bit-identical whatever the thread count and however a batch is cut into
// calls: blocks are multiples of the register width, and every element, wherever it
// lies, is computed by the same instructions of the active path.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "src/backend.hpp"
#include "src/threads.hpp"
#include "tframe/detail/batch_kernels.hpp"
#include "tframe/isa.hpp"

namespace tframe {

namespace {

/// Every path of the public enum, whatever the platform, with its name.
struct Named {
    Isa isa;
    const char* name;
};
constexpr Named kNames[] = {{Isa::scalar, "scalar"}, {Isa::sse2, "sse2"}, {Isa::avx2, "avx2"},
                            {Isa::avx512, "avx512"}, {Isa::neon, "neon"}};

bool runs_here(Isa isa) { return detail::carried(isa) && detail::cpu_runs(isa); }

Isa best_available() {
    Isa best = Isa::scalar;
    for (Isa isa : detail::kBackends)
        if (runs_here(isa)) best = isa;
    return best;
}

/// The active path; initialized on first use from TFRAME_ISA or the CPU.
std::atomic<int> g_active{-1};
std::once_flag g_init;

/// The active path's backend entries, one load per batch operation (null until the path
/// is chosen).
template <class T>
std::atomic<const detail::Backend<T>*> g_backend{nullptr};

void activate(Isa isa) {
    g_active.store(int(isa));
    g_backend<float>.store(&detail::backend<float>(isa), std::memory_order_release);
    g_backend<double>.store(&detail::backend<double>(isa), std::memory_order_release);
}

std::string available_list() {
    std::string s;
    for (Isa i : detail::kBackends)
        if (runs_here(i)) s += (s.empty() ? "" : ", ") + std::string(isa_name(i));
    return s;
}

Isa initial_isa() {
    const char* env = std::getenv("TFRAME_ISA");
    if (env == nullptr || *env == '\0') return best_available();
    Isa isa;
    try {
        isa = parse_isa(env);
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(std::string("TFRAME_ISA: ") + e.what());
    }
    if (!runs_here(isa))
        throw std::runtime_error("TFRAME_ISA=" + std::string(env) + " names a path this CPU cannot run; available: " +
                                 available_list());
    return isa;
}

}  // namespace

std::string_view isa_name(Isa isa) {
    for (const Named& n : kNames)
        if (n.isa == isa) return n.name;
    return "unknown";
}

Isa parse_isa(std::string_view name) {
    for (const Named& n : kNames)
        if (name == n.name) return n.isa;
    std::string expected;
    for (const Named& n : kNames) expected += (expected.empty() ? "" : ", ") + std::string(n.name);
    throw std::invalid_argument("unknown instruction set '" + std::string(name) + "' (expected one of " + expected +
                                ")");
}

bool isa_available(Isa isa) { return runs_here(isa); }

std::vector<Isa> available_isas() {
    std::vector<Isa> out;
    for (Isa isa : detail::kBackends)
        if (runs_here(isa)) out.push_back(isa);
    return out;
}

Isa active_isa() {
    const int isa = g_active.load(std::memory_order_relaxed);
    if (isa >= 0) return Isa(isa);  // the hot path: one load per batch operation
    std::call_once(g_init, [] {
        if (g_active.load() < 0) activate(initial_isa());
    });
    return Isa(g_active.load());
}

void set_isa(Isa isa) {
    if (!runs_here(isa))
        throw std::invalid_argument("tframe::set_isa: this CPU cannot run the " + std::string(isa_name(isa)) +
                                    " path (available: " + available_list() + ")");
    std::call_once(g_init, [] {});  // TFRAME_ISA no longer matters once a path is forced
    activate(isa);
}

namespace detail {

template <class T>
const Backend<T>& active_backend() {
    const Backend<T>* b = g_backend<T>.load(std::memory_order_acquire);
    if (b != nullptr) return *b;      // the hot path
    return backend<T>(active_isa());  // (chooses the path on first use)
}
template const Backend<float>& active_backend<float>();
template const Backend<double>& active_backend<double>();

template <class T>
const KernelTable<T>& batch_kernels(Isa isa) {
    if (!runs_here(isa))
        throw std::invalid_argument("tframe: this CPU cannot run the " + std::string(isa_name(isa)) + " path");
    return backend<T>(isa).batch;
}
template const KernelTable<float>& batch_kernels<float>(Isa);
template const KernelTable<double>& batch_kernels<double>(Isa);

namespace {

/// The active path's batch kernels.
template <class T>
const KernelTable<T>& active_table() {
    return active_backend<T>().batch;
}

/// Elements per parallel block: a multiple of every register width (at most 64 bytes), so
/// block starts stay 64-byte aligned in containers.
constexpr std::size_t kBlock = 4096;

/// Below this much work (elements × cost per element) a call stays on the calling
/// thread: waking TBB's workers costs more than it saves.
constexpr std::size_t kSerialWork = std::size_t(1) << 16;

/// The inputs of a kernel call moved `shift` elements on (broadcast operands stay).
template <class T>
Operand<T> shifted(Operand<T> op, std::size_t shift) {
    if (!op.broadcast)
        for (auto& c : op.comp)
            if (c != nullptr) c += shift;
    return op;
}
template <class T>
struct Shifted {
    Operand<T> ops[kMaxOperands];
    Shifted(const Operand<T>* in, std::size_t count, std::size_t shift) {
        for (std::size_t k = 0; k < count; ++k) ops[k] = shifted(in[k], shift);
    }
};

/// A chain's operands as the kernels take them: each broadcast operand's values
/// repeated across a register's width (index_mask 0), batches with index_mask ~0.
template <class T>
struct Prepared {
    alignas(64) T values[kMaxOperands + 1][21][kMaxLanes<T>];
    Operand<T> ops[kMaxOperands];
    Operand<T> src{};  // (none for frame chains)

    std::size_t count;

    Prepared(const Operand<T>* in, std::size_t count_, const Operand<T>* source) : count(count_) {
        for (std::size_t k = 0; k < count; ++k) ops[k] = expand(in[k], k);
        if (source != nullptr) src = expand(*source, kMaxOperands);
    }
    /// Points every batch operand at a copy of its first n (0 < n < kMaxLanes<T>) elements,
    /// padded to a full register with copies of the first: a batch shorter than one
    /// register then runs through the same instructions as a long one.
    void pad(std::size_t n) {
        for (std::size_t k = 0; k < count; ++k) pad(ops[k], k, n);
        pad(src, kMaxOperands, n);
    }
    void pad(Operand<T>& op, std::size_t slot, std::size_t n) {
        if (op.index_mask == 0) return;
        for (std::size_t c = 0; c < 21; ++c)
            if (op.comp[c] != nullptr) {
                std::copy(op.comp[c], op.comp[c] + n, values[slot][c]);
                std::fill(values[slot][c] + n, values[slot][c] + kMaxLanes<T>, op.comp[c][0]);
                op.comp[c] = values[slot][c];
            }
    }
    Operand<T> expand(Operand<T> op, std::size_t slot) {
        op.index_mask = op.broadcast ? 0 : ~std::size_t(0);
        if (op.broadcast)
            for (std::size_t c = 0; c < 21; ++c)
                if (op.comp[c] != nullptr) {
                    std::fill_n(values[slot][c], kMaxLanes<T>, *op.comp[c]);
                    op.comp[c] = values[slot][c];
                }
        return op;
    }
};

/// Runs body(table, begin, end, shift, out) over [0, n) writing `k_out` output arrays:
/// whole registers on the active path (in parallel for large work, with shift = 0). The
/// last n mod W elements, when n >= W, are computed on the same path as part of the
/// last full register [n − W, n). When no output array is an input (`apart`), that
/// register is computed straight into the output, overlapping the one before it, whose
/// elements it writes again with the values they already hold: by the kernel itself, as
/// the end of the range it is given, when it takes uneven ranges (`uneven`: the chains,
/// src/kernels.hpp), else (and after a parallel pass) by one more call after the main
/// pass. (Measured, docs/performance.md "The call's fixed cost": a one-register call
/// of the moving composition costs 135–140 ns at N = 10³; the point transform's last
/// register inside its kernel made `pts >> f1 >> … >> f8` 6 % slower, one pass no faster.)
/// Otherwise
/// its inputs are shifted by n − W and it is computed into a scratch buffer before the
/// main pass (so in-place calls read the original values), and only the elements the
/// main pass did not cover are copied out after it. A batch shorter than one register
/// (0 < n < W) is one register too: pad(n) points the body's inputs at padded copies,
/// and the first n results are copied out. Every element is thus computed by the same
/// instructions wherever it lies.
template <class T, class Body, class Pad>
void run(const KernelTable<T>& simd, std::size_t n, std::size_t cost, std::size_t k_out, T* const* out, bool apart,
         bool uneven, const Body& body, const Pad& pad) {
    const std::size_t W = simd.lanes;
    T scratch[21][kMaxLanes<T>];
    T* tail_out[21];
    const auto to_scratch = [&] {
        for (std::size_t k = 0; k < k_out; ++k) tail_out[k] = scratch[k];
    };
    if (n < W) {
        if (n == 0) return;
        pad(n);
        to_scratch();
        body(simd, 0, W, 0, tail_out);
        for (std::size_t k = 0; k < k_out; ++k) std::copy(scratch[k], scratch[k] + n, out[k]);
        return;
    }
    const std::size_t n_simd = n - n % W;
    const bool tail_first = n_simd < n && !apart;
    if (tail_first) {
        to_scratch();
        body(simd, 0, W, n - W, tail_out);
    }
    if (n_simd * cost < kSerialWork || n_simd <= kBlock || threads_available() <= 1) {
        const bool whole = apart && uneven;  // the kernel ends the range with the last register
        body(simd, 0, whole ? n : n_simd, 0, out);
        if (whole) return;
    } else {
        // One contiguous range per thread (static partitioning): each thread streams
        // one range, as the bandwidth probes do, instead of 4096-element blocks handed
        // out in any order (measured: docs/performance.md, "What moved the numbers").
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, (n_simd + kBlock - 1) / kBlock),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              body(simd, r.begin() * kBlock, std::min(r.end() * kBlock, n_simd), 0, out);
                          },
                          tbb::static_partitioner());
    }
    if (tail_first) {
        const std::size_t first = n_simd - (n - W);  // scratch index of element n_simd
        for (std::size_t k = 0; k < k_out; ++k)
            std::copy(scratch[k] + first, scratch[k] + W, out[k] + n_simd);
    } else if (n_simd < n) {
        body(simd, n - W, n, 0, out);
    }
}

}  // namespace

template <class T>
void run_transform_points(const T* rt, const T* const* in, T* const* out, std::size_t n, bool apart) {
    const T* base[3] = {in[0], in[1], in[2]};
    T padded[3][kMaxLanes<T>];
    const auto pad = [&](std::size_t m) {
        for (std::size_t c = 0; c < 3; ++c) {
            std::copy(in[c], in[c] + m, padded[c]);
            std::fill(padded[c] + m, padded[c] + kMaxLanes<T>, in[c][0]);
            base[c] = padded[c];
        }
    };
    run<T>(
        active_table<T>(), n, 1, 3, out, apart, false,
        [&](const KernelTable<T>& k, std::size_t b, std::size_t e, std::size_t shift, T* const* o) {
            const T* src[3] = {base[0] + shift, base[1] + shift, base[2] + shift};
            k.transform_points(rt, src, o, b, e);
        },
        pad);
}

template <class T>
void run_outer_points(const T* rt, std::size_t m, const T* const* in, std::size_t n, T* const* out) {
    // Parallel over frames when each frame's pass is small, else inside each pass.
    const auto one = [&](std::size_t f) {
        T* o[3] = {out[0] + f * n, out[1] + f * n, out[2] + f * n};
        run_transform_points(rt + 12 * f, in, o, n, true);  // (outer's output overlaps no point)
    };
    if (n >= kSerialWork || m * n < kSerialWork) {
        for (std::size_t f = 0; f < m; ++f) one(f);
    } else {
        tbb::parallel_for(std::size_t(0), m, one);
    }
}

/// A chain kernel (one KernelTable entry: with a points source, or a frame chain) over
/// [0, n), its operands shifted for the tail register. When every operand is a batch
/// (index_mask ~0, as to_operand gives it) and n fills a register, the kernel reads
/// them as they are; otherwise they are prepared once (broadcasts expanded, a short
/// batch padded). cost is the work per element and operand, k_out the number of output
/// arrays.
template <class T, class Entry>
void run_chain(const Operand<T>* operands, std::size_t count, std::type_identity_t<const Operand<T>*> source,
               std::size_t cost, std::size_t k_out, T* const* out, std::size_t n, bool apart,
               Entry KernelTable<T>::*entry) {
    const KernelTable<T>& simd = active_table<T>();
    const auto call = [&](const KernelTable<T>& k, const Operand<T>* src, const Operand<T>* ops, T* const* o,
                          std::size_t b, std::size_t e) {
        if constexpr (std::is_invocable_v<Entry, const Operand<T>&, const Operand<T>*, std::size_t, T* const*,
                                          std::size_t, std::size_t>)
            (k.*entry)(*src, ops, count, o, b, e);
        else
            (k.*entry)(ops, count, o, b, e);
    };
    const auto over = [&](const Operand<T>* ops, const Operand<T>* src, const auto& pad) {
        run<T>(
            simd, n, cost * count, k_out, out, apart, true,
            [&](const KernelTable<T>& k, std::size_t b, std::size_t e, std::size_t shift, T* const* o) {
                if (shift == 0) return call(k, src, ops, o, b, e);
                const Shifted<T> s(ops, count, shift);
                const Operand<T> shifted_src = src != nullptr ? shifted(*src, shift) : Operand<T>{};
                call(k, &shifted_src, s.ops, o, b, e);
            },
            pad);
    };
    bool plain = n >= simd.lanes && (source == nullptr || !source->broadcast);
    for (std::size_t k = 0; k < count; ++k) plain = plain && !operands[k].broadcast;
    if (plain) return over(operands, source, [](std::size_t) {});
    Prepared<T> p(operands, count, source);
    over(p.ops, source != nullptr ? &p.src : nullptr, [&](std::size_t m) { p.pad(m); });
}

template <class T>
void run_chain_points(const Operand<T>& source, const Operand<T>* operands, std::size_t count, T* const* out,
                      std::size_t n, bool apart) {
    run_chain(operands, count, &source, 2, 3, out, n, apart, &KernelTable<T>::chain_points);
}

template <class T>
void run_chain_moving_points(const Operand<T>& source, const Operand<T>* operands, std::size_t count, T* const* out,
                             std::size_t n, bool apart) {
    run_chain(operands, count, &source, 8, 9, out, n, apart, &KernelTable<T>::chain_moving_points);
}

template <class T>
void run_chain_frames(const Operand<T>* operands, std::size_t count, T* const* out, std::size_t n, bool apart) {
    run_chain(operands, count, nullptr, 4, 7, out, n, apart, &KernelTable<T>::chain_frames);
}

template <class T>
void run_chain_moving_frames(const Operand<T>* operands, std::size_t count, T* const* out, std::size_t n, bool apart) {
    run_chain(operands, count, nullptr, 16, 21, out, n, apart, &KernelTable<T>::chain_moving_frames);
}

#define TFRAME_INSTANTIATE_RUNNERS(T)                                                                        \
    template void run_transform_points<T>(const T*, const T* const*, T* const*, std::size_t, bool);         \
    template void run_chain_points<T>(const Operand<T>&, const Operand<T>*, std::size_t, T* const*,         \
                                      std::size_t, bool);                                                   \
    template void run_chain_moving_points<T>(const Operand<T>&, const Operand<T>*, std::size_t, T* const*,  \
                                             std::size_t, bool);                                            \
    template void run_outer_points<T>(const T*, std::size_t, const T* const*, std::size_t, T* const*);      \
    template void run_chain_frames<T>(const Operand<T>*, std::size_t, T* const*, std::size_t, bool);        \
    template void run_chain_moving_frames<T>(const Operand<T>*, std::size_t, T* const*, std::size_t, bool);
TFRAME_INSTANTIATE_RUNNERS(float)
TFRAME_INSTANTIATE_RUNNERS(double)

}  // namespace detail

std::size_t active_lanes_float() { return detail::active_backend<float>().lanes; }
std::size_t active_lanes_double() { return detail::active_backend<double>().lanes; }

}  // namespace tframe
