// src/robot/fill_avx512.cpp - the joint fill on AVX-512F (-mavx512f -mfma).
#include "src/robot/fill_simd.hpp"
TFRAME_DEFINE_FILL(fill_joint_avx512, xsimd::avx512f)
