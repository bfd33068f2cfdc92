// tframe/isa.hpp - which instruction set the batch kernels run on.
//
// One portable binary carries a scalar path and SSE2, AVX2+FMA and AVX-512F paths. The
// best one the CPU (and OS) supports is chosen on first use; the environment variable
// TFRAME_ISA=scalar|sse2|avx2|avx512 forces one (an unavailable one is an error), and
// set_isa() switches at run time (tests and benchmarks run every path this way).
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

namespace tframe {

enum class Isa { scalar, sse2, avx2, avx512 };

/// "scalar", "sse2", "avx2" or "avx512".
std::string_view isa_name(Isa isa);

/// Parses a name as isa_name prints it; throws std::invalid_argument naming the text.
Isa parse_isa(std::string_view name);

/// Whether this CPU and OS can run the path.
bool isa_available(Isa isa);

/// Every path this CPU can run, scalar first.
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
