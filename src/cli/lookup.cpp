// src/cli/lookup.cpp - `tframe lookup`: one frame relative to another in a frame graph
// (static frames, robots driven by joint tables, pose trajectories: frame_graph.hpp) at
// the times of a CSV file, with velocity and acceleration.
//
//   tframe lookup GRAPH.json --frame A --base B --at TIMES.csv [--float] [--out OUT.csv] [--quiet]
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

const char* const kLookupUsage =
    "  tframe lookup GRAPH.json --frame A --base B --at TIMES.csv [--float] [--out OUT.csv] [--quiet]\n";

namespace {

template <class T>
void write_lookup(const std::string& path, const std::string& frame_arg, const std::string& base_arg,
                  TimesReader& times, TextSink& sink, Progress& progress) {
    const FrameGraph<T> g = FrameGraph<T>::load(path);
    const std::string frame = !frame_arg.empty() ? frame_arg : g.default_from().value_or("");
    const std::string base = !base_arg.empty() ? base_arg : g.default_to().value_or("");
    if (frame.empty()) throw UsageError("lookup needs --frame A (the file gives no \"from\")");
    if (base.empty()) throw UsageError("lookup needs --base B (the file gives no \"to\")");
    const FrameId a = g.id(frame), b = g.id(base);
    const std::pair<double, double> range = g.time_range(frame, base);
    const double lo = range.first, hi = range.second;
    write_pose_rows<T>(
        times, sink, progress,
        [&](const std::vector<double>& part, const std::vector<std::uint64_t>& lines) {
            for (std::size_t i = 0; i < part.size(); ++i)
                if (!(part[i] >= lo && part[i] <= hi)) {
                    std::string msg = times.at(lines[i]) + ": time ";
                    put_number(msg, part[i]);
                    msg += " is outside the time range of '" + frame + "' in '" + base + "' [";
                    put_number(msg, lo);
                    msg += ", ";
                    put_number(msg, hi);
                    throw std::runtime_error(msg + "] (" + path + ")");
                }
        },
        [&](const std::vector<double>& part, MovingFrameBatch<T>& m) { g.lookup(a, b, part, m); });
}

}  // namespace

int lookup_command(int argc, char** argv) {
    return run_command(kLookupUsage, [&] {
        const ParsedArgs a =
            parse_args(argc, argv, {"--frame", "--base", "--at", "--out"}, {"--float", "--quiet"});
        if (a.positional.size() != 1) throw UsageError("lookup takes one frame graph file (JSON)");
        if (!a.has("--at")) throw UsageError("lookup needs --at TIMES.csv");
        TimesReader times(a.one("--at"));
        TextSink sink(a.has("--out") ? a.one("--out") : std::string());
        Progress progress(!a.flags.count("--quiet"), times.size());
        const std::string frame = a.has("--frame") ? a.one("--frame") : std::string();
        const std::string base = a.has("--base") ? a.one("--base") : std::string();
        if (a.flags.count("--float"))
            write_lookup<float>(a.positional[0], frame, base, times, sink, progress);
        else
            write_lookup<double>(a.positional[0], frame, base, times, sink, progress);
        sink.finish();
        return 0;
    });
}

}  // namespace tframe::cli
