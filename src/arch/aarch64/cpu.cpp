// src/arch/aarch64/cpu.cpp - which aarch64 backends this CPU can run (baseline code).
#include "src/backend.hpp"

namespace tframe::detail {

bool cpu_runs(Isa isa) {
    // Advanced SIMD (NEON, with FMA) is part of every AArch64 CPU (and of the ABI
    // compilers target by default), so there is nothing to ask.
    return isa == Isa::scalar || isa == Isa::neon;
}

}  // namespace tframe::detail
