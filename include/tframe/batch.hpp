// tframe/batch.hpp - structure-of-arrays batches of points, moving points, frames and
// moving frames, and the algebra's operators on them with broadcasting.
//
//   Points<float> cloud(n);                   // n points, one array per coordinate
//   Points<float> out = cloud >> f21 >> f10;  // frames folded first, one pass over the points
//   out = cloud << f;                         // writes into out's storage (no allocation)
//   cloud >>= f;                              // in place
//   MovingFrameBatch<double> l60 = l65 >> l54 >> l43;  // element-wise, one fused pass
//
// A single frame or point broadcasts against a batch; two batches combine element by
// element and must have the same size (std::invalid_argument naming both sizes, before
// anything is written). The frame notation is the scalar algebra's (docs/notation.md):
// element i of `a >> b` is a.get(i) >> b.get(i).
//
// This header is the one to include; its parts (tframe/batch/), each readable alone:
//   elements.hpp     one element read from / written to its component arrays
//   output_span.hpp  the aliasing rule of every operation that writes, and the errors
//   containers.hpp   SoaRef, Soa (owns its arrays), SoaView (user memory, writable or const)
//   interop.hpp      views on user memory and array-of-structs import / export
//   operand.hpp      one operand of a chain (Step) and its conversion for the kernels
//   fold.hpp         the folding rule: adjacent single frames become one
//   expr.hpp         a chain value (BatchExpr): its operands and the folded rigid tail
//   evaluate.hpp     evaluating a chain: the checks, then one kernel call
//   rigid_points.hpp the small chain of a cloud through single frames (RigidPointsExpr)
//   operators.hpp    >>, <<, !, >>=, <<= on batches: which operands, which chain
//   outer.hpp        every frame × every point
//   compare.hpp      approx_equal and first_mismatch for batches
#pragma once

#include "tframe/batch/compare.hpp"
#include "tframe/batch/containers.hpp"
#include "tframe/batch/elements.hpp"
#include "tframe/batch/evaluate.hpp"
#include "tframe/batch/expr.hpp"
#include "tframe/batch/fold.hpp"
#include "tframe/batch/interop.hpp"
#include "tframe/batch/operand.hpp"
#include "tframe/batch/operators.hpp"
#include "tframe/batch/outer.hpp"
#include "tframe/batch/output_span.hpp"
#include "tframe/batch/rigid_points.hpp"
#include "tframe/isa.hpp"
