// src/arch/avx512.cpp - the avx512 kernels (compiled with this ISA's -m flags; see
// src/CMakeLists.txt). Only instantiates src/kernels.hpp.
#include "src/kernels.hpp"
#include "src/lanes.hpp"

namespace tframe::detail {

const KernelTable<float>& avx512_kernels_float() {
    static const KernelTable<float> table = Kernels<float, SimdLanes<float, xsimd::avx512f>>::table(Isa::avx512);
    return table;
}

const KernelTable<double>& avx512_kernels_double() {
    static const KernelTable<double> table = Kernels<double, SimdLanes<double, xsimd::avx512f>>::table(Isa::avx512);
    return table;
}

}  // namespace tframe::detail
