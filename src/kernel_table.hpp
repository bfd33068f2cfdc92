// src/kernel_table.hpp - one backend's batch kernels, as plain function pointers: the
// batch family of the registry (src/backend.hpp). src/arch/kernels.cpp, compiled once per
// backend, fills its table per scalar type from src/kernels.hpp; src/dispatch.cpp runs
// the active one's.
#pragma once

#include <cstddef>

#include "tframe/detail/batch_kernels.hpp"
#include "tframe/isa.hpp"

namespace tframe::detail {

template <class T>
struct KernelTable {
    Isa isa;
    std::size_t lanes;
    void (*transform_points)(const T* rt, const T* const* in, T* const* out, std::size_t begin, std::size_t end);
    void (*chain_points)(const Operand<T>& src, const Operand<T>* ops, std::size_t count, T* const* out,
                         std::size_t begin, std::size_t end);
    void (*chain_moving_points)(const Operand<T>& src, const Operand<T>* ops, std::size_t count, T* const* out,
                                std::size_t begin, std::size_t end);
    void (*chain_frames)(const Operand<T>* ops, std::size_t count, T* const* out, std::size_t begin,
                         std::size_t end);
    void (*chain_moving_frames)(const Operand<T>* ops, std::size_t count, T* const* out, std::size_t begin,
                                std::size_t end);
};

/// The batch kernels of backend isa (one this build carries and the CPU runs: else
/// std::invalid_argument), straight, without the dispatcher: for the benchmark's rows that
/// time a kernel alone (bench/). The library itself reaches them through its registry.
template <class T>
const KernelTable<T>& batch_kernels(Isa isa);

}  // namespace tframe::detail
