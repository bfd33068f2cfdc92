// src/cli/trajectory.cpp - `tframe trajectory`: a TUM trajectory evaluated at the times
// of a CSV file.
//
//   tframe trajectory POSES.tum --at TIMES.csv [--interp linear|cubic] [--float] [--out OUT.csv]
//
// TIMES.csv: a header line `t`, then one time (seconds, the trajectory's time base) per
// line. OUT.csv (or standard output): t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az,
// alphax,alphay,alphaz, χ_{body,(world)} with every vector in world coordinates (ω and α
// as ang_vel_parent / ang_acc_parent), 17 significant digits. The times stream through in
// chunks (bounded memory, a progress bar on a terminal with --out); the output file appears
// only when complete (tframe::OutputFile), standard output is held back up to 64 MiB.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "src/input_file.hpp"
#include "commands.hpp"
#include "options.hpp"
#include "pose_rows.hpp"
#include "progress.hpp"
#include "text_output.hpp"
#include "tframe/detail/messages.hpp"
#include "tframe/detail/read_number.hpp"
#include "tframe/output_file.hpp"
#include "tframe/trajectory.hpp"

namespace tframe::cli {

const char* const kTrajectoryUsage =
    "  tframe trajectory POSES.tum --at TIMES.csv [--interp linear|cubic] [--float] [--out OUT.csv] [--quiet]\n";

namespace {

/// Streams the times through the trajectory, a chunk at a time, into the sink.
template <class T>
void write_rows(const Trajectory<T>& traj, TimesReader& times, TextSink& sink, Progress& progress) {
    write_pose_rows<T>(
        times, sink, progress,
        [&](const std::vector<double>& part, const std::vector<std::uint64_t>& lines) {
            try {
                traj.check_times(part);
            } catch (const TrajectoryError&) {  // the first bad time, by its line
                for (std::size_t i = 0; i < part.size(); ++i)
                    if (!(part[i] >= traj.start_time() && part[i] <= traj.end_time())) {
                        std::string msg = times.at(lines[i]) + ": time ";
                        put_number(msg, part[i]);
                        msg += " is outside the trajectory's time range [";
                        put_number(msg, traj.start_time());
                        msg += ", ";
                        put_number(msg, traj.end_time());
                        throw std::runtime_error(msg + "]");
                    }
                throw;
            }
        },
        [&](const std::vector<double>& part, MovingFrameBatch<T>& m) { traj.eval(part, m); });
}

}  // namespace

int trajectory_command(int argc, char** argv) {
    return run_command(kTrajectoryUsage, [&] {
        const ParsedArgs a = parse_args(argc, argv, {"--at", "--interp", "--out"}, {"--float", "--quiet"});
        if (a.positional.size() != 1) throw UsageError("trajectory takes one trajectory file (TUM)");
        if (!a.has("--at")) throw UsageError("trajectory needs --at TIMES.csv");
        Interp interp = Interp::cubic;
        if (a.has("--interp")) {
            try {
                interp = parse_interp(a.one("--interp"));
            } catch (const TrajectoryError& e) {
                throw option_error("--interp", e);
            }
        }
        TimesReader times(a.one("--at"));
        TextSink sink(a.has("--out") ? a.one("--out") : std::string());
        Progress progress(!a.flags.count("--quiet"), times.size());
        const std::string& poses = a.positional[0];
        if (a.flags.count("--float")) write_rows(Trajectory<float>::read_tum(poses, interp), times, sink, progress);
        else write_rows(Trajectory<double>::read_tum(poses, interp), times, sink, progress);
        sink.finish();
        return 0;
    });
}

}  // namespace tframe::cli
