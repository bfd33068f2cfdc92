// tests/trajectory_cli_test.cpp - `tframe trajectory` and `tframe deskew` as a user runs
// them (TFRAME_CLI): outputs against the library, exit codes, messages, and outputs
// that appear only when complete.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "tframe/ply.hpp"
#include "tframe/trajectory.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tframe;

const std::string kData = TFRAME_TRAJ_DATA_DIR;

using tframe::test::ToolRun;

ToolRun tool(const std::string& args, const std::string& prefix = "") {
    return tframe::test::run_command_line(prefix + std::string(TFRAME_CLI) + " " + args + " 2>&1");
}

class Dir {
public:
    Dir() : path_(fs::temp_directory_path() / ("tframe_traj_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++))) {
        fs::create_directories(path_);
    }
    ~Dir() { fs::remove_all(path_); }
    std::string operator/(const std::string& name) const { return (path_ / name).string(); }

private:
    static int& counter() {
        static int c = 0;
        return c;
    }
    fs::path path_;
};

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// `tframe trajectory ARGS --quiet` (stdout and stderr in one: the table, or the error).
ToolRun trajectory(const std::string& args) { return tool("trajectory " + args + " --quiet"); }
/// A run that cannot hang the suite: killed after 20 s (exit 124).
ToolRun tool_limited(const std::string& args) { return tool(args, "timeout 20 "); }
ToolRun deskew_cmd(const std::string& args) { return tool("deskew " + args); }

std::vector<std::vector<double>> read_csv(const std::string& path, std::string& header) {
    std::ifstream in(path);
    return tframe::test::csv_rows(in, header);
}

TEST(TrajectoryCli, EvaluatesAtTheTimesOfACsvFile) {
    Dir d;
    const std::string poses = kData + "/unix.tum";
    write_text(d / "at.csv", "t\n1700000000.123\n1700000001.5\r\n\n1700000003.25\n");
    for (const char* interp : {"linear", "cubic"}) {
        const ToolRun r = trajectory(poses + " --at " + (d / "at.csv") + " --interp " + interp + " --out " + (d / "out.csv"));
        ASSERT_EQ(r.code, 0) << r.output;
        std::string header;
        const auto rows = read_csv(d / "out.csv", header);
        EXPECT_EQ(header, "t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az,alphax,alphay,alphaz");
        ASSERT_EQ(rows.size(), 3u);
        const auto traj = Trajectory<double>::read_tum(poses, parse_interp(interp));
        for (const auto& row : rows) {
            ASSERT_EQ(row.size(), 20u);
            const MovingFrame<double> f = traj.at(row[0]);
            const Vec3<double> w = f.ang_vel_parent(), a = f.ang_acc_parent();
            const double want[20] = {row[0],      f.pos().x(), f.pos().y(), f.pos().z(), f.rot().w(),
                                     f.rot().x(), f.rot().y(), f.rot().z(), f.vel().x(), f.vel().y(),
                                     f.vel().z(), w.x(),       w.y(),       w.z(),       f.acc().x(),
                                     f.acc().y(), f.acc().z(), a.x(),       a.y(),       a.z()};
            for (std::size_t k = 0; k < 20; ++k)
                EXPECT_NEAR(row[k], want[k], 1e-9 * std::max(1.0, std::abs(want[k]))) << interp << " column " << k;
        }
    }
    // --float: the float trajectory, to stdout
    const ToolRun f = trajectory(poses + " --at " + (d / "at.csv") + " --float");
    ASSERT_EQ(f.code, 0) << f.output;
    EXPECT_EQ(f.output.rfind("t,px,", 0), 0u);
    EXPECT_EQ(std::count(f.output.begin(), f.output.end(), '\n'), 4);
}

/// What spreadsheets write: a UTF-8 byte-order mark before the header and CRLF line
/// ends; the times are read as written.
/// The times file: one column of any name, or the column --time-column names (default 't')
/// among several; a missing column, a first line that is a number: errors that say so.
TEST(TrajectoryCli, TheTimesColumnHasAnyNameOrIsChosenByName) {
    Dir d;
    const std::string poses = kData + "/two.tum";  // [10, 10.75]
    write_text(d / "t.csv", "t\n10.1\n10.5\n");
    write_text(d / "stamp.csv", "stamp\n10.1\n10.5\n");
    write_text(d / "wide.csv", "frame, when ,t\n1,10.1,0\n2,10.5,0\n");
    write_text(d / "wide_t.csv", "when,t\n0,10.1\n0,10.5\n");
    const ToolRun want = trajectory(poses + " --at " + (d / "t.csv"));
    ASSERT_EQ(want.code, 0) << want.output;
    EXPECT_EQ(trajectory(poses + " --at " + (d / "stamp.csv")).output, want.output);
    EXPECT_EQ(trajectory(poses + " --at " + (d / "wide.csv") + " --time-column when").output, want.output);
    EXPECT_EQ(trajectory(poses + " --at " + (d / "wide_t.csv")).output, want.output);
    const std::pair<std::string, std::string> bad[] = {
        {(d / "wide.csv") + " --time-column stamp", "wide.csv:1: no column 'stamp' in the header ('frame', 'when', 't')"},
        {(d / "wide_t.csv") + " --time-column x", "wide_t.csv:1: no column 'x' in the header ('when', 't')"},
        {(d / "stamp.csv") + " --time-column t", "stamp.csv:1: no column 't' in the header ('stamp')"},
    };
    for (const auto& [args, message] : bad) {
        const ToolRun r = trajectory(poses + " --at " + args);
        EXPECT_EQ(r.code, 1) << args;
        EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
    }
    write_text(d / "nocol.csv", "when,stamp\n1,10.1\n");
    ToolRun r = trajectory(poses + " --at " + (d / "nocol.csv"));
    EXPECT_NE(r.output.find("no column 't' in the header ('when', 'stamp'); choose one with --time-column NAME"),
              std::string::npos) << r.output;
    write_text(d / "ragged.csv", "when,t\n1,10.1\n10.5\n");
    r = trajectory(poses + " --at " + (d / "ragged.csv"));
    EXPECT_NE(r.output.find("ragged.csv:3: expected 2 values, got 1"), std::string::npos) << r.output;
}

/// --extrapolation as a trajectory file's edge says it (none: an error; clamp: the end
/// pose at rest; extend: the end segment continued); --threads and --chunk change nothing.
TEST(TrajectoryCli, ExtrapolationThreadsAndChunks) {
    Dir d;
    const std::string poses = kData + "/two.tum";  // [10, 10.75]
    write_text(d / "out.csv", "t\n9\n10.5\n11\n");
    const ToolRun none = trajectory(poses + " --at " + (d / "out.csv"));
    EXPECT_EQ(none.code, 1);
    EXPECT_NE(none.output.find("out.csv:2: time 9 is outside the trajectory's time range [10, 10.75]"), std::string::npos)
        << none.output;
    for (const char* how : {"clamp", "extend"}) {
        const ToolRun r = trajectory(poses + " --at " + (d / "out.csv") + " --extrapolation " + how);
        ASSERT_EQ(r.code, 0) << how << ": " << r.output;
        std::istringstream in(r.output);
        std::string header;
        const auto rows = tframe::test::csv_rows(in, header);
        ASSERT_EQ(rows.size(), 3u);
        const auto traj = Trajectory<double>::read_tum(poses, Interp::cubic,
                                                      std::string(how) == "clamp" ? Extrapolation::clamp : Extrapolation::extend);
        for (const auto& row : rows) {
            const MovingFrame<double> f = traj.at(row[0]);
            EXPECT_NEAR(row[1], f.pos().x(), 1e-12) << how << " " << row[0];
            EXPECT_NEAR(row[8], f.vel().x(), 1e-12) << how << " " << row[0];
        }
        if (std::string(how) == "clamp") {
            EXPECT_EQ(rows[2][8], 0.0);  // at rest
        }
    }
    write_text(d / "many.csv", [] {
        std::string t = "t\n";
        for (int i = 0; i <= 1000; ++i) t += std::to_string(10 + 0.75 * i / 1000) + "\n";
        return t;
    }());
    const ToolRun one = trajectory(poses + " --at " + (d / "many.csv") + " --threads 1");
    ASSERT_EQ(one.code, 0);
    EXPECT_EQ(trajectory(poses + " --at " + (d / "many.csv") + " --threads 2 --chunk 7").output, one.output);
    EXPECT_EQ(trajectory(poses + " --at " + (d / "many.csv") + " --chunk 1").output, one.output);
    EXPECT_EQ(trajectory(poses + " --at " + (d / "many.csv") + " --chunk 0").code, 2);
    EXPECT_EQ(trajectory(poses + " --at " + (d / "many.csv") + " --extrapolation far").code, 2);
}

TEST(TrajectoryCli, TimesWithAByteOrderMarkAndCrlfReadAsWritten) {
    Dir d;
    const std::string poses = kData + "/two.tum";
    write_text(d / "plain.csv", "t\n10\n10.3\n10.75\n");
    write_text(d / "excel.csv", "\xEF\xBB\xBFt\r\n10\r\n10.3\r\n10.75\r\n");
    const ToolRun a = trajectory(poses + " --at " + (d / "plain.csv"));
    const ToolRun b = trajectory(poses + " --at " + (d / "excel.csv"));
    ASSERT_EQ(a.code, 0) << a.output;
    ASSERT_EQ(b.code, 0) << b.output;
    EXPECT_EQ(a.output, b.output);
    EXPECT_EQ(std::count(b.output.begin(), b.output.end(), '\n'), 4);
}

TEST(TrajectoryCli, BadInputIsAnErrorAndLeavesTheOutputAlone) {
    Dir d;
    const std::string poses = kData + "/two.tum";
    write_text(d / "out.csv", "precious\n");
    write_text(d / "late.csv", "t\n10.1\n11\n");
    ToolRun r = trajectory(poses + " --at " + (d / "late.csv") + " --out " + (d / "out.csv"));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("late.csv:3: time 11 is outside the trajectory's time range [10, 10.75]"),
              std::string::npos)
        << r.output;
    // Times stream through in chunks: a bad time far down the file is named by its line,
    // and the output is still untouched.
    std::string many = "t\n";
    for (int i = 0; i < 40000; ++i) many += "10.5\n";
    write_text(d / "many.csv", many + "\n10.9\n");
    r = trajectory(poses + " --at " + (d / "many.csv") + " --out " + (d / "out.csv"));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("many.csv:40003: time 10.9 is outside the trajectory's time range [10, 10.75]"),
              std::string::npos)
        << r.output.substr(0, 300);
    EXPECT_EQ(read_text(d / "out.csv"), "precious\n");
    write_text(d / "nohead.csv", "10.1\n");
    r = trajectory(poses + " --at " + (d / "nohead.csv") + " --out " + (d / "out.csv"));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("nohead.csv:1: the first line '10.1' is not a header"), std::string::npos) << r.output;
    write_text(d / "word.csv", "t\n10.1\nsoon\n");
    r = trajectory(poses + " --at " + (d / "word.csv") + " --out " + (d / "out.csv"));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("word.csv:3: 'soon' is not a number"), std::string::npos) << r.output;
    write_text(d / "tiny.csv", "t\n10.1\n1e-400\n");
    r = trajectory(poses + " --at " + (d / "tiny.csv") + " --out " + (d / "out.csv"));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("tiny.csv:3: '1e-400' is not within the range of a double"), std::string::npos) << r.output;
    write_text(d / "short.tum", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
    write_text(d / "ok.csv", "t\n1.5\n");
    r = trajectory((d / "short.tum") + " --at " + (d / "ok.csv") + " --out " + (d / "out.csv"));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("short.tum:2: 7 values, expected 8"), std::string::npos) << r.output;
    write_text(d / "back.tum", "1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n");
    r = trajectory((d / "back.tum") + " --at " + (d / "ok.csv") + " --out " + (d / "out.csv"));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("back.tum:2: time 0.5 is not greater than the previous 1"), std::string::npos) << r.output;
    write_text(d / "one.tum", "1 0 0 0 0 0 0 1\n");
    r = trajectory((d / "one.tum") + " --at " + (d / "ok.csv") + " --out " + (d / "out.csv"));
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("1 poses; a trajectory needs at least 2"), std::string::npos) << r.output;
    EXPECT_EQ(read_text(d / "out.csv"), "precious\n");
    EXPECT_EQ(trajectory(poses + " --at " + (d / "ok.csv") + " --interp quintic").code, 2);
    EXPECT_EQ(trajectory(poses).code, 2);
}

// ---- deskew ----

/// A binary PLY scan: x, y, z float, normals, a time property of type TimeT, a color,
/// and a face element after the vertices.
template <class TimeT>
void write_scan(const std::string& path, const std::vector<Vec3<float>>& p, const std::vector<TimeT>& t,
                const char* time_name, ply::Format format = ply::Format::binary_little_endian) {
    ply::Cloud c;
    c.header.format = format;
    ply::Element v{"vertex", p.size(), {}};
    for (const char* n : {"x", "y", "z", "nx", "ny", "nz"}) v.properties.push_back({n, ply::Type::float32, false, ply::Type::uint8});
    v.properties.push_back({time_name, ply::type_of<TimeT>(), false, ply::Type::uint8});
    v.properties.push_back({"red", ply::Type::uint8, false, ply::Type::uint8});
    c.header.elements.push_back(v);
    c.header.elements.push_back({"face", 1, {{"vertex_indices", ply::Type::int32, true, ply::Type::uint8}}});
    ply::Chunk vc;
    vc.size = p.size();
    for (int k = 0; k < 6; ++k) vc.columns.push_back(ply::Column::of(ply::Type::float32));
    vc.columns.push_back(ply::Column::of(ply::type_of<TimeT>()));
    vc.columns.push_back(ply::Column::of(ply::Type::uint8));
    for (int k = 0; k < 3; ++k) {
        auto& xs = std::get<std::vector<float>>(vc.columns[std::size_t(k)].values);
        auto& ns = std::get<std::vector<float>>(vc.columns[std::size_t(k + 3)].values);
        for (std::size_t i = 0; i < p.size(); ++i) xs.push_back(p[i][k]), ns.push_back(k == 2 ? 1.0f : 0.0f);
    }
    std::get<std::vector<TimeT>>(vc.columns[6].values) = t;
    auto& red = std::get<std::vector<std::uint8_t>>(vc.columns[7].values);
    for (std::size_t i = 0; i < p.size(); ++i) red.push_back(std::uint8_t(i % 251));
    ply::Chunk fc;
    fc.size = 1;
    fc.columns.push_back(ply::Column::of(ply::Type::int32, true));
    fc.columns[0].offsets = {0, 3};
    std::get<std::vector<std::int32_t>>(fc.columns[0].values) = {0, 1, 2};
    c.elements = {vc, fc};
    ply::write_ply(path, c);
}

TEST(DeskewCli, MatchesTheLibraryAndKeepsEveryOtherProperty) {
    Dir d;
    const std::string poses = kData + "/unix.tum";
    const auto traj = Trajectory<float>::read_tum(poses, Interp::cubic);
    const std::size_t n = 30000;
    std::mt19937 rng(3);
    std::normal_distribution<float> g(0, 10);
    std::vector<Vec3<float>> p(n);
    std::vector<double> t_abs(n);
    std::vector<double> t_ms(n);
    for (std::size_t i = 0; i < n; ++i) {
        p[i] = Vec3<float>(g(rng), g(rng), g(rng));
        t_ms[i] = 1500.0 + 100.0 * double(i) / double(n);  // a 0.1 s sweep, in ms after an offset
        t_abs[i] = 1700000000.0 + t_ms[i] / 1e3;
    }
    write_scan<double>(d / "scan.ply", p, t_ms, "timestamp");
    const Frame<float> sb(Vec3<float>(0.1f, 0.2f, 0.3f), Quat<float>(0.9f, 0.1f, 0.2f, 0.3f));
    const std::string common = (d / "scan.ply") + " " + (d / "out.ply") + " --trajectory " + poses +
                               " --time-unit ms --time-offset 1700000000 --extrinsic-pos 0.1,0.2,0.3 --extrinsic-quat-wxyz " +
                               "0.9,0.1,0.2,0.3 --quiet --chunk 7000";
    const std::vector<Vec3<float>> in = p;
    const Points<float> pts(in);
    for (const std::string ref : {"mid", "start", "end", "1700000001.52", "world"}) {
        const ToolRun r = deskew_cmd(common + (ref == "world" ? std::string(" --out-frame world") : " --ref " + ref));
        ASSERT_EQ(r.code, 0) << r.output;
        const ply::Cloud out = ply::read_ply(d / "out.ply");
        ASSERT_EQ(out.elements.size(), 2u);
        ASSERT_EQ(out.elements[0].size, n);
        const double t_ref = ref == "mid" ? t_abs.front() + 0.5 * (t_abs.back() - t_abs.front())
                             : ref == "start" ? t_abs.front()
                             : ref == "end"   ? t_abs.back()
                                              : 1700000001.52;
        const Points<float> want = ref == "world" ? deskew_to_world(pts, t_abs, traj, sb) : deskew(pts, t_abs, traj, sb, t_ref);
        const auto& cols = out.elements[0].columns;
        for (std::size_t i = 0; i < n; i += 13)
            for (int k = 0; k < 3; ++k)
                ASSERT_NEAR(cols[std::size_t(k)].get(i), want.get(i)[k], 1e-3 * std::max(1.0, double(std::abs(want.get(i)[k]))))
                    << ref << " vertex " << i;
        // the time field and the color unchanged; the normals still unit; the face kept
        EXPECT_EQ(std::get<std::vector<double>>(cols[6].values), t_ms);
        EXPECT_EQ(cols[7].get(n - 1), double((n - 1) % 251));
        const double nn = cols[3].get(5) * cols[3].get(5) + cols[4].get(5) * cols[4].get(5) + cols[5].get(5) * cols[5].get(5);
        EXPECT_NEAR(nn, 1.0, 1e-5);
        EXPECT_EQ(out.elements[1].columns[0].items(0), (std::vector<double>{0, 1, 2}));
    }
}

TEST(DeskewCli, BadInputIsAnErrorNamingWhatAndWhere) {
    Dir d;
    const std::string poses = kData + "/two.tum";  // [10, 10.75]
    std::vector<Vec3<float>> p{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    write_scan<float>(d / "scan.ply", p, {10.1f, 10.2f, 10.3f}, "t");
    write_scan<float>(d / "late.ply", p, {10.1f, 12.5f, 10.3f}, "t");
    write_scan<float>(d / "when.ply", p, {10.1f, 10.2f, 10.3f}, "when");
    write_text(d / "out.ply", "precious\n");
    std::string out = " ";  // (built by append: GCC 12 -Wrestrict misfires on " " + string)
    out.append(d / "out.ply").append(" --trajectory ").append(poses);
    ToolRun r = deskew_cmd((d / "late.ply") + out);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("late.ply: vertex 1: time 12.5 s is outside the trajectory's time range [10, 10.75]"),
              std::string::npos)
        << r.output;
    r = deskew_cmd((d / "when.ply") + out);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("no time field (none of t, time, timestamp) in the vertex element; its properties: x, y, z, "
                            "nx, ny, nz, when, red"),
              std::string::npos)
        << r.output;
    r = deskew_cmd((d / "when.ply") + out + " --time-field stamp");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("no time field 'stamp'"), std::string::npos) << r.output;
    EXPECT_EQ(deskew_cmd((d / "when.ply") + out + " --time-field when --quiet").code, 0);
    write_text(d / "out.ply", "precious\n");
    // The time field is written back as it is: it cannot be a coordinate or a normal that turns.
    r = deskew_cmd((d / "when.ply") + out + " --time-field y");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("when.ply: the time field 'y' is a coordinate of the vertices, which deskew turns"),
              std::string::npos)
        << r.output;
    // Normals turn in the coordinates' type: float normals beside double coordinates say so.
    write_text(d / "mixed.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\n"
                                "property double z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                                "property double t\nend_header\n1 2 3 0 0 1 10.5\n");
    r = deskew_cmd((d / "mixed.ply") + out);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("mixed.ply: the vertex normals nx, ny, nz must be double, as x, y, z are"), std::string::npos)
        << r.output;
    r = deskew_cmd((d / "when.ply") + out + " --time-field nz");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("the time field 'nz' is a normal component of the vertices"), std::string::npos)
        << r.output;
    EXPECT_EQ(read_text(d / "out.ply"), "precious\n");
    r = deskew_cmd((d / "scan.ply") + out + " --ref 11");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("the reference time 11 s (--ref 11) is outside"), std::string::npos) << r.output;
    write_text(d / "one.tum", "1 0 0 0 0 0 0 1\n");
    r = deskew_cmd((d / "scan.ply") + " " + (d / "out.ply") + " --trajectory " + (d / "one.tum"));
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(read_text(d / "out.ply"), "precious\n");
    EXPECT_EQ(deskew_cmd((d / "scan.ply") + out + " --time-unit min").code, 2);
    EXPECT_EQ(deskew_cmd((d / "scan.ply") + out + " --out-frame world --ref mid").code, 2);
    EXPECT_EQ(deskew_cmd((d / "scan.ply") + out + " --to world").code, 2);
    EXPECT_EQ(deskew_cmd((d / "scan.ply") + " " + (d / "out.ply")).code, 2);
    EXPECT_EQ(read_text(d / "out.ply"), "precious\n");
}

/// The rules of transform (src/cli/vertex_checks.hpp): a point or normal that overflows
/// the coordinates' type, an infinite normal and an extrinsic beyond the type are errors
/// naming the vertex (or the extrinsic); a NaN point is a missing point and stays NaN.
TEST(DeskewCli, OverflowsAndInfiniteNormalsAreErrorsAndMissingPointsStayMissing) {
    Dir d;
    const std::string poses = kData + "/two.tum";  // [10, 10.75]
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                             "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                             "property double t\nend_header\n";
    write_text(d / "big.ply", head + "1 2 3 0 0 1 10.5\n3e38 3e38 3e38 0 0 1 10.5\n");
    write_text(d / "inf_normal.ply", head + "1 2 3 inf 0 0 10.5\n1 2 3 0 0 1 10.5\n");
    write_text(d / "big_normal.ply", head + "1 2 3 3e38 3e38 3e38 10.5\n1 2 3 0 0 1 10.5\n");
    write_text(d / "missing.ply", head + "nan 2 3 nan 0 1 10.5\n1 2 3 0 0 1 10.5\n");
    write_text(d / "out.ply", "precious\n");
    std::string out = " ";  // (built by append: GCC 12 -Wrestrict misfires on " " + string)
    out.append(d / "out.ply").append(" --trajectory ").append(poses).append(" --quiet --ascii");
    const auto fails = [&](const std::string& args, const std::string& message) {
        const ToolRun r = deskew_cmd(args);
        EXPECT_EQ(r.code, 1) << args << "\n" << r.output;
        EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
        EXPECT_EQ(read_text(d / "out.ply"), "precious\n") << args;
    };
    fails((d / "big.ply") + out + " --out-frame world", "big.ply: vertex 1: the deskewed point overflows float: (");
    fails((d / "inf_normal.ply") + out, "inf_normal.ply: vertex 0: (nx, ny, nz) = (inf, 0, 0) is infinite");
    fails((d / "big_normal.ply") + out + " --out-frame world", "big_normal.ply: vertex 0: the deskewed normal overflows float");
    fails((d / "missing.ply") + out + " --extrinsic-pos 1e39,0,0 --extrinsic-quat-wxyz 1,0,0,0",
          "the sensor's position in the body (9.9999999999999994e+38, 0, 0) overflows float");
    ASSERT_EQ(deskew_cmd((d / "missing.ply") + out).code, 0);
    const std::string text = read_text(d / "out.ply");
    EXPECT_NE(text.find("\nnan nan nan nan nan nan 10.5\n"), std::string::npos) << text;
}

/// A time in ms, µs or ns is the double nearest value / 10³ (10⁶, 10⁹) s: a scan whose
/// last point is taken at the last pose's time 0.009 s, written as 9 ms (or 9000 µs,
/// 9000000 ns), lies inside the trajectory (9 × 1e-3 is one step above 0.009).
TEST(DeskewCli, TimesInMsUsAndNsAreTheValueDividedByItsUnitsPerSecond) {
    Dir d;
    write_text(d / "short.tum", "0 0 0 0 0 0 0 1\n0.009 1 0 0 0 0 0 1\n");
    for (const auto& [unit, value] : {std::pair{"ms", "9"}, {"us", "9000"}, {"ns", "9000000"}}) {
        write_text(d / "scan.ply", std::string("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                               "property float y\nproperty float z\nproperty int t\nend_header\n1 0 0 ") +
                                       value + "\n");
        const ToolRun r = deskew_cmd((d / "scan.ply") + " " + (d / "out.ply") + " --trajectory " + (d / "short.tum") +
                                     " --time-unit " + unit + " --out-frame world --ascii --quiet");
        EXPECT_EQ(r.code, 0) << unit << ": " << r.output;
        EXPECT_NE(read_text(d / "out.ply").find("\n2 0 0 " + std::string(value) + "\n"), std::string::npos) << unit;
    }
}

/// A time field of an integer type, in each unit after an offset, and ascii and
/// big-endian scans: the points of the library's deskew at the times offset + value / (values per second).
TEST(DeskewCli, IntegerTimeFieldsInEveryUnitAndEveryPlyFormatGiveTheLibrarysPoints) {
    Dir d;
    const std::string poses = kData + "/two.tum";  // [10, 10.75]
    const auto traj = Trajectory<float>::read_tum(poses, Interp::cubic);
    std::mt19937 rng(11);
    std::normal_distribution<float> g(0, 5);
    const std::size_t n = 200;
    std::vector<Vec3<float>> p(n);
    for (auto& x : p) x = Vec3<float>(g(rng), g(rng), g(rng));
    const Points<float> pts(p);
    const auto check = [&](const std::string& scan, const std::string& unit, double offset,
                           const std::vector<double>& t) {
        const ToolRun r = deskew_cmd((d / scan) + " " + (d / "out.ply") + " --trajectory " + poses + " --time-unit " +
                                     unit + " --time-offset " + std::to_string(offset) + " --ref 10.3 --quiet");
        ASSERT_EQ(r.code, 0) << scan << ": " << r.output;
        const Points<float> want = deskew(pts, t, traj, Frame<float>(), 10.3);
        const ply::Cloud out = ply::read_ply(d / "out.ply");
        const auto& cols = out.elements[0].columns;
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t k = 0; k < 3; ++k)
                ASSERT_NEAR(cols[k].get(i), want.get(i)[Eigen::Index(k)],
                            2e-5 * std::max(1.0, std::abs(cols[k].get(i))))
                    << scan << " vertex " << i;
    };
    const auto times = [&](const auto& values, double per_second, double offset) {
        std::vector<double> t;
        for (const auto v : values) t.push_back(offset + double(v) / per_second);
        return t;
    };
    std::vector<std::uint8_t> u8(n);
    std::vector<std::int16_t> i16(n);
    std::vector<std::uint16_t> u16(n);
    std::vector<std::int32_t> i32(n);
    for (std::size_t i = 0; i < n; ++i) {
        u8[i] = std::uint8_t(i % 251);            // ms after 10.2 s
        i16[i] = std::int16_t(int(i * 3) - 300);  // ms around 10.4 s
        u16[i] = std::uint16_t(i * 327);          // µs after 10.1 s
        i32[i] = std::int32_t(i * 3'500'000);     // ns after 10 s
    }
    write_scan(d / "u8.ply", p, u8, "t");
    check("u8.ply", "ms", 10.2, times(u8, 1e3, 10.2));
    write_scan(d / "i16.ply", p, i16, "t");
    check("i16.ply", "ms", 10.4, times(i16, 1e3, 10.4));
    write_scan(d / "i32.ply", p, i32, "t");
    check("i32.ply", "ns", 10, times(i32, 1e9, 10));
    for (const ply::Format f :
         {ply::Format::binary_little_endian, ply::Format::binary_big_endian, ply::Format::ascii}) {
        write_scan(d / "u16.ply", p, u16, "time", f);
        check("u16.ply", "us", 10.1, times(u16, 1e6, 10.1));
    }
}

/// OUT.ply naming IN.ply: --ref mid reads the scan twice, then the output replaces it
/// (docs/robustness.md: as `sed -i` does); the result is the same as written elsewhere.
TEST(DeskewCli, AnOutputThatIsTheInputReplacesItByTheCompleteResult) {
    Dir d;
    std::vector<Vec3<float>> p;
    std::vector<double> t;
    for (int i = 0; i < 5000; ++i)
        p.emplace_back(float(i % 7), float(i % 11), 1.0f), t.push_back(10.0 + 0.75 * i / 5000);
    write_scan(d / "self.ply", p, t, "t");
    const std::string args = " --trajectory " + kData + "/two.tum --quiet --chunk 999";
    ASSERT_EQ(deskew_cmd((d / "self.ply") + " " + (d / "other.ply") + args).code, 0);
    ASSERT_EQ(deskew_cmd((d / "self.ply") + " " + (d / "self.ply") + args).code, 0);
    EXPECT_EQ(read_text(d / "self.ply"), read_text(d / "other.ply"));
}

/// Inputs that are not regular files are refused at once (docs/robustness.md): opening a
/// FIFO as the poses, the times or the chain file waited for a writer forever.
TEST(DeskewCli, TrajectoryTimesAndChainFilesThatAreNotRegularFilesAreRefusedAtOnce) {
    Dir d;
    const std::string fifo = d / "fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string poses = kData + "/two.tum", dir = d / "";
    write_text(d / "at.csv", "t\n10.5\n");
    write_scan<float>(d / "scan.ply", {{1, 2, 3}}, {10.5f}, "t");
    const std::string fifo_is = fifo + ": is not a regular file (a pipe, FIFO, socket or device), not a ";
    const std::pair<std::string, std::string> cases[] = {
        {"trajectory " + fifo + " --at " + (d / "at.csv"), fifo_is + "trajectory file"},
        {"trajectory " + poses + " --at " + fifo, fifo_is + "times file"},
        {"trajectory " + dir + " --at " + (d / "at.csv"), "is a directory, not a trajectory file"},
        {"trajectory " + poses + " --at /dev/zero", "/dev/zero: is not a regular file"},
        {"deskew " + (d / "scan.ply") + " " + (d / "out.ply") + " --trajectory " + fifo, fifo_is + "trajectory file"},
        {"deskew " + (d / "scan.ply") + " " + (d / "out.ply") + " --trajectory " + poses + " --chain " + fifo +
             " --frame a --base b",
         fifo_is + "chain file"}};
    for (const auto& [args, message] : cases) {
        const ToolRun r = tool_limited(args);
        EXPECT_EQ(r.code, 1) << args << "\n" << r.output;
        EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    }
    std::remove(fifo.c_str());
}

/// No points, no point times: whatever --ref says, there is nothing to turn, and the
/// output is the scan as it is (an occluded sensor's empty sweep is not an error).
TEST(DeskewCli, AScanWithoutPointsGivesTheEmptyScanWhateverTheReference) {
    Dir d;
    const std::string poses = kData + "/two.tum";
    write_scan<float>(d / "empty.ply", {}, {}, "t");
    for (const std::string how : {"", " --ref start", " --ref end", " --ref 10.5", " --out-frame world"}) {
        std::remove((d / "out.ply").c_str());
        const ToolRun r = deskew_cmd((d / "empty.ply") + " " + (d / "out.ply") + " --trajectory " + poses + how);
        ASSERT_EQ(r.code, 0) << how << ": " << r.output;
        EXPECT_EQ(ply::read_ply(d / "out.ply").elements[0].size, 0u) << how;
    }
}

TEST(DeskewCli, TheOutputFrameIsNamedOnceAndContradictionsAreUsageErrors) {
    Dir d;
    const std::string poses = kData + "/two.tum";  // [10, 10.75]
    write_scan<float>(d / "scan.ply", {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {10.1f, 10.2f, 10.3f}, "t");
    write_text(d / "rig.json", R"({"frames": [{"name": "lidar", "parent": "base", "pos": [0.1, 0.2, 0.3],
                                               "axis_angle_deg": [0, 0, 1, 30]}]})");
    const std::string chain = " --chain " + (d / "rig.json") + " --frame lidar";
    // The same extrinsic, 30° about z, said four ways.
    const std::string inline_rig = " --extrinsic-pos 0.1,0.2,0.3 --extrinsic-quat-wxyz 0.96592582628906831,0,0,0.25881904510252074";
    const std::string inline_xyzw = " --extrinsic-pos 0.1,0.2,0.3 --extrinsic-quat-xyzw 0,0,0.25881904510252074,0.96592582628906831";
    const std::string inline_rad = " --extrinsic-pos 0.1,0.2,0.3 --extrinsic-axis-angle-rad 0,0,1,0.52359877559829882";
    const std::string inline_deg = " --extrinsic-pos 0.1,0.2,0.3 --extrinsic-axis-angle-deg 0,0,1,30";
    const auto run = [&](const std::string& name, const std::string& options) {
        return deskew_cmd((d / "scan.ply") + " " + (d / name) + " --trajectory " + poses + " --quiet" + options);
    };
    const auto same = [&](const std::string& a, const std::string& b) {
        const ply::Cloud x = ply::read_ply(d / a), y = ply::read_ply(d / b);
        for (std::size_t k = 0; k < 3; ++k)
            for (std::size_t i = 0; i < 3; ++i)
                EXPECT_NEAR(x.elements[0].columns[k].get(i), y.elements[0].columns[k].get(i), 1e-6) << a << " " << b;
    };
    // World coordinates: --out-frame world; the extrinsic inline or from the chain (--base is the body).
    ASSERT_EQ(run("w1.ply", inline_rig + " --out-frame world").code, 0);
    ASSERT_EQ(run("w2.ply", inline_xyzw + " --out-frame world").code, 0);
    ASSERT_EQ(run("w3.ply", chain + " --base base --out-frame world").code, 0);
    ASSERT_EQ(run("w4.ply", inline_rad + " --out-frame world").code, 0);
    ASSERT_EQ(run("w5.ply", inline_deg + " --out-frame world").code, 0);
    for (const char* w : {"w2.ply", "w3.ply", "w4.ply", "w5.ply"}) same("w1.ply", w);
    // The sensor at t_ref (the default).
    ASSERT_EQ(run("s1.ply", inline_rig + " --out-frame sensor --ref start").code, 0);
    ASSERT_EQ(run("s2.ply", chain + " --base base --ref start").code, 0);
    same("s1.ply", "s2.ply");
    // Contradictions and the old spellings: exit 2, a message that says what to write, no output.
    const std::vector<std::pair<std::string, std::string>> bad = {
        {chain, "--chain (with --trajectory) needs --frame SENSOR and --base BODY"},
        {chain + " --base base --extrinsic-pos 1,0,0", "give either --chain or --extrinsic-pos"},
        {" --out-frame world --ref mid", "--ref picks the sensor frame's time"},
        {" --base base", "--frame and --base need --chain"},
        {" --out-frame up", "--out-frame: expected sensor or world, got 'up'"},
        {" --out-frame base", "along a trajectory, the output's frame is its world: --out-frame world"},
        {inline_rig + " --extrinsic-rpy 0,0,1", "give one rotation, not both --extrinsic-quat-wxyz and --extrinsic-rpy"},
        {" --to world", "--to is no longer an option: the frame it is relative to is --base NAME"},
        {" --body base", "--body is no longer an option: the frame the sensor is mounted on is --base NAME"},
        {" --from lidar", "--from is no longer an option: the frame looked up is --frame NAME"},
        {" --extrinsic-rot 1,0,0,0", "--extrinsic-rot is no longer an option: the quaternion's order is in its name: "
                                     "--extrinsic-quat-wxyz w,x,y,z or --extrinsic-quat-xyzw x,y,z,w"},
        {" --extrapolation far", "--extrapolation: expected none, clamp or extend, got 'far'"},
        {" --progress", "--quiet and --progress contradict each other"},
    };
    for (const auto& [options, message] : bad) {
        const ToolRun r = run("never.ply", options);
        EXPECT_EQ(r.code, 2) << options;
        EXPECT_NE(r.output.find(message), std::string::npos) << options << ": " << r.output;
        EXPECT_FALSE(std::filesystem::exists(d / "never.ply")) << options;
    }
}

}  // namespace
