// bench/pcl_peer.hpp - PCL as a peer, behind a plain class: PCL's heavy headers (and its
// Eigen settings) stay in bench/pcl_peer.cpp, built only when CMake finds PCL.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

namespace tframe::bench {

/// PCL's version, or "" when the benchmark was built without it.
std::string pcl_version();

/// What a PCL program does to transform a PCD file: pcl::io::loadPCDFile into a
/// pcl::PointCloud<pcl::PointXYZ>, pcl::transformPointCloud, pcl::io::savePCDFileBinary.
/// rt = {R row-major, t}. Throws without PCL, or when PCL cannot read or write.
void pcl_transform_pcd_file(const std::string& in, const std::string& out, const float* rt);

/// Two PCL clouds of n points (pcl::PointXYZ, and pcl::PointNormal when normals are
/// given), in and out, filled from SoA arrays; the transforms write out from in.
class PclClouds {
public:
    /// xyz: 3 arrays of n floats; normals: 3 arrays or nullptr. Throws without PCL.
    PclClouds(const float* const* xyz, const float* const* normals, std::size_t n);
    ~PclClouds();
    PclClouds(const PclClouds&) = delete;
    PclClouds& operator=(const PclClouds&) = delete;
    /// pcl::transformPointCloud(in, out, T), T from rt = {R row-major, t}.
    void transform(const float* rt);
    /// pcl::transformPointCloudWithNormals(in, out, T).
    void transform_with_normals(const float* rt);
    /// out's x of point i (so a test or a check can read the result).
    float out_x(std::size_t i) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace tframe::bench
