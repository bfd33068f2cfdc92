// src/backend.hpp - the one seam between the library and its kernels: a backend (today
// an instruction set of the platform: scalar, SSE2, AVX2, AVX-512, NEON) is one entry of
// every kernel family, and this registry is the one place that picks the entry.
//
// The families, each a table of plain function pointers over plain pointers and PODs
// (no Eigen type crosses the seam: docs/batch.md, "Instruction sets"):
//   batch       src/kernel_table.hpp       point transforms and chains (src/kernels.hpp)
//   sweep       src/robot/sweep.hpp        a robot's links, and its Jacobian
//   trajectory  src/trajectory/kernel.hpp  pose trajectories evaluated block by block
// Each family's translation unit is compiled once per backend of the platform
// (tframe_per_backend_sources, src/CMakeLists.txt), on the backend's lane policy
// (src/lanes.hpp), and defines its part for that backend; src/arch/kernels.cpp gathers
// the parts into the backend's entry; src/dispatch.cpp picks the active one.
#pragma once

#include <cstddef>
#include <type_traits>

#include "src/kernel_table.hpp"
#include "src/robot/sweep.hpp"
#include "src/trajectory/kernel.hpp"
#include "tframe/isa.hpp"

#if !defined(TFRAME_BACKENDS) || !defined(TFRAME_MAX_REGISTER_BYTES)
#error "compile with TFRAME_BACKENDS and TFRAME_MAX_REGISTER_BYTES (src/CMakeLists.txt, cmake/TframeBackends.cmake)"
#endif

namespace tframe::detail {

/// The backends this build carries, least to most preferred (TFRAME_BACKENDS of
/// cmake/TframeBackends.cmake, for the platform built for).
/// (src/CMakeLists.txt defines TFRAME_BACKENDS as "Isa::scalar,Isa::sse2,...".)
inline constexpr Isa kBackends[] = {TFRAME_BACKENDS};
inline constexpr std::size_t kBackendCount = sizeof(kBackends) / sizeof(kBackends[0]);
static_assert(kBackends[0] == Isa::scalar, "the scalar backend comes first");

/// The widest register of any backend, in bytes, and in elements of T: what a buffer of
/// one register's worth of values needs whatever the backend.
inline constexpr std::size_t kMaxRegisterBytes = TFRAME_MAX_REGISTER_BYTES;
template <class T>
inline constexpr std::size_t kMaxLanes = kMaxRegisterBytes / sizeof(T);

/// Whether this build carries backend isa.
constexpr bool carried(Isa isa) {
    for (Isa b : kBackends)
        if (b == isa) return true;
    return false;
}

/// One backend's kernels of every family, for scalar type T.
template <class T>
struct Backend {
    Isa isa;
    std::size_t lanes;  ///< elements of T per register
    KernelTable<T> batch;
    SweepFn<T> sweep;
    SweepFn<T> sweep_poses;  ///< the sweep's poses-only form
    JacobianFn<T> jacobian;
    const traj::BlockKernels<T>* trajectory;
};

/// Backend I's entry, defined by src/arch/kernels.cpp compiled for I.
template <class T, Isa I>
const Backend<T>& backend_entry();

/// f(std::integral_constant<Isa, I>{}) for the carried backend I == isa (the scalar
/// backend for one this build does not carry).
template <class F, std::size_t K = 0>
decltype(auto) with_backend(Isa isa, const F& f) {
    if constexpr (K + 1 < kBackendCount) {
        if (isa != kBackends[K]) return with_backend<F, K + 1>(isa, f);
        return f(std::integral_constant<Isa, kBackends[K]>{});
    } else {
        if (isa != kBackends[K]) return f(std::integral_constant<Isa, Isa::scalar>{});
        return f(std::integral_constant<Isa, kBackends[K]>{});
    }
}

/// The entry of a carried backend.
template <class T>
const Backend<T>& backend(Isa isa) {
    return with_backend(isa, [](auto i) -> const Backend<T>& { return backend_entry<T, decltype(i)::value>(); });
}

/// The active backend's entry (choosing it on first use: TFRAME_ISA or the CPU).
template <class T>
const Backend<T>& active_backend();

/// Whether this CPU and OS can run a backend of the platform other than scalar
/// (src/arch/<platform>/cpu.cpp, baseline code).
bool cpu_runs(Isa isa);

}  // namespace tframe::detail
