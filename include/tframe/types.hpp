// tframe/types.hpp - the vector and quaternion types of the public API.
#pragma once

#include "tframe/abi.hpp"  // first: checks Eigen's settings against the library's

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tframe {

/// A 3-vector. Which frame it is measured from and expressed in is stated where it is
/// used (docs/notation.md).
template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

/// A quaternion, Hamilton convention, constructed w first: Quat<T>(w, x, y, z).
/// Note that Eigen's coeffs() are stored x, y, z, w.
template <class T>
using Quat = Eigen::Quaternion<T>;

/// A 3x3 matrix (the cached rotation matrix of a frame).
template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

/// Any Eigen 3-vector or 3-vector expression (p + dp, R * v, ...): the point operators
/// accept these as well as Vec3<T>.
template <class D>
concept Vec3Expression = D::RowsAtCompileTime == 3 && D::ColsAtCompileTime == 1;

}  // namespace tframe
