// src/robot/sweep.hpp - a robot's links evaluated for n samples in one sweep per
// register: the frames of the links, each from its parent's, in the moving-frame layout
// of the batches (detail/batch_kernels.hpp), on every backend: the sweep family of the
// registry (src/backend.hpp). Plain pointers and PODs only: src/robot/sweep_kernels.cpp
// is compiled once per backend with its flags and must share no Eigen type with the
// rest (docs/batch.md, "Instruction sets").
//
// A sweep is a list of steps, parents before children (src/robot/robot.cpp plans it).
// For a register of W samples, each step computes its link's frame relative to the top
// of the request,
//
//   X = [tip >>] L >> B          (B = identity at the top: X = [tip >>] L)
//
// where L is the step's own frame (a joint's J(θ, θ̇, θ̈) or a fixed frame) and B the
// frame of its parent: the previous step's X, still in registers; or the parent's
// output, read back; or a slot (a parent with several children). Every X is in rates
// form (ω, α: compose() of detail/kinematics.hpp on MovingRates, the form of the batch
// chains' running result) and is converted to q̇, q̈ (derivatives()) only where a step
// writes its frame out. A link nobody reads, with one child, costs its composition and
// nothing else: no scratch batch is written or read back.
#pragma once

#include <cstddef>

#include "tframe/isa.hpp"
#include "tframe/joint_kind.hpp"

namespace tframe::detail {

template <class T>
struct SweepStep {
    /// Where B comes from: the previous step's X, the identity (the step is a link of
    /// the top), or slot `base` (>= 0) saved by an earlier step.
    /// Or kOutput: the parent's output arrays `in` (q̇, q̈ form), just written.
    static constexpr int kPrevious = -1, kTop = -2, kOutput = -3;

    JointType kind = JointType::fixed;
    int base = kTop;
    int save = -1;        ///< the slot X is saved into for a later step, or -1
    bool has_tip = false;
    /// A floating joint whose origin is the identity: J = F.
    bool origin_identity = false;
    /// The joint's constants (detail/joint_motion.hpp, JointConstants): its origin r, q_o
    /// (w, x, y, z; fixed: the frame), qn = q_o ⊗ (0, n), and R_o n, R_o u, R_o v.
    T r[3] = {};
    T qo[4] = {1, 0, 0, 0};
    T qn[4] = {};
    T n[3] = {0, 0, 1};
    T u[3] = {1, 0, 0};
    T v[3] = {0, 1, 0};
    /// A coordinate θ = mult·c + off, θ̇ = mult·ċ, θ̈ = mult·c̈ (a mimic joint reads its
    /// master's arrays; mult = 1, off = 0 otherwise).
    T mult = 1, off = 0;
    /// The fixed frame after the joint: X = tip >> J >> B.
    T tip_r[3] = {};
    T tip_q[4] = {1, 0, 0, 0};
    /// The coordinates' arrays (sample i at c[3k + d][i], d-th derivative of coordinate k),
    /// or a floating joint's state F in the moving-frame layout (frame[k][i]).
    const T* c[9] = {};
    const T* frame[21] = {};
    /// The 21 arrays X is written to in q̇, q̈ form (sample i at out[k][i]), or none.
    T* out[21] = {};
    /// The parent's output arrays, for base == kOutput.
    const T* in[21] = {};
    /// Or the pinned scratch X is written to (pins[21·pin + k], from the sweep's first
    /// sample), or -1.
    int pin = -1;
};

/// Samples per chunk: the sweep runs chunk by chunk, each segment over a whole chunk
/// (Robot::kBlock = 256 samples, so a robot's block is one chunk: each output is written
/// in runs of a block).
inline constexpr std::size_t kSweepChunk = 256;
/// Values between the arrays of a slot: a chunk padded to an odd number of cache lines,
/// so the 19 arrays do not all fall in the same L1 set (as the containers pad theirs).
template <class T>
inline constexpr std::size_t kSweepSlotStride = ((kSweepChunk * sizeof(T) / 64) | 1) * 64 / sizeof(T);

/// Evaluates steps[0, count) for samples [begin, begin + n). slots holds 19 ·
/// kSweepSlotStride<T> values per slot the steps save into (a chunk of frames in rates
/// form);
/// pins[21·p + k] is component k of pinned scratch p, for samples begin… (n long).
template <class T>
using SweepFn = void (*)(const SweepStep<T>* steps, std::size_t count, std::size_t begin, std::size_t n, T* slots,
                         T* const* pins);

/// The sweep of backend I, defined by src/robot/sweep_kernels.cpp compiled for I.
template <class T, Isa I>
SweepFn<T> sweep_kernel();
/// Its poses-only form: the same steps with X a pose (no rate read, composed or
/// written): out, in and the pins are read and written in their first 7 arrays (the pose
/// layout), a slot holds 7 of its 19.
template <class T, Isa I>
SweepFn<T> sweep_poses_kernel();

/// One link of a Jacobian's chains (src/robot/robot.cpp plans them): the pose X of the
/// link relative to the top of the request (the lowest common ancestor of the frame and
/// the base), X = [tip >>] L >> B, B the previous step's X or the identity (kTop). Poses
/// only: a Jacobian needs no rates. A moving step also keeps, in its slot of the
/// per-register scratch, the point p_k and axis a_k of its joint in top coordinates:
///   p_k = r_B + R_B r_o (the joint frame's origin, on the axis), a_k = R_B R_o n.
template <class T>
struct JacobianStep {
    static constexpr int kPrevious = -1, kTop = -2;
    /// After this step X is the frame f (its origin p_f) or the base b (its rotation R_b).
    enum class Ends : unsigned char { none, frame, base };
    JointType kind = JointType::fixed;
    int base = kTop;
    Ends ends = Ends::none;
    bool has_tip = false;
    bool origin_identity = false;
    int slot = -1;  ///< where p_k, R_B are kept (moving steps), or -1
    /// As SweepStep's: the joint's constants, the coordinates' (position) arrays c[3k], or
    /// a floating joint's state (frame[layout::pos …], frame[layout::rot …]).
    T r[3] = {};
    T qo[4] = {1, 0, 0, 0};
    T qn[4] = {};
    T n[3] = {0, 0, 1};
    T u[3] = {1, 0, 0};
    T v[3] = {0, 1, 0};
    T mult = 1, off = 0;
    T tip_r[3] = {};
    T tip_q[4] = {1, 0, 0, 0};
    const T* c[9] = {};
    const T* frame[21] = {};
};

/// One contribution to a column of the Jacobian: the velocity coordinate moves the frame
/// f relative to the base b by w·(a × (p_f − p_k), a) (a rotation) or w·(a, 0) (a
/// translation), a = R_B axis (axis in the joint's parent's axes, R_B and p_k of the
/// step's slot: the parent in top coordinates and the moved joint frame's origin),
/// rotated into b's axes (R_bᵀ), w = ±multiplier (− on b's side). `add`: added to what an
/// earlier contribution wrote into the column (a mimic and its master on the path),
/// else stored.
template <class T>
struct JacobianColumn {
    int slot = 0;
    bool rotation = true;
    bool add = false;
    T w = 1;
    T axis[3] = {0, 0, 1};
    T* out[6] = {};  ///< rows (linear x, y, z, angular x, y, z), sample i at out[r][i]
};

/// The Jacobian of src/robot/robot.cpp for samples [begin, begin + n): steps[0, count),
/// then columns[0, n_cols). to_base: the base is not the top (rotate by R_bᵀ); at_top:
/// the frame is the top (p_f = 0). work: 12 · slots · 64 / sizeof(T) values.
template <class T>
struct JacobianRequest {
    const JacobianStep<T>* steps = nullptr;
    std::size_t count = 0;
    const JacobianColumn<T>* columns = nullptr;
    std::size_t n_cols = 0;
    bool to_base = false;
    T* work = nullptr;
};
template <class T>
using JacobianFn = void (*)(const JacobianRequest<T>& request, std::size_t begin, std::size_t n);

/// The Jacobian of backend I, defined by src/robot/sweep_kernels.cpp compiled for I.
template <class T, Isa I>
JacobianFn<T> jacobian_kernel();

}  // namespace tframe::detail
