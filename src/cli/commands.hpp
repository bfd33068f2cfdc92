// src/cli/commands.hpp - the commands of the `tframe` tool that live in their own files,
// and the one way every command turns what it throws into an exit code. Each command
// takes main's argc/argv (argv[1] is the command), parses its own options, prints its
// errors and returns the exit code: 0; 1 for bad input; 2 for a usage error.
#pragma once

#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <string_view>

#include "options.hpp"

namespace tframe::cli {

/// tframe fk ROBOT.urdf --joints TRAJ.csv --frames F1,F2,... [...] (src/cli/fk.cpp)
int fk_command(int argc, char** argv);
/// tframe trajectory POSES.tum --at TIMES.csv [...] (src/cli/trajectory.cpp)
int trajectory_command(int argc, char** argv);
/// tframe lookup GRAPH.json --frame A --base B --at TIMES.csv [...] (src/cli/lookup.cpp)
int lookup_command(int argc, char** argv);
/// tframe deskew IN OUT --trajectory POSES.tum [...] (src/cli/deskew.cpp)
int deskew_command(int argc, char** argv);

/// The options each of these commands takes (its --help lists them).
extern const Options kFkOptions;
extern const Options kTrajectoryOptions;
extern const Options kLookupOptions;
extern const Options kDeskewOptions;

/// The usage lines of these commands (main's usage text is made of them too).
extern const char* const kFkUsage;
extern const char* const kTrajectoryUsage;
extern const char* const kDeskewUsage;
extern const char* const kLookupUsage;

/// A message of the library for the tool's stderr: without the "tframe: " some of the
/// library's messages start with, since the tool prints its own (run_command); a message
/// quoted inside another one (option_error) must not carry a second either.
inline const char* without_prefix(const char* message) {
    return std::strncmp(message, "tframe: ", 8) == 0 ? message + 8 : message;
}

/// The usage error of an option whose value the library refused: "OPTION: " and what the
/// library said (library_message: without its "tframe: " or its function's name).
inline UsageError option_error(const std::string& option, const std::exception& e) {
    return UsageError(option + ": " + library_message(e));
}

/// Runs a command's body and returns its exit code. What it throws ends as one line on
/// stderr, "tframe: " and the message (without a "tframe: " of its own): a UsageError
/// returns 2 and prints `usage` after it; std::bad_alloc returns 1 ("out of memory"); any
/// other exception returns 1.
template <class Body>
int run_command(const char* usage, Body&& body) {
    try {
        return body();
    } catch (const UsageError& e) {
        std::fprintf(stderr, "tframe: %s\nusage:\n%s", without_prefix(e.what()), usage);
        return 2;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "tframe: out of memory\n");
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tframe: %s\n", without_prefix(e.what()));
        return 1;
    }
}

}  // namespace tframe::cli
