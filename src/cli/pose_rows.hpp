// src/cli/pose_rows.hpp - what `tframe trajectory` and `tframe lookup` share: their
// set-up from the options (PoseRowsCommand), the times file (TimesReader) and the one
// writer of their rows: t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,
// wz,ax,ay,az,alphax,alphay,alphaz (every vector in the base's coordinates, ω and α as
// ang_vel_parent / ang_acc_parent), 17 significant digits, a chunk of times at a time.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "options.hpp"
#include "progress.hpp"
#include "src/input_file.hpp"
#include "text_output.hpp"
#include "tframe/batch.hpp"
#include "tframe/detail/messages.hpp"
#include "tframe/detail/read_number.hpp"

namespace tframe::cli {

/// The times of a CSV file (blank lines skipped), a chunk at a time, each with its line
/// number. The first line is the header: one column of any name, or several, of which
/// `column` (or else 't') holds the times.
class TimesReader {
public:
    explicit TimesReader(const std::string& path, const std::string& column = {}) : path_(path), in_(open(path)) {
        if (!in_) throw std::runtime_error(path + ": cannot open the times file");
        in_.seekg(0, std::ios::end);
        size_ = std::uint64_t(std::max<std::streamoff>(in_.tellg(), 0));
        in_.seekg(0);
        std::string v;
        if (!next_value(v)) throw std::runtime_error(path + ": no header line (the name of the times' column)");
        drop_utf8_bom(v);
        std::vector<std::string> names = split_fields(v);
        for (std::size_t c = 0; c < names.size(); ++c) {
            if (names[c].empty())
                throw std::runtime_error(at() + ": column " + std::to_string(c + 1) + " of the header has no name");
            double x = 0;
            if (detail::read_number(names[c], x) == detail::NumberText::number)
                throw std::runtime_error(at() + ": the first line '" + detail::excerpt(v) +
                                         "' is not a header (it holds a number); name the times' column, e.g. 't'");
        }
        columns_ = names.size();
        const std::string wanted = !column.empty() ? column : names.size() == 1 ? names[0] : "t";
        const auto it = std::find(names.begin(), names.end(), wanted);
        if (it == names.end()) {
            std::string list;
            for (const std::string& n : names) list += (list.empty() ? "'" : ", '") + detail::excerpt(n) + "'";
            throw std::runtime_error(at() + ": no column '" + detail::excerpt(wanted) + "' in the header (" + list +
                                     ")" + (column.empty() ? "; choose one with --time-column NAME" : ""));
        }
        if (std::find(it + 1, names.end(), wanted) != names.end())
            throw std::runtime_error(at() + ": the column '" + detail::excerpt(wanted) + "' appears twice in the header");
        column_ = std::size_t(it - names.begin());
        name_ = wanted;
    }
    /// The name of the times' column.
    const std::string& column_name() const { return name_; }
    /// Up to `max` times into t (and their lines); false at the end of the file.
    bool read(std::vector<double>& t, std::vector<std::uint64_t>& lines, std::size_t max) {
        t.clear(), lines.clear();
        std::string v;
        while (t.size() < max && next_value(v)) {
            if (columns_ > 1) {
                std::vector<std::string> fields = split_fields(v);
                if (fields.size() != columns_)
                    throw std::runtime_error(at() + ": expected " + std::to_string(columns_) + " values, got " +
                                             std::to_string(fields.size()));
                v = fields[column_];
            }
            double x = 0;
            if (const auto read = detail::read_number(v, x); read != detail::NumberText::number)
                throw std::runtime_error(at() + ": '" + detail::excerpt(v) + "' is not " + detail::number_problem(read));
            if (!std::isfinite(x)) throw std::runtime_error(at() + ": time " + detail::excerpt(v) + " is not finite");
            t.push_back(x), lines.push_back(line_);
        }
        if (in_.bad()) throw std::runtime_error(path_ + ": read error");
        return !t.empty();
    }
    std::uint64_t size() const { return size_; }
    std::uint64_t position() {
        const auto p = in_.tellg();
        return p < 0 ? size_ : std::uint64_t(p);
    }
    std::string at() const { return at(line_); }
    std::string at(std::uint64_t line) const { return path_ + ":" + std::to_string(line); }

private:
    static std::ifstream open(const std::string& path) {
        if (const std::string why = detail::not_a_regular_file(path); !why.empty())
            throw std::runtime_error(path + ": " + why + ", not a times file");
        return std::ifstream(path, std::ios::binary);
    }
    /// The comma-separated fields of a line, each trimmed.
    static std::vector<std::string> split_fields(const std::string& line) {
        std::vector<std::string> out;
        std::size_t b = 0;
        for (;;) {
            const std::size_t e = std::min(line.find(',', b), line.size());
            const std::string f = line.substr(b, e - b);
            const auto fb = f.find_first_not_of(" \t\r"), fe = f.find_last_not_of(" \t\r");
            out.push_back(fb == std::string::npos ? std::string() : f.substr(fb, fe - fb + 1));
            if (e == line.size()) return out;
            b = e + 1;
        }
    }
    /// The next non-blank line, trimmed.
    bool next_value(std::string& v) {
        while (std::getline(in_, line_text_)) {
            ++line_;
            const auto b = line_text_.find_first_not_of(" \t\r"), e = line_text_.find_last_not_of(" \t\r");
            if (b == std::string::npos) continue;
            v.assign(line_text_, b, e - b + 1);
            return true;
        }
        return false;
    }
    std::string path_;
    std::ifstream in_;
    std::string line_text_;
    std::uint64_t line_ = 0, size_ = 0;
    std::size_t columns_ = 1, column_ = 0;
    std::string name_;
};

/// The quantity that column k (of the 20, after t) belongs to.
constexpr const char* pose_quantity_of(int k) {
    return k < 4 ? "position" : k < 8 ? "rotation" : k < 11 ? "velocity" : k < 14 ? "angular velocity"
                              : k < 17 ? "acceleration" : "angular acceleration";
}

/// Streams the times, a chunk at a time, through check(part, lines) (throws for a time it
/// cannot answer, naming its line) and eval(part, m) (fills m), into the sink.
/// The rows per chunk when --chunk does not say.
constexpr std::size_t kPoseRows = 1 << 14;

/// Returns the number of rows written.
template <class T, class Check, class Eval>
std::uint64_t write_pose_rows(TimesReader& times, TextSink& sink, Progress& progress, Check&& check, Eval&& eval,
                              std::size_t rows_per_chunk = kPoseRows) {
    std::uint64_t count = 0;
    sink.write("t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az,alphax,alphay,alphaz\n");
    std::vector<double> part;
    std::vector<std::uint64_t> lines;
    std::string text;
    MovingFrameBatch<T> m;
    while (times.read(part, lines, rows_per_chunk)) {
        count += part.size();
        check(part, lines);
        eval(part, m);
        text.clear();
        for (std::size_t i = 0; i < part.size(); ++i) {
            const MovingFrame<T> f = m.get(i);
            const Vec3<T> w = f.ang_vel_parent(), a = f.ang_acc_parent();
            const double row[20] = {part[i],      f.pos().x(),  f.pos().y(),  f.pos().z(),  f.rot().w(),
                                    f.rot().x(),  f.rot().y(),  f.rot().z(),  f.vel().x(),  f.vel().y(),
                                    f.vel().z(),  w.x(),        w.y(),        w.z(),        f.acc().x(),
                                    f.acc().y(),  f.acc().z(),  a.x(),        a.y(),        a.z()};
            for (int k = 1; k < 20; ++k)
                if (!std::isfinite(row[k]))  // finite poses, times in range: the rates overflow T
                {
                    std::string msg = times.at(lines[i]) + ": the " + pose_quantity_of(k) + " at t = ";
                    put_number(msg, part[i]);
                    throw std::runtime_error(msg + " overflows a " + detail::scalar_name<T>());
                }
            for (int k = 0; k < 20; ++k) {
                put_number(text, row[k]);
                text.push_back(k == 19 ? '\n' : ',');
            }
        }
        sink.write(text);
        progress.update(times.position());
    }
    progress.update(times.size());
    return count;
}

/// What `tframe trajectory` and `tframe lookup` set up alike from their options, in this
/// order: --at (required), --quiet / --progress, --chunk, --threads (a limit for as long
/// as this lives), the times file (--at, --time-column), the output (--out, or standard
/// output) and the progress over the times file.
struct PoseRowsCommand {
    PoseRowsCommand(const ParsedArgs& a, const std::string& command)
        : at(times_path(a, command)),
          report(report_option(a)),
          chunk(chunk_option(a, kPoseRows)),
          threads(a),
          times(at, a.get("--time-column").value_or("")),
          out(a.get("--out").value_or("")),
          sink(out),
          progress(!report.quiet, times.size(), report.force_bar) {}

    /// write_pose_rows over the times into the output; returns the number of rows.
    template <class T, class Check, class Eval>
    std::uint64_t write(Check&& check, Eval&& eval) {
        return write_pose_rows<T>(times, sink, progress, check, eval, chunk);
    }
    /// Commits the output and prints the summary line (`how` the rows were made).
    void finish(std::uint64_t rows, const std::string& how) {
        sink.finish();
        print_summary(report, rows, "times", at, how, out);
    }

    std::string at;
    Report report;
    std::size_t chunk;
    ThreadLimit threads;
    TimesReader times;
    std::string out;
    TextSink sink;
    Progress progress;

private:
    static std::string times_path(const ParsedArgs& a, const std::string& command) {
        if (!a.has("--at")) throw UsageError(command + " needs --at TIMES.csv");
        return a.one("--at");
    }
};


}  // namespace tframe::cli
