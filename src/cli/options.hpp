// src/cli/options.hpp - the one option vocabulary of every command (main.cpp: info and
// transform; fk.cpp, trajectory.cpp, lookup.cpp, deskew.cpp): each option defined once
// here (its name, its value, its help line), a command lists the ones it takes; the old
// spellings refused with their new names; the number formats of option values; the
// options every command reads the same way (threads, chunk, quiet/progress, interpolation,
// extrapolation, an inline frame).
#pragma once

#include <tbb/global_control.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tframe/detail/read_number.hpp"
#include "tframe/rotations.hpp"
#include "tframe/tframe.hpp"
#include "tframe/trajectory.hpp"

namespace tframe::cli {

/// A usage error: exit code 2 with the command's usage text.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// One option of the vocabulary. `value` is what follows it (empty: a flag).
struct Option {
    const char* name;
    const char* value;
    const char* help;
    bool repeatable = false;
};

/// Every option of every command, defined once.
namespace opt {
// output, and the frames looked up
inline const Option out{"--out", "FILE", "the output (it appears complete or not at all); default: standard output"};
inline const Option out_ply{"--out", "OUT", "the output cloud (or as the second file: IN OUT)"};
inline const Option frame{"--frame", "NAME", "the frame looked up (the points' frame); default: the file's \"from\""};
inline const Option frames{"--frame", "F1,F2,...", "the frames looked up (--frames is the same option)"};
inline const Option base{"--base", "NAME", "the frame it is relative to (the output's coordinates); default: the file's \"to\""};
inline const Option chain{"--chain", "FILE.json", "a chain file (static frames) or a frame graph (robots, trajectories)"};
inline const Option at{"--at", "TIMES.csv", "the times (seconds): a CSV file with a header line"};
inline const Option at_time{"--at", "SECONDS", "the time at which the frame graph is looked up"};
inline const Option time_column{"--time-column", "NAME", "the column of --at holding the times (default: its only column, or 't')"};
// an inline frame χ_{in,(out)} (transform) and the sensor's extrinsic χ_{sensor,(body)} (deskew)
inline const Option pos{"--pos", "x,y,z", "the position"};
inline const Option quat_wxyz{"--quat-wxyz", "w,x,y,z", "the rotation, a quaternion written w first"};
inline const Option quat_xyzw{"--quat-xyzw", "x,y,z,w", "the rotation, a quaternion written w last (SciPy, ROS, Eigen coeffs())"};
inline const Option rpy{"--rpy", "roll,pitch,yaw", "the rotation in radians, R = Rz(yaw) Ry(pitch) Rx(roll)"};
inline const Option axis_angle_rad{"--axis-angle-rad", "x,y,z,radians", "the rotation about an axis, in radians"};
inline const Option axis_angle_deg{"--axis-angle-deg", "x,y,z,degrees", "the rotation about an axis, in degrees"};
inline const Option extrinsic_pos{"--extrinsic-pos", "x,y,z", "the sensor's position in the body"};
inline const Option extrinsic_quat_wxyz{"--extrinsic-quat-wxyz", "w,x,y,z", "the sensor's rotation in the body, w first"};
inline const Option extrinsic_quat_xyzw{"--extrinsic-quat-xyzw", "x,y,z,w", "the sensor's rotation in the body, w last"};
inline const Option extrinsic_rpy{"--extrinsic-rpy", "roll,pitch,yaw", "the sensor's rotation in the body, radians"};
inline const Option extrinsic_axis_angle_rad{"--extrinsic-axis-angle-rad", "x,y,z,radians", "the same about an axis, radians"};
inline const Option extrinsic_axis_angle_deg{"--extrinsic-axis-angle-deg", "x,y,z,degrees", "the same about an axis, degrees"};
// running
inline const Option threads{"--threads", "N", "at most N threads (1 to 1024; default: every core)"};
inline const Option chunk{"--chunk", "N", "at most N records (points, rows, times) per chunk (bounded memory)"};
inline const Option quiet{"--quiet", "", "no progress bar and no summary line on stderr"};
inline const Option progress{"--progress", "", "draw the progress bar on stderr even when it is not a terminal"};
inline const Option interp{"--interp", "linear|cubic", "the trajectory's interpolation (default cubic)"};
inline const Option extrapolation{"--extrapolation", "none|clamp|extend",
                                  "times outside the trajectory: an error (none, the default), the end pose at rest, "
                                  "the end segment continued"};
inline const Option ascii{"--ascii", "", "write ascii PLY (default binary_little_endian)"};
inline const Option use_float{"--float", "", "compute in float (default double)"};
}  // namespace opt

using Options = std::vector<const Option*>;

/// The help lines of a command's options (its usage text ends with them).
inline std::string options_help(const Options& options) {
    std::string s = "options:\n";
    for (const Option* o : options) {
        std::string left = std::string("  ") + o->name + (*o->value ? std::string(" ") + o->value : std::string());
        if (left.size() < 32) left.resize(32, ' ');
        else left += "\n" + std::string(32, ' ');
        s += left + o->help + (o->repeatable ? " (repeatable)" : "") + "\n";
    }
    return s;
}

/// The spellings the tool no longer takes, each with what replaced it (a usage error
/// naming the new option: the old ones said an order or a unit the name did not).
inline const std::map<std::string, std::string, std::less<>>& renamed_options() {
    static const std::map<std::string, std::string, std::less<>> m = {
        {"--rot", "the quaternion's order is in its name: --quat-wxyz w,x,y,z or --quat-xyzw x,y,z,w"},
        {"--axis-angle", "the angle's unit is in its name: --axis-angle-deg x,y,z,degrees or --axis-angle-rad "
                         "x,y,z,radians"},
        {"--extrinsic-rot", "the quaternion's order is in its name: --extrinsic-quat-wxyz w,x,y,z or "
                            "--extrinsic-quat-xyzw x,y,z,w"},
        {"--extrinsic-axis-angle", "the angle's unit is in its name: --extrinsic-axis-angle-deg or "
                                   "--extrinsic-axis-angle-rad"},
        {"--from", "the frame looked up is --frame NAME (every command)"},
        {"--to", "the frame it is relative to is --base NAME (every command; deskew's world output is "
                 "--out-frame world)"},
        {"--body", "the frame the sensor is mounted on is --base NAME (every command)"},
        {"--quat", "the quaternion's order is in its name: --quat-wxyz w,x,y,z or --quat-xyzw x,y,z,w"},
    };
    return m;
}

struct ParsedArgs {
    std::vector<std::string> positional;
    std::map<std::string, std::vector<std::string>> values;  ///< every value given, in order
    std::set<std::string> flags;

    bool has(const std::string& k) const { return values.count(k) != 0 || flags.count(k) != 0; }
    bool flag(const std::string& k) const { return flags.count(k) != 0; }
    /// The one value of k (a second one is a usage error unless repeatable).
    const std::string& one(const std::string& k) const {
        const auto& v = values.at(k);
        if (v.size() != 1) throw UsageError(k + " is given twice");
        return v.front();
    }
    std::optional<std::string> get(const std::string& k) const {
        if (!values.count(k)) return std::nullopt;
        return one(k);
    }
};

/// argv[2..] against the command's options. `aliases` maps another spelling to an
/// option's name (fk's --frames). An unknown option, an old spelling, a missing value,
/// an option given twice (unless repeatable): usage errors naming it.
inline ParsedArgs parse_args(int argc, char** argv, const Options& options,
                             const std::map<std::string, std::string>& aliases = {}) {
    ParsedArgs p;
    const auto find = [&](const std::string& name) -> const Option* {
        for (const Option* o : options)
            if (name == o->name) return o;
        return nullptr;
    };
    for (int i = 2; i < argc; ++i) {
        std::string a = argv[i];
        if (const auto al = aliases.find(a); al != aliases.end()) a = al->second;
        if (a.size() > 1 && a[0] == '-' && !(a[1] >= '0' && a[1] <= '9') && a[1] != '.') {
            const Option* o = find(a);
            if (!o) {
                if (const auto r = renamed_options().find(a); r != renamed_options().end())
                    throw UsageError(a + " is no longer an option: " + r->second);
                throw UsageError("unknown option '" + a + "' (" + argv[1] + " --help lists its options)");
            }
            if (!*o->value) {
                if (!p.flags.insert(a).second) throw UsageError(a + " is given twice");
                continue;
            }
            if (i + 1 >= argc) throw UsageError(a + " needs a value (" + o->value + ")");
            auto& v = p.values[a];
            if (!v.empty() && !o->repeatable) throw UsageError(a + " is given twice");
            v.push_back(argv[++i]);
        } else {
            p.positional.push_back(a);
        }
    }
    return p;
}

/// Drops a UTF-8 byte-order mark from the first line of a CSV table (spreadsheets write
/// one): the header's first name is then read as written.
inline void drop_utf8_bom(std::string& first_line) {
    if (first_line.rfind("\xEF\xBB\xBF", 0) == 0) first_line.erase(0, 3);
}

/// `count` comma-separated finite numbers, each optionally with one leading '+' (a usage
/// error otherwise).
inline std::vector<double> parse_numbers(const std::string& what, const std::string& text, std::size_t count) {
    const std::string expected =
        count == 1 ? std::string("a finite number") : std::to_string(count) + " comma-separated numbers";
    std::vector<double> v;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = std::min(text.find(',', start), text.size());
        double x = 0;
        if (detail::read_number(std::string_view(text).substr(start, end - start), x) != detail::NumberText::number ||
            !std::isfinite(x))
            throw UsageError(what + ": expected " + expected + ", got '" + text + "'");
        v.push_back(x);
        start = end + 1;
    }
    if (v.size() != count) throw UsageError(what + ": expected " + expected + ", got '" + text + "'");
    return v;
}

/// A whole number from lo to hi, in decimal digits (a usage error otherwise).
inline std::size_t parse_whole(const std::string& what, const std::string& text, std::size_t lo, std::size_t hi) {
    std::size_t v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v < lo || v > hi)
        throw UsageError(what + ": expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                         ", got '" + text + "'");
    return v;
}

/// --threads N: a whole number from 1 to 1024.
inline std::size_t parse_threads(const std::string& text) { return parse_whole("--threads", text, 1, 1024); }

/// --threads N as a limit on TBB for as long as it lives (none without the option).
class ThreadLimit {
public:
    explicit ThreadLimit(const ParsedArgs& a) {
        if (a.has("--threads")) limit_.emplace(tbb::global_control::max_allowed_parallelism, parse_threads(a.one("--threads")));
    }

private:
    std::optional<tbb::global_control> limit_;
};

/// --chunk N (1 to `max`), or `fallback`.
inline std::size_t chunk_option(const ParsedArgs& a, std::size_t fallback, std::size_t max = 1'000'000'000) {
    return a.has("--chunk") ? parse_whole("--chunk", a.one("--chunk"), 1, max) : fallback;
}

/// What the command reports on stderr: --quiet nothing; --progress the bar even off a
/// terminal; the summary line unless --quiet.
struct Report {
    bool quiet = false, force_bar = false;
};
inline Report report_option(const ParsedArgs& a) {
    Report r{a.flag("--quiet"), a.flag("--progress")};
    if (r.quiet && r.force_bar) throw UsageError("--quiet and --progress contradict each other; give one");
    return r;
}

/// A message of the library quoted after an option: without its "tframe: " or the name
/// of the function it came from ("tframe::Frame: "): the option is the place.
inline std::string library_message(const std::exception& e) {
    std::string_view m = e.what();
    if (m.rfind("tframe: ", 0) == 0) m.remove_prefix(8);
    if (m.rfind("tframe::", 0) == 0) {
        const std::size_t end = m.find(": ");
        if (end != std::string_view::npos &&
            m.substr(0, end).find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_:") ==
                std::string_view::npos)
            m.remove_prefix(end + 2);
    }
    return std::string(m);
}

/// --interp linear|cubic (default cubic).
inline Interp interp_option(const ParsedArgs& a) {
    if (!a.has("--interp")) return Interp::cubic;
    try {
        return parse_interp(a.one("--interp"));
    } catch (const tframe::TrajectoryError& e) {
        throw UsageError("--interp: " + library_message(e));
    }
}

/// --extrapolation none|clamp|extend (default none).
inline Extrapolation extrapolation_option(const ParsedArgs& a) {
    if (!a.has("--extrapolation")) return Extrapolation::none;
    const std::string& e = a.one("--extrapolation");
    if (e == "none") return Extrapolation::none;
    if (e == "clamp") return Extrapolation::clamp;
    if (e == "extend") return Extrapolation::extend;
    throw UsageError("--extrapolation: expected none, clamp or extend, got '" + e + "'");
}

/// The rotation options of an inline frame, under `prefix` ("--" for transform's
/// --quat-wxyz…, "--extrinsic-" for deskew's): the option names.
inline std::vector<std::string> rotation_options(const std::string& prefix) {
    return {prefix + "quat-wxyz", prefix + "quat-xyzw", prefix + "rpy", prefix + "axis-angle-rad",
            prefix + "axis-angle-deg"};
}

/// Whether any option of an inline frame under `prefix` is given.
inline bool has_inline_frame(const ParsedArgs& a, const std::string& prefix) {
    if (a.has(prefix + "pos")) return true;
    for (const std::string& k : rotation_options(prefix))
        if (a.has(k)) return true;
    return false;
}

/// The inline frame of `prefix`pos and at most one rotation option (identity when none).
/// A zero quaternion or axis: a usage error naming the option.
inline Frame<double> inline_frame(const ParsedArgs& a, const std::string& prefix) {
    Vec3<double> pos = Vec3<double>::Zero();
    Quat<double> rot = Quat<double>::Identity();
    if (a.has(prefix + "pos")) {
        const auto p = parse_numbers(prefix + "pos", a.one(prefix + "pos"), 3);
        pos = Vec3<double>(p[0], p[1], p[2]);
    }
    const std::vector<std::string> names = rotation_options(prefix);
    std::string given;
    for (const std::string& k : names)
        if (a.has(k)) {
            if (!given.empty()) throw UsageError("give one rotation, not both " + given + " and " + k);
            given = k;
        }
    if (given.empty()) return Frame<double>(pos, rot);
    const std::string& text = a.one(given);
    try {
        if (given == names[0] || given == names[1]) {
            const auto q = parse_numbers(given, text, 4);
            const Quat<double> quat = given == names[0] ? Quat<double>(q[0], q[1], q[2], q[3])
                                                        : Quat<double>(q[3], q[0], q[1], q[2]);
            rot = Frame<double>(Vec3<double>::Zero(), quat).rot();
        } else if (given == names[2]) {
            const auto r = parse_numbers(given, text, 3);
            rot = quat_from_rpy(r[0], r[1], r[2]);
        } else {
            const auto v = parse_numbers(given, text, 4);
            const Vec3<double> axis(v[0], v[1], v[2]);
            rot = given == names[3] ? quat_from_axis_angle(axis, v[3]) : quat_from_axis_angle_degrees(axis, v[3]);
        }
    } catch (const std::invalid_argument& e) {  // a zero or non-finite quaternion (Frame's precondition)
        throw UsageError(given + ": " + library_message(e));
    } catch (const tframe::Error& e) {  // a zero axis, a non-finite angle
        throw UsageError(given + ": " + library_message(e));
    }
    return Frame<double>(pos, rot);
}

/// The options of an inline frame, for a command's option list.
inline Options inline_frame_options() {
    return {&opt::pos, &opt::quat_wxyz, &opt::quat_xyzw, &opt::rpy, &opt::axis_angle_rad, &opt::axis_angle_deg};
}
inline Options extrinsic_options() {
    return {&opt::extrinsic_pos,           &opt::extrinsic_quat_wxyz,     &opt::extrinsic_quat_xyzw,
            &opt::extrinsic_rpy,           &opt::extrinsic_axis_angle_rad, &opt::extrinsic_axis_angle_deg};
}

/// Options lists joined.
inline Options operator+(Options a, const Options& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

/// The summary line every command prints on stderr when done (unless --quiet):
/// "tframe: <count> <things> of <input> <how> -> <output>".
inline void print_summary(const Report& r, unsigned long long count, const char* things, const std::string& input,
                          const std::string& how, const std::string& output) {
    if (r.quiet) return;
    std::fprintf(stderr, "tframe: %llu %s of %s %s -> %s\n", count, things, input.c_str(), how.c_str(),
                 output.empty() ? "stdout" : output.c_str());
}

}  // namespace tframe::cli
