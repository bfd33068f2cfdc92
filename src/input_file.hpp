// src/input_file.hpp - the text inputs read through std::ifstream (TUM trajectories, URDF
// files, chain files, the command line's CSV tables) must be regular files, as the PLY
// reader's are (docs/robustness.md, "Only regular files are read"): opening a FIFO waits
// for a writer that may never come, and a device such as /dev/zero never ends.
#pragma once

#include <sys/stat.h>

#include <string>

namespace tframe::detail {

/// Why `path` is not a file to read text from ("is a directory", "is not a regular file
/// (…)"), or empty. stat(2) follows symbolic links and never blocks; a path that does
/// not exist is left to the open, whose message says so.
inline std::string not_a_regular_file(const std::string& path) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return {};
    return S_ISDIR(st.st_mode) ? "is a directory" : "is not a regular file (a pipe, FIFO, socket or device)";
}

}  // namespace tframe::detail
