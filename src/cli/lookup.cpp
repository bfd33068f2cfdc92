// src/cli/lookup.cpp - `tframe lookup`: one frame relative to another in a frame graph
// (static frames, robots driven by joint tables, pose trajectories: frame_graph.hpp) at
// the times of a CSV file, with velocity and acceleration.
//
//   tframe lookup GRAPH.json --frame A --base B --at TIMES.csv [--time-column NAME] [--float] [--out OUT.csv]
//          [--threads N] [--chunk N] [--quiet | --progress]
//
// --frame and --base default to the file's "from" and "to". TIMES.csv and OUT.csv as in
// `tframe trajectory` (src/cli/pose_rows.hpp): t,px,…,alphaz, χ_{A,(B)} with every vector
// in B's coordinates (ω and α as ang_vel_parent / ang_acc_parent). A time outside an edge's
// range (under extrapolation "none") is an error naming its line and the range.
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "pose_rows.hpp"
#include "progress.hpp"
#include "text_output.hpp"
#include "tframe/frame_graph.hpp"

namespace tframe::cli {

const Options kLookupOptions = {&opt::frame,     &opt::base, &opt::at,      &opt::time_column, &opt::use_float,
                                 &opt::out,       &opt::threads, &opt::chunk, &opt::quiet,      &opt::progress};

const char* const kLookupUsage =
    "  tframe lookup GRAPH.json --frame A --base B --at TIMES.csv [--time-column NAME] [--float] [--out OUT.csv]\n"
    "         [--threads N] [--chunk N]\n";

namespace {

template <class T>
std::string write_lookup(const std::string& path, const std::string& frame_arg, const std::string& base_arg,
                         PoseRowsCommand& io, std::uint64_t& rows) {
    const FrameGraph<T> g = FrameGraph<T>::load(path);
    const std::string frame = !frame_arg.empty() ? frame_arg : g.default_from().value_or("");
    const std::string base = !base_arg.empty() ? base_arg : g.default_to().value_or("");
    if (frame.empty()) throw UsageError("lookup needs --frame A (the file gives no \"from\")");
    if (base.empty()) throw UsageError("lookup needs --base B (the file gives no \"to\")");
    const FrameId a = g.id(frame), b = g.id(base);
    const std::pair<double, double> range = g.time_range(frame, base);
    const double lo = range.first, hi = range.second;
    rows = io.write<T>(
        [&](const std::vector<double>& part, const std::vector<std::uint64_t>& lines) {
            for (std::size_t i = 0; i < part.size(); ++i)
                if (!(part[i] >= lo && part[i] <= hi)) {
                    std::string msg = io.times.at(lines[i]) + ": time ";
                    put_number(msg, part[i]);
                    msg += " is outside the time range of '" + frame + "' in '" + base + "' [";
                    put_number(msg, lo);
                    msg += ", ";
                    put_number(msg, hi);
                    throw std::runtime_error(msg + "] (" + path + ")");
                }
        },
        [&](const std::vector<double>& part, MovingFrameBatch<T>& m) { g.lookup(a, b, part, m); });
    return "chi_{" + frame + ",(" + base + ")}";
}

}  // namespace

int lookup_command(int argc, char** argv) {
    return run_command(kLookupUsage, [&] {
        const ParsedArgs a = parse_args(argc, argv, kLookupOptions);
        if (a.positional.size() != 1)
            throw UsageError("lookup takes one frame graph file (JSON); the output is --out FILE");
        PoseRowsCommand io(a, "lookup");
        const std::string frame = a.get("--frame").value_or("");
        const std::string base = a.get("--base").value_or("");
        const bool use_float = a.flag("--float");
        std::uint64_t rows = 0;
        const std::string what = use_float ? write_lookup<float>(a.positional[0], frame, base, io, rows)
                                           : write_lookup<double>(a.positional[0], frame, base, io, rows);
        io.finish(rows, "through " + what + " of " + a.positional[0] + " (" + (use_float ? "float" : "double") + ")");
        return 0;
    });
}

}  // namespace tframe::cli
