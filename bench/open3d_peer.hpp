// bench/open3d_peer.hpp - Open3D as a peer, behind plain functions: its headers (and
// its Eigen settings) stay in bench/open3d_peer.cpp.
#pragma once

#include <string>

namespace tframe::bench {

/// Whether the benchmark was built with Open3D.
bool open3d_available();
/// Open3D's read + transform + write of a PLY point cloud (legacy geometry::PointCloud,
/// double), binary output: p' = R(q) p + t, q = (w, x, y, z).
void open3d_transform_file(const std::string& in, const std::string& out, const double t[3], const double q[4]);

}  // namespace tframe::bench
