// src/per_isa.hpp - the start of every file compiled once per backend
// (tframe_per_backend_sources in src/CMakeLists.txt, each built with
// -DTFRAME_ARCH_ISA=<name> and the backend's flags: cmake/TframeBackends.cmake): the
// backend it is compiled for and that backend's lane policy.
#pragma once

#include "src/lanes.hpp"

#ifndef TFRAME_ARCH_ISA
#error "compile with -DTFRAME_ARCH_ISA=<a backend of cmake/TframeBackends.cmake>"
#endif

namespace tframe::detail {
namespace {

/// The backend this translation unit is compiled for.
constexpr Isa kIsa = Isa::TFRAME_ARCH_ISA;

/// Its lane policy (src/lanes.hpp).
template <class T>
using Lanes = LanesFor<T, kIsa>;

}  // namespace
}  // namespace tframe::detail
