// tests/graph_cli_test.cpp - `tframe lookup`, `tframe transform --chain GRAPH --at T` and
// `tframe deskew --chain GRAPH` as a user runs them (TFRAME_CLI) on the demo's mobile
// manipulator (examples/data/manipulator.json): rows and points against the library's
// lookup, the file's default ends, --float, exit codes and messages.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/errors.hpp"
#include "tframe/frame_graph.hpp"
#include "tframe/ply.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tframe;

const std::string kGraph = TFRAME_DATA_DIR "/manipulator.json";
const std::string kTimes = TFRAME_DATA_DIR "/lidar_times.csv";

using tframe::test::ToolRun;

ToolRun tool(const std::string& args) {
    return tframe::test::run_command_line(std::string(TFRAME_CLI) + " " + args + " 2>&1");
}

std::vector<std::vector<double>> rows_of(const std::string& csv) {
    std::istringstream in(csv);
    std::string header;
    return tframe::test::csv_rows(in, header);
}

void expect_rows_match(const std::string& csv, const std::string& frame, const std::string& base, double tol) {
    ASSERT_EQ(csv.substr(0, csv.find('\n')),
              "t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az,alphax,alphay,alphaz");
    const auto rows = rows_of(csv);
    ASSERT_EQ(rows.size(), 10u);
    const auto g = FrameGraph<double>::load(kGraph);
    for (const auto& r : rows) {
        ASSERT_EQ(r.size(), 20u);
        const MovingFrame<double> f = g.lookup(frame, base, r[0]);
        const Vec3<double> w = f.ang_vel_parent(), a = f.ang_acc_parent();
        const double want[19] = {f.pos().x(), f.pos().y(), f.pos().z(), f.rot().w(), f.rot().x(), f.rot().y(),
                                 f.rot().z(), f.vel().x(), f.vel().y(), f.vel().z(), w.x(),       w.y(),
                                 w.z(),       f.acc().x(), f.acc().y(), f.acc().z(), a.x(),       a.y(),
                                 a.z()};
        for (std::size_t k = 0; k < 19; ++k)
            EXPECT_NEAR(r[k + 1], want[k], tol * (1 + std::abs(want[k]))) << k << " at " << r[0];
    }
}

TEST(LookupCli, RowsAreTheLibrarysLookupInTheBasesCoordinates) {
    const ToolRun r = tool("lookup " + kGraph + " --frame lidar --base world --at " + kTimes + " --quiet");
    ASSERT_EQ(r.code, 0) << r.output;
    expect_rows_match(r.output, "lidar", "world", 1e-15);
    const ToolRun d = tool("lookup " + kGraph + " --at " + kTimes + " --quiet");  // the file's "from" and "to"
    ASSERT_EQ(d.code, 0) << d.output;
    EXPECT_EQ(d.output, r.output);
    const ToolRun back = tool("lookup " + kGraph + " --frame world --base wrist_1_link --at " + kTimes + " --quiet");
    ASSERT_EQ(back.code, 0) << back.output;
    expect_rows_match(back.output, "world", "wrist_1_link", 1e-15);
    const ToolRun f = tool("lookup " + kGraph + " --frame lidar --base world --at " + kTimes + " --float" + " --quiet");
    ASSERT_EQ(f.code, 0) << f.output;
    expect_rows_match(f.output, "lidar", "world", 1e-4);
}

TEST(LookupCli, IntoAFile) {
    const std::string out = (fs::temp_directory_path() / ("tframe_lookup_" + std::to_string(::getpid()) + ".csv")).string();
    const ToolRun r = tool("lookup " + kGraph + " --at " + kTimes + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    std::ifstream in(out);
    std::stringstream s;
    s << in.rdbuf();
    fs::remove(out);
    expect_rows_match(s.str(), "lidar", "world", 1e-15);
}

TEST(LookupCli, ErrorsNameTheFileTheFrameAndTheLine) {
    ToolRun r = tool("lookup " + kGraph + " --frame camera --base world --at " + kTimes);
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.output, "tframe: " + kGraph + ": no frame 'camera' in the frame graph\n");
    r = tool("lookup " + kGraph + " --frame lidar");
    EXPECT_EQ(r.code, 2);
    EXPECT_CONTAINS(r.output, "tframe: lookup needs --at TIMES.csv\nusage:\n  tframe lookup GRAPH.json");
    r = tool("lookup --at " + kTimes);
    EXPECT_EQ(r.code, 2);
    EXPECT_CONTAINS(r.output, "lookup takes one frame graph file (JSON)");
    const std::string late = (fs::temp_directory_path() / ("tframe_late_" + std::to_string(::getpid()) + ".csv")).string();
    std::ofstream(late) << "t\n1\n10.5\n";
    r = tool("lookup " + kGraph + " --at " + late);
    fs::remove(late);
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.output, "tframe: " + late + ":3: time 10.5 is outside the time range of 'lidar' in 'world' [0, 10] (" +
                            kGraph + ")\n");
    r = tool("lookup " + std::string(TFRAME_DATA_DIR) + "/nope.json --at " + kTimes);
    EXPECT_EQ(r.code, 1);
    EXPECT_CONTAINS(r.output, "nope.json: cannot open the chain file");
}

/// A scratch folder, removed at the end.
struct Scratch {
    fs::path dir = fs::temp_directory_path() / ("tframe_graph_cli_" + std::to_string(::getpid()));
    Scratch() { fs::create_directories(dir); }
    ~Scratch() { fs::remove_all(dir); }
    std::string operator/(const std::string& name) const { return (dir / name).string(); }
};

/// Three points with normals and their own times, in double (ascii PLY).
const std::string kScan =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
    "property double nx\nproperty double ny\nproperty double nz\nproperty double t\nend_header\n"
    "1 0 0 0 0 1 0.5\n0 2 0 1 0 0 1.25\n0 0 3 0 1 0 2\n";
const double kScanTimes[3] = {0.5, 1.25, 2.0};
const Vec3<double> kPoints[3] = {{1, 0, 0}, {0, 2, 0}, {0, 0, 3}};
const Vec3<double> kNormals[3] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};

/// Column k (x, y, z, nx, ny, nz) of vertex i of a PLY file.
double vertex_value(const ply::Cloud& c, std::size_t i, std::size_t k) { return c.elements[0].columns[k].get(i); }

TEST(TransformCli, AFrameGraphIsLookedUpAtTheTimeGiven) {
    Scratch d;
    std::ofstream(d / "in.ply") << kScan;
    const ToolRun r = tool("transform " + (d / "in.ply") + " --out " + (d / "out.ply") + " --chain " + kGraph +
                           " --frame lidar --base world --at 1.5 --ascii");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_CONTAINS(r.output, "tframe: 3 vertices of " + (d / "in.ply") + " through chi_{lidar,(world)} at t = 1.5 s");
    const Frame<double> f = FrameGraph<double>::load(kGraph).lookup("lidar", "world", 1.5).frame();
    const ply::Cloud out = ply::read_ply(d / "out.ply");
    for (std::size_t i = 0; i < 3; ++i) {
        const Vec3<double> p = kPoints[i] >> f, n = f.rot() * kNormals[i];
        for (std::size_t k = 0; k < 3; ++k) {
            EXPECT_NEAR(vertex_value(out, i, k), p[int(k)], 1e-12) << i << " " << k;
            EXPECT_NEAR(vertex_value(out, i, k + 3), n[int(k)], 1e-12) << i << " " << k;
        }
    }
    // The file's "from" and "to"; another time, another cloud.
    ASSERT_EQ(tool("transform " + (d / "in.ply") + " " + (d / "same.ply") + " --chain " + kGraph +
                   " --at 1.5 --ascii --quiet").code, 0);
    EXPECT_EQ(ply::read_ply(d / "same.ply").elements[0].columns[0].get(0), vertex_value(out, 0, 0));
    // A static part of the graph needs no time; a moving one does.
    ASSERT_EQ(tool("transform " + (d / "in.ply") + " " + (d / "s.ply") + " --chain " + kGraph +
                   " --frame arm_mount --base base --quiet").code, 0);
    const ToolRun moving = tool("transform " + (d / "in.ply") + " " + (d / "m.ply") + " --chain " + kGraph + " --quiet");
    EXPECT_EQ(moving.code, 2);
    EXPECT_CONTAINS(moving.output, "the path from 'lidar' to 'world' moves (the ");
    EXPECT_CONTAINS(moving.output, "): give the time with --at SECONDS");
    const ToolRun late = tool("transform " + (d / "in.ply") + " " + (d / "l.ply") + " --chain " + kGraph + " --at 11");
    EXPECT_EQ(late.code, 1);
    EXPECT_CONTAINS(late.output, "(--at 11)");
    EXPECT_FALSE(fs::exists(d / "m.ply"));
    EXPECT_FALSE(fs::exists(d / "l.ply"));
}

TEST(DeskewCli, EveryPointThroughTheFrameGraphAtItsOwnTime) {
    Scratch d;
    std::ofstream(d / "in.ply") << kScan;
    const FrameGraph<double> g = FrameGraph<double>::load(kGraph);
    // In the base's coordinates: p_i >> χ_{lidar,(world)}(t_i).
    ToolRun r = tool("deskew " + (d / "in.ply") + " --out " + (d / "w.ply") + " --chain " + kGraph +
                     " --frame lidar --base world --out-frame base --ascii");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_CONTAINS(r.output, "tframe: 3 vertices of " + (d / "in.ply") + " deskewed through chi_{lidar,(world)} of ");
    ply::Cloud out = ply::read_ply(d / "w.ply");
    for (std::size_t i = 0; i < 3; ++i) {
        const Frame<double> f = g.lookup("lidar", "world", kScanTimes[i]).frame();
        const Vec3<double> p = kPoints[i] >> f, n = f.rot() * kNormals[i];
        for (std::size_t k = 0; k < 3; ++k) {
            EXPECT_NEAR(vertex_value(out, i, k), p[int(k)], 1e-12) << i << " " << k;
            EXPECT_NEAR(vertex_value(out, i, k + 3), n[int(k)], 1e-12) << i << " " << k;
        }
        EXPECT_EQ(out.elements[0].columns[6].get(i), kScanTimes[i]);  // the time field as it was
    }
    // In the sensor frame at t_ref: p_i >> χ(t_i) << χ(t_ref); the file's ends by default.
    r = tool("deskew " + (d / "in.ply") + " " + (d / "s.ply") + " --chain " + kGraph + " --ref 1 --ascii --quiet");
    ASSERT_EQ(r.code, 0) << r.output;
    out = ply::read_ply(d / "s.ply");
    const Frame<double> ref = g.lookup("lidar", "world", 1.0).frame();
    for (std::size_t i = 0; i < 3; ++i) {
        const Frame<double> f = g.lookup("lidar", "world", kScanTimes[i]).frame();
        const Vec3<double> p = kPoints[i] >> f >> !ref;
        for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(vertex_value(out, i, k), p[int(k)], 1e-12) << i << " " << k;
    }
    // Float points go through the float graph.
    std::string single = kScan;
    for (std::size_t at; (at = single.find("double x")) != std::string::npos || (at = single.find("double y")) != std::string::npos ||
                         (at = single.find("double z")) != std::string::npos ||
                         (at = single.find("double n")) != std::string::npos;)
        single.replace(at, 6, "float");
    std::ofstream(d / "f.ply") << single;
    ASSERT_EQ(tool("deskew " + (d / "f.ply") + " " + (d / "fo.ply") + " --chain " + kGraph +
                   " --out-frame base --ascii --quiet").code, 0);
    // Errors: what the graph gives each edge, a point outside the graph's times, the trajectory's options.
    const std::pair<std::string, std::string> bad[] = {
        {" --interp linear", "--interp needs --trajectory; a frame graph gives each edge its own"},
        {" --extrinsic-pos 1,0,0", "--extrinsic-* need --trajectory"},
        {" --out-frame world", "through a frame graph, the output's frame is --base: --out-frame base"},
        {" --frame camera", "no frame 'camera' in the frame graph"},
        {" --time-offset 9", "vertex 1: time 10.25 s is outside the time range of 'lidar' in 'world' [0, 10]"},
    };
    for (const auto& [options, message] : bad) {
        r = tool("deskew " + (d / "in.ply") + " " + (d / "never.ply") + " --chain " + kGraph + options);
        EXPECT_NE(r.code, 0) << options;
        EXPECT_CONTAINS(r.output, message);
        EXPECT_FALSE(fs::exists(d / "never.ply")) << options;
    }
}

}  // namespace
