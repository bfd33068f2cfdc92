// src/robot/fill.hpp - the joint's frame J(θ, θ̇, θ̈) for n samples, in the moving-frame
// layout of the batches (detail/batch_kernels.hpp), on every ISA path. Plain pointers
// and PODs only: src/robot/fill_kernels.cpp is compiled once per entry of
// TFRAME_ISA_LIST with that entry's -m flags and must share no Eigen type with the rest
// (docs/batch.md, "Instruction sets").
#pragma once

#include <cstddef>

#include "tframe/isa.hpp"

namespace tframe::detail {

/// One joint: θ = mult·q + off (likewise θ̇ = mult·q̇, θ̈ = mult·q̈), origin {r, q_o},
/// unit axis n in the joint frame and R_o n in the parent.
template <class T>
struct JointFill {
    T r[3];
    T qo[4];  // w, x, y, z
    T axis[3];
    T axis_parent[3];
    T mult, off;
    bool prismatic;
    /// The revolute fill leaves pos, vel and acc alone (the caller wrote r_o, 0, 0 before).
    bool constants_there;
    /// J in rates form (Operand::rates, detail/batch_kernels.hpp), for a chain's operand:
    /// ω = θ̇ R_o n and α = θ̈ R_o n (J relative to its parent, in the parent's axes) in
    /// the first three components of rot_dt and rot_dtdt, instead of q̇ and q̈.
    bool rates = false;
};

/// Writes the 21 components of J for samples 0..n-1: revolute
///   J = {r_o, q_o ⊗ (cos θ/2, sin θ/2 n), 0, q̇ = ½ q ⊗ (0, θ̇ n), 0, q̈ = q ⊗ (−¼θ̇², ½θ̈ n)}
/// (ω = θ̇ n and α = θ̈ n local, the constructors' formulas of detail/kinematics.hpp), or
/// in rates form J = {r_o, q, 0, ω = θ̇ R_o n, 0, α = θ̈ R_o n} (R_o n = R n: the rotation
/// about n keeps n); prismatic J = {r_o + θ R_o n, q_o, θ̇ R_o n, 0, θ̈ R_o n, 0}.
template <class T>
using FillFn = void (*)(const JointFill<T>& j, const T* q, const T* qd, const T* qdd, std::size_t n, T* const* out);

/// The fill of instruction set I, defined by src/robot/fill_kernels.cpp compiled for I.
template <class T, Isa I>
FillFn<T> fill_kernel();

/// The fill of a path (the batch engine's active one, for the robots).
template <class T>
inline FillFn<T> fill_for(Isa isa) {
    switch (isa) {
#define TFRAME_ISA_FILL(name, lanes, check) \
    case Isa::name: return fill_kernel<T, Isa::name>();
        TFRAME_ISA_LIST(TFRAME_ISA_FILL)
#undef TFRAME_ISA_FILL
    }
    return fill_kernel<T, Isa::scalar>();
}

}  // namespace tframe::detail
