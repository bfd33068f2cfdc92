// bench/pcl_peer.cpp - see pcl_peer.hpp. Compiled with TFRAME_BENCH_PCL when CMake finds
// PCL; otherwise the peer says it is absent. Built with the baseline flags a Debian user's
// program gets (PCL's transforms then take their SSE2 path).
#include "bench/pcl_peer.hpp"

#include <stdexcept>

#if TFRAME_BENCH_PCL
#include <pcl/common/transforms.h>
#include <pcl/io/pcd_io.h>
#include <pcl/pcl_config.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#endif

namespace tframe::bench {

#if TFRAME_BENCH_PCL
std::string pcl_version() { return PCL_VERSION_PRETTY; }

struct PclClouds::Impl {
    pcl::PointCloud<pcl::PointXYZ> in, out;
    pcl::PointCloud<pcl::PointNormal> nin, nout;
};

namespace {
Eigen::Affine3f affine(const float* rt) {
    Eigen::Affine3f m = Eigen::Affine3f::Identity();
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) m.matrix()(a, b) = rt[3 * a + b];
        m.matrix()(a, 3) = rt[9 + a];
    }
    return m;
}
}  // namespace

PclClouds::PclClouds(const float* const* xyz, const float* const* normals, std::size_t n) : impl_(new Impl) {
    impl_->in.resize(n);
    for (std::size_t i = 0; i < n; ++i) impl_->in[i] = pcl::PointXYZ(xyz[0][i], xyz[1][i], xyz[2][i]);
    impl_->out = impl_->in;
    if (normals != nullptr) {
        impl_->nin.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            auto& p = impl_->nin[i];
            p.x = xyz[0][i], p.y = xyz[1][i], p.z = xyz[2][i];
            p.normal_x = normals[0][i], p.normal_y = normals[1][i], p.normal_z = normals[2][i];
            p.curvature = 0;
        }
        impl_->nout = impl_->nin;
    }
}
PclClouds::~PclClouds() = default;

void PclClouds::transform(const float* rt) { pcl::transformPointCloud(impl_->in, impl_->out, affine(rt)); }
void PclClouds::transform_with_normals(const float* rt) {
    pcl::transformPointCloudWithNormals(impl_->nin, impl_->nout, affine(rt));
}
float PclClouds::out_x(std::size_t i) const { return impl_->out[i].x; }

void pcl_transform_pcd_file(const std::string& in, const std::string& out, const float* rt) {
    pcl::PointCloud<pcl::PointXYZ> cloud, moved;
    if (pcl::io::loadPCDFile(in, cloud) != 0) throw std::runtime_error("PCL cannot read " + in);
    pcl::transformPointCloud(cloud, moved, affine(rt));
    if (pcl::io::savePCDFileBinary(out, moved) != 0) throw std::runtime_error("PCL cannot write " + out);
}
#else
std::string pcl_version() { return ""; }

struct PclClouds::Impl {};
PclClouds::PclClouds(const float* const*, const float* const*, std::size_t) {
    throw std::runtime_error("PCL was not found when the benchmark was built (Debian libpcl-dev)");
}
PclClouds::~PclClouds() = default;
void PclClouds::transform(const float*) {}
void PclClouds::transform_with_normals(const float*) {}
float PclClouds::out_x(std::size_t) const { return 0; }
void pcl_transform_pcd_file(const std::string&, const std::string&, const float*) {
    throw std::runtime_error("PCL was not found when the benchmark was built (Debian libpcl-dev)");
}
#endif

}  // namespace tframe::bench
