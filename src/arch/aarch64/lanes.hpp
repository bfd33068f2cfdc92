// src/arch/aarch64/lanes.hpp - the lane policy of aarch64 (Advanced SIMD, xsimd's neon64:
// 4 floats or 2 doubles per register, FMA) and the lane architecture of its backend.
// Included through src/lanes.hpp only, by files compiled once per backend.
#pragma once

#include <xsimd/xsimd.hpp>

namespace tframe::detail {

template <>
struct ArchOf<Isa::neon> {
    using type = xsimd::neon64;
};

namespace {

/// xsimd's operations as they are: AArch64 arithmetic takes no memory operands (a load
/// is never folded, so load_once is a load), and NEON has no gather (xsimd's, element by
/// element).
template <class T, class Arch>
struct SimdLanes : XsimdLanes<T, Arch> {};

}  // namespace
}  // namespace tframe::detail
