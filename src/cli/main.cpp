// src/cli/main.cpp - the `tframe` command-line tool.
//
//   tframe info IN
//   tframe transform IN [--out] OUT [--pos x,y,z] [--quat-wxyz w,x,y,z | --quat-xyzw x,y,z,w | --rpy r,p,y
//                    | --axis-angle-rad x,y,z,rad | --axis-angle-deg x,y,z,deg]
//   tframe transform IN [--out] OUT --chain CHAIN.json [--frame FRAME] [--base FRAME] [--at SECONDS]
//       [--ascii] [--threads N] [--chunk N] [--quiet | --progress]
//
// transform maps every vertex position p (given in the input frame) to the output frame,
// p' = p >> χ_{in,(out)}; normals (nx, ny, nz) rotate with it; every other element and
// property is copied unchanged. The file streams through in chunks (bounded memory);
// OUT appears only when complete (tframe::OutputFile), so nothing is lost on error. The
// rules for files and their tests: docs/robustness.md.
#include <signal.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "commands.hpp"
#include "tframe/batch.hpp"
#include "tframe/checked.hpp"
#include "tframe/cloud.hpp"
#include "tframe/frame_graph.hpp"
#include "tframe/frame_tree.hpp"
#include "tframe/output_file.hpp"
#include "tframe/pcd.hpp"
#include "tframe/ply.hpp"
#include "tframe/rotations.hpp"
#include "tframe/tframe.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "text_output.hpp"
#include "vertex_checks.hpp"

namespace {

using tframe::Frame;
using tframe::Named;
using Quatd = tframe::Quat<double>;
using Vec3d = tframe::Vec3<double>;

using tframe::cli::ParsedArgs;
using tframe::cli::parse_numbers;
using tframe::cli::parse_whole;
using tframe::cli::UsageError;

/// Values held per chunk while a file streams through (its records in their own types).
constexpr std::size_t kChunkBytes = std::size_t(256) << 10;

/// The options of transform (src/cli/options.hpp).
const tframe::cli::Options kTransformOptions =
    tframe::cli::Options{&tframe::cli::opt::out_ply, &tframe::cli::opt::chain, &tframe::cli::opt::frame,
                         &tframe::cli::opt::base, &tframe::cli::opt::at_time} +
    tframe::cli::inline_frame_options() +
    tframe::cli::Options{&tframe::cli::opt::ascii, &tframe::cli::opt::threads, &tframe::cli::opt::chunk,
                         &tframe::cli::opt::quiet, &tframe::cli::opt::progress};

/// The usage of every command: info and transform here, the others from their files.
const std::string kTransformUsage =
    "  tframe transform IN OUT [--pos x,y,z] [--quat-wxyz w,x,y,z | --quat-xyzw x,y,z,w | --rpy r,p,y\n"
    "                   | --axis-angle-rad x,y,z,radians | --axis-angle-deg x,y,z,degrees]\n"
    "  tframe transform IN OUT --chain CHAIN.json [--frame FRAME] [--base FRAME] [--at SECONDS]\n";
const std::string kCommonNote =
    "Clouds (IN, OUT) are PLY or PCD: read by their content, written in the format of OUT's extension.\n"
    "Angles are in radians unless the option says -deg; quaternions say their order (-wxyz, -xyzw).\n"
    "Every command: --out FILE, --quiet, --progress, --threads N, --chunk N; `tframe CMD --help` lists its options.\n";
const std::string kUsage = std::string("  tframe info IN\n") + kTransformUsage + tframe::cli::kFkUsage +
                           tframe::cli::kTrajectoryUsage + tframe::cli::kLookupUsage + tframe::cli::kDeskewUsage +
                           "  tframe --version; tframe CMD --help\n" + kCommonNote;

/// printf into a string.
template <class... A>
void appendf(std::string& out, const char* format, A... args) {
    const int n = std::snprintf(nullptr, 0, format, args...);
    if (n <= 0) return;
    const std::size_t at = out.size();
    out.resize(at + std::size_t(n) + 1);
    std::snprintf(out.data() + at, std::size_t(n) + 1, format, args...);
    out.resize(at + std::size_t(n));
}

int info(const ParsedArgs& o) {
    if (o.positional.size() != 1) throw UsageError("info takes one file");

    const auto reader = tframe::cloud::open(o.positional[0]);
    auto& r = *reader;
    r.keep_list_items(false);  // every value is checked; only the coordinates are kept
    const auto& h = r.header();
    // The report is printed once the whole file has been read: a file with an error
    // prints the error alone (src/cli/text_output.hpp), and a failed write to stdout is
    // an error.
    std::string report;
    if (h.format == tframe::cloud::Format::ply) {
        appendf(report, "%s: PLY %s, %zu element(s)\n", o.positional[0].c_str(), h.encoding.c_str(), h.elements.size());
    } else {
        const auto n = static_cast<unsigned long long>(h.elements[0].count);
        appendf(report, "%s: PCD %s, %llu point(s)", o.positional[0].c_str(), h.encoding.c_str(), n);
        if (h.height > 1)
            appendf(report, ", organized: %llu x %llu\n", static_cast<unsigned long long>(h.width),
                    static_cast<unsigned long long>(h.height));
        else
            report += ", unorganized\n";
        const auto& v = h.viewpoint;
        appendf(report, "  viewpoint: position (%.17g, %.17g, %.17g), rotation (w, x, y, z) (%.17g, %.17g, %.17g, %.17g)\n",
                v[0], v[1], v[2], v[3], v[4], v[5], v[6]);
    }
    for (const auto& e : h.elements) {
        appendf(report, "  element %s: %llu\n", e.name.c_str(), static_cast<unsigned long long>(e.count));
        for (const auto& p : e.properties) {
            if (p.is_list)
                appendf(report, "    list %s %s %s\n", tframe::cloud::type_name(p.count_type), tframe::cloud::type_name(p.type),
                        p.name.c_str());
            else if (p.count != 1)
                appendf(report, "    %s %s[%u]\n", tframe::cloud::type_name(p.type), p.name.c_str(), unsigned(p.count));
            else
                appendf(report, "    %s %s\n", tframe::cloud::type_name(p.type), p.name.c_str());
        }
    }
    // The whole file is read (and checked), a chunk at a time; only the vertex
    // coordinates are looked at.
    std::string why;
    const auto cols = tframe::cloud::find_vertex_columns(h, why);
    Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    std::uint64_t missing = 0;
    tframe::cloud::Chunk chunk;
    while (const auto e = r.current_element()) {
        if (!cols || *e != cols->element) {
            r.skip_element();
            continue;
        }
        r.read(chunk, kChunkBytes, kChunkBytes);
        for (std::size_t i = 0; i < chunk.size; ++i) {
            const Vec3d p(chunk.columns[cols->x].get(i), chunk.columns[cols->y].get(i), chunk.columns[cols->z].get(i));
            if (p.hasNaN()) {
                ++missing;
                continue;
            }
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
    }
    if (!cols) {
        appendf(report, "  (no bounding box: %s)\n", why.c_str());
    } else if (lo.x() <= hi.x()) {
        appendf(report, "  bounding box: x [%g, %g], y [%g, %g], z [%g, %g]\n", lo.x(), hi.x(), lo.y(), hi.y(), lo.z(),
                hi.z());
    }
    if (missing > 0)
        appendf(report, "  %llu vertices with NaN coordinates (missing points)\n", static_cast<unsigned long long>(missing));
    tframe::cli::TextSink out("");
    out.write(report);
    out.finish();
    return 0;
}

using tframe::cli::Progress;
using tframe::cli::Place;
using tframe::cli::vertex_error;
using tframe::cli::number;

// ---- moving the coordinates of one chunk ----
//
// The rules (docs/robustness.md, src/cli/vertex_checks.hpp): a NaN coordinate marks a
// missing point, written back as NaN, NaN, NaN; an infinite input or a result the
// property's type cannot hold is an error naming the vertex. Float columns go through the
// float kernels, double columns through the double ones, anything else (integers, mixed
// types) through double and back.

template <class T>
void move(T* x, T* y, T* z, std::size_t n, const Frame<double>& f, const Place& at, const char* type) {
    tframe::cli::checked_move(x, y, z, n, at, "transformed", type, [&] {
        auto pts = tframe::view_points(x, y, z, n);
        if constexpr (std::is_same_v<T, double>)
            pts >>= f;  // p' = p >> χ_{in,(out)}
        else
            pts >>= f.cast<T>();
    });
}

/// Stores a double result into a column of another type, or names the vertex it does not fit.
template <class V>
void store_back(tframe::cloud::Column& c, const std::vector<double>& v, std::size_t n, const Place& at, std::size_t k) {
    auto out = c.as<V>();
    for (std::size_t i = 0; i < n; ++i) {
        const double d = v[i];
        if constexpr (std::is_integral_v<V>) {
            if (std::isnan(d))
                vertex_error(at, i, std::string("a missing point (a NaN coordinate) cannot be written: ") +
                                        at.names[k] + " is an integer property (" +
                                        tframe::cloud::type_name(tframe::cloud::type_of<V>()) + "), which holds no NaN");
            const double r = std::nearbyint(d);
            if (!(r >= double(std::numeric_limits<V>::min()) && r <= double(std::numeric_limits<V>::max())))
                vertex_error(at, i, std::string("the transformed ") + at.names[k] + " = " + number(d) +
                                        " does not fit the property's type " +
                                        tframe::cloud::type_name(tframe::cloud::type_of<V>()) + " (" +
                                        std::to_string(std::numeric_limits<V>::min() + 0) + " to " +
                                        std::to_string(std::numeric_limits<V>::max() + 0) + ")");
            out[i] = V(r);
        } else {
            if (std::isfinite(d) && !std::isfinite(V(d)))
                vertex_error(at, i, std::string("the transformed ") + at.names[k] + " overflows " +
                                        tframe::cloud::type_name(tframe::cloud::type_of<V>()));
            out[i] = V(d);
        }
    }
}

/// Moves three columns of a chunk by f (a position) or its rotation (a direction).
void move_columns(tframe::cloud::Chunk& chunk, const std::array<std::size_t, 3>& cols, const Frame<double>& f,
                  const Place& at) {
    using tframe::cloud::Type;
    auto& cx = chunk.columns[cols[0]];
    auto& cy = chunk.columns[cols[1]];
    auto& cz = chunk.columns[cols[2]];
    const std::size_t n = chunk.size;
    const Type t = cx.type();
    if (cy.type() == t && cz.type() == t && (t == Type::float32 || t == Type::float64)) {
        if (t == Type::float32)
            move(cx.as<float>().data(), cy.as<float>().data(), cz.as<float>().data(), n, f, at, "float");
        else
            move(cx.as<double>().data(), cy.as<double>().data(), cz.as<double>().data(), n, f, at, "double");
        return;
    }
    std::vector<double> v[3];
    for (std::size_t k = 0; k < 3; ++k) {
        v[k].resize(n);
        for (std::size_t i = 0; i < n; ++i) v[k][i] = chunk.columns[cols[k]].get(i);
    }
    move(v[0].data(), v[1].data(), v[2].data(), n, f, at, "double");
    for (std::size_t k = 0; k < 3; ++k) {
        auto& c = chunk.columns[cols[k]];
        std::visit([&](auto& values) {
            using V = typename std::decay_t<decltype(values)>::value_type;
            store_back<V>(c, v[k], n, at, k);
        }, c.values);
    }
}

void on_signal(int sig) {
    tframe::OutputFile::remove_temporaries();
    ::signal(sig, SIG_DFL);
    ::raise(sig);
}

/// Removes the output's temporary on every signal whose default action ends the program
/// (and that can be caught: not SIGKILL); a signal the caller set to be ignored stays so.
void remove_temporaries_on_signals() {
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigfillset(&sa.sa_mask);  // one handler at a time
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE, SIGXFSZ, SIGXCPU, SIGUSR1, SIGUSR2, SIGALRM,
                    SIGVTALRM, SIGPROF, SIGPWR, SIGSTKFLT, SIGIO}) {
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
        ::sigaction(sig, &sa, nullptr);
    }
}

/// IN and OUT: `IN OUT` or `IN --out OUT` (one of them).
std::pair<std::string, std::string> in_and_out(const ParsedArgs& o, const char* command) {
    const auto out = o.get("--out");
    if (o.positional.size() == 2 && !out) return {o.positional[0], o.positional[1]};
    if (o.positional.size() == 1 && out) return {o.positional[0], *out};
    if (o.positional.size() == 2 && out)
        throw UsageError(std::string(command) + ": the output is given twice ('" + o.positional[1] + "' and --out " +
                         *out + ")");
    throw UsageError(std::string(command) + " takes an input and an output file (IN OUT or IN --out OUT)");
}

/// The path from `frame` up to the common ancestor and down to `base` holds a moving edge.
std::optional<std::string> moving_edge(const tframe::FrameGraph<double>& g, const std::string& frame,
                                       const std::string& base) {
    const auto up = [&](const std::string& f) {
        std::vector<std::string> v{f};
        while (const auto p = g.parent(v.back())) v.push_back(*p);
        return v;
    };
    const std::vector<std::string> a = up(frame), b = up(base);
    for (const auto* side : {&a, &b})
        for (const std::string& f : *side) {
            if (std::find(a.begin(), a.end(), f) != a.end() && std::find(b.begin(), b.end(), f) != b.end()) break;
            const tframe::EdgeKind k = g.edge_kind(f);
            if (k == tframe::EdgeKind::robot || k == tframe::EdgeKind::trajectory)
                return std::string(tframe::edge_kind_name(k)) + " edge of '" + f + "'";
        }
    return std::nullopt;
}

int transform(const ParsedArgs& o) {
    const auto [in_path, out_path] = in_and_out(o, "transform");
    const tframe::cli::Report report = tframe::cli::report_option(o);
    Frame<double> f;
    std::string description;
    if (o.has("--chain")) {
        if (tframe::cli::has_inline_frame(o, "--"))
            throw UsageError("give either --chain or an inline transform (--pos, --quat-wxyz, ...), not both");
        const std::string& path = o.one("--chain");
        // A frame graph (robots, trajectories) is looked up at --at SECONDS; a chain file
        // of static frames needs no time.
        const tframe::FrameGraph<double> g = tframe::FrameGraph<double>::load(path);
        const std::string from = o.has("--frame") ? o.one("--frame") : g.default_from().value_or("");
        const std::string to = o.has("--base") ? o.one("--base") : g.default_to().value_or("");
        if (from.empty() || to.empty())
            throw UsageError("the chain needs --frame and --base (or \"from\" and \"to\" in the file)");
        description = "chi_{" + from + ",(" + to + ")}";
        if (g.robot_count() == 0 && g.trajectory_count() == 0) {
            // Static frames: the chain file's checked composition (no time needed, --at ignored).
            const auto named = tframe::load_chain(path).tree.resolve(from, to);
            f = named.value();
            description = "chi_{" + std::string(named.child()) + ",(" + std::string(named.parent()) + ")}";
        } else {
            (void)g.id(from), (void)g.id(to);  // (unknown frames: the graph's error, naming the file)
            double t = 0;
            if (o.has("--at")) {
                t = parse_numbers("--at", o.one("--at"), 1)[0];
                description += " at t = " + o.one("--at") + " s";
            } else if (const auto moving = moving_edge(g, from, to)) {
                throw UsageError(path + ": the path from '" + from + "' to '" + to + "' moves (the " + *moving +
                                 "): give the time with --at SECONDS");
            }
            const std::vector<double> times{t};
            try {
                f = g.lookup_poses(from, to, times).get(0);
            } catch (const tframe::TrajectoryError& e) {
                throw std::runtime_error(std::string(tframe::cli::without_prefix(e.what())) + " (--at " +
                                         o.get("--at").value_or("") + ")");
            }
        }
    } else {
        if (o.has("--frame") || o.has("--base")) throw UsageError("--frame and --base need --chain");
        if (o.has("--at")) throw UsageError("--at needs --chain (a frame graph)");
        f = tframe::cli::inline_frame(o, "--");
        description = "the inline frame";
    }
    if (!f.pos().allFinite())
        throw std::runtime_error("the frame " + description + " is not finite (its position overflows a double)");
    const tframe::cli::ThreadLimit threads(o);
    const std::size_t chunk_records = tframe::cli::chunk_option(o, kChunkBytes);  // (the byte budget binds first)

    const auto in = tframe::cloud::open(in_path);
    auto& reader = *in;
    // The output's format is its extension's (.ply, .pcd; any other: the input's).
    tframe::cloud::Format out_format = reader.header().format;
    try {
        out_format = tframe::cloud::format_of_path(out_path);
    } catch (const tframe::cloud::Error&) {
    }
    std::string why;
    const auto cols = tframe::cloud::find_vertex_columns(reader.header(), why);
    if (!cols) throw std::runtime_error(in_path + ": nothing to transform: " + why);
    // The viewpoint (PCD: the sensor's pose in the cloud's frame) moves with the cloud.
    tframe::cloud::Header moved = reader.header();
    if (moved.viewpoint != tframe::cloud::kIdentityViewpoint || moved.format == tframe::cloud::Format::pcd) {
        const auto& v = moved.viewpoint;
        Quatd q(v[3], v[4], v[5], v[6]);
        if (!(q.norm() > 0)) throw std::runtime_error(in_path + ": the VIEWPOINT's rotation is zero");
        q.normalize();
        const Frame<double> sensor = Frame<double>(Vec3d(v[0], v[1], v[2]), q) >> f;  // χ_{sensor,(out)}
        const Quatd r = sensor.rot();
        moved.viewpoint = {sensor.pos().x(), sensor.pos().y(), sensor.pos().z(), r.w(), r.x(), r.y(), r.z()};
    }
    const tframe::cloud::Header header =
        tframe::cloud::convert(moved, out_format, o.flags.count("--ascii") ? "ascii" : "", in_path);
    // The output's header is the input's in another format: checked against the
    // reader's rules (its size changes with the format line) before the output exists,
    // an error naming the input.
    tframe::cloud::check_header(header, in_path);

    std::uint64_t vertices = 0;
    const auto writer = tframe::cloud::create(out_path, header);
    Progress progress(!report.quiet, reader.file_size(), report.force_bar);
    const Frame<double> rotation_only(Vec3d::Zero(), f.rot());
    const auto& nn = cols->normal_names;
    tframe::cloud::Chunk chunk;
    while (const auto e = reader.current_element()) {
        const bool is_vertex = *e == cols->element;
        reader.read(chunk, chunk_records, kChunkBytes);
        if (is_vertex) {
            move_columns(chunk, {cols->x, cols->y, cols->z}, f, Place{in_path, vertices, {"x", "y", "z"}, "point"});
            if (cols->normal)
                move_columns(chunk, *cols->normal, rotation_only,
                             Place{in_path, vertices, {nn[0].c_str(), nn[1].c_str(), nn[2].c_str()}, "normal"});
            vertices += chunk.size;
        }
        writer->write(chunk);
        progress.update(reader.position());
    }
    writer->close();
    tframe::cli::print_summary(report, vertices, "vertices", in_path,
                               "through " + description + " (" + std::string(tframe::cloud::format_name(header.format)) +
                                   " " + header.encoding + ")",
                               out_path);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    remove_temporaries_on_signals();
    return tframe::cli::run_command(kUsage.c_str(), [&] {
        if (argc < 2) throw UsageError("no command");
        const std::string cmd = argv[1];
        if (cmd == "-h" || cmd == "--help" || cmd == "help") {
            std::printf("usage:\n%s", kUsage.c_str());
            return 0;
        }
        if (cmd == "--version" || cmd == "-V") {
            std::printf("tframe %s\n", TFRAME_VERSION);
            return 0;
        }
        // `tframe CMD --help` (or -h anywhere after CMD): that command's usage on stdout, exit 0.
        for (int i = 2; i < argc; ++i)
            if (std::string_view(argv[i]) == "--help" || std::string_view(argv[i]) == "-h") {
                namespace cli = tframe::cli;
                static const std::map<std::string, std::string> kCommandUsage = {
                    {"info", "  tframe info IN\n"},
                    {"transform", kTransformUsage + cli::options_help(kTransformOptions)},
                    {"fk", std::string(cli::kFkUsage) + cli::options_help(cli::kFkOptions)},
                    {"trajectory", std::string(cli::kTrajectoryUsage) + cli::options_help(cli::kTrajectoryOptions)},
                    {"lookup", std::string(cli::kLookupUsage) + cli::options_help(cli::kLookupOptions)},
                    {"deskew", std::string(cli::kDeskewUsage) + cli::options_help(cli::kDeskewOptions)},
                };
                const auto it = kCommandUsage.find(cmd);
                if (it == kCommandUsage.end()) throw UsageError("unknown command '" + cmd + "'");
                std::printf("usage:\n%s", it->second.c_str());
                return 0;
            }
        if (cmd == "fk") return tframe::cli::fk_command(argc, argv);
        if (cmd == "trajectory") return tframe::cli::trajectory_command(argc, argv);
        if (cmd == "lookup") return tframe::cli::lookup_command(argc, argv);
        if (cmd == "deskew") return tframe::cli::deskew_command(argc, argv);
        if (cmd != "info" && cmd != "transform") throw UsageError("unknown command '" + cmd + "'");
        // A usage error of info or transform shows that command's usage.
        static const std::string usage = cmd == "info" ? std::string("  tframe info IN\n")
                                                       : kTransformUsage + kCommonNote;
        return tframe::cli::run_command(usage.c_str(), [&] {
            const ParsedArgs o = tframe::cli::parse_args(
                argc, argv, cmd == "info" ? tframe::cli::Options{&tframe::cli::opt::quiet} : kTransformOptions);
            try {
                return cmd == "info" ? info(o) : transform(o);
            } catch (const std::bad_alloc&) {
                throw std::runtime_error((o.positional.empty() ? std::string("tframe") : o.positional[0]) +
                                         ": out of memory (a single record larger than the memory left?)");
            }
        });
    });
}
