// src/trajectory/scalar.cpp - the scalar trajectory kernels (compiled with this ISA's flags;
// see src/CMakeLists.txt). Only instantiates kernel_impl.hpp.
#include <immintrin.h>
#include <xsimd/xsimd.hpp>

#include <type_traits>

#include "src/trajectory/kernel.hpp"
#include "tframe/detail/batch_kernels.hpp"

namespace {
#include "src/trajectory/kernel_impl.hpp"
}  // namespace

namespace tframe::detail::traj {

const BlockKernels<float>& traj_kernels_scalar_float() {
    static const BlockKernels<float> k = make_kernels<float, ScalarPolicy<float>>();
    return k;
}

const BlockKernels<double>& traj_kernels_scalar_double() {
    static const BlockKernels<double> k = make_kernels<double, ScalarPolicy<double>>();
    return k;
}

}  // namespace tframe::detail::traj
