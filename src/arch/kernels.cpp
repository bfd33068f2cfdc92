// src/arch/kernels.cpp - the kernel tables of one instruction set. CMake compiles this
// file once per entry of TFRAME_ISA_LIST (include/tframe/isa.hpp), with
// -DTFRAME_ARCH_ISA=<name> and that entry's -m flags (src/CMakeLists.txt); it only
// instantiates src/kernels.hpp with the entry's lanes, so no code for this ISA leaks
// into a symbol another translation unit could link to.
#include "src/kernels.hpp"
#include "src/per_isa.hpp"

namespace tframe::detail {

template <>
const KernelTable<float>& kernels_for<float, kIsa>() {
    static const KernelTable<float> table = Kernels<float, Lanes<float>>::table(kIsa);
    return table;
}

template <>
const KernelTable<double>& kernels_for<double, kIsa>() {
    static const KernelTable<double> table = Kernels<double, Lanes<double>>::table(kIsa);
    return table;
}

}  // namespace tframe::detail
