// tests/open3d_test.cpp - PCD against a second reader and writer, Open3D 0.16 (Debian
// libopen3d-dev): tframe's output in every DATA kind read by open3d::io::ReadPointCloud
// (points, normals, colours), the PCL-written fixtures read by both, and Open3D's own
// output read by tframe. Built only when Open3D is found (CI does not install it).
//
// Open3D's legacy PointCloud holds doubles: a float read from a binary file is exact in
// it, and from ascii text rounds to the float tframe reads, so points and normals compare
// exactly as floats; its colours are the packed rgb's bytes / 255.
#include <gtest/gtest.h>

#include <open3d/geometry/PointCloud.h>
#include <open3d/io/PointCloudIO.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "support/cloud.hpp"
#include "tframe/cloud.hpp"
#include "tframe/pcd.hpp"

namespace tframe::test {
namespace {

using cloud::Chunk;
using cloud::Cloud;
using cloud::Column;
using cloud::Header;
using cloud::Type;

const char* const kData[] = {"ascii", "binary", "binary_compressed"};

std::string data_file(const std::string& name) { return std::string(TFRAME_PCD_DATA_DIR) + "/" + name; }

/// Open3D's reading of path, NaN points kept (as tframe keeps them).
open3d::geometry::PointCloud open3d_read(const std::string& path) {
    open3d::geometry::PointCloud pc;
    open3d::io::ReadPointCloudOption option;
    option.remove_nan_points = false;
    option.remove_infinite_points = false;
    EXPECT_TRUE(open3d::io::ReadPointCloud(path, pc, option)) << path;
    return pc;
}

/// The same float, NaN matching NaN: every field compared is a float field, which Open3D
/// holds as a double (exact from binary; from ascii text it is strtod's double, which
/// rounds to the float tframe reads from the same text).
bool same(double open3d, double value) {
    return float(open3d) == float(value) || (std::isnan(open3d) && std::isnan(value));
}

/// Column `name` of a cloud's points, as doubles.
std::vector<double> column(const Cloud& c, const std::string& name) {
    const auto k = c.header.elements[0].find(name);
    EXPECT_TRUE(k.has_value()) << name;
    std::vector<double> v;
    if (!k) return v;
    const Column& col = c.elements[0].columns[*k];
    for (std::size_t i = 0; i < col.value_count(); ++i) v.push_back(col.get(i));
    return v;
}

class Open3d : public ScratchDirTest {
protected:
    Open3d() : ScratchDirTest("tframe_open3d_") {}
};

TEST_F(Open3d, ReadsWhatTframeWritesInEveryData) {
    // An organized 5 x 4 cloud: x y z, normals, a packed colour, an intensity, a padding
    // field; every fourth point is NaN (no return).
    const std::size_t w = 5, h = 4, n = w * h;
    Header hd;
    hd.format = cloud::Format::pcd;
    hd.comments = {"# .PCD v0.7 - Point Cloud Data file format"};
    cloud::Element e{"vertex", n, {}};
    for (const char* name : {"x", "y", "z", "normal_x", "normal_y", "normal_z", "rgb", "intensity"})
        e.properties.push_back({name, Type::float32, false, Type::uint8, 1});
    e.properties.push_back({"_", Type::uint8, false, Type::uint8, 4});
    hd.elements.push_back(e);
    hd.width = w;
    hd.height = h;
    std::mt19937 rng(28);
    std::uniform_real_distribution<float> u(-100, 100);
    Chunk c;
    c.size = n;
    for (const auto& p : e.properties) {
        Column col = Column::of(p.type);
        for (std::size_t i = 0; i < n * p.count; ++i) {
            if (p.name == "rgb") {
                const std::uint32_t rgb = std::uint32_t(rng() & 0xffffff);
                std::get<std::vector<float>>(col.values).push_back(std::bit_cast<float>(rgb));
            } else if (p.type == Type::uint8) {
                std::get<std::vector<std::uint8_t>>(col.values).push_back(std::uint8_t(i));
            } else {
                const bool missing = i % 4 == 3 && (p.name == "x" || p.name == "y" || p.name == "z");
                std::get<std::vector<float>>(col.values).push_back(missing ? std::nanf("") : u(rng));
            }
        }
        c.columns.push_back(std::move(col));
    }
    for (const char* data : kData) {
        SCOPED_TRACE(data);
        hd.encoding = data;
        cloud::write_cloud(path("t.pcd"), {hd, {c}});
        const auto pc = open3d_read(path("t.pcd"));
        ASSERT_EQ(pc.points_.size(), n);
        ASSERT_EQ(pc.normals_.size(), n);
        ASSERT_EQ(pc.colors_.size(), n);
        const auto& x = c.columns[0].as<float>();
        const auto& y = c.columns[1].as<float>();
        const auto& z = c.columns[2].as<float>();
        const auto& nx = c.columns[3].as<float>();
        const auto& nz = c.columns[5].as<float>();
        const auto& rgb = c.columns[6].as<float>();
        for (std::size_t i = 0; i < n; ++i) {
            EXPECT_TRUE(same(pc.points_[i].x(), x[i]) && same(pc.points_[i].y(), y[i]) && same(pc.points_[i].z(), z[i]))
                << i;
            EXPECT_TRUE(same(pc.normals_[i].x(), nx[i])) << i;
            EXPECT_TRUE(same(pc.normals_[i].z(), nz[i])) << i;
            const std::uint32_t bits = std::bit_cast<std::uint32_t>(rgb[i]);
            EXPECT_DOUBLE_EQ(pc.colors_[i].x(), double((bits >> 16) & 0xff) / 255.0) << i;
            EXPECT_DOUBLE_EQ(pc.colors_[i].z(), double(bits & 0xff) / 255.0) << i;
        }
    }
}

TEST(Open3dPcl, PclWrittenFilesReadTheSameByBoth) {
    for (const char* name : {"organized_binary.pcd", "organized_compressed.pcd", "organized_ascii.pcd",
                             "xyzrgb_binary.pcd", "xyzrgb_compressed.pcd"}) {
        SCOPED_TRACE(name);
        const Cloud t = cloud::read_cloud(data_file(name));
        const auto pc = open3d_read(data_file(name));
        const std::vector<double> x = column(t, "x"), y = column(t, "y"), z = column(t, "z");
        ASSERT_EQ(pc.points_.size(), x.size());
        for (std::size_t i = 0; i < x.size(); ++i)
            EXPECT_TRUE(same(pc.points_[i].x(), x[i]) && same(pc.points_[i].y(), y[i]) && same(pc.points_[i].z(), z[i]))
                << i;
        if (t.header.elements[0].find("normal_x")) {
            const std::vector<double> nx = column(t, "normal_x");
            ASSERT_EQ(pc.normals_.size(), nx.size());
            for (std::size_t i = 0; i < nx.size(); ++i) EXPECT_TRUE(same(pc.normals_[i].x(), nx[i])) << i;
        }
    }
}

TEST_F(Open3d, TframeReadsWhatOpen3dWritesInEveryData) {
    open3d::geometry::PointCloud pc;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-10, 10);
    for (int i = 0; i < 37; ++i) {
        pc.points_.emplace_back(u(rng), u(rng), u(rng));
        pc.normals_.emplace_back(u(rng), u(rng), u(rng));
    }
    using Option = open3d::io::WritePointCloudOption;
    for (const auto& [ascii, compressed, data] :
         {std::tuple{Option::IsAscii::Ascii, Option::Compressed::Uncompressed, "ascii"},
          std::tuple{Option::IsAscii::Binary, Option::Compressed::Uncompressed, "binary"},
          std::tuple{Option::IsAscii::Binary, Option::Compressed::Compressed, "binary_compressed"}}) {
        SCOPED_TRACE(data);
        Option option;
        option.write_ascii = ascii;
        option.compressed = compressed;
        ASSERT_TRUE(open3d::io::WritePointCloud(path("o.pcd"), pc, option));
        const Cloud t = cloud::read_cloud(path("o.pcd"));
        EXPECT_EQ(t.header.encoding, data);
        const std::vector<double> x = column(t, "x"), y = column(t, "y"), z = column(t, "z"), nx = column(t, "normal_x");
        ASSERT_EQ(x.size(), pc.points_.size());
        // Open3D writes its doubles as float fields (F4): each value within half a float
        // ulp (|v| < 10: 10 * 2^-24), a little more through its ascii text (%.10g).
        const bool is_float = t.header.elements[0].properties[0].type == Type::float32;
        EXPECT_TRUE(is_float);
        const double tol = 10 * 0x1p-23;
        for (std::size_t i = 0; i < x.size(); ++i) {
            const auto& p = pc.points_[i];
            EXPECT_NEAR(x[i], p.x(), tol) << i;
            EXPECT_NEAR(y[i], p.y(), tol) << i;
            EXPECT_NEAR(z[i], p.z(), tol) << i;
            EXPECT_NEAR(nx[i], pc.normals_[i].x(), tol) << i;
        }
    }
}

}  // namespace
}  // namespace tframe::test
