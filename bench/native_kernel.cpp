// bench/native_kernel.cpp - the library's kernels compiled with -march=native, to
// measure what the portable binary gives up (bench/CMakeLists.txt sets the flag), and a
// loop of the scalar algebra compiled the same way (the base of the composition target).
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

void native_scalar_compose_moving(const float* a, const float* b, float* c, std::size_t n) {
    using namespace detail;
    // One frame at a time, as MovingFrame<float>'s >> does: compose with the right
    // operand's cached rotation matrix, then cache the result's (Frame::from_unit).
    const auto get = [](const float* r) {
        return MovingState<float>{{{r[0], r[1], r[2]}, {r[7], r[8], r[9]}, {r[14], r[15], r[16]}},
                                  {{r[3], r[4], r[5], r[6]}, {r[10], r[11], r[12], r[13]}, {r[17], r[18], r[19], r[20]}}};
    };
    for (std::size_t i = 0; i < n; ++i) {
        const float* rb = b + kNativeRecord * i;
        M3<float> R;
        for (int k = 0; k < 9; ++k) R.m[k / 3][k % 3] = rb[21 + k];
        const MovingState<float> x = compose(get(a + kNativeRecord * i), get(rb), R);
        const M3<float> Rx = rotmat(x.rot.q);
        float* r = c + kNativeRecord * i;
        const float v[21] = {x.origin.p.x,   x.origin.p.y,   x.origin.p.z,   x.rot.q.w,      x.rot.q.x,
                             x.rot.q.y,      x.rot.q.z,      x.origin.v.x,   x.origin.v.y,   x.origin.v.z,
                             x.rot.q_dt.w,   x.rot.q_dt.x,   x.rot.q_dt.y,   x.rot.q_dt.z,   x.origin.a.x,
                             x.origin.a.y,   x.origin.a.z,   x.rot.q_dtdt.w, x.rot.q_dtdt.x, x.rot.q_dtdt.y,
                             x.rot.q_dtdt.z};
        for (int k = 0; k < 21; ++k) r[k] = v[k];
        for (int k = 0; k < 9; ++k) r[21 + k] = Rx.m[k / 3][k % 3];
    }
}

void native_compose_moving(const float* const* a, const float* const* b, float* const* out, std::size_t n) {
    detail::Operand<float> ops[2] = {};
    for (std::size_t k = 0; k < 21; ++k) ops[0].comp[k] = a[k], ops[1].comp[k] = b[k];
    ops[0].moving = ops[1].moving = true;
    ops[0].index_mask = ops[1].index_mask = ~std::size_t(0);
    Native::chain_moving_frames(ops, 2, out, 0, n);
}

}  // namespace tframe::bench
