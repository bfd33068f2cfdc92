// src/per_isa.hpp - the start of every file compiled once per entry of TFRAME_ISA_LIST
// (tframe_per_isa_sources in src/CMakeLists.txt, each built with
// -DTFRAME_ARCH_ISA=<name> and that entry's -m flags): the entry it is compiled for and
// that entry's lanes.
#pragma once

#include "src/lanes.hpp"

#ifndef TFRAME_ARCH_ISA
#error "compile with -DTFRAME_ARCH_ISA=<an entry of TFRAME_ISA_LIST>"
#endif

namespace tframe::detail {
namespace {

/// The entry of TFRAME_ISA_LIST this translation unit is compiled for.
constexpr Isa kIsa = Isa::TFRAME_ARCH_ISA;

/// Its lane policy (src/lanes.hpp).
template <class T>
using Lanes = LanesFor<T, kIsa>;

}  // namespace
}  // namespace tframe::detail
