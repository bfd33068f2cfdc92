// src/kernel_table.hpp - one ISA's set of kernels, as plain function pointers. The
// translation unit of each ISA (src/arch/kernels.cpp, compiled once per entry of
// TFRAME_ISA_LIST) defines its table per scalar type; src/dispatch.cpp picks one.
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

/// The kernels of instruction set I, defined by src/arch/kernels.cpp compiled for I.
template <class T, Isa I>
const KernelTable<T>& kernels_for();

}  // namespace tframe::detail
