// bench/open3d_peer.cpp - see open3d_peer.hpp. Compiled with TFRAME_BENCH_OPEN3D when
// CMake finds Open3D; otherwise the peer says it is absent.
#include "bench/open3d_peer.hpp"

#include <stdexcept>

#if TFRAME_BENCH_OPEN3D
#include <open3d/geometry/PointCloud.h>
#include <open3d/io/PointCloudIO.h>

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
#else
bool open3d_available() { return false; }
void open3d_transform_file(const std::string&, const std::string&, const double*, const double*) {
    throw std::runtime_error("Open3D was not found when the benchmark was built");
}
#endif

}  // namespace tframe::bench
