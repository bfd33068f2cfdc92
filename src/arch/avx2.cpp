// src/arch/avx2.cpp - the avx2 kernels (compiled with this ISA's -m flags; see
// src/CMakeLists.txt). Only instantiates src/kernels.hpp.
#include "src/kernels.hpp"
#include "src/lanes.hpp"

namespace tframe::detail {

const KernelTable<float>& avx2_kernels_float() {
    static const KernelTable<float> table = Kernels<float, SimdLanes<float, xsimd::fma3<xsimd::avx2>>>::table(Isa::avx2);
    return table;
}

const KernelTable<double>& avx2_kernels_double() {
    static const KernelTable<double> table = Kernels<double, SimdLanes<double, xsimd::fma3<xsimd::avx2>>>::table(Isa::avx2);
    return table;
}

}  // namespace tframe::detail
