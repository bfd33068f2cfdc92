// tframe/detail/batch_kernels.hpp - the interface between the batch containers
// (tframe/batch.hpp) and the compiled kernels (src/). Plain pointers only: no Eigen, no
// xsimd, no TBB, so the per-ISA translation units and the public headers share no
// type whose layout depends on compiler flags.
#pragma once

#include <cstddef>

#include "tframe/isa.hpp"

namespace tframe::detail {

/// Component layout of every structure-of-arrays container (one array per scalar):
///   points         K = 3 : x y z
///   moving points  K = 9 : pos xyz, vel xyz, acc xyz
///   frames         K = 7 : pos xyz, rot wxyz
///   moving frames  K = 21: pos xyz, rot wxyz, vel xyz, rot_dt wxyz, acc xyz, rot_dtdt wxyz
/// (a moving point is laid out like the origin part of a moving frame: pos, vel, acc).
namespace layout {
inline constexpr std::size_t pos = 0, rot = 3, vel = 7, rot_dt = 10, acc = 14, rot_dtdt = 17;
}

/// The most operands one chain (one fused pass) takes.
inline constexpr std::size_t kMaxOperands = 16;

/// One operand of a chain: a batch (one value per element) or a single frame
/// broadcast to every element, applied with >> or, when `inverted`, with << (the first
/// operand of a frame chain, when inverted, is !operand).
template <class T>
struct Operand {
    const T* comp[21];  ///< components in the moving-frame layout; only 7 when !moving
    bool broadcast;     ///< comp[k][0] serves every element
    bool moving;        ///< comp[7..20] hold the motion; otherwise the frame is at rest
    bool inverted;
    /// Element i of component k is comp[k][i & index_mask]: ~0 for a batch (as
    /// to_operand gives it; the kernels then read its arrays as they are), 0 for a
    /// broadcast operand, which the dispatcher expands to a register's width, so the
    /// kernels load every operand the same way, without a branch.
    std::size_t index_mask;
};

// Entry points (src/dispatch.cpp). They run the active ISA's kernel over n elements,
// in parallel above a size cutoff, and check nothing: the containers check sizes and
// aliasing before calling. Output arrays may alias input arrays element for element.
// `apart` says that no output array is an input array (the caller knows it from the
// arrays' extents: batch/output_span.hpp); the last n mod W elements are then computed
// straight into the output (by the chain kernels inside their last block, by the point
// transform after the main pass), else before the main pass, into scratch.

/// out[i] = R in[i] + t, with rt = {R row-major (9), t (3)}.
template <class T>
void run_transform_points(const T* rt, const T* const* in, T* const* out, std::size_t n, bool apart = false);
/// Points through a chain of frames (position only). The source is an Operand whose
/// comp[0..2] are x, y, z (a batch, or one point broadcast).
template <class T>
void run_chain_points(const Operand<T>& src, const Operand<T>* ops, std::size_t count, T* const* out, std::size_t n,
                      bool apart = false);
/// Moving points through a chain of moving frames; src comp[0..8] = pos, vel, acc.
template <class T>
void run_chain_moving_points(const Operand<T>& src, const Operand<T>* ops, std::size_t count, T* const* out,
                             std::size_t n, bool apart = false);
/// Every frame applied to every point: out[m·n + i] = in[i] >> frame m, with frames as
/// m rigid transforms rt[12·m ..] = {R row-major, t}.
template <class T>
void run_outer_points(const T* rt, std::size_t m, const T* const* in, std::size_t n, T* const* out);
/// A chain of frames (poses, 7 output components).
template <class T>
void run_chain_frames(const Operand<T>* ops, std::size_t count, T* const* out, std::size_t n, bool apart = false);
/// A chain of moving frames (21 output components).
template <class T>
void run_chain_moving_frames(const Operand<T>* ops, std::size_t count, T* const* out, std::size_t n,
                             bool apart = false);

#define TFRAME_DECLARE_RUNNERS(T)                                                                              \
    extern template void run_transform_points<T>(const T*, const T* const*, T* const*, std::size_t, bool);    \
    extern template void run_chain_points<T>(const Operand<T>&, const Operand<T>*, std::size_t, T* const*,    \
                                             std::size_t, bool);                                              \
    extern template void run_chain_moving_points<T>(const Operand<T>&, const Operand<T>*, std::size_t,        \
                                                    T* const*, std::size_t, bool);                            \
    extern template void run_outer_points<T>(const T*, std::size_t, const T* const*, std::size_t, T* const*); \
    extern template void run_chain_frames<T>(const Operand<T>*, std::size_t, T* const*, std::size_t, bool);   \
    extern template void run_chain_moving_frames<T>(const Operand<T>*, std::size_t, T* const*, std::size_t,   \
                                                    bool);
TFRAME_DECLARE_RUNNERS(float)
TFRAME_DECLARE_RUNNERS(double)
#undef TFRAME_DECLARE_RUNNERS

}  // namespace tframe::detail
