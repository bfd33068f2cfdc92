// src/arch/scalar.cpp - the scalar kernels (baseline flags): the scalar path, and
// batches shorter than one register on every path.
#include "src/kernels.hpp"
#include "src/lanes.hpp"

namespace tframe::detail {

const KernelTable<float>& scalar_kernels_float() {
    static const KernelTable<float> table = Kernels<float, ScalarLanes<float>>::table(Isa::scalar);
    return table;
}

const KernelTable<double>& scalar_kernels_double() {
    static const KernelTable<double> table = Kernels<double, ScalarLanes<double>>::table(Isa::scalar);
    return table;
}

}  // namespace tframe::detail
