// src/cli/deskew.cpp - `tframe deskew`: LiDAR motion compensation of a PLY scan whose
// vertices carry their own time.
//
//   tframe deskew IN.ply OUT.ply --trajectory POSES.tum [--time-field NAME] [--time-unit s|ms|us|ns]
//          [--time-offset SECONDS] [--out-frame sensor|world] [--ref start|mid|end|SECONDS]
//          [--interp linear|cubic]
//          [--extrinsic-pos x,y,z --extrinsic-rot w,x,y,z | --chain FILE --from SENSOR --body BODY]
//          [--threads N] [--chunk N] [--ascii] [--quiet]
//
// Vertex i, measured in the sensor frame at t_i = offset + value / (values per second), goes to the
// sensor frame at t_ref: p' = p >> χ_{s,(w)}(t_i) << χ_{s,(w)}(t_ref) (tframe::deskew), or
// to the world with --out-frame world. The spellings are kept where they are
// unambiguous: without --chain, `--to world` means --out-frame world; with --chain,
// `--to BODY` means --body BODY (and a second --to is an error pointing at --out-frame).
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
#include "tframe/frame_tree.hpp"
#include "tframe/cloud.hpp"
#include "tframe/trajectory.hpp"

namespace tframe::cli {

const char* const kDeskewUsage =
    "  tframe deskew IN.ply OUT.ply --trajectory POSES.tum [--time-field NAME] [--time-unit s|ms|us|ns]\n"
    "         [--time-offset SECONDS] [--out-frame sensor|world] [--ref start|mid|end|SECONDS] [--interp linear|cubic]\n"
    "         [--extrinsic-pos x,y,z --extrinsic-rot w,x,y,z | --chain FILE --from SENSOR --body BODY]\n"
    "         [--threads N] [--chunk N] [--ascii] [--quiet]\n"
    "         (--to world is --out-frame world; with --chain, --to BODY is --body BODY)\n";

namespace {

constexpr std::size_t kChunkBytes = std::size_t(256) << 10;

std::string num(double v) {
    std::ostringstream o;
    o.precision(17);
    o << v;
    return o.str();
}

struct Setup {
    std::string in, out, poses;
    Interp interp = Interp::cubic;
    std::optional<std::string> time_field;
    double per_second = 1, offset = 0;  ///< --time-unit as values per second (1, 10³, 10⁶, 10⁹)
    bool to_world = false;
    std::string ref = "mid";  ///< start, mid, end or a number
    Frame<double> sensor_in_body;
    bool ascii = false, quiet = false;
    std::size_t chunk_records = kChunkBytes;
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

/// The point times of a chunk, each checked: a number, inside the trajectory.
template <class T>
void chunk_times(const cloud::Column& col, std::size_t n, const Setup& s, std::uint64_t first, const Trajectory<T>* traj,
                 std::vector<double>& t) {
    t.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        // Divided, not multiplied by 1e-3 (which is not 1/1000 in binary): 9 ms is the
        // double nearest 0.009 s, so a scan's last time can equal the last pose's.
        t[i] = s.offset + col.get(i) / s.per_second;
        if (!std::isfinite(t[i]))
            throw std::runtime_error(s.in + ": vertex " + std::to_string(first + i) + ": time " + num(t[i]) + " is not finite");
        if (traj && !(t[i] >= traj->start_time() && t[i] <= traj->end_time()))
            throw std::runtime_error(s.in + ": vertex " + std::to_string(first + i) + ": time " + num(t[i]) +
                                     " s is outside the trajectory's time range [" + num(traj->start_time()) + ", " +
                                     num(traj->end_time()) + "] (" + s.poses + ")");
    }
}

/// The earliest and latest point time (a first pass over the time column); none for a
/// scan without vertices.
template <class T>
std::optional<std::pair<double, double>> time_range(const Setup& s, const Columns& c, const Trajectory<T>& traj) {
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
        chunk_times<T>(chunk.columns[c.time], chunk.size, s, first, &traj, t);
        for (double x : t) lo = std::min(lo, x), hi = std::max(hi, x);
        first += chunk.size;
    }
    if (first == 0) return std::nullopt;
    return std::pair{lo, hi};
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

template <class T>
int run(const Setup& s, const Columns& c) {
    const Trajectory<T> traj = Trajectory<T>::read_tum(s.poses, s.interp);
    double t_ref = 0;
    bool no_points = false;  // --ref start|mid|end of a scan without vertices: no time, nothing to turn
    if (!s.to_world) {
        if (s.ref == "start" || s.ref == "mid" || s.ref == "end") {
            const auto range = time_range<T>(s, c, traj);
            no_points = !range;
            const auto [lo, hi] = range.value_or(std::pair{traj.start_time(), traj.start_time()});
            t_ref = s.ref == "start" ? lo : s.ref == "end" ? hi : lo + 0.5 * (hi - lo);
        } else {
            t_ref = parse_numbers("--ref", s.ref, 1)[0];
        }
        if (!(t_ref >= traj.start_time() && t_ref <= traj.end_time()))
            throw std::runtime_error("the reference time " + num(t_ref) + " s (--ref " + s.ref +
                                     ") is outside the trajectory's time range [" + num(traj.start_time()) + ", " +
                                     num(traj.end_time()) + "] (" + s.poses + ")");
    }
    const Frame<T> sb = s.sensor_in_body.cast<T>();
    if (!sb.pos().allFinite())
        throw std::runtime_error("the sensor's position in the body " + triple(s.sensor_in_body.pos().x(), s.sensor_in_body.pos().y(),
                                                                            s.sensor_in_body.pos().z()) +
                                 " overflows " + detail::scalar_name<T>() + ", the type of the points");
    const auto in = cloud::open(s.in);
    auto& reader = *in;
    const auto writer = cloud::create(s.out, output_header(reader.header(), s));
    Progress progress(!s.quiet, reader.file_size());
    cloud::Chunk chunk;
    std::vector<double> t;
    std::uint64_t vertices = 0;
    while (const auto e = reader.current_element()) {
        const bool is_vertex = *e == c.element;
        reader.read(chunk, s.chunk_records, kChunkBytes);
        if (is_vertex && chunk.size > 0) {
            const std::size_t n = chunk.size;
            chunk_times<T>(chunk.columns[c.time], n, s, vertices, &traj, t);
            const auto view = [&](std::size_t a, std::size_t b, std::size_t d, const char* what) {
                auto& ca = chunk.columns[a];
                auto& cb = chunk.columns[b];
                auto& cd = chunk.columns[d];
                if (ca.type() != cloud::type_of<T>() || cb.type() != cloud::type_of<T>() || cd.type() != cloud::type_of<T>())
                    throw std::runtime_error(s.in + ": the vertex " + what);
                return view_points(ca.as<T>().data(), cb.as<T>().data(), cd.as<T>().data(), n);
            };
            // The rules of src/cli/vertex_checks.hpp: NaN marks a missing point, infinity
            // in or out (an overflow) is an error naming the vertex.
            const auto checked = [&](auto& v, const Place& at, const auto& move) {
                checked_move(v.component(0), v.component(1), v.component(2), n, at, "deskewed",
                             detail::scalar_name<T>(), move);
            };
            auto p = view(c.x, c.y, c.z, "coordinates x, y, z must be all float or all double");
            checked(p, Place{s.in, vertices, {"x", "y", "z"}, "point"}, [&] {
                if (s.to_world) deskew_to_world(p, t, traj, sb, p);
                else deskew(p, t, traj, sb, t_ref, p);
            });
            if (c.normal) {
                auto nv = view((*c.normal)[0], (*c.normal)[1], (*c.normal)[2],
                               std::is_same_v<T, float> ? "normals nx, ny, nz must be float, as x, y, z are"
                                                        : "normals nx, ny, nz must be double, as x, y, z are");
                const auto& nn = c.normal_names;
                checked(nv, Place{s.in, vertices, {nn[0].c_str(), nn[1].c_str(), nn[2].c_str()}, "normal"}, [&] {
                    if (s.to_world) deskew_directions_to_world(nv, t, traj, sb, nv);
                    else deskew_directions(nv, t, traj, sb, t_ref, nv);
                });
            }
            vertices += n;
        }
        writer->write(chunk);
        progress.update(reader.position());
    }
    writer->close();
    if (!s.quiet) {
        const std::string to = s.to_world  ? std::string("world")
                               : no_points ? "the sensor frame at --ref " + s.ref + " (none: no points)"
                                           : "the sensor frame at t = " + num(t_ref) + " s";
        std::fprintf(stderr, "tframe: %llu vertices of %s deskewed along %s (%s, time field '%s') to %s -> %s\n",
                     static_cast<unsigned long long>(vertices), s.in.c_str(), s.poses.c_str(), interp_name(s.interp),
                     c.time_name.c_str(), to.c_str(), s.out.c_str());
    }
    return 0;
}

Setup parse_setup(const ParsedArgs& a) {
    Setup s;
    if (a.positional.size() != 2) throw UsageError("deskew takes an input and an output file");
    s.in = a.positional[0], s.out = a.positional[1];
    if (!a.has("--trajectory")) throw UsageError("deskew needs --trajectory POSES.tum");
    s.poses = a.one("--trajectory");
    if (a.has("--interp")) {
        try {
            s.interp = parse_interp(a.one("--interp"));
        } catch (const TrajectoryError& e) {
            throw option_error("--interp", e);
        }
    }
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
    // The output frame: --out-frame sensor|world (default sensor: the sensor at t_ref).
    // The spellings stay where they say one thing: without --chain, `--to world`
    // is --out-frame world; with --chain, `--to BODY` is --body BODY.
    std::optional<std::string> out_frame;
    if (a.has("--out-frame")) {
        out_frame = a.one("--out-frame");
        if (*out_frame != "sensor" && *out_frame != "world")
            throw UsageError("--out-frame: expected sensor or world, got '" + *out_frame + "'");
    }
    const std::vector<std::string> to = a.has("--to") ? a.values.at("--to") : std::vector<std::string>{};
    if (a.has("--chain")) {
        if (a.has("--extrinsic-pos") || a.has("--extrinsic-rot"))
            throw UsageError("give either --chain or --extrinsic-pos/--extrinsic-rot, not both");
        if (to.size() > 1)
            throw UsageError("with --chain, --to names the body frame (once); for world coordinates use --out-frame world");
        if (a.has("--body") && !to.empty())
            throw UsageError("--body and --to both name the body frame; give one (--body)");
        if (!a.has("--from") || (to.empty() && !a.has("--body")))
            throw UsageError("--chain needs --from SENSOR and --body BODY");
        const std::string body = a.has("--body") ? a.one("--body") : to[0];
        const ChainFile chain = load_chain(a.one("--chain"));
        s.sensor_in_body = chain.tree.resolve(a.one("--from"), body).value();
        s.to_world = out_frame == "world";
    } else {
        if (a.has("--from")) throw UsageError("--from needs --chain");
        if (a.has("--body")) throw UsageError("--body needs --chain");
        if (to.size() > 1) throw UsageError("--to is given twice");
        if (to.size() == 1 && to[0] != "world")
            throw UsageError("--to: without --chain the only target is 'world', got '" + to[0] + "'");
        if (to.size() == 1 && out_frame == "sensor")
            throw UsageError("--to world and --out-frame sensor contradict each other");
        s.to_world = to.size() == 1 || out_frame == "world";
        Vec3<double> pos = Vec3<double>::Zero();
        Quat<double> rot = Quat<double>::Identity();
        if (a.has("--extrinsic-pos")) {
            const auto p = parse_numbers("--extrinsic-pos", a.one("--extrinsic-pos"), 3);
            pos = Vec3<double>(p[0], p[1], p[2]);
        }
        if (a.has("--extrinsic-rot")) {
            const auto q = parse_numbers("--extrinsic-rot", a.one("--extrinsic-rot"), 4);
            try {
                rot = Frame<double>(pos, Quat<double>(q[0], q[1], q[2], q[3])).rot();
            } catch (const std::invalid_argument& e) {
                throw option_error("--extrinsic-rot", e);
            }
        }
        s.sensor_in_body = Frame<double>(pos, rot);
    }
    if (a.has("--ref")) {
        if (s.to_world) throw UsageError("--ref picks the sensor frame's time; world coordinates (--out-frame world) have none: give one");
        s.ref = a.one("--ref");
        if (s.ref != "start" && s.ref != "mid" && s.ref != "end") parse_numbers("--ref", s.ref, 1);
    }
    if (a.has("--chunk")) s.chunk_records = parse_whole("--chunk", a.one("--chunk"), 1, 1'000'000'000);
    s.ascii = a.flags.count("--ascii") != 0;
    s.quiet = a.flags.count("--quiet") != 0;
    return s;
}

}  // namespace

int deskew_command(int argc, char** argv) {
    return run_command(kDeskewUsage, [&] {
        const ParsedArgs a = parse_args(argc, argv,
                                        {"--trajectory", "--time-field", "--time-unit", "--time-offset", "--ref", "--to",
                                         "--out-frame", "--body", "--interp", "--extrinsic-pos", "--extrinsic-rot",
                                         "--chain", "--from",
                                         "--threads", "--chunk"},
                                        {"--ascii", "--quiet"}, {"--to"});
        const Setup s = parse_setup(a);
        std::optional<tbb::global_control> threads;
        if (a.has("--threads"))
            threads.emplace(tbb::global_control::max_allowed_parallelism, parse_threads(a.one("--threads")));
        const cloud::Header header = cloud::open(s.in)->header();
        const Columns c = find_columns(header, s);
        // The output's header is the input's in another format: checked against the
        // reader's rules (its size changes with the format line) before the poses are
        // read or the output exists, an error naming the input.
        cloud::check_header(output_header(header, s), s.in);
        const cloud::Type xt = header.elements[c.element].properties[c.x].type;
        return xt == cloud::Type::float32 ? run<float>(s, c) : run<double>(s, c);
    });
}

}  // namespace tframe::cli
