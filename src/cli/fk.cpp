// src/cli/fk.cpp - `tframe fk`: the frames of a robot along a joint trajectory.
//
//   tframe fk ROBOT.urdf --joints TRAJ.csv --frame tool0,link3 [--base LINK] [--float]
//             [--out OUT.csv] [--threads N] [--chunk ROWS] [--quiet | --progress]
//
// TRAJ.csv: a header row; an optional `t` column (copied to the output as written); a
// column per moving joint named as in the URDF (its position), and optional `<joint>.vel`
// and `<joint>.acc` columns (absent: zero). Output: `t` if given, then per frame F the 19
// columns F.px … F.alphaz of χ_{F,(BASE)}: every vector relative to BASE and in BASE
// coordinates (ω and α too), the quaternion w first; 17 significant digits.
//
// Rows stream through in chunks (bounded memory); with --out the file appears complete
// or not at all (OutputFile). On stdout the first 64 MiB are held back, so a bad value
// in a shorter trajectory leaves stdout empty too. Bad input: exit 1 and a message naming
// the file, line, column and text; usage errors: exit 2.
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tframe/detail/messages.hpp"
#include "tframe/detail/read_number.hpp"
#include "tframe/output_file.hpp"
#include "tframe/robot.hpp"
#include "src/input_file.hpp"
#include "commands.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "text_output.hpp"

namespace {

using tframe::cli::ParsedArgs;
using tframe::cli::parse_args;
using tframe::cli::parse_threads;
using tframe::cli::parse_whole;
using tframe::cli::UsageError;
struct FkError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct FkOptions {
    std::string urdf, joints, out, base;
    std::vector<std::string> frames;
    bool use_float = false;
    tframe::cli::Report report;
    std::optional<std::size_t> threads;
    std::optional<std::size_t> chunk;  ///< rows per chunk (default: kChunkRows within kChunkBytes)
    /// --joint-column COLUMN=QUANTITY (repeatable): what a column holds, by its name.
    std::map<std::string, std::string> joint_columns;
};

std::vector<std::string> split(std::string_view s, char sep) {
    std::vector<std::string> out;
    std::size_t b = 0;
    for (;;) {
        const std::size_t e = s.find(sep, b);
        out.emplace_back(s.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
        if (e == std::string_view::npos) return out;
        b = e + 1;
    }
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
}

FkOptions parse_fk(int argc, char** argv) {
    const ParsedArgs a = parse_args(argc, argv, tframe::cli::kFkOptions, {{"--frames", "--frame"}});
    FkOptions o;
    o.use_float = a.flag("--float");
    o.report = tframe::cli::report_option(a);
    if (a.positional.size() > 1)
        throw UsageError("fk takes one URDF file (got '" + a.positional[0] + "' and '" + a.positional[1] + "')");
    if (a.positional.empty()) throw UsageError("fk needs a URDF file");
    o.urdf = a.positional[0];
    if (!a.has("--joints")) throw UsageError("fk needs --joints TRAJ.csv");
    if (!a.has("--frame")) throw UsageError("fk needs --frame F1,F2,... (the frames looked up)");
    const auto v = [&](const char* k) { return a.one(k); };
    o.joints = v("--joints");
    for (const std::string& f : split(v("--frame"), ','))
        if (trim(f).empty())
            throw UsageError("--frame: an empty frame name in '" + v("--frame") + "'");
        else
            o.frames.emplace_back(trim(f));
    for (auto f = o.frames.begin(); f != o.frames.end(); ++f)
        if (std::find(o.frames.begin(), f, *f) != f)
            throw UsageError("--frame names '" + *f + "' twice (its columns would appear twice)");
    if (a.has("--base")) o.base = v("--base");
    if (a.has("--joint-column"))
        for (const std::string& m : a.values.at("--joint-column")) {
            const std::size_t eq = m.find('=');
            if (eq == std::string::npos || eq == 0 || eq + 1 == m.size())
                throw UsageError("--joint-column takes COLUMN=JOINT (e.g. q_t=t, q_t_vel=t.vel), got '" + m + "'");
            if (!o.joint_columns.emplace(m.substr(0, eq), m.substr(eq + 1)).second)
                throw UsageError("--joint-column names column '" + m.substr(0, eq) + "' twice");
        }
    if (a.has("--out")) o.out = v("--out");
    if (a.has("--threads")) o.threads = parse_threads(v("--threads"));
    if (a.has("--chunk")) o.chunk = parse_whole("--chunk", v("--chunk"), 1, 100'000'000);
    return o;
}

/// The quantity that output column c of a frame (of its 19) belongs to.
constexpr const char* quantity_of(std::size_t c) {
    return c < 3 ? "position" : c < 7 ? "rotation" : c < 10 ? "velocity" : c < 13 ? "angular velocity"
                              : c < 16 ? "acceleration" : "angular acceleration";
}

/// The 19 columns of a frame, as fk writes them (and reads a floating joint's state).
constexpr const char* kSuffix[19] = {"px", "py", "pz", "qw", "qx", "qy", "qz", "vx", "vy", "vz",
                                     "wx", "wy", "wz", "ax", "ay", "az", "alphax", "alphay", "alphaz"};

/// What each input column is: the time, array `index` of a joint's states
/// (JointStates::array: coordinate k's q, q̇, q̈ at 3k, 3k + 1, 3k + 2), or component `index`
/// (of kSuffix) of a floating joint's frame.
struct Column {
    enum Kind { time, coordinate, frame } kind;
    std::size_t joint = 0, index = 0;
};

template <class T>
int run_fk(const FkOptions& o) {
    const tframe::Robot<T> robot = tframe::load_urdf<T>(o.urdf);
    std::vector<tframe::FrameId> frames;
    for (const std::string& f : o.frames) frames.push_back(robot.frame_id(f));
    const tframe::FrameId base = o.base.empty() ? robot.root() : robot.frame_id(o.base);

    if (const std::string why = tframe::detail::not_a_regular_file(o.joints); !why.empty())
        throw FkError(o.joints + ": " + why + ", not a joint trajectory file");
    std::ifstream in(o.joints, std::ios::binary);
    if (!in) throw FkError(o.joints + ": cannot open the joint trajectory file");
    in.seekg(0, std::ios::end);
    const auto size = std::streamoff(in.tellg());
    in.seekg(0);
    std::string line;
    std::size_t line_no = 1;
    if (!std::getline(in, line)) throw FkError(o.joints + ": the file is empty (expected a header row)");
    tframe::cli::drop_utf8_bom(line);
    // The header.
    std::vector<std::string> names;
    for (const std::string& h : split(line, ',')) names.emplace_back(trim(h));
    std::vector<Column> cols;
    std::vector<bool> seen_q(9 * robot.joint_count(), false);  // positions seen, by joint and coordinate (or component)
    std::map<std::string, std::size_t> seen;
    bool has_t = false;
    for (std::size_t c = 0; c < names.size(); ++c) {
        const std::string& h = names[c];
        const std::string where = o.joints + ":1: column " + std::to_string(c + 1) + " '" + tframe::detail::excerpt(h) + "'";
        if (h.empty()) throw FkError(where + ": an empty column name");
        if (!seen.emplace(h, c).second) throw FkError(where + ": the column appears twice");
        // --joint-column COLUMN=QUANTITY: the column holds QUANTITY, named as a column
        // would be, but a joint's own name first (a joint named 't', or ending in .vel
        // or .acc, has its position there).
        const auto mapped = o.joint_columns.find(h);
        if (mapped == o.joint_columns.end() && h == "t") {
            cols.push_back({Column::time, 0}), has_t = true;
            continue;
        }
        const std::string& quantity = mapped == o.joint_columns.end() ? h : mapped->second;
        // NAME, NAME.vel, NAME.acc for a joint of one coordinate; NAME.x, NAME.y,
        // NAME.theta (and their .vel, .acc) for a planar one; NAME.px … NAME.alphaz for a
        // floating one (kSuffix).
        const std::string& q = quantity;
        const auto& jn = robot.joint_names();
        const auto find = [&](const std::string& name) {
            return std::size_t(std::find(jn.begin(), jn.end(), name) - jn.begin());
        };
        std::size_t derivative = 0;
        std::string joint = q;
        const bool exact = mapped != o.joint_columns.end() && find(q) < jn.size();
        if (!exact && q.size() > 4 && q.compare(q.size() - 4, 4, ".vel") == 0) derivative = 1, joint = q.substr(0, q.size() - 4);
        if (!exact && q.size() > 4 && q.compare(q.size() - 4, 4, ".acc") == 0) derivative = 2, joint = q.substr(0, q.size() - 4);
        std::size_t j = find(joint);
        std::optional<Column> col;
        if (j < jn.size() && tframe::joint_kind(robot.joint_type(j)).positions == 1) {
            col = Column{Column::coordinate, j, derivative};
        } else if (const std::size_t dot = joint.rfind('.'); dot != std::string::npos) {
            const std::string owner = joint.substr(0, dot), part = joint.substr(dot + 1);
            j = find(owner);
            if (j < jn.size()) {
                const tframe::JointKind& kind = tframe::joint_kind(robot.joint_type(j));
                if (kind.type == tframe::JointType::floating && derivative == 0) {
                    for (std::size_t k = 0; k < 19; ++k)
                        if (part == kSuffix[k]) col = Column{Column::frame, j, k};
                } else {
                    for (std::size_t k = 0; k < kind.positions; ++k)
                        if (part == kind.coordinates[k]) col = Column{Column::coordinate, j, 3 * k + derivative};
                }
            }
        }
        if (!col) {
            if (const auto why = robot.without_column(joint))
                throw FkError(where + ": joint '" + joint + "' is " +
                              (why->fixed ? std::string("fixed") : "a mimic joint (it follows '" + why->master + "')") +
                              ": it takes no column");
            if (j < jn.size() && robot.joint_type(j) == tframe::JointType::floating)
                throw FkError(where + ": joint '" + joint + "' is floating: its columns are " + joint + ".px … " +
                              joint + ".alphaz (as fk writes a frame)");
            if (j < jn.size())
                throw FkError(where + ": joint '" + joint + "' is " +
                              std::string(tframe::joint_type_name(robot.joint_type(j))) + ": its columns are " + joint +
                              ".x, " + joint + ".y, " + joint + ".theta (and .vel, .acc)");
            if (mapped == o.joint_columns.end() && find(h) < jn.size())
                throw FkError(where + ": joint '" + h +
                              "' has a reserved name: a column 't' is the time and names ending in .vel or .acc are "
                              "rates; name its column with --joint-column COLUMN=" + h);
            throw FkError(where + ": unknown column (not 't', a moving joint of " + o.urdf +
                          ", or <joint>.vel / <joint>.acc)" +
                          (mapped == o.joint_columns.end() ? std::string() : " (--joint-column " + h + "=" + q + ")"));
        }
        if (col->kind == Column::coordinate ? col->index % 3 == 0 : col->index < 7) seen_q[col->joint * 9 + (col->kind == Column::coordinate ? col->index / 3 : col->index)] = true;
        cols.push_back(*col);
    }
    for (std::size_t j = 0; j < robot.joint_count(); ++j) {
        const tframe::JointKind& kind = tframe::joint_kind(robot.joint_type(j));
        const std::string& name = robot.joint_names()[j];
        if (kind.type == tframe::JointType::floating) {
            for (std::size_t c = 0; c < 7; ++c)
                if (!seen_q[j * 9 + c])
                    throw FkError(o.joints + ":1: no column '" + name + "." + kSuffix[c] + "' for floating joint '" +
                                  name + "' (its pose: " + name + ".px … " + name + ".qz)");
        } else {
            for (std::size_t k = 0; k < kind.positions; ++k)
                if (!seen_q[j * 9 + k]) {
                    const bool reserved = name == "t" || (name.size() > 4 && (name.compare(name.size() - 4, 4, ".vel") == 0 ||
                                                                              name.compare(name.size() - 4, 4, ".acc") == 0));
                    throw FkError(o.joints + ":1: no column for joint '" + name + "'" +
                                  (kind.positions == 1 ? std::string(" (its position)")
                                                       : " ('" + name + "." + std::string(kind.coordinates[k]) + "')") +
                                  (reserved ? ": a column 't' is the time and names ending in .vel or .acc are rates; "
                                              "name its column with --joint-column COLUMN=" + name
                                            : std::string()));
                }
        }
    }
    // Rows per chunk: --chunk, else up to 8192 whose joint states and results fit 32 MiB
    // (a robot of thousands of joints takes fewer rows, not gigabytes).
    constexpr std::size_t kChunkRows = 8192, kChunkBytes = std::size_t(32) << 20;
    std::size_t state_arrays = 0;
    for (std::size_t j = 0; j < robot.joint_count(); ++j) state_arrays += tframe::joint_state_arrays(robot.joint_type(j));
    const std::size_t row_bytes = (state_arrays + 21 * frames.size()) * sizeof(T);
    const std::size_t chunk =
        o.chunk.value_or(std::clamp<std::size_t>(kChunkBytes / std::max<std::size_t>(row_bytes, 1), 1, kChunkRows));

    tframe::cli::TextSink sink(o.out);
    {
        std::string header;
        if (has_t) header += "t";
        for (const std::string& f : o.frames)
            for (const char* s : kSuffix) header += (header.empty() ? "" : ",") + f + "." + s;
        sink.write(header + "\n");
    }
    tframe::cli::Progress progress(!o.report.quiet, size > 0 ? std::uint64_t(size) : 0, o.report.force_bar);
    std::uint64_t row_count = 0;
    std::vector<tframe::MovingFrameBatch<T>> results(frames.size());
    std::vector<tframe::MovingFrameBatch<T>*> ptrs;
    for (auto& r : results) ptrs.push_back(&r);
    std::vector<std::string> times;
    std::vector<std::size_t> row_lines;  // the line of each row of the chunk
    std::optional<tframe::JointStates<T>> states;
    std::vector<double> frame_values(19 * robot.joint_count(), 0.0);
    std::string text;
    bool done = false;
    while (!done) {
        // Read up to `chunk` rows.
        std::size_t rows = 0;
        if (!states || states->samples() != chunk) states.emplace(robot, chunk);
        tframe::JointStates<T>& s = *states;
        for (std::size_t j = 0; j < robot.joint_count(); ++j)
            if (robot.joint_type(j) != tframe::JointType::floating)  // (a floating joint's frame: set per row)
                for (std::size_t k = 0; k < tframe::joint_state_arrays(robot.joint_type(j)); ++k)
                    std::fill_n(s.array(j, k), s.samples(), T(0));
        times.clear();
        row_lines.clear();
        while (rows < chunk) {
            if (!std::getline(in, line)) {
                done = true;
                break;
            }
            ++line_no;
            if (trim(line).empty()) continue;
            const std::vector<std::string> fields = split(line, ',');
            if (fields.size() != cols.size())
                throw FkError(o.joints + ":" + std::to_string(line_no) + ": expected " + std::to_string(cols.size()) +
                              " values, got " + std::to_string(fields.size()));
            for (std::size_t c = 0; c < cols.size(); ++c) {
                const std::string_view f = trim(fields[c]);
                double v = 0;
                const auto read = tframe::detail::read_number(f, v);
                if (read != tframe::detail::NumberText::number || !std::isfinite(v) || !std::isfinite(T(v)))
                    throw FkError(o.joints + ":" + std::to_string(line_no) + ": column " + std::to_string(c + 1) +
                                  " '" + tframe::detail::excerpt(names[c]) + "': '" + tframe::detail::excerpt(f) +
                                  "' is not " +
                                  (read == tframe::detail::NumberText::number
                                       ? "a finite value" + std::string(std::is_same_v<T, float> ? " in float" : "")
                                       : tframe::detail::number_problem(read)));
                switch (cols[c].kind) {
                    case Column::time: times.emplace_back(f); break;
                    case Column::coordinate: s.array(cols[c].joint, cols[c].index)[rows] = T(v); break;
                    case Column::frame: frame_values[cols[c].joint * 19 + cols[c].index] = v; break;
                }
            }
            // Floating joints: the frame of the row's 19 values (ω, α in the parent's axes,
            // as fk writes them; absent ones zero).
            for (std::size_t j = 0; j < robot.joint_count(); ++j) {
                if (robot.joint_type(j) != tframe::JointType::floating) continue;
                const double* x = &frame_values[j * 19];
                const auto vec = [&](std::size_t k) { return tframe::Vec3<double>(x[k], x[k + 1], x[k + 2]); };
                const tframe::Quat<double> q(x[3], x[4], x[5], x[6]);
                if (!(q.norm() > 0))
                    throw FkError(o.joints + ":" + std::to_string(line_no) + ": the quaternion of floating joint '" +
                                  robot.joint_names()[j] + "' is zero");
                const tframe::Quat<double> u = q.normalized();
                const tframe::MovingFrame<double> fr(vec(0), u, vec(7), u.conjugate() * vec(10), vec(13),
                                                     u.conjugate() * vec(16));
                s.frame(j).set(rows, fr.template cast<T>());
                std::fill_n(&frame_values[j * 19], 19, 0.0);
            }
            row_lines.push_back(line_no);
            ++rows;
        }
        if (rows == 0) break;
        if (rows < s.samples()) {  // the last chunk: states of its own size
            tframe::JointStates<T> last(robot, rows);
            for (std::size_t j = 0; j < robot.joint_count(); ++j)
                for (std::size_t k = 0; k < tframe::joint_state_arrays(robot.joint_type(j)); ++k)
                    std::copy_n(s.array(j, k), rows, last.array(j, k));
            states.emplace(std::move(last));
        }
        robot.forward(*states, frames, base, ptrs);
        row_count += rows;
        text.clear();
        for (std::size_t i = 0; i < rows; ++i) {
            bool first = true;
            const auto sep = [&] {
                if (!first) text += ',';
                first = false;
            };
            if (has_t) sep(), text += times[i];
            for (std::size_t k = 0; k < results.size(); ++k) {
                const tframe::MovingFrame<T> f = results[k].get(i);
                const tframe::Vec3<T> w = f.ang_vel_parent(), al = f.ang_acc_parent();
                const T v[19] = {f.pos().x(), f.pos().y(), f.pos().z(), f.rot().w(), f.rot().x(), f.rot().y(),
                                 f.rot().z(), f.vel().x(), f.vel().y(), f.vel().z(), w.x(),       w.y(),
                                 w.z(),       f.acc().x(), f.acc().y(), f.acc().z(), al.x(),      al.y(), al.z()};
                for (std::size_t q = 0; q < 19; ++q)
                    if (!std::isfinite(v[q]))  // finite inputs whose products overflow T
                        throw FkError(o.joints + ":" + std::to_string(row_lines[i]) + ": the " + quantity_of(q) +
                                      " of frame '" + o.frames[k] + "' overflows a " + tframe::detail::scalar_name<T>() +
                                      " (the joint values, or the robot's origins, are too large)");
                for (const T x : v) sep(), tframe::cli::put_number(text, double(x));
            }
            text += '\n';
        }
        sink.write(text);
        const auto pos = in.tellg();
        progress.update(pos < 0 ? std::uint64_t(size) : std::uint64_t(pos));
    }
    if (in.bad()) throw FkError(o.joints + ": cannot read the file");
    sink.finish();
    progress.update(std::uint64_t(std::max<std::streamoff>(size, 0)));
    std::string listed;
    for (const std::string& f : o.frames) listed += (listed.empty() ? "" : ",") + f;
    tframe::cli::print_summary(o.report, row_count, "rows", o.joints,
                               "through " + o.urdf + ": " + listed + " in '" + robot.frame_name(base) + "' (" +
                                   tframe::detail::scalar_name<T>() + ")",
                               o.out);
    return 0;
}

}  // namespace

namespace {
const tframe::cli::Option kJoints{"--joints", "TRAJ.csv", "the joint trajectory: a header row, t, a column per joint"};
const tframe::cli::Option kJointColumn{"--joint-column", "COLUMN=JOINT", "what a column holds, by its name", true};
}  // namespace

const tframe::cli::Options tframe::cli::kFkOptions = {
    &kJoints,       &opt::frames, &opt::base,  &opt::out,   &opt::use_float, &opt::threads,
    &opt::chunk,    &opt::quiet,  &opt::progress, &kJointColumn};

const char* const tframe::cli::kFkUsage =
    "  tframe fk ROBOT.urdf --joints TRAJ.csv --frame F1,F2,... [--base LINK] [--float] [--out OUT.csv]\n"
    "         [--threads N] [--chunk ROWS] [--joint-column COLUMN=JOINT ...] [--quiet | --progress]\n";

/// `tframe fk …` (argv[1] is "fk"); returns the exit code.
int tframe::cli::fk_command(int argc, char** argv) {
    return run_command(kFkUsage, [&] {
        const FkOptions o = parse_fk(argc, argv);
        std::optional<tbb::global_control> limit;
        if (o.threads) limit.emplace(tbb::global_control::max_allowed_parallelism, *o.threads);
        return o.use_float ? run_fk<float>(o) : run_fk<double>(o);
    });
}
