// src/robot/fill_avx2.cpp - the joint fill on AVX2 + FMA (-mavx2 -mfma).
#include "src/robot/fill_simd.hpp"
TFRAME_DEFINE_FILL(fill_joint_avx2, xsimd::fma3<xsimd::avx2>)
