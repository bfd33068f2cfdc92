// src/cli/deskew.cpp - `tframe deskew`: LiDAR motion compensation of a PLY or PCD scan whose
// vertices carry their own time.
//
//   tframe deskew IN [--out] OUT --trajectory POSES.tum [--interp linear|cubic]
//          [--extrapolation none|clamp|extend] [--out-frame sensor|world]
//          [--extrinsic-pos x,y,z --extrinsic-quat-wxyz w,x,y,z | ... | --chain FILE --frame SENSOR --base BODY]
//   tframe deskew IN [--out] OUT --chain GRAPH.json [--frame SENSOR] [--base B] [--out-frame sensor|base]
//   common: [--time-field NAME] [--time-unit s|ms|us|ns] [--time-offset SECONDS] [--ref start|mid|end|SECONDS]
//          [--threads N] [--chunk N] [--ascii] [--quiet | --progress]
//
// Along a trajectory: vertex i, measured in the sensor frame at t_i = offset + value /
// (values per second), goes to the sensor frame at t_ref: p' = p >> χ_{s,(w)}(t_i) <<
// χ_{s,(w)}(t_ref) (tframe::deskew), or to the world with --out-frame world; χ_{s,(w)} =
// χ_{s,(body)} >> χ_{body,(w)}(t), the extrinsic inline or from a static chain file.
// Through a frame graph (--chain without --trajectory): χ_{s,(B)}(t_i) is the graph's
// lookup of --frame in --base at each point's time (a LiDAR on a moving arm on a moving
// base): p' = p >> χ_{s,(B)}(t_i) << χ_{s,(B)}(t_ref), or p >> χ_{s,(B)}(t_i) with
// --out-frame base (B's coordinates).
// --ref start/mid/end: the earliest point time, the midpoint of earliest and latest, the
// latest (a first pass over the time column); default mid. Normals turn with their
// points; every other property, the time field included, is written back unchanged.
// Streams in chunks (bounded memory); the output appears only when complete.
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "vertex_checks.hpp"
#include "tframe/detail/messages.hpp"
#include "tframe/frame_graph.hpp"
#include "tframe/frame_tree.hpp"
#include "tframe/cloud.hpp"
#include "tframe/trajectory.hpp"

namespace tframe::cli {

const char* const kDeskewUsage =
    "  tframe deskew IN OUT --trajectory POSES.tum [--interp linear|cubic] [--extrapolation none|clamp|extend]\n"
    "         [--out-frame sensor|world] [--extrinsic-pos x,y,z] [--extrinsic-quat-wxyz w,x,y,z | --extrinsic-quat-xyzw\n"
    "         x,y,z,w | --extrinsic-rpy r,p,y | --extrinsic-axis-angle-rad|-deg x,y,z,a | --chain FILE --frame SENSOR\n"
    "         --base BODY]\n"
    "  tframe deskew IN OUT --chain GRAPH.json [--frame SENSOR] [--base B] [--out-frame sensor|base]\n"
    "         and either: [--time-field NAME] [--time-unit s|ms|us|ns] [--time-offset SECONDS]\n"
    "         [--ref start|mid|end|SECONDS] [--threads N] [--chunk N] [--ascii] [--quiet | --progress]\n";

namespace {
const Option kTrajectory{"--trajectory", "POSES.tum", "the body's poses in the world (TUM: t x y z qx qy qz qw)"};
const Option kTimeField{"--time-field", "NAME", "the vertex property holding the point times (default t, time or timestamp)"};
const Option kTimeUnit{"--time-unit", "s|ms|us|ns", "the unit of the time field (default s)"};
const Option kTimeOffset{"--time-offset", "SECONDS", "added to every point time (after the unit)"};
const Option kOutFrame{"--out-frame", "sensor|world|base",
                       "the output's frame: the sensor at --ref (default), the trajectory's world, the graph's --base"};
const Option kRef{"--ref", "start|mid|end|SECONDS", "the time of the sensor frame the points go to (default mid)"};
}  // namespace

const Options kDeskewOptions =
    Options{&opt::out_ply, &kTrajectory, &opt::chain, &opt::frame, &opt::base, &kTimeField, &kTimeUnit, &kTimeOffset,
            &kOutFrame, &kRef, &opt::interp, &opt::extrapolation} +
    extrinsic_options() + Options{&opt::ascii, &opt::threads, &opt::chunk, &opt::quiet, &opt::progress};

namespace {

constexpr std::size_t kChunkBytes = std::size_t(256) << 10;

std::string num(double v) {
    std::ostringstream o;
    o.precision(17);
    o << v;
    return o.str();
}

struct Setup {
    std::string in, out, poses;  ///< poses: the TUM trajectory (empty: through the graph)
    std::string graph, frame, base;  ///< the frame graph and the lookup (graph mode)
    Interp interp = Interp::cubic;
    Extrapolation extrapolation = Extrapolation::none;
    std::optional<std::string> time_field;
    double per_second = 1, offset = 0;  ///< --time-unit as values per second (1, 10³, 10⁶, 10⁹)
    bool to_world = false;              ///< the trajectory's world, or the graph's base
    std::string ref = "mid";            ///< start, mid, end or a number
    Frame<double> sensor_in_body;
    Report report;
    bool ascii = false;
    std::size_t chunk_records = kChunkBytes;
};

/// The times the point times must lie in (none to check: ±infinity) and what they are, for messages.
struct TimeRange {
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    std::string what;  ///< "the trajectory's time range", ...
    std::string file;
    bool check = true;
};

/// The vertex element's columns that deskew reads.
struct Columns {
    std::size_t element = 0, x = 0, y = 0, z = 0, time = 0;
    std::optional<std::array<std::size_t, 3>> normal;
    std::array<std::string, 3> normal_names;
    std::string time_name;
};

Columns find_columns(const cloud::Header& h, const Setup& s) {
    std::string why;
    const std::vector<std::string> names =
        s.time_field ? std::vector<std::string>{*s.time_field} : std::vector<std::string>{"t", "time", "timestamp"};
    const auto v = cloud::find_vertex_columns(h, why, names);
    if (!v) throw std::runtime_error(s.in + ": " + why);
    Columns c;
    c.element = v->element;
    c.x = v->x, c.y = v->y, c.z = v->z;
    c.normal = v->normal;
    c.normal_names = v->normal_names;
    if (!v->time) {
        std::string props;
        for (const auto& p : h.elements[v->element].properties) props += (props.empty() ? "" : ", ") + p.name;
        throw std::runtime_error(s.in + ": no time field " +
                                 (s.time_field ? "'" + *s.time_field + "'" : std::string("(none of t, time, timestamp)")) +
                                 " in the vertex element; its properties: " + props +
                                 " (choose one with --time-field NAME)");
    }
    c.time = *v->time;
    c.time_name = v->time_name;
    // The time field is written back unchanged: it cannot also be a coordinate that turns.
    const bool coordinate = c.time == c.x || c.time == c.y || c.time == c.z;
    const bool normal = c.normal && std::find(c.normal->begin(), c.normal->end(), c.time) != c.normal->end();
    if (coordinate || normal)
        throw std::runtime_error(s.in + ": the time field '" + c.time_name + "' is a " +
                                 (coordinate ? "coordinate" : "normal component") +
                                 " of the vertices, which deskew turns; the time field is kept as it is (choose "
                                 "another with --time-field NAME)");
    return c;
}

/// The point times of a chunk, each checked: a number, inside the range.
inline void chunk_times(const cloud::Column& col, std::size_t n, const Setup& s, std::uint64_t first, const TimeRange& range,
                        std::vector<double>& t) {
    t.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        // Divided, not multiplied by 1e-3 (which is not 1/1000 in binary): 9 ms is the
        // double nearest 0.009 s, so a scan's last time can equal the last pose's.
        t[i] = s.offset + col.get(i) / s.per_second;
        if (!std::isfinite(t[i]))
            throw std::runtime_error(s.in + ": vertex " + std::to_string(first + i) + ": time " + num(t[i]) + " is not finite");
        if (range.check && !(t[i] >= range.lo && t[i] <= range.hi))
            throw std::runtime_error(s.in + ": vertex " + std::to_string(first + i) + ": time " + num(t[i]) +
                                     " s is outside " + range.what + " [" + num(range.lo) + ", " + num(range.hi) +
                                     "] (" + range.file + ")");
    }
}

/// The earliest and latest point time (a first pass over the time column); none for a
/// scan without vertices.
inline std::optional<std::pair<double, double>> time_range(const Setup& s, const Columns& c, const TimeRange& range) {
    const auto in = cloud::open(s.in);
    auto& r = *in;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    std::uint64_t first = 0;
    cloud::Chunk chunk;
    std::vector<double> t;
    while (const auto e = r.current_element()) {
        if (*e != c.element) {
            r.skip_element();
            continue;
        }
        r.read(chunk, s.chunk_records, kChunkBytes);
        chunk_times(chunk.columns[c.time], chunk.size, s, first, range, t);
        for (double x : t) lo = std::min(lo, x), hi = std::max(hi, x);
        first += chunk.size;
    }
    if (first == 0) return std::nullopt;
    return std::pair{lo, hi};
}

/// The reference time of --ref (start, mid, end: from the scan's times), checked against
/// the range; `no_points` when the scan has no vertices.
inline double reference_time(const Setup& s, const Columns& c, const TimeRange& range, bool& no_points) {
    double t_ref = 0;
    if (s.ref == "start" || s.ref == "mid" || s.ref == "end") {
        const auto times = time_range(s, c, range);
        no_points = !times;
        const double any = std::isfinite(range.lo) ? range.lo : std::isfinite(range.hi) ? range.hi : 0.0;
        const auto [lo, hi] = times.value_or(std::pair{any, any});
        t_ref = s.ref == "start" ? lo : s.ref == "end" ? hi : lo + 0.5 * (hi - lo);
    } else {
        t_ref = parse_numbers("--ref", s.ref, 1)[0];
    }
    if (range.check && !(t_ref >= range.lo && t_ref <= range.hi))
        throw std::runtime_error("the reference time " + num(t_ref) + " s (--ref " + s.ref + ") is outside " +
                                 range.what + " [" + num(range.lo) + ", " + num(range.hi) + "] (" + range.file + ")");
    return t_ref;
}

/// The output's header: the input's in the output's format (its extension's: .ply, .pcd;
/// any other, the input's). The viewpoint is kept as it is.
cloud::Header output_header(const cloud::Header& in, const Setup& s) {
    cloud::Format to = in.format;
    try {
        to = cloud::format_of_path(s.out);
    } catch (const cloud::Error&) {
    }
    return cloud::convert(in, to, s.ascii ? "ascii" : "", s.in);
}

/// The one chunk loop of both deskews: the input, element by element, into the output;
/// in each chunk of vertices their times (chunk_times), then the points moved by
/// points(p, t) and the normals by directions(n, t) (p, n: views of the chunk's columns;
/// t: the chunk's times), each between the checks of src/cli/vertex_checks.hpp (NaN marks
/// a missing point, infinity in or out is an error naming the vertex). Returns the number
/// of vertices.
template <class T, class Points, class Directions>
std::uint64_t deskew_chunks(const Setup& s, const Columns& c, const TimeRange& range, const Points& points,
                            const Directions& directions) {
    const auto in = cloud::open(s.in);
    auto& reader = *in;
    const auto writer = cloud::create(s.out, output_header(reader.header(), s));
    Progress progress(!s.report.quiet, reader.file_size(), s.report.force_bar);
    cloud::Chunk chunk;
    std::vector<double> t;
    std::uint64_t vertices = 0;
    while (const auto e = reader.current_element()) {
        const bool is_vertex = *e == c.element;
        reader.read(chunk, s.chunk_records, kChunkBytes);
        if (is_vertex && chunk.size > 0) {
            const std::size_t n = chunk.size;
            chunk_times(chunk.columns[c.time], n, s, vertices, range, t);
            const auto view = [&](std::size_t x, std::size_t y, std::size_t z, const char* what) {
                auto &cx = chunk.columns[x], &cy = chunk.columns[y], &cz = chunk.columns[z];
                if (cx.type() != cloud::type_of<T>() || cy.type() != cloud::type_of<T>() || cz.type() != cloud::type_of<T>())
                    throw std::runtime_error(s.in + ": the vertex " + what);
                return view_points(cx.as<T>().data(), cy.as<T>().data(), cz.as<T>().data(), n);
            };
            const auto checked = [&](auto& v, const Place& at, const auto& move) {
                checked_move(v.component(0), v.component(1), v.component(2), n, at, "deskewed",
                             detail::scalar_name<T>(), move);
            };
            auto p = view(c.x, c.y, c.z, "coordinates x, y, z must be all float or all double");
            checked(p, Place{s.in, vertices, {"x", "y", "z"}, "point"}, [&] { points(p, t); });
            if (c.normal) {
                auto nv = view((*c.normal)[0], (*c.normal)[1], (*c.normal)[2],
                               std::is_same_v<T, float> ? "normals nx, ny, nz must be float, as x, y, z are"
                                                        : "normals nx, ny, nz must be double, as x, y, z are");
                const auto& nn = c.normal_names;
                checked(nv, Place{s.in, vertices, {nn[0].c_str(), nn[1].c_str(), nn[2].c_str()}, "normal"},
                        [&] { directions(nv, t); });
            }
            vertices += n;
        }
        writer->write(chunk);
        progress.update(reader.position());
    }
    writer->close();
    return vertices;
}

template <class T>
int run(const Setup& s, const Columns& c) {
    const Trajectory<T> traj = Trajectory<T>::read_tum(s.poses, s.interp, s.extrapolation);
    const TimeRange range{traj.start_time(), traj.end_time(), "the trajectory's time range", s.poses,
                          s.extrapolation == Extrapolation::none};
    double t_ref = 0;
    bool no_points = false;  // --ref start|mid|end of a scan without vertices: no time, nothing to turn
    if (!s.to_world) t_ref = reference_time(s, c, range, no_points);
    const Frame<T> sb = s.sensor_in_body.cast<T>();
    if (!sb.pos().allFinite())
        throw std::runtime_error("the sensor's position in the body " + triple(s.sensor_in_body.pos().x(), s.sensor_in_body.pos().y(),
                                                                            s.sensor_in_body.pos().z()) +
                                 " overflows " + detail::scalar_name<T>() + ", the type of the points");
    const std::uint64_t vertices = deskew_chunks<T>(
        s, c, range,
        [&](auto& p, const std::vector<double>& t) {
            if (s.to_world) deskew_to_world(p, t, traj, sb, p);
            else deskew(p, t, traj, sb, t_ref, p);
        },
        [&](auto& n, const std::vector<double>& t) {
            if (s.to_world) deskew_directions_to_world(n, t, traj, sb, n);
            else deskew_directions(n, t, traj, sb, t_ref, n);
        });
    const std::string to = s.to_world  ? std::string("world")
                           : no_points ? "the sensor frame at --ref " + s.ref + " (none: no points)"
                                       : "the sensor frame at t = " + num(t_ref) + " s";
    print_summary(s.report, vertices, "vertices", s.in,
                  "deskewed along " + s.poses + " (" + interp_name(s.interp) + ", time field '" + c.time_name +
                      "') to " + to,
                  s.out);
    return 0;
}

/// Deskew through a frame graph: χ_{s,(B)}(t_i) looked up at each point's time.
template <class T>
int run_graph(const Setup& s, const Columns& c) {
    const FrameGraph<T> g = FrameGraph<T>::load(s.graph);
    const std::string frame = !s.frame.empty() ? s.frame : g.default_from().value_or("");
    const std::string base = !s.base.empty() ? s.base : g.default_to().value_or("");
    if (frame.empty()) throw UsageError("deskew needs --frame SENSOR (" + s.graph + " gives no \"from\")");
    if (base.empty()) throw UsageError("deskew needs --base B (" + s.graph + " gives no \"to\")");
    const FrameId fa = g.id(frame), fb = g.id(base);
    const auto [lo, hi] = g.time_range(frame, base);
    const TimeRange range{lo, hi, "the time range of '" + frame + "' in '" + base + "'", s.graph, true};
    double t_ref = 0;
    bool no_points = false;
    Frame<T> ref_inverse;  // χ_{s,(B)}(t_ref)⁻¹: B's coordinates to the sensor's at t_ref
    if (!s.to_world) {
        t_ref = reference_time(s, c, range, no_points);
        const std::vector<double> at{t_ref};
        FrameBatch<T> r;
        g.lookup_poses(fa, fb, at, r);
        ref_inverse = !r.get(0);
    }
    const Frame<T> ref_rotation(Vec3<T>::Zero(), ref_inverse.rot());
    FrameBatch<T> poses;
    const std::uint64_t vertices = deskew_chunks<T>(
        s, c, range,
        [&](auto& p, const std::vector<double>& t) {
            g.lookup_poses(fa, fb, t, poses);
            if (s.to_world) p = p >> poses;
            else p = p >> poses >> ref_inverse;
        },
        [&](auto& n, const std::vector<double>&) {  // (after the points: their poses, rotations only)
            for (std::size_t k = 0; k < 3; ++k) std::fill_n(poses.component(k), poses.size(), T(0));
            if (s.to_world) n = n >> poses;
            else n = n >> poses >> ref_rotation;
        });
    const std::string to = s.to_world  ? "'" + base + "'"
                           : no_points ? "the sensor frame at --ref " + s.ref + " (none: no points)"
                                       : "the sensor frame at t = " + num(t_ref) + " s";
    print_summary(s.report, vertices, "vertices", s.in,
                  "deskewed through chi_{" + frame + ",(" + base + ")} of " + s.graph + " (time field '" + c.time_name +
                      "') to " + to,
                  s.out);
    return 0;
}

Setup parse_setup(const ParsedArgs& a) {
    Setup s;
    if (a.positional.size() == 2 && !a.has("--out")) s.in = a.positional[0], s.out = a.positional[1];
    else if (a.positional.size() == 1 && a.has("--out")) s.in = a.positional[0], s.out = a.one("--out");
    else if (a.positional.size() == 2)
        throw UsageError("deskew: the output is given twice ('" + a.positional[1] + "' and --out " + a.one("--out") + ")");
    else throw UsageError("deskew takes an input and an output file (IN OUT or IN --out OUT)");
    s.report = report_option(a);
    const bool graph = !a.has("--trajectory");
    if (graph && !a.has("--chain"))
        throw UsageError("deskew needs --trajectory POSES.tum, or --chain GRAPH.json (a frame graph)");
    if (a.has("--time-field")) s.time_field = a.one("--time-field");
    if (a.has("--time-unit")) {
        const std::string& u = a.one("--time-unit");
        if (u == "s") s.per_second = 1;
        else if (u == "ms") s.per_second = 1e3;
        else if (u == "us") s.per_second = 1e6;
        else if (u == "ns") s.per_second = 1e9;
        else throw UsageError("--time-unit: expected s, ms, us or ns, got '" + u + "'");
    }
    if (a.has("--time-offset")) s.offset = parse_numbers("--time-offset", a.one("--time-offset"), 1)[0];
    // The output frame: the sensor at --ref (default); the trajectory's world, or the
    // graph's --base.
    const std::string out_frame = a.get("--out-frame").value_or("sensor");
    const char* outside = graph ? "base" : "world";
    if (out_frame != "sensor" && out_frame != outside)
        throw UsageError("--out-frame: expected sensor or " + std::string(outside) + ", got '" + out_frame + "'" +
                         (out_frame == "world" || out_frame == "base"
                              ? (graph ? " (through a frame graph, the output's frame is --base: --out-frame base)"
                                       : " (along a trajectory, the output's frame is its world: --out-frame world)")
                              : ""));
    s.to_world = out_frame != "sensor";
    if (graph) {
        if (has_inline_frame(a, "--extrinsic-"))
            throw UsageError("--extrinsic-* need --trajectory; through a frame graph the sensor is a frame of the graph "
                             "(--frame SENSOR)");
        if (a.has("--interp") || a.has("--extrapolation"))
            throw UsageError(std::string(a.has("--interp") ? "--interp" : "--extrapolation") +
                             " needs --trajectory; a frame graph gives each edge its own (\"interp\", "
                             "\"extrapolation\" in the file)");
        s.graph = a.one("--chain");
        s.frame = a.get("--frame").value_or("");
        s.base = a.get("--base").value_or("");
    } else {
        s.poses = a.one("--trajectory");
        s.interp = interp_option(a);
        s.extrapolation = extrapolation_option(a);
        if (a.has("--chain")) {
            if (has_inline_frame(a, "--extrinsic-"))
                throw UsageError("give either --chain or --extrinsic-pos/--extrinsic-quat-..., not both");
            if (!a.has("--frame") || !a.has("--base"))
                throw UsageError("--chain (with --trajectory) needs --frame SENSOR and --base BODY");
            const ChainFile chain = load_chain(a.one("--chain"));
            s.sensor_in_body = chain.tree.resolve(a.one("--frame"), a.one("--base")).value();
        } else {
            if (a.has("--frame") || a.has("--base")) throw UsageError("--frame and --base need --chain");
            s.sensor_in_body = inline_frame(a, "--extrinsic-");
        }
    }
    if (a.has("--ref")) {
        if (s.to_world)
            throw UsageError("--ref picks the sensor frame's time; --out-frame " + out_frame + " has none: give one");
        s.ref = a.one("--ref");
        if (s.ref != "start" && s.ref != "mid" && s.ref != "end") parse_numbers("--ref", s.ref, 1);
    }
    s.chunk_records = chunk_option(a, kChunkBytes);
    s.ascii = a.flag("--ascii");
    return s;
}

}  // namespace

int deskew_command(int argc, char** argv) {
    return run_command(kDeskewUsage, [&] {
        const ParsedArgs a = parse_args(argc, argv, kDeskewOptions);
        const Setup s = parse_setup(a);
        const ThreadLimit threads(a);
        const cloud::Header header = cloud::open(s.in)->header();
        const Columns c = find_columns(header, s);
        // The output's header is the input's in another format: checked against the
        // reader's rules (its size changes with the format line) before the poses are
        // read or the output exists, an error naming the input.
        cloud::check_header(output_header(header, s), s.in);
        const bool single = header.elements[c.element].properties[c.x].type == cloud::Type::float32;
        if (!s.graph.empty()) return single ? run_graph<float>(s, c) : run_graph<double>(s, c);
        return single ? run<float>(s, c) : run<double>(s, c);
    });
}

}  // namespace tframe::cli
