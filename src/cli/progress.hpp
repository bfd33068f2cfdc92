// src/cli/progress.hpp - the progress bar the streaming commands draw on a terminal.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace tframe::cli {

/// A 40-column bar on stderr, redrawn when the percentage changes: when enabled and
/// stderr is a terminal, or when forced (--progress).
class Progress {
public:
    Progress(bool enabled, std::uint64_t total, bool force = false)
        : enabled_(force || (enabled && isatty(2))), total_(total) {}
    void update(std::uint64_t done) {
        if (!enabled_ || total_ == 0) return;
        const int pct = int(100 * done / total_);
        if (pct == last_) return;
        last_ = pct;
        std::fprintf(stderr, "\r[%-40s] %3d %%", std::string(std::size_t(pct * 40 / 100), '#').c_str(), pct);
        if (pct == 100) std::fprintf(stderr, "\n");
    }

private:
    bool enabled_;
    std::uint64_t total_;
    int last_ = -1;
};

}  // namespace tframe::cli
