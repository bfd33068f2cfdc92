// src/arch/sse2.cpp - the sse2 kernels (compiled with this ISA's -m flags; see
// src/CMakeLists.txt). Only instantiates src/kernels.hpp.
#include "src/kernels.hpp"
#include "src/lanes.hpp"

namespace tframe::detail {

const KernelTable<float>& sse2_kernels_float() {
    static const KernelTable<float> table = Kernels<float, SimdLanes<float, xsimd::sse2>>::table(Isa::sse2);
    return table;
}

const KernelTable<double>& sse2_kernels_double() {
    static const KernelTable<double> table = Kernels<double, SimdLanes<double, xsimd::sse2>>::table(Isa::sse2);
    return table;
}

}  // namespace tframe::detail
