// tframe/isa.hpp - which instruction set the batch kernels run on.
//
// One portable binary carries a scalar path and the SIMD paths of its platform: on x86-64
// SSE2, AVX2+FMA and AVX-512F; on aarch64 NEON. The best one the CPU (and OS) supports is
// chosen on first use; the environment variable TFRAME_ISA=<name> forces one (an unknown
// or unavailable one is an error), and set_isa() switches at run time (tests and
// benchmarks run every path this way).
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

namespace tframe {

/// Every path tframe knows, on any platform. A build carries the scalar path and those
/// of the platform it is built for (the backend lists of cmake/TframeBackends.cmake);
/// isa_available() says false for the others.
enum class Isa {
    scalar,  ///< one element at a time, plain C++ (every platform)
    sse2,    ///< x86-64: 128-bit registers
    avx2,    ///< x86-64: 256-bit registers and FMA
    avx512,  ///< x86-64: 512-bit registers (AVX-512F) and FMA
    neon,    ///< aarch64: 128-bit Advanced SIMD registers and FMA
};

/// The name of a path: "scalar", "sse2", "avx2", "avx512" or "neon".
std::string_view isa_name(Isa isa);

/// Parses a name as isa_name prints it; throws std::invalid_argument naming the text.
Isa parse_isa(std::string_view name);

/// Whether this build carries the path and this CPU and OS can run it.
bool isa_available(Isa isa);

/// Every path this build carries and this CPU can run, scalar first, the best last.
std::vector<Isa> available_isas();

/// The path the batch kernels use now. The first call reads TFRAME_ISA and throws
/// std::runtime_error if it names an unknown or unavailable path.
Isa active_isa();

/// Forces a path; throws std::invalid_argument if this CPU cannot run it. Not
/// thread-safe with respect to kernels running concurrently.
void set_isa(Isa isa);

/// Lanes per register of the active path for float / double (1 for scalar).
std::size_t active_lanes_float();
std::size_t active_lanes_double();

}  // namespace tframe
