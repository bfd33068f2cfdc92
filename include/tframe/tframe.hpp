// tframe/tframe.hpp - the umbrella header of the scalar T algebra.
//
//   #include <tframe/tframe.hpp>
//   tframe::MovingFrame<double> f21 = ..., f10 = ...;
//   auto f20 = f21 >> f10;            // χ_{2,(0)} = χ_{2,(1)} >> χ_{1,(0)}
//   auto p0 = p2 >> f21 >> f10;       // a point given in 2, expressed in 0
//
// Notation and conventions: docs/notation.md.
#pragma once

#include "tframe/approx.hpp"
#include "tframe/frame.hpp"
#include "tframe/moving_frame.hpp"
#include "tframe/moving_point.hpp"
#include "tframe/types.hpp"
