// bench/probes_avx512.cpp - compiled with -mavx512f -mfma (bench/CMakeLists.txt).
#include <xsimd/xsimd.hpp>

#include "bench/probes.hpp"

namespace tframe::bench {
namespace {

/// Any other n_in >= n_out: out[k] = the sum of the inputs k, k + n_out, k + 2·n_out, ...
template <class T>
void stream_sum(const T* const* in, std::size_t n_in, T* const* out, std::size_t n_out, std::size_t n) {
    using B = xsimd::batch<T, xsimd::avx512f>;
    std::size_t i = 0;
    for (; i + B::size <= n; i += B::size)
        for (std::size_t k = 0; k < n_out; ++k) {
            B v = B::load_unaligned(in[k] + i);
            for (std::size_t j = k + n_out; j < n_in; j += n_out) v += B::load_unaligned(in[j] + i);
            v.store_unaligned(out[k] + i);
        }
    for (; i < n; ++i)
        for (std::size_t k = 0; k < n_out; ++k) {
            T v = in[k][i];
            for (std::size_t j = k + n_out; j < n_in; j += n_out) v += in[j][i];
            out[k][i] = v;
        }
}

template <class T>
void stream(const T* const* in, std::size_t n_in, T* const* out, std::size_t n_out, std::size_t n) {
    using B = xsimd::batch<T, xsimd::avx512f>;
    if (n_in != n_out && n_in != 2 * n_out) return stream_sum(in, n_in, out, n_out, n);
    const bool add = n_in == 2 * n_out;
    std::size_t i = 0;
    for (; i + B::size <= n; i += B::size)
        for (std::size_t k = 0; k < n_out; ++k) {
            B v = B::load_unaligned(in[k] + i);
            if (add) v += B::load_unaligned(in[n_out + k] + i);
            v.store_unaligned(out[k] + i);
        }
    for (; i < n; ++i)
        for (std::size_t k = 0; k < n_out; ++k) out[k][i] = in[k][i] + (add ? in[n_out + k][i] : T(0));
}

}  // namespace

void probe_stream(const float* const* in, std::size_t n_in, float* const* out, std::size_t n_out, std::size_t n) {
    stream(in, n_in, out, n_out, n);
}
void probe_stream(const double* const* in, std::size_t n_in, double* const* out, std::size_t n_out, std::size_t n) {
    stream(in, n_in, out, n_out, n);
}

float fma_peak(std::size_t iterations) {
    using B = xsimd::batch<float, xsimd::avx512f>;
    B acc[16];
    for (int k = 0; k < 16; ++k) acc[k] = B(1.0f + float(k) * 1e-3f);
    const B a(0.999999f), b(1e-7f);
    for (std::size_t it = 0; it < iterations; ++it)
        for (int k = 0; k < 16; ++k) acc[k] = B(_mm512_fmadd_ps(acc[k], a, b));
    B sum = acc[0];
    for (int k = 1; k < 16; ++k) sum += acc[k];
    alignas(64) float lanes[16];
    sum.store_aligned(lanes);  // (xsimd 8.1's hadd on avx512f needs AVX512DQ)
    float total = 0;
    for (float x : lanes) total += x;
    return total;
}

}  // namespace tframe::bench
