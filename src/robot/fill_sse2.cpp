// src/robot/fill_sse2.cpp - the joint fill on SSE2 (the baseline).
#include "src/robot/fill_simd.hpp"
TFRAME_DEFINE_FILL(fill_joint_sse2, xsimd::sse2)
