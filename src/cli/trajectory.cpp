// src/cli/trajectory.cpp - `tframe trajectory`: a TUM trajectory evaluated at the times
// of a CSV file.
//
//   tframe trajectory POSES.tum --at TIMES.csv [--interp linear|cubic] [--float] [--out OUT.csv]
//
// TIMES.csv: a header line `t`, then one time (seconds, the trajectory's time base) per
// line. OUT.csv (or standard output): t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az,
// alphax,alphay,alphaz, χ_{body,(world)} with every vector in world coordinates (ω and α
// as ang_vel_parent / ang_acc_parent), 17 significant digits. The output file appears only
// when complete (tframe::OutputFile).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "tframe/output_file.hpp"
#include "tframe/trajectory.hpp"

namespace tframe::cli {

const char* const kTrajectoryUsage =
    "  tframe trajectory POSES.tum --at TIMES.csv [--interp linear|cubic] [--float] [--out OUT.csv]\n";

namespace {

/// Times from a CSV file with the header `t` (blank lines skipped).
std::vector<double> read_times(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open the times file");
    std::vector<double> t;
    std::string line;
    std::size_t lineno = 0;
    bool header = false;
    while (std::getline(in, line)) {
        ++lineno;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const auto b = line.find_first_not_of(" \t"), e = line.find_last_not_of(" \t");
        if (b == std::string::npos) continue;
        const std::string v = line.substr(b, e - b + 1);
        if (!header) {
            if (v != "t") throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected the header 't', got '" + v + "'");
            header = true;
            continue;
        }
        double x = 0;
        const char* f = v.data() + (v[0] == '+' && v.size() > 1 && v[1] != '-' && v[1] != '+' ? 1 : 0);
        const auto r = std::from_chars(f, v.data() + v.size(), x);
        if (r.ec != std::errc() || r.ptr != v.data() + v.size())
            throw std::runtime_error(path + ":" + std::to_string(lineno) + ": '" + v + "' is not a number");
        if (!std::isfinite(x)) throw std::runtime_error(path + ":" + std::to_string(lineno) + ": time " + v + " is not finite");
        t.push_back(x);
    }
    if (in.bad()) throw std::runtime_error(path + ": read error");
    if (!header) throw std::runtime_error(path + ": no header line 't'");
    return t;
}

/// Appends v with 17 significant digits.
void put(std::string& s, double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
    s.append(buf, r.ptr);
}

template <class T>
void write_rows(const Trajectory<T>& traj, const std::vector<double>& times, const std::string& times_path,
                const std::function<void(const std::string&)>& sink) {
    constexpr std::size_t kRows = 1 << 14;
    std::string text = "t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ax,ay,az,alphax,alphay,alphaz\n";
    try {
        traj.check_times(times);  // every error before any output
    } catch (const std::out_of_range& e) {
        throw std::runtime_error(times_path + ": " + e.what());
    }
    MovingFrameBatch<T> m;
    for (std::size_t b = 0; b < times.size(); b += kRows) {
        const std::span<const double> part = std::span<const double>(times).subspan(b, std::min(kRows, times.size() - b));
        traj.eval(part, m);
        for (std::size_t i = 0; i < part.size(); ++i) {
            const MovingFrame<T> f = m.get(i);
            const Vec3<T> w = f.ang_vel_parent(), a = f.ang_acc_parent();
            const double row[20] = {part[i],      f.pos().x(),  f.pos().y(),  f.pos().z(),  f.rot().w(),
                                    f.rot().x(),  f.rot().y(),  f.rot().z(),  f.vel().x(),  f.vel().y(),
                                    f.vel().z(),  w.x(),        w.y(),        w.z(),        f.acc().x(),
                                    f.acc().y(),  f.acc().z(),  a.x(),        a.y(),        a.z()};
            for (int k = 1; k < 20; ++k)
                if (!std::isfinite(row[k]))  // finite poses, times in range: the rates overflow T
                    throw std::runtime_error(times_path + ": at t = " + std::to_string(part[i]) + ": the " +
                                             (k < 4    ? "position"
                                              : k < 8  ? "rotation"
                                              : k < 11 ? "velocity"
                                              : k < 14 ? "angular velocity"
                                              : k < 17 ? "acceleration"
                                                       : "angular acceleration") +
                                             " overflows a " + (std::is_same_v<T, float> ? "float" : "double"));
            for (int k = 0; k < 20; ++k) {
                put(text, row[k]);
                text.push_back(k == 19 ? '\n' : ',');
            }
        }
        sink(text);
        text.clear();
    }
    if (!text.empty()) sink(text);
}

}  // namespace

int trajectory_command(int argc, char** argv) {
    try {
        const ParsedArgs a = parse_args(argc, argv, {"--at", "--interp", "--out"}, {"--float"});
        if (a.positional.size() != 1) throw UsageError("trajectory takes one trajectory file (TUM)");
        if (!a.has("--at")) throw UsageError("trajectory needs --at TIMES.csv");
        Interp interp = Interp::cubic;
        if (a.has("--interp")) {
            try {
                interp = parse_interp(a.one("--interp"));
            } catch (const std::invalid_argument& e) {
                throw UsageError(std::string("--interp: ") + e.what());
            }
        }
        const std::vector<double> times = read_times(a.one("--at"));
        std::unique_ptr<OutputFile> file;
        if (a.has("--out")) file = std::make_unique<OutputFile>(a.one("--out"));
        const auto sink = [&](const std::string& s) {
            if (file) file->write(s.data(), s.size());
            else if (std::fwrite(s.data(), 1, s.size(), stdout) != s.size()) throw std::runtime_error("cannot write the output");
        };
        const std::string& poses = a.positional[0];
        if (a.flags.count("--float")) write_rows(Trajectory<float>::read_tum(poses, interp), times, a.one("--at"), sink);
        else write_rows(Trajectory<double>::read_tum(poses, interp), times, a.one("--at"), sink);
        if (file) file->commit();
        else if (std::fflush(stdout) != 0) throw std::runtime_error("cannot write the output");
        return 0;
    } catch (const UsageError& e) {
        std::fprintf(stderr, "tframe: %s\nusage:\n%s", e.what(), kTrajectoryUsage);
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tframe: %s\n", e.what());
        return 1;
    }
}

}  // namespace tframe::cli
