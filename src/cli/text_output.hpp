// src/cli/text_output.hpp - the text output of the commands that print tables (fk,
// trajectory): numbers that round-trip, and a sink that is either an OutputFile (appears
// complete or not at all) or standard output, held back up to 64 MiB so that an input with
// an error in its first 64 MiB of output prints nothing.
#pragma once

#include <charconv>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include "tframe/output_file.hpp"

namespace tframe::cli {

/// Appends v with 17 significant digits (a double reads back exactly).
inline void put_number(std::string& s, double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
    s.append(buf, r.ptr);
}

/// Output bytes: to the OutputFile at `path`, or (path empty) to stdout, held back up to kHold.
class TextSink {
public:
    explicit TextSink(const std::string& path) {
        if (!path.empty()) file_.emplace(path);
    }
    void write(const std::string& s) {
        if (file_) return file_->write(s.data(), s.size());
        held_ += s;
        if (held_.size() >= kHold) flush();
    }
    /// Commits the file, or writes what is held to stdout.
    void finish() {
        if (file_) return file_->commit();
        flush();
        if (std::fflush(stdout) != 0) throw std::runtime_error("cannot write to stdout");
    }

private:
    static constexpr std::size_t kHold = std::size_t(64) << 20;
    void flush() {
        if (!held_.empty() && std::fwrite(held_.data(), 1, held_.size(), stdout) != held_.size())
            throw std::runtime_error("cannot write to stdout");
        held_.clear();
    }
    std::optional<OutputFile> file_;
    std::string held_;
};

}  // namespace tframe::cli
