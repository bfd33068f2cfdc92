// src/cli/main.cpp - the `tframe` command-line tool.
//
//   tframe info IN.ply
//   tframe transform IN.ply OUT.ply (--pos x,y,z) (--rot w,x,y,z | --rpy r,p,y | --axis-angle x,y,z,deg)
//   tframe transform IN.ply OUT.ply --chain chain.json [--from FRAME --to FRAME]
//       [--ascii] [--threads N] [--chunk N] [--quiet]
//
// transform maps every vertex position p (given in the input frame) to the output frame,
// p' = p >> χ_{in,(out)}; normals (nx, ny, nz) rotate with it; every other element and
// property is copied unchanged. The file streams through in chunks (bounded memory);
// OUT is written to OUT.tmp and renamed only when complete, so nothing is lost on error.
#include <tbb/global_control.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "tframe/batch.hpp"
#include "tframe/checked.hpp"
#include "tframe/frame_tree.hpp"
#include "tframe/ply.hpp"
#include "tframe/rotations.hpp"
#include "tframe/tframe.hpp"

namespace {

using tframe::Frame;
using tframe::Named;
using Quatd = tframe::Quat<double>;
using Vec3d = tframe::Vec3<double>;

/// A usage error: exit code 2 with the usage text.
struct Usage : std::runtime_error {
    using std::runtime_error::runtime_error;
};

constexpr const char* kUsage =
    "usage:\n"
    "  tframe info IN.ply\n"
    "  tframe transform IN.ply OUT.ply [--pos x,y,z] [--rot w,x,y,z | --rpy roll,pitch,yaw | --axis-angle x,y,z,deg]\n"
    "  tframe transform IN.ply OUT.ply --chain CHAIN.json [--from FRAME] [--to FRAME]\n"
    "options: --ascii (write ascii; default binary_little_endian), --threads N, --chunk N (vertices per chunk),\n"
    "         --quiet (no progress bar)\n"
    "Angles: --rpy in radians, R = Rz(yaw) Ry(pitch) Rx(roll); --axis-angle in degrees.\n";

std::vector<double> numbers(const std::string& what, const std::string& text, std::size_t count) {
    std::vector<double> v;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = std::min(text.find(',', start), text.size());
        double x;
        const auto r = std::from_chars(text.data() + start, text.data() + end, x);
        if (r.ec != std::errc() || r.ptr != text.data() + end || !std::isfinite(x))
            throw Usage(what + ": expected " + std::to_string(count) + " comma-separated numbers, got '" + text + "'");
        v.push_back(x);
        start = end + 1;
    }
    if (v.size() != count)
        throw Usage(what + ": expected " + std::to_string(count) + " comma-separated numbers, got '" + text + "'");
    return v;
}

// ---- the commands ----

struct Options {
    std::vector<std::string> positional;
    std::map<std::string, std::string> values;
    bool ascii = false, quiet = false;
};

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--ascii") {
            o.ascii = true;
        } else if (a == "--quiet") {
            o.quiet = true;
        } else if (a.rfind("--", 0) == 0) {
            static const char* known[] = {"--pos", "--rot", "--rpy", "--axis-angle", "--chain",
                                          "--from", "--to", "--threads", "--chunk"};
            if (std::find(std::begin(known), std::end(known), a) == std::end(known))
                throw Usage("unknown option '" + a + "'");
            if (i + 1 >= argc) throw Usage(a + " needs a value");
            o.values[a] = argv[++i];
        } else {
            o.positional.push_back(a);
        }
    }
    return o;
}

struct Bounds {
    Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity());
    Vec3d hi = -Vec3d::Constant(std::numeric_limits<double>::infinity());
};

int info(const Options& o) {
    if (o.positional.size() != 1) throw Usage("info takes one file");
    tframe::ply::PlyReader r(o.positional[0]);
    const auto& h = r.header();
    std::printf("%s: PLY %s, %zu element(s)\n", o.positional[0].c_str(), tframe::ply::format_name(h.format),
                h.elements.size());
    for (const auto& e : h.elements) {
        std::printf("  element %s: %zu\n", e.name.c_str(), e.count);
        for (const auto& p : e.properties) {
            if (p.is_list)
                std::printf("    list %s %s %s\n", tframe::ply::type_name(p.count_type), tframe::ply::type_name(p.type),
                            p.name.c_str());
            else
                std::printf("    %s %s\n", tframe::ply::type_name(p.type), p.name.c_str());
        }
    }
    const int v = h.find("vertex");
    if (v < 0) return 0;
    const auto& ve = h.elements[std::size_t(v)];
    const int x = ve.find("x"), y = ve.find("y"), z = ve.find("z");
    if (x < 0 || y < 0 || z < 0) return 0;
    Bounds b;
    tframe::ply::Chunk chunk;
    while (r.current_element() >= 0) {
        const bool is_vertex = r.current_element() == v;
        r.read(chunk, std::size_t(1) << 20);
        if (!is_vertex) continue;
        for (std::size_t i = 0; i < chunk.size; ++i) {
            const Vec3d p(chunk.columns[std::size_t(x)][i], chunk.columns[std::size_t(y)][i], chunk.columns[std::size_t(z)][i]);
            b.lo = b.lo.cwiseMin(p);
            b.hi = b.hi.cwiseMax(p);
        }
    }
    if (ve.count > 0)
        std::printf("  bounding box: x [%g, %g], y [%g, %g], z [%g, %g]\n", b.lo.x(), b.hi.x(), b.lo.y(), b.hi.y(),
                    b.lo.z(), b.hi.z());
    return 0;
}

Frame<double> inline_frame(const Options& o) {
    Vec3d pos = Vec3d::Zero();
    Quatd rot = Quatd::Identity();
    const auto has = [&](const char* k) { return o.values.count(k) != 0; };
    if (has("--pos")) {
        const auto p = numbers("--pos", o.values.at("--pos"), 3);
        pos = Vec3d(p[0], p[1], p[2]);
    }
    if (int(has("--rot")) + int(has("--rpy")) + int(has("--axis-angle")) > 1)
        throw Usage("give at most one of --rot, --rpy, --axis-angle");
    if (has("--rot")) {
        const auto q = numbers("--rot", o.values.at("--rot"), 4);
        try {
            rot = tframe::Frame<double>(Vec3d::Zero(), Quatd(q[0], q[1], q[2], q[3])).rot();
        } catch (const std::invalid_argument& e) {
            throw Usage(std::string("--rot: ") + e.what());
        }
    } else if (has("--rpy")) {
        const auto r = numbers("--rpy", o.values.at("--rpy"), 3);
        rot = tframe::quat_from_rpy(r[0], r[1], r[2]);
    } else if (has("--axis-angle")) {
        const auto a = numbers("--axis-angle", o.values.at("--axis-angle"), 4);
        try {
            rot = tframe::quat_from_axis_angle_degrees(Vec3d(a[0], a[1], a[2]), a[3]);
        } catch (const std::invalid_argument& e) {
            throw Usage(std::string("--axis-angle: ") + e.what());
        }
    }
    return Frame<double>(pos, rot);
}

class Progress {
public:
    Progress(bool enabled, std::uint64_t total) : enabled_(enabled && isatty(2)), total_(total) {}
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

int transform(const Options& o) {
    if (o.positional.size() != 2) throw Usage("transform takes an input and an output file");
    const std::string& in_path = o.positional[0];
    const std::string& out_path = o.positional[1];
    Frame<double> f;
    std::string description;
    if (o.values.count("--chain")) {
        if (o.values.count("--pos") || o.values.count("--rot") || o.values.count("--rpy") || o.values.count("--axis-angle"))
            throw Usage("give either --chain or an inline transform, not both");
        const tframe::ChainFile chain = tframe::load_chain(o.values.at("--chain"));
        const std::string from = o.values.count("--from") ? o.values.at("--from") : chain.from.value_or("");
        const std::string to = o.values.count("--to") ? o.values.at("--to") : chain.to.value_or("");
        if (from.empty() || to.empty()) throw Usage("the chain needs --from and --to (or \"from\" and \"to\" in the file)");
        const auto named = chain.tree.resolve(from, to);
        f = named.value();
        description = "chi_{" + std::string(named.child()) + ",(" + std::string(named.parent()) + ")}";
    } else {
        f = inline_frame(o);
        description = "the inline frame";
    }
    std::optional<tbb::global_control> threads;
    if (o.values.count("--threads")) {
        const auto n = numbers("--threads", o.values.at("--threads"), 1)[0];
        if (!(n >= 1 && n <= 1024 && n == std::floor(n))) throw Usage("--threads: expected a whole number from 1");
        threads.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(n));
    }
    std::size_t chunk_size = std::size_t(1) << 20;
    if (o.values.count("--chunk")) {
        const auto n = numbers("--chunk", o.values.at("--chunk"), 1)[0];
        if (!(n >= 1 && n <= 1e9 && n == std::floor(n))) throw Usage("--chunk: expected a whole number from 1");
        chunk_size = std::size_t(n);
    }

    tframe::ply::PlyReader reader(in_path);
    tframe::ply::Header header = reader.header();
    header.format = o.ascii ? tframe::ply::Format::ascii : tframe::ply::Format::binary_little_endian;
    const int v = header.find("vertex");
    int cx = -1, cy = -1, cz = -1, nx = -1, ny = -1, nz = -1;
    if (v >= 0) {
        const auto& ve = header.elements[std::size_t(v)];
        cx = ve.find("x"), cy = ve.find("y"), cz = ve.find("z");
        nx = ve.find("nx"), ny = ve.find("ny"), nz = ve.find("nz");
    }
    if (cx < 0 || cy < 0 || cz < 0) throw std::runtime_error(in_path + ": no vertex element with x, y, z properties");

    const std::string tmp = out_path + ".tmp";
    std::size_t vertices = 0;
    try {
        tframe::ply::PlyWriter writer(tmp, header);
        Progress progress(!o.quiet, reader.file_size());
        const Frame<double> rotation_only(Vec3d::Zero(), f.rot());
        tframe::ply::Chunk chunk;
        while (reader.current_element() >= 0) {
            const bool is_vertex = reader.current_element() == v;
            reader.read(chunk, chunk_size);
            if (is_vertex) {
                auto col = [&](int c) { return chunk.columns[std::size_t(c)].data(); };
                auto pts = tframe::view_points(col(cx), col(cy), col(cz), chunk.size);
                pts >>= f;  // p' = p >> χ_{in,(out)}
                if (nx >= 0 && ny >= 0 && nz >= 0) {
                    auto normals = tframe::view_points(col(nx), col(ny), col(nz), chunk.size);
                    normals >>= rotation_only;
                }
                vertices += chunk.size;
            }
            writer.write(chunk);
            progress.update(reader.position());
        }
        writer.close();
    } catch (...) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw;
    }
    std::filesystem::rename(tmp, out_path);
    if (!o.quiet)
        std::fprintf(stderr, "tframe: %zu vertices of %s through %s -> %s (%s)\n", vertices, in_path.c_str(),
                     description.c_str(), out_path.c_str(), tframe::ply::format_name(header.format));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        if (argc < 2) throw Usage("no command");
        const std::string cmd = argv[1];
        if (cmd == "-h" || cmd == "--help" || cmd == "help") {
            std::fputs(kUsage, stdout);
            return 0;
        }
        const Options o = parse(argc, argv);
        if (cmd == "info") return info(o);
        if (cmd == "transform") return transform(o);
        throw Usage("unknown command '" + cmd + "'");
    } catch (const Usage& e) {
        std::fprintf(stderr, "tframe: %s\n%s", e.what(), kUsage);
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tframe: %s\n", e.what());
        return 1;
    }
}
