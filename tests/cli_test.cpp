// The `tframe` command-line tool on real files: the bunny, generated large files, and a
// corpus of malformed files. Runs the installed binary's build-tree copy
// (TFRAME_CLI) and checks outputs and exit codes.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "tframe/ply.hpp"
#include "tframe/tframe.hpp"

namespace tframe::test {
namespace {

namespace fs = std::filesystem;

struct CliResult {
    int code;
    std::string output;  // stdout and stderr
};

CliResult cli(const std::string& args) {
    const std::string cmd = std::string(TFRAME_CLI) + " " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (p == nullptr) return {-1, "popen failed"};
    std::string out;
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    const int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        dir = fs::temp_directory_path() / ("tframe_cli_" + std::to_string(::getpid()) + "_" +
                                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir);
    }
    void TearDown() override { fs::remove_all(dir); }
    std::string path(const std::string& name) const { return (dir / name).string(); }
    void write(const std::string& name, const std::string& bytes) const {
        std::ofstream(path(name), std::ios::binary) << bytes;
    }
    static std::string bunny() { return std::string(TFRAME_DATA_DIR) + "/bunny.ply"; }
    fs::path dir;
};

TEST_F(Cli, InfoOnTheBunny) {
    const CliResult r = cli("info " + bunny());
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("PLY ascii"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("element vertex: 1839"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("element face: 3674"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("list uchar int vertex_indices"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("bounding box: x ["), std::string::npos) << r.output;
}

/// `tframe --version`, and `tframe CMD --help` for every command: its usage on stdout, exit 0
/// (it was "unknown option", exit 2); an unknown command's --help is still a usage error.
TEST_F(Cli, VersionAndEveryCommandsHelp) {
    const CliResult v = cli("--version 2>/dev/null");
    EXPECT_EQ(v.code, 0);
    EXPECT_EQ(v.output.rfind("tframe ", 0), 0u) << v.output;
    EXPECT_NE(v.output.find('.'), std::string::npos) << v.output;
    for (const std::string cmd : {"info", "transform", "fk", "trajectory", "deskew"}) {
        for (const std::string flag : {"--help", "-h"}) {
            const CliResult r = cli(cmd + " " + flag + " 2>/dev/null");  // stdout alone
            EXPECT_EQ(r.code, 0) << cmd << " " << flag << ": " << r.output;
            EXPECT_EQ(r.output.rfind("usage:\n  tframe " + cmd, 0), 0u) << r.output;
        }
    }
    const CliResult late = cli("transform a.ply b.ply --pos 1,2,3 --help 2>/dev/null");
    EXPECT_EQ(late.code, 0) << late.output;
    EXPECT_NE(late.output.find("--chain CHAIN.json"), std::string::npos) << late.output;
    const CliResult unknown = cli("nosuch --help");
    EXPECT_EQ(unknown.code, 2) << unknown.output;
    EXPECT_NE(unknown.output.find("unknown command 'nosuch'"), std::string::npos) << unknown.output;
}

/// info prints its report once the whole file has been read: a file with an error prints
/// the error alone; a report that cannot be written (a full device, a closed stdout) is an
/// error.
TEST_F(Cli, InfoPrintsNothingButTheErrorOfABadFileAndFailsWhenStdoutFails) {
    write("tail.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                      "property float z\nend_header\n1 2 3\n4 5 6\n");
    const CliResult bad = cli("info " + path("tail.ply"));
    EXPECT_EQ(bad.code, 1);
    EXPECT_EQ(bad.output.find("element vertex"), std::string::npos) << bad.output;
    EXPECT_NE(bad.output.find("data after the last element"), std::string::npos) << bad.output;
    // stderr to the pipe, stdout to where the test says.
    const auto info_to = [&](const std::string& stdout_to) {
        const std::string cmd = std::string(TFRAME_CLI) + " info " + bunny() + " 2>&1 " + stdout_to;
        FILE* p = popen(cmd.c_str(), "r");
        std::string out;
        char buf[4096];
        for (std::size_t n; p != nullptr && (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
        const int status = p == nullptr ? -1 : pclose(p);
        return CliResult{WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
    };
    for (const char* to : {">/dev/full", ">&-"}) {
        const CliResult r = info_to(to);
        EXPECT_EQ(r.code, 1) << to << ": " << r.output;
        EXPECT_NE(r.output.find("tframe: cannot write to stdout"), std::string::npos) << to << ": " << r.output;
    }
}

TEST_F(Cli, TransformKeepsFacesAndMovesEveryVertex) {
    const CliResult r = cli("transform " + bunny() + " " + path("out.ply") + " --pos 1,2,3 --quat-wxyz 0.5,0.5,0.5,0.5 --quiet");
    ASSERT_EQ(r.code, 0) << r.output;
    const auto in = ply::read_ply(bunny());
    const auto out = ply::read_ply(path("out.ply"));
    EXPECT_EQ(out.header.format, ply::Format::binary_little_endian);
    ASSERT_EQ(out.header.elements.size(), 2u);
    EXPECT_EQ(out.header.elements[0].count, 1839u);
    EXPECT_EQ(out.elements[1].columns[0].values, in.elements[1].columns[0].values);  // faces unchanged
    EXPECT_EQ(out.elements[1].columns[0].offsets, in.elements[1].columns[0].offsets);
    EXPECT_EQ(out.header.comments, in.header.comments);
    const Frame<double> f(Vec3<double>(1, 2, 3), Quat<double>(0.5, 0.5, 0.5, 0.5));
    for (std::size_t i = 0; i < 1839; i += 97) {
        const auto& c = in.elements[0].columns;
        const Vec3<double> want = Vec3<double>(c[0].get(i), c[1].get(i), c[2].get(i)) >> f;
        const auto& o = out.elements[0].columns;
        EXPECT_NEAR(o[0].get(i), want.x(), 1e-5) << i;
        EXPECT_NEAR(o[1].get(i), want.y(), 1e-5) << i;
        EXPECT_NEAR(o[2].get(i), want.z(), 1e-5) << i;
    }
}

TEST_F(Cli, AsciiOutputAndTheRoundTripBack) {
    ASSERT_EQ(cli("transform " + bunny() + " " + path("a.ply") + " --rpy 0.1,0.2,0.3 --pos 1,0,0 --ascii --quiet").code, 0);
    ASSERT_EQ(cli("transform " + path("a.ply") + " " + path("b.ply") + " --axis-angle-deg 0,0,1,0 --quiet").code, 0);
    const auto a = ply::read_ply(path("a.ply"));
    EXPECT_EQ(a.header.format, ply::Format::ascii);
    const auto b = ply::read_ply(path("b.ply"));
    // The identity keeps every float exactly (ascii holds the float's shortest decimal).
    for (std::size_t c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < a.elements[0].size; ++i)
            ASSERT_EQ(float(a.elements[0].columns[c].get(i)), float(b.elements[0].columns[c].get(i))) << c << ", " << i;
}

TEST_F(Cli, ChainFileResolvesAndIsChecked) {
    write("chain.json", R"({"frames": [
        {"name": "scanner", "parent": "tripod", "pos": [0, 0, 1]},
        {"name": "tripod", "parent": "world", "pos": [10, 0, 0], "axis_angle_deg": [0, 0, 1, 90]},
        {"name": "map", "parent": "earth"}]})");
    const CliResult ok = cli("transform " + bunny() + " " + path("w.ply") + " --chain " + path("chain.json") +
                       " --frame scanner --base world");
    ASSERT_EQ(ok.code, 0) << ok.output;
    EXPECT_NE(ok.output.find("chi_{scanner,(world)}"), std::string::npos) << ok.output;
    const auto in = ply::read_ply(bunny()), out = ply::read_ply(path("w.ply"));
    // scanner → tripod: +1 z; tripod → world: rotate 90° about z, then +10 x.
    const auto& c = in.elements[0].columns;
    const auto& o = out.elements[0].columns;
    EXPECT_NEAR(o[0].get(0), 10 - c[1].get(0), 1e-5);
    EXPECT_NEAR(o[1].get(0), c[0].get(0), 1e-5);
    EXPECT_NEAR(o[2].get(0), c[2].get(0) + 1, 1e-5);
    // The reverse direction goes through inverses.
    ASSERT_EQ(cli("transform " + path("w.ply") + " " + path("back.ply") + " --chain " + path("chain.json") +
                  " --frame world --base scanner --quiet")
                  .code,
              0);
    const auto back = ply::read_ply(path("back.ply"));
    EXPECT_NEAR(back.elements[0].columns[0].get(5), c[0].get(5), 1e-5);
    // A chain that does not connect names the break.
    const CliResult broken = cli("transform " + bunny() + " " + path("x.ply") + " --chain " + path("chain.json") +
                           " --frame scanner --base map");
    EXPECT_EQ(broken.code, 1);
    EXPECT_NE(broken.output.find("does not connect 'scanner' to 'map': 'scanner' leads up to 'world', 'map' leads "
                                 "up to 'earth'"),
              std::string::npos)
        << broken.output;
    EXPECT_FALSE(fs::exists(path("x.ply")));
    write("bad.json", R"({"frames": [{"name": "a", "parent": "b", "quat_wxyz": [0, 0, 0, 0]}]})");
    const CliResult zero = cli("transform " + bunny() + " " + path("x.ply") + " --chain " + path("bad.json") + " --frame a --base b");
    EXPECT_EQ(zero.code, 1);
    EXPECT_NE(zero.output.find("frames[0]: tframe::Frame: rotation quaternion (w, x, y, z) = (0, 0, 0, 0) is zero"),
              std::string::npos)
        << zero.output;
    write("syntax.json", R"({"frames": [ {"name": )");
    const CliResult syntax = cli("transform " + bunny() + " " + path("x.ply") + " --chain " + path("syntax.json"));
    EXPECT_EQ(syntax.code, 1);
    EXPECT_NE(syntax.output.find("syntax.json: byte offset"), std::string::npos) << syntax.output;
}

/// A binary little-endian cloud of n vertices (x, y, z float, an int tag) and no faces.
std::string binary_cloud(std::size_t n, bool big_endian = false) {
    std::ostringstream s;
    s << "ply\nformat " << (big_endian ? "binary_big_endian" : "binary_little_endian")
      << " 1.0\nelement vertex " << n << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property int tag\nend_header\n";
    for (std::size_t i = 0; i < n; ++i) {
        float v[3] = {float(i % 1000), float(i / 1000), 1.0f};
        std::int32_t tag = std::int32_t(i);
        unsigned char rec[16];
        std::memcpy(rec, v, 12);
        std::memcpy(rec + 12, &tag, 4);
        if (big_endian)
            for (int k = 0; k < 4; ++k) std::reverse(rec + 4 * k, rec + 4 * k + 4);
        s.write(reinterpret_cast<const char*>(rec), 16);
    }
    return s.str();
}

TEST_F(Cli, LargeFilesStreamInChunks) {
    const std::size_t n = 2'000'003;
    write("big.ply", binary_cloud(n));
    const CliResult r = cli("transform " + path("big.ply") + " " + path("big_out.ply") +
                      " --pos 0,0,5 --chunk 100000 --threads 2 --quiet");
    ASSERT_EQ(r.code, 0) << r.output;
    ply::PlyReader out(path("big_out.ply"));
    ASSERT_EQ(out.header().elements[0].count, n);
    ply::Chunk c;
    std::size_t seen = 0;
    while (out.current_element()) {
        out.read(c, 500'000);
        for (std::size_t i = 0; i < c.size; i += 9973) {
            const std::size_t k = seen + i;
            ASSERT_EQ(c.columns[0].get(i), double(k % 1000));
            ASSERT_EQ(c.columns[2].get(i), 6.0);
            ASSERT_EQ(c.columns[3].get(i), double(k));  // the tag survives
        }
        seen += c.size;
    }
    EXPECT_EQ(seen, n);
}

TEST_F(Cli, BigEndianInput) {
    write("be.ply", binary_cloud(1000, true));
    ASSERT_EQ(cli("transform " + path("be.ply") + " " + path("le.ply") + " --quiet").code, 0);
    const auto out = ply::read_ply(path("le.ply"));
    EXPECT_EQ(out.elements[0].columns[0].get(123), 123.0);
    EXPECT_EQ(out.elements[0].columns[3].get(999), 999.0);
}

struct Malformed {
    const char* name;
    std::string bytes;
    const char* message;  // must appear in the error
};

TEST_F(Cli, MalformedFilesAreErrorsThatSayWhereAndLoseNothing) {
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n";
    const std::vector<Malformed> corpus = {
        {"empty.ply", "", "line 1: expected 'ply' (empty file)"},
        {"magic.ply", "PLY\n", "line 1: expected 'ply', found 'PLY' (not a PLY file)"},
        {"format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "line 2: unknown format 'binary_middle_endian'"},
        {"version.ply", "ply\nformat ascii 2.0\nend_header\n", "line 2: unsupported PLY version '2.0'"},
        {"noformat.ply", "ply\nelement vertex 0\nend_header\n", "no 'format' line"},
        {"keyword.ply", "ply\nformat ascii 1.0\nelemnt vertex 3\nend_header\n", "line 3: unknown header keyword 'elemnt'"},
        {"type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n1\n",
         "line 4: unknown property type 'float128'"},
        {"count.ply", "ply\nformat ascii 1.0\nelement vertex lots\nend_header\n", "line 3: expected 'element <name> <count>'"},
        {"noend.ply", head, "expected 'end_header' before the end of the file"},
        {"number.ply", head + "end_header\n1 2 3\n4 five 6\n", "line 9: expected a float value, found 'five'"},
        {"short.ply", head + "end_header\n1 2 3\n4 5\n", "the header declares 2 'vertex' records"},
        {"truncated.ply", head + "end_header\n1 2 3\n4 5      \n", "line 9: the line ends where value 3 of record 1 of element 'vertex' was expected (one record per line)"},
        {"huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000000\nproperty float x\nend_header\n",
         "the header declares 4000000000000 'vertex' records of at least 4 bytes each, but only 0 bytes follow"},
        {"list.ply",
         "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty list uint int vertex_indices\nend_header\n" +
             std::string(12, '\0') + std::string("\xff\xff\xff\x7f", 4),
         "list 'vertex_indices' of record 0 of element 'face' claims 2147483647 items of 4 bytes, but only 0 bytes are left"},
        {"intrange.ply",
         head.substr(0, head.find("element")) +
             "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
             "property list uchar int v\nend_header\n0 0 0\n300 1 2\n",
         "line 11: expected a list length (uchar, not negative) for 'v', found '300'"},
    };
    write("existing.ply", "precious");
    for (const auto& m : corpus) {
        write(m.name, m.bytes);
        const CliResult r = cli("transform " + path(m.name) + " " + path("existing.ply") + " --quiet");
        EXPECT_EQ(r.code, 1) << m.name << ": " << r.output;
        EXPECT_NE(r.output.find(path(m.name)), std::string::npos) << m.name << " names the file: " << r.output;
        EXPECT_NE(r.output.find(m.message), std::string::npos) << m.name << ": " << r.output;
        std::ifstream kept(path("existing.ply"));
        std::string content((std::istreambuf_iterator<char>(kept)), std::istreambuf_iterator<char>());
        EXPECT_EQ(content, "precious") << m.name << " must not touch the output";
        EXPECT_FALSE(fs::exists(path("existing.ply.tmp"))) << m.name;
    }
}

TEST_F(Cli, UsageErrorsExitWithTwo) {
    EXPECT_EQ(cli("").code, 2);
    EXPECT_EQ(cli("frobnicate").code, 2);
    EXPECT_EQ(cli("transform " + bunny()).code, 2);
    const CliResult bad = cli("transform " + bunny() + " " + path("o.ply") + " --pos 1,2");
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.output.find("--pos: expected 3 comma-separated numbers, got '1,2'"), std::string::npos) << bad.output;
    const CliResult zero = cli("transform " + bunny() + " " + path("o.ply") + " --quat-wxyz 0,0,0,0");
    EXPECT_EQ(zero.code, 2);
    EXPECT_NE(zero.output.find("is zero"), std::string::npos) << zero.output;
    EXPECT_EQ(cli("transform " + bunny() + " " + path("o.ply") + " --wat 3").code, 2);
    EXPECT_EQ(cli("info " + path("missing.ply")).code, 1);
    EXPECT_EQ(cli("--help").code, 0);
}

TEST_F(Cli, ChainFileErrorsExitWithOneAndNameTheFrame) {
    write("chain.json", R"({"frames": [{"name": "a", "parent": "b"}]})");
    const auto run = [&](const std::string& file, const std::string& ends) {
        return cli("transform " + bunny() + " " + path("x.ply") + " --chain " + path(file) + " " + ends);
    };
    const CliResult same = run("chain.json", "--frame nosuch --base nosuch");  // was the identity
    EXPECT_EQ(same.code, 1);
    EXPECT_NE(same.output.find("chain.json: no frame 'nosuch' in the chain file"), std::string::npos) << same.output;
    const CliResult to = run("chain.json", "--frame a --base x");  // was "'x' leads up to 'x'"
    EXPECT_EQ(to.code, 1);
    EXPECT_NE(to.output.find("no frame 'x' in the chain file"), std::string::npos) << to.output;
    write("zero.json", R"({"frames": [{"name": "a", "parent": "b", "axis_angle_deg": [0, 0, 0, 90]}]})");
    const CliResult zero = run("zero.json", "--frame a --base b");  // was 2, the usage code
    EXPECT_EQ(zero.code, 1);
    EXPECT_NE(zero.output.find("zero.json: frames[0]: tframe::quat_from_axis_angle: rotation axis (0, 0, 0) is zero"),
              std::string::npos)
        << zero.output;
    write("deep.json", std::string(200000, '['));
    const CliResult deep = run("deep.json", "--frame a --base b");
    EXPECT_EQ(deep.code, 1);
    EXPECT_NE(deep.output.find("deep.json: byte offset 64: nesting deeper than 64 levels"), std::string::npos)
        << deep.output;
    write("far.json", R"({"frames": [{"name": "a", "parent": "b", "pos": [1e308, 0, 0]},
                                      {"name": "b", "parent": "c", "pos": [1e308, 0, 0]}]})");
    const CliResult far = run("far.json", "--frame a --base c");
    EXPECT_EQ(far.code, 1);
    EXPECT_NE(far.output.find("is not finite"), std::string::npos) << far.output;
    EXPECT_FALSE(fs::exists(path("x.ply")));
    // The inline axis is normalized robustly: 1e154·(1, 1, 1) is (1, 1, 1), not the identity.
    ASSERT_EQ(cli("transform " + bunny() + " " + path("h.ply") + " --axis-angle-deg 1e154,1e154,1e154,120 --quiet").code, 0);
    const auto in = ply::read_ply(bunny()), out = ply::read_ply(path("h.ply"));
    EXPECT_NEAR(out.elements[0].columns[1].get(0), in.elements[0].columns[0].get(0), 1e-6);  // x -> y
    EXPECT_NEAR(out.elements[0].columns[2].get(0), in.elements[0].columns[1].get(0), 1e-6);  // y -> z
}

// ---- the file rules of docs/robustness.md, one test per rule ----

std::string read_all(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

const std::string kAsciiHead = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n";

TEST_F(Cli, CoordinatesDeclaredAsListsAreAnErrorNotACrash) {
    write("x.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nproperty float y\nproperty float z\n"
                   "end_header\n1 1 2 3\n");
    const CliResult info = cli("info " + path("x.ply"));
    EXPECT_EQ(info.code, 0) << info.output;
    EXPECT_NE(info.output.find("no bounding box: the vertex property 'x' is a list"), std::string::npos) << info.output;
    const CliResult t = cli("transform " + path("x.ply") + " " + path("o.ply") + " --pos 1,0,0");
    EXPECT_EQ(t.code, 1) << t.output;
    EXPECT_NE(t.output.find("x.ply: nothing to transform: the vertex property 'x' is a list"), std::string::npos) << t.output;
    write("n.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                   "property float nx\nproperty float ny\nproperty list uchar float nz\nend_header\n1 2 3 0 0 1 1\n");
    EXPECT_EQ(cli("transform " + path("n.ply") + " " + path("o.ply") + " --quiet").code, 1);
    EXPECT_FALSE(fs::exists(path("o.ply")));
}

TEST_F(Cli, TheInputIsNeverTouchedWhateverTheOutputIsCalled) {
    write("s.ply.tmp", kAsciiHead + "1 2 3\n4 5 6\n");
    const std::string before = read_all(path("s.ply.tmp"));
    ASSERT_EQ(cli("transform " + path("s.ply.tmp") + " " + path("s.ply") + " --pos 1,0,0 --quiet").code, 0);
    EXPECT_EQ(read_all(path("s.ply.tmp")), before);
    // Input and output the same file: replaced by the complete result, as sed -i does.
    write("same.ply", kAsciiHead + "1 2 3\n4 5 6\n");
    ASSERT_EQ(cli("transform " + path("same.ply") + " " + path("same.ply") + " --pos 1,0,0 --ascii --quiet").code, 0);
    EXPECT_NE(read_all(path("same.ply")).find("2 2 3\n5 5 6\n"), std::string::npos) << read_all(path("same.ply"));
}

TEST_F(Cli, FilesNextToTheOutputAreNeverTouched) {
    write("in.ply", kAsciiHead + "1 2 3\n4 5 6\n");
    write("other", "precious");
    // An existing OUT.tmp, a symbolic link and a hard link there: none is written or removed.
    write("a.ply.tmp", "mine");
    fs::create_symlink(path("other"), path("b.ply.tmp"));
    fs::create_hard_link(path("other"), path("c.ply.tmp"));
    for (const char* out : {"a.ply", "b.ply", "c.ply"}) {
        ASSERT_EQ(cli("transform " + path("in.ply") + " " + path(out) + " --quiet").code, 0) << out;
        EXPECT_TRUE(fs::exists(path(out)));
    }
    EXPECT_EQ(read_all(path("a.ply.tmp")), "mine");
    EXPECT_TRUE(fs::is_symlink(path("b.ply.tmp")));
    EXPECT_EQ(read_all(path("other")), "precious");
    EXPECT_EQ(read_all(path("c.ply.tmp")), "precious");
    // A symbolic link at OUT is replaced by the file; its target is left alone.
    fs::create_symlink(path("other"), path("link.ply"));
    ASSERT_EQ(cli("transform " + path("in.ply") + " " + path("link.ply") + " --quiet").code, 0);
    EXPECT_FALSE(fs::is_symlink(path("link.ply")));
    EXPECT_EQ(read_all(path("other")), "precious");
    std::size_t entries = 0;
    for (const auto& e : fs::directory_iterator(dir)) entries += e.path().filename().string().find(".tframe-") == std::string::npos;
    EXPECT_EQ(entries, 9u);  // in, other, 3 tmp names, a, b, c, link: no temporary left
}

TEST_F(Cli, AnExistingOutputIsReplacedOnlyByACompleteOneAndKeepsItsMode) {
    write("in.ply", kAsciiHead + "1 2 3\n4 5 6\n");
    write("out.ply", "old");
    fs::permissions(path("out.ply"), fs::perms(0640));
    ASSERT_EQ(cli("transform " + path("in.ply") + " " + path("out.ply") + " --quiet").code, 0);
    EXPECT_EQ(fs::status(path("out.ply")).permissions() & fs::perms::all, fs::perms(0640));
    EXPECT_NE(read_all(path("out.ply")), "old");
    // A file that fails half-way leaves the old output as it was.
    write("out.ply", "old");
    write("bad.ply", kAsciiHead + "1 2 3\n4 5 x\n");
    EXPECT_EQ(cli("transform " + path("bad.ply") + " " + path("out.ply") + " --quiet").code, 1);
    EXPECT_EQ(read_all(path("out.ply")), "old");
}

TEST_F(Cli, OutputsThatAreNotRegularFilesAreRefused) {
    write("in.ply", kAsciiHead + "1 2 3\n4 5 6\n");
    fs::create_directory(path("d.ply"));
    const CliResult d = cli("transform " + path("in.ply") + " " + path("d.ply") + " --quiet");
    EXPECT_EQ(d.code, 1);
    EXPECT_NE(d.output.find("d.ply: is a directory"), std::string::npos) << d.output;
    ASSERT_EQ(::mkfifo(path("f.ply").c_str(), 0600), 0);
    const CliResult f = cli("transform " + path("in.ply") + " " + path("f.ply") + " --quiet");
    EXPECT_EQ(f.code, 1);
    EXPECT_NE(f.output.find("f.ply: exists and is not a regular file"), std::string::npos) << f.output;
    const CliResult m = cli("transform " + path("in.ply") + " " + path("no/such/dir/o.ply") + " --quiet");
    EXPECT_EQ(m.code, 1);
    EXPECT_NE(m.output.find("o.ply: cannot create a temporary file in its directory: No such file or directory"),
              std::string::npos)
        << m.output;
}

TEST_F(Cli, AnOutputNameAtTheFileSystemsLimitWorks) {
    write("in.ply", kAsciiHead + "1 2 3\n4 5 6\n");
    const std::string name = std::string(251, 'n') + ".ply";  // 255 bytes
    ASSERT_EQ(cli("transform " + path("in.ply") + " " + path(name) + " --quiet").code, 0);
    EXPECT_TRUE(fs::exists(path(name)));
}

TEST_F(Cli, InputsThatAreNotRegularFilesAreRefusedWithoutWaiting) {
    ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
    const CliResult f = cli("info " + path("fifo"));
    EXPECT_EQ(f.code, 1);
    EXPECT_NE(f.output.find("fifo: is not a regular file (a pipe, FIFO, socket or device)"), std::string::npos) << f.output;
    const CliResult d = cli("info " + dir.string());
    EXPECT_EQ(d.code, 1);
    EXPECT_NE(d.output.find("is a directory, not a PLY file"), std::string::npos) << d.output;
    EXPECT_EQ(cli("transform /dev/null " + path("o.ply")).code, 1);
    EXPECT_FALSE(fs::exists(path("o.ply")));
}

TEST_F(Cli, ResultsAPropertyCannotHoldAreErrorsNamingTheVertex) {
    write("u.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty uchar x\nproperty uchar y\nproperty uchar z\n"
                   "end_header\n1 1 1\n250 1 2\n");
    const CliResult u = cli("transform " + path("u.ply") + " " + path("o.ply") + " --pos 10,0,0");
    EXPECT_EQ(u.code, 1);
    EXPECT_NE(u.output.find("u.ply: vertex 1: the transformed x = 260 does not fit the property's type uchar (0 to 255)"),
              std::string::npos)
        << u.output;
    write("i.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nproperty int y\nproperty int z\nend_header\n1 2 3\n");
    const CliResult i = cli("transform " + path("i.ply") + " " + path("o.ply") + " --pos 1e10,0,0");
    EXPECT_EQ(i.code, 1);
    EXPECT_NE(i.output.find("vertex 0: the transformed x = 10000000001 does not fit"), std::string::npos) << i.output;
    EXPECT_FALSE(fs::exists(path("o.ply")));
    // Integers round to nearest and stay integers.
    ASSERT_EQ(cli("transform " + path("i.ply") + " " + path("o.ply") + " --pos 0.6,-0.6,0 --ascii --quiet").code, 0);
    EXPECT_NE(read_all(path("o.ply")).find("end_header\n2 1 3\n"), std::string::npos) << read_all(path("o.ply"));
    // A float result beyond float's range.
    write("f.ply", kAsciiHead + "3e38 0 0\n1 1 1\n");
    const CliResult f = cli("transform " + path("f.ply") + " " + path("o2.ply") + " --pos 1e38,0,0");
    EXPECT_EQ(f.code, 1);
    EXPECT_NE(f.output.find("vertex 0: the transformed point overflows float"), std::string::npos) << f.output;
}

TEST_F(Cli, MissingPointsPassAsNaNAndInfinitiesAreRefused) {
    write("nan.ply", kAsciiHead + "nan 1 2\n1 2 3\n");
    ASSERT_EQ(cli("transform " + path("nan.ply") + " " + path("o.ply") + " --pos 1,1,1 --ascii --quiet").code, 0);
    EXPECT_NE(read_all(path("o.ply")).find("end_header\nnan nan nan\n2 3 4\n"), std::string::npos) << read_all(path("o.ply"));
    write("inf.ply", kAsciiHead + "1 2 3\ninf 0 0\n");
    const CliResult r = cli("transform " + path("inf.ply") + " " + path("o2.ply") + " --quat-wxyz 0.5,0.5,0.5,0.5");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("vertex 1: (x, y, z) = (inf, 0, 0) is infinite"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(path("o2.ply")));
    write("big.ply", kAsciiHead + "1e39 0 0\n1 1 1\n");
    EXPECT_EQ(cli("transform " + path("big.ply") + " " + path("o3.ply")).code, 1);
}

TEST_F(Cli, LargeFiniteCoordinatesAreNeverMistakenForInfinities) {
    // |x| + |y| + |z| overflows float here; every component and every result is finite.
    write("big.ply", kAsciiHead + "3e38 3e38 3e38\nnan 0 0\n");
    for (const char* chunk : {"", " --chunk 1"})
        EXPECT_EQ(cli("transform " + path("big.ply") + " " + path("o.ply") + " --quiet" + chunk).code, 0) << chunk;
    write("b4.ply", kAsciiHead + "1e38 1e38 1e38\nnan 0 0\n");
    EXPECT_EQ(cli("transform " + path("b4.ply") + " " + path("o.ply") + " --pos 2.3e38,2.3e38,2.3e38 --quiet").code, 0);
}

TEST_F(Cli, AMissingPointCannotBeWrittenIntoIntegerCoordinates) {
    write("i1.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty uchar x\nproperty uchar y\nproperty float z\n"
                    "end_header\n250 0 1\n3 4 nan\n");
    const CliResult r = cli("transform " + path("i1.ply") + " " + path("o.ply") + " --pos 0.5,0,0");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("vertex 1: a missing point (a NaN coordinate) cannot be written: x is an integer property"),
              std::string::npos)
        << r.output;
}

TEST_F(Cli, AReplacedOutputKeepsItsOwnerAndGroup) {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root to give a file to another owner";
    write("in.ply", kAsciiHead + "1 2 3\n4 5 6\n");
    write("own.ply", "old");
    ASSERT_EQ(::chown(path("own.ply").c_str(), 65534, 65534), 0);
    ASSERT_EQ(cli("transform " + path("in.ply") + " " + path("own.ply") + " --quiet").code, 0);
    struct stat st;
    ASSERT_EQ(::stat(path("own.ply").c_str(), &st), 0);
    EXPECT_EQ(st.st_uid, 65534u);
    EXPECT_EQ(st.st_gid, 65534u);
}

TEST_F(Cli, DoubleOutputIsTheSameForEveryChunkSizeAndThreadCount) {
    std::ostringstream s;
    s << "ply\nformat binary_little_endian 1.0\nelement vertex 2000\nproperty double x\nproperty double y\n"
      << "property double z\nend_header\n";
    for (int i = 0; i < 2000; ++i) {
        const double v[3] = {std::sin(i) * 100, std::cos(i * 0.7) * 3, i * 1e-3};
        s.write(reinterpret_cast<const char*>(v), sizeof v);
    }
    write("d.ply", s.str());
    const std::string t = " --pos 0.1,0.2,0.3 --rpy 0.3,-1.1,2.9 --quiet";
    ASSERT_EQ(cli("transform " + path("d.ply") + " " + path("ref.ply") + t).code, 0);
    for (const char* opts : {" --chunk 7", " --chunk 1", " --chunk 13 --threads 2", " --threads 1", " --chunk 1999"}) {
        ASSERT_EQ(cli("transform " + path("d.ply") + " " + path("o.ply") + t + opts).code, 0) << opts;
        EXPECT_EQ(read_all(path("o.ply")), read_all(path("ref.ply"))) << opts;
    }
}

TEST_F(Cli, UntouchedPropertiesComeBackByteForByte) {
    std::ostringstream s;
    s << "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
      << "property float intensity\nproperty double t\nend_header\n";
    const std::uint32_t snan = 0x7f800001u;
    const std::uint64_t dnan = 0x7ff0000000000001ull;
    for (int i = 0; i < 2; ++i) {
        const float p[3] = {1, 2, 3};
        s.write(reinterpret_cast<const char*>(p), sizeof p);
        s.write(reinterpret_cast<const char*>(&snan), 4);
        s.write(reinterpret_cast<const char*>(&dnan), 8);
    }
    write("s.ply", s.str());
    ASSERT_EQ(cli("transform " + path("s.ply") + " " + path("o.ply") + " --pos 1,0,0 --quiet").code, 0);
    const std::string in = read_all(path("s.ply")), out = read_all(path("o.ply"));
    ASSERT_EQ(in.size(), out.size());
    const std::size_t data = in.find("end_header\n") + 11;
    for (std::size_t r = 0; r < 2; ++r) EXPECT_EQ(out.substr(data + r * 24 + 12, 12), in.substr(data + r * 24 + 12, 12)) << r;
}

TEST_F(Cli, OptionsAreStrict) {
    write("in.ply", kAsciiHead + "1 2 3\n4 5 6\n");
    const std::string t = "transform " + path("in.ply") + " " + path("o.ply");
    const CliResult twice = cli(t + " --pos 1,2,3 --pos 4,5,6");
    EXPECT_EQ(twice.code, 2);
    EXPECT_NE(twice.output.find("--pos is given twice"), std::string::npos) << twice.output;
    EXPECT_EQ(cli(t + " --quiet --quiet").code, 2);
    EXPECT_EQ(cli("info " + path("in.ply") + " --ascii").code, 2);
    const CliResult from = cli(t + " --frame a --base b");
    EXPECT_EQ(from.code, 2);
    EXPECT_NE(from.output.find("--frame and --base need --chain"), std::string::npos) << from.output;
    // Numbers as people write them.
    EXPECT_EQ(cli(t + " --pos +1,-2,0." + std::string(67, '0') + "1 --quiet").code, 0);
    EXPECT_EQ(cli(t + " --pos +-1,0,0").code, 2);
    EXPECT_EQ(cli(t + " --pos ++1,0,0").code, 2);
    EXPECT_EQ(cli(t + " --pos 1,,0").code, 2);
    // Counts are whole numbers in decimal digits, in their range.
    for (const char* bad : {"0", "1.5", "1e3", "-1", "+2", "", "2000"}) {
        const CliResult r = cli(t + " --threads '" + bad + "'");
        EXPECT_EQ(r.code, 2) << bad;
        EXPECT_NE(r.output.find(std::string("--threads: expected a whole number from 1 to 1024, got '") + bad + "'"),
                  std::string::npos)
            << r.output;
    }
    EXPECT_EQ(cli(t + " --threads 2 --chunk 7 --quiet").code, 0);
    // A word starting with '-' is an option, also with one dash.
    const CliResult dash = cli(t + " -x");
    EXPECT_EQ(dash.code, 2);
    EXPECT_NE(dash.output.find("unknown option '-x'"), std::string::npos) << dash.output;
}

/// A cloud of one vertex (x, y, z float, t double) whose header takes exactly
/// `header_bytes` bytes in format f (a comment of the right length).
tframe::ply::Cloud cloud_with_header_of(std::size_t header_bytes, tframe::ply::Format f) {
    using tframe::ply::Type;
    tframe::ply::Cloud c;
    c.header.format = f;
    c.header.elements.push_back(
        {"vertex", 1, {{"x", Type::float32}, {"y", Type::float32}, {"z", Type::float32}, {"t", Type::float64}}});
    c.header.comments.push_back("comment ");
    c.header.comments.back() += std::string(header_bytes - tframe::ply::header_text(c.header, "c").size(), 'c');
    tframe::ply::Chunk v;
    v.size = 1;
    for (float x : {1.0f, 2.0f, 3.0f}) {
        v.columns.push_back(tframe::ply::Column::of(Type::float32));
        std::get<std::vector<float>>(v.columns.back().values).push_back(x);
    }
    v.columns.push_back(tframe::ply::Column::of(Type::float64));
    std::get<std::vector<double>>(v.columns.back().values).push_back(0.5);
    c.elements.push_back(v);
    return c;
}

TEST_F(Cli, AnOutputHeaderTheReaderWouldRefuseIsAnErrorNamingTheInputAndNothingIsWritten) {
    // The output's header is the input's in the output's format: 15 bytes longer from
    // ascii to binary_little_endian ("format ascii 1.0" is shorter), 3 from big to little
    // endian. It is checked as it will be written, against the reader's 1 MiB, before
    // anything is written: an input that would give an unreadable output is an error
    // naming the input, for transform and deskew alike.
    using tframe::ply::Format;
    constexpr std::size_t MiB = tframe::ply::max_header_bytes;
    write("poses.tum", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n");
    const std::string commands[] = {"transform IN OUT --pos 1,2,3 --quiet",
                                    "deskew IN OUT --trajectory " + path("poses.tum") + " --quiet"};
    struct Case {
        std::size_t bytes;
        Format in;
        const char* flags;
        std::size_t written;  ///< the output's header, 0 if refused
    };
    const Case cases[] = {
        {MiB, Format::ascii, "", 0},                                   // 1048591 bytes as binary
        {MiB - 14, Format::ascii, "", 0},                              // 1048577
        {MiB - 15, Format::ascii, "", MiB},                            // exactly 1 MiB: fine
        {MiB, Format::ascii, "--ascii", MiB},                          // the same format line
        {MiB - 2, Format::binary_big_endian, "", 0},                   // 1048577
        {MiB - 3, Format::binary_big_endian, "", MiB},
        {MiB, Format::binary_little_endian, "", MiB},
        {MiB - 12, Format::binary_little_endian, "--ascii", MiB - 27},  // shorter
    };
    for (const std::string& command : commands) {
        for (const Case& c : cases) {
            fs::remove_all(dir);
            fs::create_directories(dir);
            write("poses.tum", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n");
            const tframe::ply::Cloud cloud = cloud_with_header_of(c.bytes, c.in);
            tframe::ply::write_ply(path("in.ply"), cloud);
            write("out.ply", "precious");
            ASSERT_EQ(cli("info " + path("in.ply")).code, 0) << "the input reads";
            std::string args = command;
            args.replace(args.find("IN"), 2, path("in.ply"));
            args.replace(args.find("OUT"), 3, path("out.ply"));
            const CliResult r = cli(args + " " + c.flags);
            const std::string what = args + " " + c.flags + " (header " + std::to_string(c.bytes) + " bytes, " +
                                     tframe::ply::format_name(c.in) + ")";
            std::vector<std::string> names;
            for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
            std::sort(names.begin(), names.end());
            EXPECT_EQ(names, (std::vector<std::string>{"in.ply", "out.ply", "poses.tum"})) << what;
            std::ifstream out(path("out.ply"), std::ios::binary);
            const std::string bytes((std::istreambuf_iterator<char>(out)), std::istreambuf_iterator<char>());
            if (c.written == 0) {
                EXPECT_EQ(r.code, 1) << what << ": " << r.output;
                const std::size_t grows = c.in == Format::ascii ? 15 : 3;
                EXPECT_EQ(r.output, "tframe: " + path("in.ply") + ": the header written as binary_little_endian would be " +
                                        std::to_string(c.bytes + grows) +
                                        " bytes, more than the 1048576 bytes (1 MiB) a PLY header may hold (its comments "
                                        "take " + std::to_string(cloud.header.comments[0].size() + 1) + " of them)\n")
                    << what;
                EXPECT_EQ(bytes, "precious") << what << ": the output is left alone";
            } else {
                EXPECT_EQ(r.code, 0) << what << ": " << r.output;
                const CliResult back = cli("info " + path("out.ply"));
                EXPECT_EQ(back.code, 0) << what << ": the output reads back: " << back.output;
                EXPECT_EQ(bytes.find("end_header\n") + 11, c.written) << what;
            }
        }
    }
}

TEST_F(Cli, AHeaderNameWithAControlByteIsRefusedByInfoAndTransformNamingTheInput) {
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
    write("ctl.ply", head + "element f\x01 0\nend_header\n1 2 3\n");
    write("ctlprop.ply", head + "property uchar re\x7f" "d\nend_header\n1 2 3 4\n");
    for (const auto& [file, message] :
         {std::pair<std::string, std::string>{"ctl.ply", "ctl.ply: line 7: the element name 'f\\x01' holds the control byte \\x01"},
          {"ctlprop.ply", "ctlprop.ply: line 7: element 'vertex': the property name 're\\x7fd' holds the control byte \\x7f"}}) {
        const CliResult info = cli("info " + path(file));
        EXPECT_EQ(info.code, 1);
        EXPECT_NE(info.output.find(message), std::string::npos) << info.output;
        const CliResult t = cli("transform " + path(file) + " " + path("out.ply") + " --quiet");
        EXPECT_EQ(t.code, 1);
        EXPECT_NE(t.output.find("tframe: " + path(file) + ": line 7: "), std::string::npos) << t.output;
        EXPECT_FALSE(fs::exists(path("out.ply")));
    }
}

TEST_F(Cli, MessagesCarryTheToolsPrefixOnce) {
    // The tool prints "tframe: " before every message; a message of the library quoted
    // in an option's error keeps neither its own "tframe: " nor its function's name.
    write("in.ply", kAsciiHead + "1 2 3\n4 5 6\n");
    write("poses.tum", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n");
    write("at.csv", "t\n0.5\n");
    const std::string in = path("in.ply") + " " + path("o.ply") + " ";
    const std::string deskew = "deskew " + in + "--trajectory " + path("poses.tum") + " ";
    const std::pair<std::string, std::string> runs[] = {
        {deskew + "--interp quintic", "tframe: --interp: unknown interpolation 'quintic' (expected linear or cubic)"},
        {"trajectory " + path("poses.tum") + " --at " + path("at.csv") + " --interp quintic",
         "tframe: --interp: unknown interpolation 'quintic' (expected linear or cubic)"},
        {"transform " + in + "--quat-wxyz 0,0,0,0", "tframe: --quat-wxyz: rotation quaternion (w, x, y, z) = (0, 0, 0, 0) is zero"},
        {"transform " + in + "--quat-xyzw 0,0,0,0", "tframe: --quat-xyzw: rotation quaternion (w, x, y, z) = (0, 0, 0, 0) is zero"},
        {"transform " + in + "--axis-angle-deg 0,0,0,90", "tframe: --axis-angle-deg: rotation axis (0, 0, 0) is zero"},
        {"transform " + in + "--axis-angle-rad 0,0,0,1", "tframe: --axis-angle-rad: rotation axis (0, 0, 0) is zero"},
        {deskew + "--extrinsic-quat-wxyz 0,0,0,0",
         "tframe: --extrinsic-quat-wxyz: rotation quaternion (w, x, y, z) = (0, 0, 0, 0) is zero"},
    };
    for (const auto& [args, first_line] : runs) {
        const CliResult r = cli(args);
        EXPECT_EQ(r.code, 2) << args;
        const std::string line = r.output.substr(0, r.output.find('\n'));
        EXPECT_EQ(line.rfind(first_line, 0), 0u) << args << "\n" << r.output;
        EXPECT_EQ(line.find("tframe", 1), std::string::npos) << args << ": " << line;
    }
    EXPECT_FALSE(fs::exists(path("o.ply")));
}

/// Units and quaternion orders said by name: the same rotation four ways gives the same
/// cloud; the old spellings (which said neither) are usage errors naming the new ones.
TEST_F(Cli, RotationsSayTheirOrderAndTheirUnit) {
    write("in.ply", kAsciiHead + "1 2 3\n4 5 6\n");
    const auto run = [&](const std::string& out, const std::string& rotation) {
        const CliResult r = cli("transform " + path("in.ply") + " " + path(out) + " --pos 1,2,3 " + rotation + " --ascii --quiet");
        EXPECT_EQ(r.code, 0) << rotation << ": " << r.output;
        return ply::read_ply(path(out));
    };
    // 90° about z: w, x, y, z = (√½, 0, 0, √½); x, y, z, w = (0, 0, √½, √½).
    const ply::Cloud a = run("a.ply", "--quat-wxyz 0.70710678118654757,0,0,0.70710678118654757");
    const ply::Cloud b = run("b.ply", "--quat-xyzw 0,0,0.70710678118654757,0.70710678118654757");
    const ply::Cloud c = run("c.ply", "--axis-angle-rad 0,0,1,1.5707963267948966");
    const ply::Cloud d = run("d.ply", "--axis-angle-deg 0,0,1,90");
    const ply::Cloud e = run("e.ply", "--rpy 0,0,1.5707963267948966");
    for (const ply::Cloud* x : {&b, &c, &d, &e})
        for (std::size_t k = 0; k < 3; ++k)
            for (std::size_t i = 0; i < 2; ++i)
                EXPECT_NEAR(x->elements[0].columns[k].get(i), a.elements[0].columns[k].get(i), 1e-6) << k << " " << i;
    EXPECT_NEAR(a.elements[0].columns[0].get(0), 1 - 2, 1e-6);  // (1, 2, 3) turned: (-2, 1, 3), then + (1, 2, 3)
    EXPECT_NEAR(a.elements[0].columns[1].get(0), 2 + 1, 1e-6);
    const std::pair<std::string, std::string> old[] = {
        {"--rot 1,0,0,0", "tframe: --rot is no longer an option: the quaternion's order is in its name: --quat-wxyz "
                          "w,x,y,z or --quat-xyzw x,y,z,w"},
        {"--axis-angle 0,0,1,90", "tframe: --axis-angle is no longer an option: the angle's unit is in its name: "
                                  "--axis-angle-deg x,y,z,degrees or --axis-angle-rad x,y,z,radians"},
        {"--quat 1,0,0,0", "tframe: --quat is no longer an option"},
        {"--chain c.json --from a --to b", "tframe: --from is no longer an option: the frame looked up is --frame NAME"},
        {"--chain c.json --frame a --to b", "tframe: --to is no longer an option: the frame it is relative to is --base NAME"},
        {"--quat-wxyz 1,0,0,0 --rpy 0,0,1", "tframe: give one rotation, not both --quat-wxyz and --rpy"},
        {"--quat-xyzw 1,0,0", "tframe: --quat-xyzw: expected 4 comma-separated numbers, got '1,0,0'"},
        {"--bogus 1", "tframe: unknown option '--bogus' (transform --help lists its options)"},
    };
    for (const auto& [args, message] : old) {
        const CliResult r = cli("transform " + path("in.ply") + " " + path("never.ply") + " " + args);
        EXPECT_EQ(r.code, 2) << args;
        EXPECT_EQ(r.output.rfind(message, 0), 0u) << args << "\n" << r.output;
        EXPECT_FALSE(fs::exists(path("never.ply"))) << args;
    }
}

/// One vocabulary: every command's --help lists the shared options it takes, in the same
/// words; the output is --out everywhere (IN OUT still works for clouds, not both).
TEST_F(Cli, EveryCommandSpeaksTheSameOptions) {
    for (const char* cmd : {"transform", "fk", "trajectory", "lookup", "deskew"}) {
        const CliResult h = cli(std::string(cmd) + " --help");
        ASSERT_EQ(h.code, 0) << cmd;
        for (const char* option : {"--out ", "--threads N", "--chunk N", "--quiet ", "--progress "})
            EXPECT_NE(h.output.find("\n  " + std::string(option)), std::string::npos) << cmd << " " << option << "\n" << h.output;
        EXPECT_NE(h.output.find("  --quiet                       no progress bar and no summary line on stderr\n"),
                  std::string::npos) << cmd;
    }
    for (const char* cmd : {"transform", "fk", "lookup", "deskew"})
        EXPECT_NE(cli(std::string(cmd) + " --help").output.find("\n  --base "), std::string::npos) << cmd;
    for (const char* cmd : {"trajectory", "deskew"})
        EXPECT_NE(cli(std::string(cmd) + " --help").output.find("\n  --extrapolation none|clamp|extend"), std::string::npos) << cmd;
    write("in.ply", kAsciiHead + "1 2 3\n4 5 6\n");
    const std::string in = path("in.ply");
    ASSERT_EQ(cli("transform " + in + " --out " + path("a.ply") + " --pos 1,0,0 --quiet").code, 0);
    ASSERT_EQ(cli("transform " + in + " " + path("b.ply") + " --pos 1,0,0 --quiet").code, 0);
    EXPECT_EQ(ply::read_ply(path("a.ply")).elements[0].columns[0].get(1), 5.0);
    EXPECT_EQ(ply::read_ply(path("b.ply")).elements[0].columns[0].get(1), 5.0);
    const CliResult twice = cli("transform " + in + " " + path("c.ply") + " --out " + path("d.ply") + " --pos 1,0,0");
    EXPECT_EQ(twice.code, 2);
    EXPECT_NE(twice.output.find("transform: the output is given twice"), std::string::npos) << twice.output;
    EXPECT_FALSE(fs::exists(path("c.ply")) || fs::exists(path("d.ply")));
}

/// Every command ends with one summary line on stderr, "tframe: N things of IN ... -> OUT"
/// (none with --quiet); --progress draws the bar even when stderr is not a terminal.
TEST_F(Cli, EveryCommandPrintsOneSummaryLineAndProgressOnRequest) {
    const std::string data = TFRAME_DATA_DIR;
    write("in.ply", kAsciiHead + "1 2 3\n4 5 6\n");
    write("poses.tum", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n");
    write("at.csv", "time\n0.25\n0.5\n");
    write("scan.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
                      "property double t\nend_header\n1 2 3 0.25\n4 5 6 0.75\n");
    write("joints.csv", "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint\n"
                        "0,0,0,0,0,0\n0.1,0.2,0.3,0.4,0.5,0.6\n");
    const std::pair<std::string, std::string> runs[] = {
        {"transform " + path("in.ply") + " " + path("o.ply") + " --pos 1,0,0",
         "tframe: 2 vertices of " + path("in.ply") + " through the inline frame (PLY binary_little_endian) -> " + path("o.ply")},
        {"fk " + data + "/ur5.urdf --joints " + path("joints.csv") + " --frame tool0 --out " + path("fk.csv"),
         "tframe: 2 rows of " + path("joints.csv") + " through " + data + "/ur5.urdf: tool0 in 'base_link' (double) -> " +
             path("fk.csv")},
        {"trajectory " + path("poses.tum") + " --at " + path("at.csv") + " --out " + path("t.csv"),
         "tframe: 2 times of " + path("at.csv") + " through " + path("poses.tum") + " (cubic, double) -> " + path("t.csv")},
        {"lookup " + data + "/manipulator.json --at " + path("at.csv") + " --out " + path("l.csv"),
         "tframe: 2 times of " + path("at.csv") + " through chi_{lidar,(world)} of " + data +
             "/manipulator.json (double) -> " + path("l.csv")},
        {"deskew " + path("scan.ply") + " --out " + path("d.ply") + " --trajectory " + path("poses.tum"),
         "tframe: 2 vertices of " + path("scan.ply") + " deskewed along " + path("poses.tum") +
             " (cubic, time field 't') to the sensor frame at t = 0.5 s -> " + path("d.ply")},
    };
    for (const auto& [args, line] : runs) {
        const CliResult r = cli(args);
        ASSERT_EQ(r.code, 0) << args << "\n" << r.output;
        EXPECT_EQ(r.output, line + "\n") << args;
        const CliResult quiet = cli(args + " --quiet");
        EXPECT_EQ(quiet.output, "") << args;
        const CliResult bar = cli(args + " --progress");
        EXPECT_NE(bar.output.find("] 100 %\n"), std::string::npos) << args << "\n" << bar.output;
        EXPECT_NE(bar.output.find(line + "\n"), std::string::npos) << args << "\n" << bar.output;
    }
}

/// The docs cannot drift from the tool: every option written after `tframe CMD` on a line
/// of README.md or docs/*.md is one that `tframe CMD --help` lists.
TEST_F(Cli, EveryOptionTheDocsWriteIsOneTheCommandTakes) {
    const fs::path root = fs::path(TFRAME_DATA_DIR).parent_path().parent_path();
    std::vector<fs::path> pages{root / "README.md"};
    for (const auto& e : fs::directory_iterator(root / "docs"))
        if (e.path().extension() == ".md") pages.push_back(e.path());
    std::map<std::string, std::string> help;
    for (const char* cmd : {"info", "transform", "fk", "trajectory", "lookup", "deskew"})
        help[cmd] = cli(std::string(cmd) + " --help").output;
    const std::regex command(R"(tframe (info|transform|fk|trajectory|lookup|deskew)\b([^`]*))");
    const std::regex option(R"((^|[^\w-])(--[a-z][a-z0-9-]*))");
    std::size_t checked = 0;
    for (const fs::path& page : pages) {
        std::ifstream in(page);
        std::string line;
        for (int n = 1; std::getline(in, line); ++n)
            for (auto m = std::sregex_iterator(line.begin(), line.end(), command); m != std::sregex_iterator(); ++m) {
                const std::string cmd = (*m)[1], rest = (*m)[2];
                for (auto o = std::sregex_iterator(rest.begin(), rest.end(), option); o != std::sregex_iterator(); ++o) {
                    const std::string name = (*o)[2];
                    if (name == "--help" || name == "--frames" || (cmd == "info" && name == "--quiet")) continue;
                    ++checked;
                    EXPECT_TRUE(help[cmd].find("\n  " + name + " ") != std::string::npos ||
                                help[cmd].find("\n  " + name + "\n") != std::string::npos)
                        << page.filename().string() << ":" << n << ": tframe " << cmd << " takes no " << name;
                }
            }
    }
    EXPECT_GT(checked, 50u);
}

}  // namespace
}  // namespace tframe::test
