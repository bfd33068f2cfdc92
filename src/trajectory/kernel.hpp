// src/trajectory/kernel.hpp - the interface between Trajectory (trajectory.cpp, baseline
// flags) and its evaluation kernels (src/trajectory/kernels.cpp, compiled once per
// backend with its flags): the trajectory family of the registry (src/backend.hpp).
// Plain pointers only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "tframe/detail/trajectory_math.hpp"
#include "tframe/isa.hpp"

namespace tframe::detail::traj {

/// Samples per kernel call: a multiple of every register width.
inline constexpr std::size_t kBlock = 64;

/// The index type of the record offsets: as wide as T, so that a register of offsets
/// has as many lanes as one of T (the gathers take them).
template <class T>
using RecordIndex = std::conditional_t<std::is_same_v<T, float>, std::int32_t, std::int64_t>;

/// Evaluates the samples [0, count) of a block (count ≤ kBlock), in whole registers: the
/// lanes up to the next multiple of the register width are computed and written too, so
/// s, idx (and out) hold kBlock entries and those past count must be ordinary values.
/// Sample i has s[i] (time since its segment's start) and its segment's record at
/// records + idx[i]: the kSegmentScalars Segment scalars in member order (gathered per
/// register); origin[0..2] is added to every position (eval_segment). Writes component k
/// of sample i to out[k][i] in the moving-frame layout (detail/batch_kernels.hpp); the
/// pose kinds write pos and rot only.
template <class T>
using BlockFn = void (*)(std::size_t count, const T* s, const RecordIndex<T>* idx, const T* records, const T* origin,
                         T* const* out);

/// Deskew's kernel (fused: no frame is stored): the points [0, count) of a block (whole
/// registers, as BlockFn), in[0..2][i] taken at the
/// samples' times (s, idx as for BlockFn), each through the pose of its sample:
///     out = back + point_to_parent(in + shift, r(s), A(q(s)))     (positions)
///     out = A(q(s)) in                                             (directions)
/// with shift_back[0..2] = shift, [3..5] = back (kinematics.hpp's point formula, the
/// batch engine's). The output may be the input.
template <class T>
using PointBlockFn = void (*)(std::size_t count, const T* s, const RecordIndex<T>* idx, const T* records,
                              const T* const* in, T* const* out, const T* shift_back);

/// What a vectorized segment lookup needs (Trajectory's lookup, as plain values).
struct LookupArgs {
    const double* t;                ///< the N + 1 pose times
    /// Per bucket, 4 doubles (a 32-byte-aligned LookupBucket of tframe/trajectory.hpp):
    /// t_k, t_k+1, t_k+2 (t_N past the end) and k, for the segment k at the bucket's start.
    const double* buckets;
    std::size_t nbuckets, N, first; ///< first: subtracted from every segment (a RecordMap)
    double scale;                   ///< buckets per second
};

/// Looks up kBlock times at once: where every time lies in [t_0, t_N] and the bucket's
/// segment or the next one holds it (t_k ≤ x < t_k+1, or x = t_N on the last), writes
/// s[i] = T(x − t_k) and idx[i] = (k − first)·kSegmentScalars, exactly what the scalar
/// lookup gives, and returns true; otherwise writes nothing useful and returns false
/// (the caller looks the block up time by time). Paths without gathers always say false.
template <class T>
using LookupFn = bool (*)(const double* times, const LookupArgs& a, T* s, RecordIndex<T>* idx);

/// One kernel per SampleKind; `uniform` ones take every sample's segment to be the
/// first's (idx[0]; the other offsets are not read).
/// The point kernels are indexed by (cubic ? 2 : 0) + (directions ? 1 : 0).
template <class T>
struct BlockKernels {
    BlockFn<T> fn[4];
    BlockFn<T> uniform[4];
    LookupFn<T> lookup;
    PointBlockFn<T> points[4];
    PointBlockFn<T> points_uniform[4];
};

/// The kernels of backend I, defined by src/trajectory/kernels.cpp compiled for I.
template <class T, Isa I>
const BlockKernels<T>& traj_kernels_for();

}  // namespace tframe::detail::traj
