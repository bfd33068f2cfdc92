// tframe/isa.hpp - which instruction set the batch kernels run on.
//
// One portable binary carries a scalar path and SSE2, AVX2+FMA and AVX-512F paths. The
// best one the CPU (and OS) supports is chosen on first use; the environment variable
// TFRAME_ISA=scalar|sse2|avx2|avx512 forces one (an unavailable one is an error), and
// set_isa() switches at run time (tests and benchmarks run every path this way).
#pragma once

#include <cstddef>
#include <string_view>
#include <type_traits>
#include <vector>

/// The one list of instruction sets, from least to most preferred:
/// X(name, lane architecture, CPU check). Everything else is generated from it: the
/// enum and its names here; in src/, the CPU detection (the check may use `xs`, xsimd's
/// available_architectures(), as a second opinion: valgrind hides AVX-512 from the
/// CPUID-based check only sometimes), the kernel tables and their dispatch, and one
/// translation unit per entry (src/arch/kernels.cpp, compiled with the flags
/// src/CMakeLists.txt gives that name). Adding an instruction set is a line here and
/// its compiler flags there.
#define TFRAME_ISA_LIST(X)                                                                                  \
    X(scalar, ::tframe::detail::scalar_lanes, true)                                                         \
    X(sse2, ::xsimd::sse2, __builtin_cpu_supports("sse2"))                                                  \
    X(avx2, ::xsimd::fma3<::xsimd::avx2>, __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && xs.fma3_avx2) \
    X(avx512, ::xsimd::avx512f, __builtin_cpu_supports("avx512f") && xs.avx512f)

namespace tframe {

#define TFRAME_ISA_ENUM_ENTRY(name, lanes, check) name,
enum class Isa { TFRAME_ISA_LIST(TFRAME_ISA_ENUM_ENTRY) };
#undef TFRAME_ISA_ENUM_ENTRY

/// The name of an entry of TFRAME_ISA_LIST: "scalar", "sse2", "avx2" or "avx512".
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

namespace detail {
/// f(std::integral_constant<Isa, I>{}) for the entry I == isa: the one switch over
/// TFRAME_ISA_LIST that picks a per-ISA function (kernel tables, fills, sweeps).
template <class F>
decltype(auto) with_isa(Isa isa, const F& f) {
    switch (isa) {
#define TFRAME_ISA_CALL(name, lanes, check) \
    case Isa::name: return f(std::integral_constant<Isa, Isa::name>{});
        TFRAME_ISA_LIST(TFRAME_ISA_CALL)
#undef TFRAME_ISA_CALL
    }
    return f(std::integral_constant<Isa, Isa::scalar>{});
}
}  // namespace detail

}  // namespace tframe
