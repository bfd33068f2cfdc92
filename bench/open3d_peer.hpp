// bench/open3d_peer.hpp - Open3D as a peer, behind plain functions: its headers (and
// its Eigen settings) stay in bench/open3d_peer.cpp.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

namespace tframe::bench {

/// Whether the benchmark was built with Open3D.
bool open3d_available();
/// Open3D's read + transform + write of a PLY point cloud (legacy geometry::PointCloud,
/// double), binary output: p' = R(q) p + t, q = (w, x, y, z).
void open3d_transform_file(const std::string& in, const std::string& out, const double t[3], const double q[4]);
/// Open3D's version, or "" when the benchmark was built without it.
std::string open3d_version();

/// Open3D point clouds of n points in memory, filled from SoA arrays, transformed in
/// place (Open3D's Transform has no out-of-place form) with `threads` OpenMP threads:
/// - legacy geometry::PointCloud (std::vector<Eigen::Vector3d>, double), with normals
///   when given: Transform(4×4) maps each point as a homogeneous vector (and divides by
///   its w), and rotates the normals;
/// - tensor t::geometry::PointCloud, float32 positions ("positions" only).
class Open3dClouds {
public:
    /// xyz, normals: 3 arrays of n doubles (normals may be nullptr). Throws without Open3D.
    Open3dClouds(const double* const* xyz, const double* const* normals, std::size_t n);
    /// xyz: 3 arrays of n floats, for the tensor cloud.
    Open3dClouds(const float* const* xyz, std::size_t n);
    ~Open3dClouds();
    Open3dClouds(const Open3dClouds&) = delete;
    Open3dClouds& operator=(const Open3dClouds&) = delete;
    /// rt = {R row-major, t}: the legacy cloud's Transform (double).
    void transform_legacy(const double* rt, int threads);
    /// The tensor cloud's Transform with a float32 4×4 tensor.
    void transform_tensor(const float* rt, int threads);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace tframe::bench
