// bench/native_kernel.cpp - the library's kernels compiled with -march=native, to
// measure what the portable binary gives up (bench/CMakeLists.txt sets the flag).
#include "bench/probes.hpp"
#include "src/kernels.hpp"
#include "src/lanes.hpp"

namespace tframe::bench {
namespace {
using Native = detail::Kernels<float, detail::SimdLanes<float, xsimd::avx512f>>;
}

void native_transform_points(const float* rt, const float* const* in, float* const* out, std::size_t n) {
    Native::transform_points(rt, in, out, 0, n);
}

void native_compose_moving(const float* const* a, const float* const* b, float* const* out, std::size_t n) {
    detail::Operand<float> ops[2] = {};
    for (std::size_t k = 0; k < 21; ++k) ops[0].comp[k] = a[k], ops[1].comp[k] = b[k];
    ops[0].moving = ops[1].moving = true;
    ops[0].index_mask = ops[1].index_mask = ~std::size_t(0);
    Native::chain_moving_frames(ops, 2, out, 0, n);
}

}  // namespace tframe::bench
