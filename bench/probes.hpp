// bench/probes.hpp - same-binary reference measurements: memory probes with the access
// pattern of each kernel, and the FMA throughput ceiling. AVX-512 code (compiled with
// its flags in probes_avx512.cpp); call only when tframe::isa_available(Isa::avx512).
#pragma once

#include <cstddef>

namespace tframe::bench {

/// For i in [0, n), for k < n_out: out[k][i] = in[k][i] + in[n_out + k][i] + ... (the
/// inputs k, k + n_out, k + 2·n_out, ... below n_in; n_in >= n_out): reads n_in arrays
/// and writes n_out, streaming all of them at once like the kernels do. in and out may
/// be the same arrays (an in-place probe).
void probe_stream(const float* const* in, std::size_t n_in, float* const* out, std::size_t n_out, std::size_t n);
void probe_stream(const double* const* in, std::size_t n_in, double* const* out, std::size_t n_out, std::size_t n);

/// Runs `iterations` rounds of 16 independent 16-lane float FMAs in registers; returns
/// a value that depends on all of them (so nothing is optimized away). FMAs done:
/// iterations · 16 · 16.
float fma_peak(std::size_t iterations);

/// The same point-transform kernel as the library's AVX-512 path, compiled with
/// -march=native (bench/native_kernel.cpp): out = R in + t over [0, n), n a multiple of 16.
void native_transform_points(const float* rt, const float* const* in, float* const* out, std::size_t n);
/// And the moving-frame composition a >> b (21-component layout), n a multiple of 16.
void native_compose_moving(const float* const* a, const float* const* b, float* const* out, std::size_t n);

/// A loop of the scalar algebra compiled with -march=native: c[i] = a[i] >> b[i], one
/// frame at a time, as `MovingFrame<float>`'s >> (kinematics.hpp's compose with the right
/// operand's cached rotation matrix, then the result's matrix cached). Records of
/// kNativeRecord floats, as a MovingFrame holds them: the 21 components in the batch
/// layout (pos, rot, vel, rot_dt, acc, rot_dtdt), then R row by row.
inline constexpr std::size_t kNativeRecord = 30;
void native_scalar_compose_moving(const float* a, const float* b, float* c, std::size_t n);

}  // namespace tframe::bench
