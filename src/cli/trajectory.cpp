// src/cli/trajectory.cpp - `tframe trajectory`: a TUM trajectory evaluated at the times
// of a CSV file.
//
//   tframe trajectory POSES.tum --at TIMES.csv [--time-column NAME] [--interp linear|cubic]
//          [--extrapolation none|clamp|extend] [--float] [--out OUT.csv] [--threads N] [--chunk N]
//          [--quiet | --progress]
//
// TIMES.csv: a header line, then the times (seconds, the trajectory's time base): its only
// column (any name), or the column --time-column (default 't') of several. OUT.csv (or standard output): t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az,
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

const Options kTrajectoryOptions = {&opt::at,      &opt::time_column, &opt::interp, &opt::extrapolation,
                                     &opt::use_float, &opt::out,      &opt::threads, &opt::chunk,
                                     &opt::quiet,   &opt::progress};

const char* const kTrajectoryUsage =
    "  tframe trajectory POSES.tum --at TIMES.csv [--time-column NAME] [--interp linear|cubic]\n"
    "         [--extrapolation none|clamp|extend] [--float] [--out OUT.csv] [--threads N] [--chunk N]\n";

namespace {

/// Streams the times through the trajectory, a chunk at a time, into the sink.
template <class T>
std::uint64_t write_rows(const Trajectory<T>& traj, PoseRowsCommand& io) {
    return io.write<T>(
        [&](const std::vector<double>& part, const std::vector<std::uint64_t>& lines) {
            if (traj.extrapolation() != Extrapolation::none) return;
            try {
                traj.check_times(part);
            } catch (const TrajectoryError&) {  // the first bad time, by its line
                for (std::size_t i = 0; i < part.size(); ++i)
                    if (!(part[i] >= traj.start_time() && part[i] <= traj.end_time())) {
                        std::string msg = io.times.at(lines[i]) + ": time ";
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
        const ParsedArgs a = parse_args(argc, argv, kTrajectoryOptions);
        if (a.positional.size() != 1)
            throw UsageError("trajectory takes one trajectory file (TUM); the output is --out FILE");
        const Interp interp = interp_option(a);
        const Extrapolation extrapolation = extrapolation_option(a);
        PoseRowsCommand io(a, "trajectory");
        const std::string& poses = a.positional[0];
        const bool use_float = a.flag("--float");
        const std::uint64_t rows = use_float ? write_rows(Trajectory<float>::read_tum(poses, interp, extrapolation), io)
                                             : write_rows(Trajectory<double>::read_tum(poses, interp, extrapolation), io);
        io.finish(rows, std::string("through ") + poses + " (" + interp_name(interp) + ", " +
                            (use_float ? "float" : "double") + ")");
        return 0;
    });
}

}  // namespace tframe::cli
