// src/arch/x86/cpu.cpp - which x86-64 backends this CPU and OS can run (baseline code).
#include <xsimd/xsimd.hpp>

#include "src/backend.hpp"

namespace tframe::detail {

bool cpu_runs(Isa isa) {
    // __builtin_cpu_supports checks the OS saves the wider registers too. xsimd's own
    // detection is consulted as a second opinion (valgrind, for one, hides AVX-512 from
    // the CPUID-based check only sometimes); its .sse2 and .avx are wrong on some CPUs.
    const auto& xs = xsimd::available_architectures();
    switch (isa) {
        case Isa::scalar: return true;
        case Isa::sse2: return __builtin_cpu_supports("sse2");
        case Isa::avx2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && xs.fma3_avx2;
        case Isa::avx512: return __builtin_cpu_supports("avx512f") && xs.avx512f;
        default: return false;
    }
}

}  // namespace tframe::detail
