// `tframe fk` (src/cli/fk.cpp) as a user runs it: its output against the library, its
// columns and formats, thread counts, and every bad input (exit 1, a message naming the
// problem, no output file).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tframe/robot.hpp"

namespace tframe::test {
namespace {

namespace fs = std::filesystem;
const std::string kData = TFRAME_ROBOT_DATA_DIR;
const std::string kCli = TFRAME_CLI;

struct CliRun {
    int code;
    std::string out, err;
};

fs::path work_dir() {
    static const fs::path d = [] {
        const fs::path p = fs::temp_directory_path() / ("tframe_fk_test_" + std::to_string(::getpid()));
        fs::create_directories(p);
        return p;
    }();
    return d;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

CliRun run_command(const std::string& command) {
    const fs::path out = work_dir() / "stdout", err = work_dir() / "stderr";
    const std::string cmd = command + " > " + out.string() + " 2> " + err.string();
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}
CliRun run(const std::string& args) { return run_command(kCli + " " + args); }

std::string write(const std::string& name, const std::string& text) {
    const fs::path p = work_dir() / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
}

std::vector<std::vector<std::string>> csv(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> r;
        std::istringstream l(line);
        std::string f;
        while (std::getline(l, f, ',')) r.push_back(f);
        rows.push_back(r);
    }
    return rows;
}

const std::vector<std::string> kUr5Joints = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                             "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};

/// A UR5 trajectory of n rows with t, every position, and velocities and accelerations
/// of some joints (the others absent: zero).
std::string trajectory(std::size_t n, JointStates<double>* s = nullptr) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-2, 2);
    std::ostringstream o;
    o.precision(17);
    o << "t";
    for (const auto& j : kUr5Joints) o << "," << j;
    o << ",elbow_joint.vel,wrist_1_joint.acc,shoulder_pan_joint.vel,shoulder_pan_joint.acc\n";
    for (std::size_t i = 0; i < n; ++i) {
        o << "  " << double(i) * 0.004 << " ";  // spaces around values are allowed
        double v[10];
        for (double& x : v) x = u(rng);
        for (int k = 0; k < 10; ++k) o << "," << v[k];
        o << "\n";
        if (s) {
            for (std::size_t j = 0; j < 6; ++j) s->q(kUr5Joints[j])[i] = v[j];
            s->qd("elbow_joint")[i] = v[6], s->qdd("wrist_1_joint")[i] = v[7];
            s->qd("shoulder_pan_joint")[i] = v[8], s->qdd("shoulder_pan_joint")[i] = v[9];
        }
    }
    return o.str();
}

TEST(FkCommand, OutputIsTheLibrarysFramesRelativeToTheBase) {
    const auto r = load_urdf<double>(kData + "/ur5.urdf");
    const std::size_t n = 3000;
    JointStates<double> s(r, n);
    const std::string traj = write("traj.csv", trajectory(n, &s));
    const std::string out = (work_dir() / "fk.csv").string();
    const CliRun x = run("fk " + kData + "/ur5.urdf --joints " + traj + " --frames tool0,forearm_link --base upper_arm_link --out " +
                      out + " --quiet");
    ASSERT_EQ(x.code, 0) << x.err;
    EXPECT_EQ(x.out, "");
    const auto rows = csv(slurp(out));
    ASSERT_EQ(rows.size(), n + 1);
    ASSERT_EQ(rows[0].size(), 1u + 2 * 19);
    EXPECT_EQ(rows[0][0], "t");
    EXPECT_EQ(rows[0][1], "tool0.px");
    EXPECT_EQ(rows[0][11], "tool0.wx");
    EXPECT_EQ(rows[0][19], "tool0.alphaz");
    EXPECT_EQ(rows[0][20], "forearm_link.px");
    const auto want = r.forward(s, {"tool0", "forearm_link"}, "upper_arm_link");
    double e = 0;
    for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(std::stod(rows[i + 1][0]), double(i) * 0.004);
        for (std::size_t f = 0; f < 2; ++f) {
            const MovingFrame<double> m = want[f].get(i);
            const Vec3<double> w = m.ang_vel_parent(), a = m.ang_acc_parent();
            const double v[19] = {m.pos().x(), m.pos().y(), m.pos().z(), m.rot().w(), m.rot().x(), m.rot().y(), m.rot().z(),
                                  m.vel().x(), m.vel().y(), m.vel().z(), w.x(),       w.y(),       w.z(),       m.acc().x(),
                                  m.acc().y(), m.acc().z(), a.x(),       a.y(),       a.z()};
            for (std::size_t k = 0; k < 19; ++k)
                e = std::max(e, std::abs(std::stod(rows[i + 1][1 + 19 * f + k]) - v[k]) / std::max(1.0, std::abs(v[k])));
        }
    }
    EXPECT_LE(e, 1e-13);  // the same computation, in chunks of other sizes
}

TEST(FkCommand, StdoutFloatThreadsAndChunks) {
    const std::string traj = write("traj2.csv", trajectory(500));
    const CliRun a = run("fk " + kData + "/ur5.urdf --joints " + traj + " --frames tool0 --threads 1 --chunk 100");
    const CliRun b = run("fk " + kData + "/ur5.urdf --joints " + traj + " --frames tool0 --threads 2 --chunk 100");
    ASSERT_EQ(a.code, 0) << a.err;
    EXPECT_EQ(a.out, b.out);  // bit-identical for any thread count
    const auto rows = csv(a.out);
    ASSERT_EQ(rows.size(), 501u);
    EXPECT_EQ(rows[1][0], "0");  // t copied as written (trimmed)
    // 17 significant digits: every double round-trips.
    EXPECT_NE(rows[1][1].find_first_of("0123456789"), std::string::npos);
    const CliRun f = run("fk " + kData + "/ur5.urdf --joints " + traj + " --frames tool0 --float");
    ASSERT_EQ(f.code, 0) << f.err;
    const auto fr = csv(f.out);
    ASSERT_EQ(fr.size(), 501u);
    for (std::size_t k = 1; k < 20; ++k) EXPECT_NEAR(std::stod(fr[7][k]), std::stod(rows[7][k]), 2e-5) << k;
    // Without t and without rate columns.
    std::string plain = "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint\n"
                        "0.1,0.2,0.3,0.4,0.5,0.6\n";
    const CliRun p = run("fk " + kData + "/ur5.urdf --joints " + write("plain.csv", plain) + " --frames tool0,base_link");
    ASSERT_EQ(p.code, 0) << p.err;
    const auto pr = csv(p.out);
    ASSERT_EQ(pr.size(), 2u);
    EXPECT_EQ(pr[0][0], "tool0.px");
    for (std::size_t k = 8; k < 20; ++k) EXPECT_EQ(pr[1][k], "0") << k;  // at rest
    EXPECT_EQ(pr[1][19 + 3], "1");  // base_link: the identity
}

/// What spreadsheets write: a UTF-8 byte-order mark before the header and CRLF line
/// ends. The rows are read as written: the same output as the plain file.
TEST(FkCommand, ASpreadsheetsCsvWithByteOrderMarkAndCrlfReadsAsWritten) {
    const std::string plain = trajectory(40);
    std::string excel = "\xEF\xBB\xBF";
    for (const char c : plain) excel += c == '\n' ? std::string("\r\n") : std::string(1, c);
    const std::string args = " --frames tool0,wrist_2_link --base shoulder_link";
    const CliRun a = run("fk " + kData + "/ur5.urdf --joints " + write("plain3.csv", plain) + args);
    const CliRun b = run("fk " + kData + "/ur5.urdf --joints " + write("excel.csv", excel) + args);
    ASSERT_EQ(a.code, 0) << a.err;
    ASSERT_EQ(b.code, 0) << b.err;
    EXPECT_EQ(a.out, b.out);
    EXPECT_EQ(b.out.find('\r'), std::string::npos);
    // Values written with a leading '+' (as some exporters do) read as without it.
    const std::size_t body = plain.find('\n') + 1;  // the header as it is
    std::string plus = plain.substr(0, body);
    for (std::size_t i = body; i < plain.size(); ++i)
        plus += (plain[i] == ',' && i + 1 < plain.size() && plain[i + 1] != '-') ? ",+" : std::string(1, plain[i]);
    const CliRun c = run("fk " + kData + "/ur5.urdf --joints " + write("plus.csv", plus) + args);
    ASSERT_EQ(c.code, 0) << c.err;
    EXPECT_EQ(a.out, c.out);
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

/// The rows of a chunk take the joint states' memory: for a robot of 3200 joints (about
/// as many as a URDF's 16384 '<' bytes hold) the default 8192 rows would be 630 MB of
/// states; the chunk shrinks to fit 32 MiB, so the run fits in 400 MB of address space
/// (not checked under AddressSanitizer, whose shadow memory reserves terabytes).
TEST(FkCommand, ARobotOfThousandsOfJointsStreamsInBoundedMemory) {
    if (kSanitized) GTEST_SKIP() << "address-space limits do not apply under AddressSanitizer";
    const std::size_t n = 3200;
    std::ostringstream urdf, joints;
    urdf << "<robot name='wide'><link name='l0'/>";
    for (std::size_t i = 0; i < n; ++i)
        urdf << "<link name='l" << i + 1 << "'/><joint name='j" << i << "' type='continuous'><parent link='l" << i
             << "'/><child link='l" << i + 1 << "'/></joint>";
    urdf << "</robot>";
    for (std::size_t i = 0; i < n; ++i) joints << (i ? "," : "") << "j" << i;
    for (int r = 0; r < 3; ++r) {
        joints << "\n";
        for (std::size_t i = 0; i < n; ++i) joints << (i ? "," : "") << "0.001";
    }
    const std::string cmd = "ulimit -v 400000 && " + kCli + " fk " + write("wide.urdf", urdf.str()) + " --joints " +
                            write("wide.csv", joints.str() + "\n") + " --frames l3200 --quiet --out " +
                            (work_dir() / "wide_out.csv").string();
    const int status = std::system(("sh -c '" + cmd + "' 2> " + (work_dir() / "wide_err").string()).c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(work_dir() / "wide_err");
    EXPECT_EQ(csv(slurp(work_dir() / "wide_out.csv")).size(), 4u);
}

/// --out naming the joint table itself: the table is read to its end before the output
/// replaces it (docs/robustness.md: as `sed -i` does), so the result is the same.
TEST(FkCommand, AnOutputThatIsTheInputReplacesItByTheCompleteResult) {
    const std::string table = trajectory(300);
    const std::string in = write("self.csv", table), other = (work_dir() / "other.csv").string();
    const std::string args = "fk " + kData + "/ur5.urdf --frames tool0 --quiet --chunk 64 --joints " + in + " --out ";
    ASSERT_EQ(run(args + other).code, 0);
    ASSERT_EQ(run(args + in).code, 0);
    EXPECT_EQ(slurp(in), slurp(other));
}

void expect_error(const std::string& args, const std::string& message) {
    const fs::path out = work_dir() / "never.csv";
    fs::remove(out);
    const CliRun x = run("fk " + args + " --out " + out.string());
    EXPECT_EQ(x.code, 1) << args << "\n" << x.err;
    EXPECT_NE(x.err.find(message), std::string::npos) << x.err;
    EXPECT_FALSE(fs::exists(out)) << args;
    std::size_t temporaries = 0;
    for (const auto& e : fs::directory_iterator(work_dir()))
        if (e.path().filename().string().rfind("never.csv", 0) == 0) ++temporaries;
    EXPECT_EQ(temporaries, 0u) << "a temporary was left behind";
}

TEST(FkCommand, BadInputIsExitOneNamingTheProblemAndWritesNothing) {
    const std::string ur5 = kData + "/ur5.urdf";
    const std::string head = "t,shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint";
    const std::string row = "0,1,2,3,4,5,6\n";
    expect_error(ur5 + " --joints " + write("m.csv", "t,shoulder_pan_joint\n0,1\n") + " --frames tool0",
                 "m.csv:1: no column for joint 'shoulder_lift_joint'");
    expect_error(ur5 + " --joints " + write("u.csv", head + ",knee\n" + "0,1,2,3,4,5,6,7\n") + " --frames tool0",
                 "column 8 'knee': unknown column");
    expect_error(ur5 + " --joints " + write("d.csv", head + ",elbow_joint\n") + " --frames tool0",
                 "column 8 'elbow_joint': the column appears twice");
    expect_error(ur5 + " --joints " + write("n.csv", head + "\n" + row + "0,1,2,x3,4,5,6\n") + " --frames tool0",
                 "n.csv:3: column 4 'elbow_joint': 'x3' is not a number");
    // A leading '+' reads as in the other numeric inputs (but one sign only).
    expect_error(ur5 + " --joints " + write("pm.csv", head + "\n" + "0,1,2,+-3,4,5,6\n") + " --frames tool0",
                 "pm.csv:2: column 4 'elbow_joint': '+-3' is not a number");
    expect_error(ur5 + " --joints " + write("i.csv", head + "\n" + "0,1,2,inf,4,5,6\n") + " --frames tool0",
                 "i.csv:2: column 4 'elbow_joint': 'inf' is not a finite value");
    expect_error(ur5 + " --joints " + write("f.csv", head + "\n" + "0,1,2,1e39,4,5,6\n") + " --frames tool0 --float",
                 "'1e39' is not a finite value in float");
    expect_error(ur5 + " --joints " + write("c.csv", head + "\n" + "0,1,2\n") + " --frames tool0",
                 "c.csv:2: expected 7 values, got 3");
    expect_error(ur5 + " --joints " + write("r.csv", head + "\n" + "0,1,2,1e400,4,5,6\n") + " --frames tool0",
                 "r.csv:2: column 4 'elbow_joint': '1e400' is not within the range of a double");
    expect_error(
        ur5 + " --joints " + write("v.csv", head + ",knee_joint.vel\n" + "0,1,2,3,4,5,6,7\n") + " --frames tool0",
        "v.csv:1: column 8 'knee_joint.vel': unknown column");
    expect_error(ur5 + " --joints " +
                     write("p.csv",
                           "t,shoulder_pan_joint,shoulder_lift_joint,elbow_joint.vel,wrist_1_joint,"
                           "wrist_2_joint,wrist_3_joint\n0,1,2,3,4,5,6\n") +
                     " --frames tool0",
                 "p.csv:1: no column for joint 'elbow_joint' (its position)");
    // Finite inputs whose products a T cannot hold: the row (its line) and the quantity.
    const std::string vel = ",shoulder_pan_joint.vel,shoulder_lift_joint.vel,elbow_joint.vel";
    expect_error(ur5 + " --joints " + write("o.csv", head + vel + "\n" + "0,1,2,3,4,5,6,0,0,0\n\n" + "0,1,2,3,4,5,6,1e200,1e200,1e200\n") +
                     " --frames tool0",
                 "o.csv:4: the acceleration of frame 'tool0' overflows a double (the joint values, or the robot's origins, are too large)");
    expect_error(ur5 + " --joints " + write("of.csv", head + vel + "\n" + "0,1,2,3,4,5,6,1e30,1e30,1e30\n") + " --frames tool0 --float",
                 "of.csv:2: the acceleration of frame 'tool0' overflows a float");
    expect_error(ur5 + " --joints " + write("e.csv", "") + " --frames tool0", "e.csv: the file is empty");
    expect_error(ur5 + " --joints " + (work_dir() / "missing.csv").string() + " --frames tool0",
                 "missing.csv: cannot open the joint trajectory file");
    const std::string ok = write("ok.csv", head + "\n" + row);
    expect_error(ur5 + " --joints " + ok + " --frames tool0,moon", "no link 'moon' in the robot 'ur5'");
    expect_error(ur5 + " --joints " + ok + " --frames tool0 --base moon", "no link 'moon'");
    expect_error(write("bad.urdf", "<robot name='x'><link name='a'/>") + " --joints " + ok + " --frames a",
                 "bad.urdf: the URDF does not parse");
    expect_error(write("two.urdf", "<robot name='x'><link name='a'/><link name='b'/></robot>") + " --joints " + ok +
                     " --frames a",
                 "two.urdf: the URDF does not parse");
    // The URDF bounds (16384 '<', 32768 '=', 16 MiB; src/robot/urdf.cpp), whatever the
    // XML around: issue 23's reproducers, which crashed the command (exit 139).
    std::string x1 = "<?xml version=\">\" <!-- ?><robot name=\"r\">";
    for (int i = 0; i < 100000; ++i) x1 += "<a>";
    expect_error(write("x1.urdf", x1) + " --joints " + ok + " --frames a",
                 "x1.urdf: the URDF has 100003 '<' bytes, more than tframe's limit of 16384 (XML tags: TinyXML's "
                 "time and stack grow with their nesting)");
    std::string ff = "<robot name='r'><link name='l0'/>";
    for (int i = 0; i < 200000; ++i)
        ff += "<joint\fname='" + std::to_string(i) + "' type='fixed'><parent link='l0'/><child link='" +
              std::to_string(i + 1) + "'/></joint>";
    expect_error(write("ff.urdf", ff + "</robot>") + " --joints " + ok + " --frames a",
                 "ff.urdf: the URDF has 800003 '<' bytes, more than tframe's limit of 16384");
    std::string deep = "<robot name='r'><link name='a'/>";
    for (int i = 0; i < 16382; ++i) deep += "<a>";
    expect_error(write("deep.urdf", deep) + " --joints " + ok + " --frames a", "deep.urdf: the URDF does not parse");
    expect_error(write("big.urdf", "<robot name='r'><link name='a'/></robot>" + std::string(std::size_t(16) << 20, ' ')) +
                     " --joints " + ok + " --frames a",
                 "big.urdf: the URDF file is larger than tframe's limit of 16 MiB");
    fs::remove(work_dir() / "big.urdf");
    fs::remove(work_dir() / "ff.urdf");
    // Mimic and fixed joints take no column.
    const std::string br = kData + "/branched.urdf";
    const std::string bhead = "pan,slide,shoulder,elbow,wrist,finger_left";
    expect_error(br + " --joints " + write("mi.csv", bhead + ",finger_right\n") + " --frames palm",
                 "joint 'finger_right' is a mimic joint (it follows 'finger_left'): it takes no column");
    expect_error(br + " --joints " + write("fx.csv", bhead + ",camera_mount\n") + " --frames palm",
                 "joint 'camera_mount' is fixed: it takes no column");
    EXPECT_EQ(run("fk " + br + " --joints " + write("b.csv", bhead + "\n1,2,3,4,5,6\n") + " --frames finger_r --base camera").code, 0);
}

/// Inputs that are not regular files are refused at once (docs/robustness.md): opening a
/// FIFO waited for a writer forever, /dev/zero never ended, a directory read as empty.
TEST(FkCommand, InputsThatAreNotRegularFilesAreRefusedAtOnce) {
    const std::string fifo = (work_dir() / "fifo").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string ur5 = kData + "/ur5.urdf", dir = work_dir().string();
    const std::string ok = write("ok4.csv", "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,"
                                            "wrist_2_joint,wrist_3_joint\n0,0,0,0,0,0\n");
    const std::pair<std::string, std::string> cases[] = {
        {fifo + " --joints " + ok, fifo + ": is not a regular file (a pipe, FIFO, socket or device), not a URDF file"},
        {dir + " --joints " + ok, dir + ": is a directory, not a URDF file"},
        {ur5 + " --joints " + fifo, fifo + ": is not a regular file (a pipe, FIFO, socket or device), not a joint"},
        {ur5 + " --joints /dev/zero", "/dev/zero: is not a regular file"},
        {ur5 + " --joints " + dir, dir + ": is a directory, not a joint trajectory file"}};
    for (const auto& [args, message] : cases) {
        const CliRun x = run_command("timeout 20 " + kCli + " fk " + args + " --frames tool0");
        EXPECT_EQ(x.code, 1) << args << "\n" << x.err;
        EXPECT_NE(x.err.find(message), std::string::npos) << x.err;
    }
    std::filesystem::remove(fifo);
}

TEST(FkCommand, UsageErrorsAreExitTwo) {
    EXPECT_EQ(run("fk").code, 2);
    EXPECT_EQ(run("fk " + kData + "/ur5.urdf --frames tool0").code, 2);
    EXPECT_EQ(run("fk " + kData + "/ur5.urdf --joints x.csv").code, 2);
    EXPECT_EQ(run("fk " + kData + "/ur5.urdf --joints x.csv --frames tool0 --bogus").code, 2);
    EXPECT_EQ(run("fk " + kData + "/ur5.urdf --joints x.csv --frames tool0 --threads 0").code, 2);
    EXPECT_EQ(run("fk " + kData + "/ur5.urdf --joints x.csv --frames tool0,,x").code, 2);
    const CliRun twice = run("fk " + kData + "/ur5.urdf --joints x.csv --frames tool0,base_link,tool0");
    EXPECT_EQ(twice.code, 2);
    EXPECT_NE(twice.err.find("--frame names 'tool0' twice"), std::string::npos) << twice.err;
}


/// A floating joint's 19 columns are those fk writes for a frame: the output of one run
/// (a frame relative to its parent) is the input of the next, and gives it back; absent
/// velocity and acceleration columns are zero; a planar joint takes x, y, theta (and their
/// .vel, .acc); missing pose columns and a floating joint named bare say what is expected.
TEST(FkCli, FloatingAndPlanarJointsTakeTheColumnsOfAFrameAndOfThePlane) {
    const std::string urdf = write("free.urdf", R"(<robot name="free"><link name="world"/><link name="body"/>
      <link name="cart"/><joint name="base_joint" type="floating"><parent link="world"/><child link="body"/></joint>
      <joint name="slide" type="planar"><parent link="world"/><child link="cart"/><axis xyz="0 0 1"/></joint></robot>)");
    const char* suffix[19] = {"px", "py", "pz", "qw", "qx", "qy", "qz", "vx", "vy", "vz",
                              "wx", "wy", "wz", "ax", "ay", "az", "alphax", "alphay", "alphaz"};
    std::string header = "slide.x,slide.y,slide.theta,slide.theta.vel";
    for (const char* c : suffix) header += std::string(",base_joint.") + c;
    const std::string row = "0.5,-0.25,0.5,2,1,2,3,0.5,0.5,0.5,0.5,0.1,0.2,0.3,-1,0.5,0.25,1,2,3,0.5,-0.5,1.5";
    const CliRun a = run("fk " + urdf + " --joints " + write("free.csv", header + "\n" + row + "\n") +
                         " --frames body,cart --quiet");
    ASSERT_EQ(a.code, 0) << a.err;
    const auto out = csv(a.out);
    ASSERT_EQ(out.size(), 2u);
    ASSERT_EQ(out[1].size(), 38u);
    const auto in = csv(header + "\n" + row);
    for (std::size_t c = 0; c < 19; ++c)
        EXPECT_NEAR(std::stod(out[1][c]), std::stod(in[1][4 + c]), 1e-14) << "body." << suffix[c];
    // The cart: (x, y) in the plane, turned by theta about z, turning at 2 rad/s.
    EXPECT_NEAR(std::stod(out[1][19]), 0.5, 1e-15);
    EXPECT_NEAR(std::stod(out[1][20]), -0.25, 1e-15);
    EXPECT_NEAR(std::stod(out[1][22]), std::cos(0.25), 1e-15);
    EXPECT_NEAR(std::stod(out[1][25]), std::sin(0.25), 1e-15);
    EXPECT_NEAR(std::stod(out[1][19 + 12]), 2, 1e-15);
    // fk's own output, renamed, is the next run's input.
    std::string again = "slide.x,slide.y,slide.theta";
    for (const char* c : suffix) again += std::string(",base_joint.") + c;
    std::string values = "0,0,0";
    for (std::size_t c = 0; c < 19; ++c) values += "," + out[1][c];
    const CliRun b = run("fk " + urdf + " --joints " + write("again.csv", again + "\n" + values + "\n") + " --frames body --quiet");
    ASSERT_EQ(b.code, 0) << b.err;
    for (std::size_t k = 0; k < 19; ++k) EXPECT_NEAR(std::stod(csv(b.out)[1][k]), std::stod(out[1][k]), 1e-14) << suffix[k];
    // Absent rates are zero; a missing pose column, a bare floating joint, a bare planar one.
    const CliRun c = run("fk " + urdf + " --joints " +
                         write("pose.csv", "slide.x,slide.y,slide.theta,base_joint.px,base_joint.py,base_joint.pz,"
                                           "base_joint.qw,base_joint.qx,base_joint.qy,base_joint.qz\n0,0,0,1,2,3,1,0,0,0\n") +
                         " --frames body --quiet");
    ASSERT_EQ(c.code, 0) << c.err;
    EXPECT_EQ(csv(c.out)[1][7], "0");
    const CliRun d = run("fk " + urdf + " --joints " + write("nopose.csv", "slide.x,slide.y,slide.theta,base_joint.px\n0,0,0,1\n") +
                         " --frames body --quiet");
    EXPECT_EQ(d.code, 1);
    EXPECT_NE(d.err.find("no column 'base_joint.py' for floating joint 'base_joint' (its pose: base_joint.px … base_joint.qz)"),
              std::string::npos)
        << d.err;
    const CliRun e = run("fk " + urdf + " --joints " + write("bare.csv", "base_joint\n0\n") + " --frames body --quiet");
    EXPECT_NE(e.err.find("joint 'base_joint' is floating: its columns are base_joint.px … base_joint.alphaz"),
              std::string::npos)
        << e.err;
    const CliRun f = run("fk " + urdf + " --joints " + write("bare2.csv", "slide\n0\n") + " --frames body --quiet");
    EXPECT_NE(f.err.find("joint 'slide' is planar: its columns are slide.x, slide.y, slide.theta (and .vel, .acc)"),
              std::string::npos)
        << f.err;
}


/// Joints named 't' or ending in .vel: without --joint-column the message says what is
/// reserved; with it, their columns are read (a joint's own name first, then .vel, .acc).
TEST(FkCli, JointsWithReservedNamesTakeTheirColumnsByJointColumn) {
    const std::string urdf = write("reserved.urdf", R"(<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="t" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="s.vel" type="prismatic"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)");
    const std::string plain = write("reserved.csv", "t,s.vel\n0.5,0.25\n");
    const CliRun a = run("fk " + urdf + " --joints " + plain + " --frames c --quiet");
    EXPECT_EQ(a.code, 1);
    EXPECT_NE(a.err.find(": a column 't' is the time and names ending in .vel or .acc are rates; name its column with "
                         "--joint-column COLUMN="),
              std::string::npos)
        << a.err;
    const std::string named = write("named.csv", "time,q_t,q_s,v_t\n1.5,0.5,0.25,2\n");
    const CliRun b = run("fk " + urdf + " --joints " + named +
                         " --frames c --quiet --joint-column q_t=t --joint-column q_s=s.vel --joint-column v_t=t.vel"
                         " --joint-column time=t.acc");
    ASSERT_EQ(b.code, 0) << b.err;
    const auto out = csv(b.out);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[1][0], "0.5");   // c.px: joint t along x
    EXPECT_EQ(out[1][1], "0.25");  // c.py: joint s.vel along y
    EXPECT_EQ(out[1][7], "2");     // c.vx
    EXPECT_EQ(out[1][13], "1.5");  // c.ax
    const CliRun c = run("fk " + urdf + " --joints " + named + " --frames c --quiet --joint-column q_t");
    EXPECT_EQ(c.code, 2);
    EXPECT_NE(c.err.find("--joint-column takes COLUMN=JOINT"), std::string::npos) << c.err;
}

}  // namespace
}  // namespace tframe::test
