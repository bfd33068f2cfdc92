// tests/graph_cli_test.cpp - `tframe lookup` as a user runs it (TFRAME_CLI) on the demo's
// mobile manipulator (examples/data/manipulator.json): rows against the library's lookup,
// the file's default ends, --float, exit codes and messages.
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

}  // namespace
