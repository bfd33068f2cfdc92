// bench/open3d_peer.cpp - see open3d_peer.hpp. Compiled with TFRAME_BENCH_OPEN3D when
// CMake finds Open3D; otherwise the peer says it is absent.
#include "bench/open3d_peer.hpp"

#include <stdexcept>

#if TFRAME_BENCH_OPEN3D
#include <open3d/geometry/PointCloud.h>
#include <omp.h>
#include <open3d/Open3DConfig.h>
#include <open3d/core/Tensor.h>
#include <open3d/io/PointCloudIO.h>
#include <open3d/t/geometry/PointCloud.h>

#include <Eigen/Geometry>
#endif

namespace tframe::bench {

#if TFRAME_BENCH_OPEN3D
bool open3d_available() { return true; }

void open3d_transform_file(const std::string& in, const std::string& out, const double t[3], const double q[4]) {
    open3d::geometry::PointCloud cloud;
    if (!open3d::io::ReadPointCloud(in, cloud)) throw std::runtime_error("Open3D cannot read " + in);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    m.topRightCorner<3, 1>() = Eigen::Vector3d(t[0], t[1], t[2]);
    cloud.Transform(m);
    open3d::io::WritePointCloudOption binary;
    binary.write_ascii = open3d::io::WritePointCloudOption::IsAscii::Binary;
    if (!open3d::io::WritePointCloud(out, cloud, binary)) throw std::runtime_error("Open3D cannot write " + out);
}

std::string open3d_version() { return OPEN3D_VERSION; }

struct Open3dClouds::Impl {
    open3d::geometry::PointCloud legacy;
    open3d::t::geometry::PointCloud tensor;
};

Open3dClouds::Open3dClouds(const double* const* xyz, const double* const* normals, std::size_t n) : impl_(new Impl) {
    auto& c = impl_->legacy;
    c.points_.resize(n);
    for (std::size_t i = 0; i < n; ++i) c.points_[i] = Eigen::Vector3d(xyz[0][i], xyz[1][i], xyz[2][i]);
    if (normals != nullptr) {
        c.normals_.resize(n);
        for (std::size_t i = 0; i < n; ++i) c.normals_[i] = Eigen::Vector3d(normals[0][i], normals[1][i], normals[2][i]);
    }
}

Open3dClouds::Open3dClouds(const float* const* xyz, std::size_t n) : impl_(new Impl) {
    open3d::core::Tensor p({std::int64_t(n), 3}, open3d::core::Float32);
    float* d = p.GetDataPtr<float>();
    for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) d[3 * i + std::size_t(k)] = xyz[k][i];
    impl_->tensor = open3d::t::geometry::PointCloud(p);
}
Open3dClouds::~Open3dClouds() = default;

void Open3dClouds::transform_legacy(const double* rt, int threads) {
    omp_set_num_threads(threads);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) m(a, b) = rt[3 * a + b];
        m(a, 3) = rt[9 + a];
    }
    impl_->legacy.Transform(m);
}

void Open3dClouds::transform_tensor(const float* rt, int threads) {
    omp_set_num_threads(threads);
    float m[16] = {rt[0], rt[1], rt[2], rt[9], rt[3], rt[4], rt[5], rt[10], rt[6], rt[7], rt[8], rt[11], 0, 0, 0, 1};
    impl_->tensor.Transform(open3d::core::Tensor(m, {4, 4}, open3d::core::Float32));
}
#else
bool open3d_available() { return false; }
void open3d_transform_file(const std::string&, const std::string&, const double*, const double*) {
    throw std::runtime_error("Open3D was not found when the benchmark was built");
}

std::string open3d_version() { return ""; }

struct Open3dClouds::Impl {};
Open3dClouds::Open3dClouds(const double* const*, const double* const*, std::size_t) {
    throw std::runtime_error("Open3D was not found when the benchmark was built (Debian libopen3d-dev)");
}
Open3dClouds::Open3dClouds(const float* const*, std::size_t) {
    throw std::runtime_error("Open3D was not found when the benchmark was built (Debian libopen3d-dev)");
}
Open3dClouds::~Open3dClouds() = default;
void Open3dClouds::transform_legacy(const double*, int) {}
void Open3dClouds::transform_tensor(const float*, int) {}
#endif

}  // namespace tframe::bench
