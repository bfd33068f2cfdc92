// src/cli/commands.hpp - commands of the `tframe` tool that live in their own files.
// Each takes main's argc/argv (argv[1] is the command), parses its own options, prints
// its errors and returns the exit code (0; 1 for bad input; 2 for a usage error).
#pragma once

namespace tframe::cli {

/// tframe trajectory POSES.tum --at TIMES.csv [--interp linear|cubic] [--float] [--out OUT.csv]
int trajectory_command(int argc, char** argv);
/// tframe deskew IN.ply OUT.ply --trajectory POSES.tum [...] (src/cli/deskew.cpp)
int deskew_command(int argc, char** argv);

/// The usage lines of these commands (in main's usage text too).
extern const char* const kTrajectoryUsage;
extern const char* const kDeskewUsage;

}  // namespace tframe::cli
