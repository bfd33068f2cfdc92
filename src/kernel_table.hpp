// src/kernel_table.hpp - one ISA's set of kernels, as plain function pointers. Each
// src/arch/*.cpp defines one table per scalar type; src/dispatch.cpp picks one.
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

// Defined in src/arch/<isa>.cpp.
const KernelTable<float>& scalar_kernels_float();
const KernelTable<double>& scalar_kernels_double();
const KernelTable<float>& sse2_kernels_float();
const KernelTable<double>& sse2_kernels_double();
const KernelTable<float>& avx2_kernels_float();
const KernelTable<double>& avx2_kernels_double();
const KernelTable<float>& avx512_kernels_float();
const KernelTable<double>& avx512_kernels_double();

}  // namespace tframe::detail
