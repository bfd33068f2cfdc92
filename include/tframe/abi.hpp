// tframe/abi.hpp - the Eigen settings the library and every file that uses it share.
//
// Eigen's fixed-size alignment follows the instruction set a file is compiled for: with
// -mavx, -mavx2 or -march=native its default EIGEN_MAX_ALIGN_BYTES is 32 or 64 instead
// of 16, and sizeof(Frame<double>) 160 instead of 144. A file compiled so and the
// library would disagree on the layout of every frame they pass, and the linker keeps
// one copy of each inline function for both: a crash, not an error. So tframe pins the
// two macros for everyone: the library is built with the values below, the CMake target
// tframe::tframe passes them to every file that links it (docs/building.md, "Using
// tframe from your project: compiler flags"), and this header refuses to compile a file
// that sees others. A header cannot set them itself: they must be defined before the
// first Eigen header of every file of the program, as Eigen's own rule says
// ("Alignment issues").
//
// CMake reads the two values from the #defines below (CMakeLists.txt).
#pragma once

#define TFRAME_EIGEN_MAX_ALIGN_BYTES 16
#define TFRAME_EIGEN_MAX_STATIC_ALIGN_BYTES 16

#include <Eigen/Core>

#define TFRAME_DETAIL_STR2(x) #x
#define TFRAME_DETAIL_STR(x) TFRAME_DETAIL_STR2(x)
#define TFRAME_DETAIL_CAT2(a, b) a##b
#define TFRAME_DETAIL_CAT(a, b) TFRAME_DETAIL_CAT2(a, b)

#define TFRAME_DETAIL_ABI_FIX                                                                                         \
    ": the layout of Eigen's fixed-size types (and so of tframe's frames) would differ from the library's, "         \
    "a crash rather than an error. Compile every file with -DEIGEN_MAX_ALIGN_BYTES=16 "                              \
    "-DEIGEN_MAX_STATIC_ALIGN_BYTES=16 whatever its -m flags (with CMake, link tframe::tframe from "               \
    "find_package(tframe): it adds both); they must come before the first Eigen header, so a tframe header "        \
    "cannot define them for you (docs/building.md, \"Using tframe from your project: compiler flags\")"

static_assert(EIGEN_MAX_ALIGN_BYTES == TFRAME_EIGEN_MAX_ALIGN_BYTES,
              "tframe: EIGEN_MAX_ALIGN_BYTES is " TFRAME_DETAIL_STR(EIGEN_MAX_ALIGN_BYTES) " in this file, "
              "libtframe was built with " TFRAME_DETAIL_STR(TFRAME_EIGEN_MAX_ALIGN_BYTES) TFRAME_DETAIL_ABI_FIX);
static_assert(EIGEN_MAX_STATIC_ALIGN_BYTES == TFRAME_EIGEN_MAX_STATIC_ALIGN_BYTES,
              "tframe: EIGEN_MAX_STATIC_ALIGN_BYTES is " TFRAME_DETAIL_STR(EIGEN_MAX_STATIC_ALIGN_BYTES) " in this "
              "file, libtframe was built with " TFRAME_DETAIL_STR(TFRAME_EIGEN_MAX_STATIC_ALIGN_BYTES)
                  TFRAME_DETAIL_ABI_FIX);

// The link-time half: every file that includes tframe refers to a symbol whose name
// spells this file's two values, and the library (src/abi.cpp) defines only the one
// for its own. Headers and a library from different builds (a stale libtframe.a, a
// library built with other values) are then an undefined reference naming the values
// this file expects, e.g. tframe::detail::abi::eigen_max_align_bytes_16_static_16.
#define TFRAME_DETAIL_ABI_TAG                                                                                         \
    TFRAME_DETAIL_CAT(TFRAME_DETAIL_CAT(TFRAME_DETAIL_CAT(eigen_max_align_bytes_, EIGEN_MAX_ALIGN_BYTES), _static_), \
                      EIGEN_MAX_STATIC_ALIGN_BYTES)

namespace tframe::detail::abi {
extern const char TFRAME_DETAIL_ABI_TAG;
#if defined(__GNUC__)
// One pointer per file, kept by `used` so the reference survives optimization.
[[gnu::used]] static const char* const tag_reference = &TFRAME_DETAIL_ABI_TAG;
#endif
}  // namespace tframe::detail::abi
