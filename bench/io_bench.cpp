// bench/io_bench.cpp - the `tframe transform` tool on files, against `cp` of the same
// file and Open3D's read + transform + write (docs/performance.md, "Files").
//
//   pair/file_transform_of_cp/N:<n>     ratio = t(cp) / t(tframe transform): the tool's
//                                       speed as a fraction of a plain copy's
//   pair/file_transform_vs_open3d/N:<n> ratio = t(Open3D) / t(tframe transform)
//
//   pair/pcd_transform_of_cp/N:<n>     the same for a binary PCD of N float x, y, z
//   pair/pcd_transform_vs_pcl_tool/N:<n> ratio = t(pcl_transform_point_cloud) / t(tframe)
//   pair/pcd_transform_vs_pcl_io/N:<n>  ratio = t(loadPCDFile + transformPointCloud +
//                                       savePCDFileBinary, in this process) / t(tframe)
//   pair/pcd_compressed_of_lzf/N:<n>    ratio = t(lzf_decompress + lzf_compress of the
//                                       file's block, in this process) / t(tframe
//                                       transform of the binary_compressed file): the
//                                       tool's speed as a fraction of LZF's own
//
// Both tools run as the user runs them: `cp IN OUT` and `tframe transform IN OUT --pos
// … --quat-wxyz … --threads 1 --quiet` as child processes (a fork and exec cost ~1 ms of the
// 30–700 ms measured), Open3D in this process (legacy PointCloud, double: it has no tool
// for this). The input is a binary little-endian PLY of N float x, y, z vertices (12 N
// bytes) in $TMPDIR, warm in the page cache; each side writes its own output there.
// TFRAME_CLI names the tool (default: the build tree's, else the `tframe` beside this program).
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <liblzf/lzf.h>

#include <fstream>
#include <sstream>

#include "bench/open3d_peer.hpp"
#include "bench/paired.hpp"
#include "bench/pcl_peer.hpp"
#include "tframe/cloud.hpp"
#include "tframe/ply.hpp"

extern char** environ;

namespace tframe::bench {
namespace {

std::string scratch(const std::string& name) {
    const char* t = std::getenv("TMPDIR");
    return (std::filesystem::path(t != nullptr && *t != '\0' ? t : "/tmp") / ("tframe_bench_" + std::to_string(::getpid()) + "_" + name)).string();
}

/// A binary PLY of n float vertices, written once per run (removed at exit).
const std::string& cloud_file(std::size_t n) {
    static std::string path;
    static std::size_t made = 0;
    static const bool cleanup = [] {
        std::atexit([] {
            if (!path.empty()) std::filesystem::remove(path);
        });
        return true;
    }();
    (void)cleanup;
    if (made == n) return path;
    if (!path.empty()) std::filesystem::remove(path);
    path = scratch("in_" + std::to_string(n) + ".ply");
    ply::Header h;
    h.format = ply::Format::binary_little_endian;
    h.elements.push_back({"vertex", n, {{"x", ply::Type::float32, false, ply::Type::uint8},
                                        {"y", ply::Type::float32, false, ply::Type::uint8},
                                        {"z", ply::Type::float32, false, ply::Type::uint8}}});
    ply::PlyWriter w(path, h);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-50, 50);
    for (std::size_t done = 0; done < n;) {
        const std::size_t k = std::min<std::size_t>(1 << 16, n - done);
        ply::Chunk c;
        c.size = k;
        for (int p = 0; p < 3; ++p) {
            c.columns.push_back(ply::Column::of(ply::Type::float32));
            auto& v = std::get<std::vector<float>>(c.columns.back().values);
            for (std::size_t i = 0; i < k; ++i) v.push_back(u(rng));
        }
        w.write(c);
        done += k;
    }
    w.close();
    made = n;
    return path;
}

/// The PLY cloud of n points as a PCD file of `data` (binary, binary_compressed), written
/// once per run by tframe (removed at exit).
const std::string& pcd_file(std::size_t n, const std::string& data) {
    static std::string paths[2];
    static std::size_t made[2] = {0, 0};
    static const bool cleanup = [] {
        std::atexit([] {
            for (const auto& p : paths)
                if (!p.empty()) std::filesystem::remove(p);
        });
        return true;
    }();
    (void)cleanup;
    const int k = data == "binary" ? 0 : 1;
    if (made[k] == n) return paths[k];
    if (!paths[k].empty()) std::filesystem::remove(paths[k]);
    paths[k] = scratch("in_" + std::to_string(n) + "_" + data + ".pcd");
    const auto in = cloud::open(cloud_file(n));
    const auto out = cloud::create(paths[k], cloud::convert(in->header(), cloud::Format::pcd, data, "bench"));
    cloud::Chunk c;
    while (in->current_element()) {
        in->read(c, 1 << 16);
        out->write(c);
    }
    out->close();
    made[k] = n;
    return paths[k];
}

/// The LZF block of a binary_compressed file (after "DATA binary_compressed\n" and its two sizes).
std::pair<std::string, std::size_t> lzf_block(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    const std::string all = s.str();
    const std::string marker = "DATA binary_compressed\n";
    const std::size_t at = all.find(marker) + marker.size();
    std::uint32_t sizes[2];
    std::memcpy(sizes, all.data() + at, 8);
    return {all.substr(at + 8, sizes[0]), sizes[1]};
}

void run(const std::vector<std::string>& argv) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid;
    if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0)
        throw std::runtime_error("cannot start " + argv[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error(argv[0] + " failed");
}

/// $TFRAME_CLI, else the build tree's tool, else (an installed tframe-bench) the `tframe`
/// beside this program.
std::string cli() {
    const char* env = std::getenv("TFRAME_CLI");
    if (env != nullptr && *env != '\0') return env;
    if (std::filesystem::exists(TFRAME_BENCH_CLI)) return TFRAME_BENCH_CLI;
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("tframe") : (self.parent_path() / "tframe").string();
}

constexpr double kPos[3] = {1, 2, 3};
constexpr double kRot[4] = {0.5, 0.5, 0.5, 0.5};  // w, x, y, z

void tframe_transform(const std::string& in, const std::string& out) {
    run({cli(), "transform", in, out, "--pos", "1,2,3", "--quat-wxyz", "0.5,0.5,0.5,0.5", "--threads", "1", "--quiet"});
}

}  // namespace

void register_io() {
    for (std::size_t n : {std::size_t(1'000'000), std::size_t(10'000'000)}) {
        const std::string sz = "/N:" + std::to_string(n);
        // The tool on a file of n points against `cp` of the same file (ext: the outputs').
        const auto of_cp = [n](benchmark::State& st, const std::string& in, const std::string& ext) {
            const std::string a = scratch("cp." + ext), b = scratch("tframe." + ext);
            try {
                paired(st, n, 1.0, [&] { run({"cp", in, a}); }, [&] { tframe_transform(in, b); });
            } catch (const std::exception& e) {
                st.SkipWithError(e.what());
            }
            std::filesystem::remove(a);
            std::filesystem::remove(b);
        };
        benchmark::RegisterBenchmark(("pair/file_transform_of_cp" + sz).c_str(), [n, of_cp](benchmark::State& st) {
            of_cp(st, cloud_file(n), "ply");
            st.counters["bytes"] = double(12 * n);
        })->MinTime(2.0)->UseRealTime();
        benchmark::RegisterBenchmark(("pair/pcd_transform_of_cp" + sz).c_str(), [n, of_cp](benchmark::State& st) {
            of_cp(st, pcd_file(n, "binary"), "pcd");
        })->MinTime(2.0)->UseRealTime();
        benchmark::RegisterBenchmark(("pair/pcd_transform_vs_pcl_tool" + sz).c_str(), [n](benchmark::State& st) {
            if (pcl_version().empty()) {
                st.SkipWithError("PCL was not found when the benchmark was built (Debian libpcl-dev, pcl-tools)");
                return;
            }
            const std::string& in = pcd_file(n, "binary");
            const std::string a = scratch("pcl.pcd"), b = scratch("tframe.pcd");
            // (PCL's tool takes the quaternion x, y, z, w; it prints what it does: to /dev/null)
            const std::string tool = "pcl_transform_point_cloud '" + in + "' '" + a +
                                     "' -trans 1,2,3 -quat 0.5,0.5,0.5,0.5 > /dev/null 2>&1";
            try {
                paired(st, n, 1.0, [&] { run({"sh", "-c", tool}); }, [&] { tframe_transform(in, b); });
            } catch (const std::exception& e) {
                st.SkipWithError(e.what());
            }
            std::filesystem::remove(a);
            std::filesystem::remove(b);
        })->MinTime(n >= 10'000'000 ? 8.0 : 2.0)->UseRealTime();
        benchmark::RegisterBenchmark(("pair/pcd_transform_vs_pcl_io" + sz).c_str(), [n](benchmark::State& st) {
            if (pcl_version().empty()) {
                st.SkipWithError("PCL was not found when the benchmark was built (Debian libpcl-dev)");
                return;
            }
            const std::string& in = pcd_file(n, "binary");
            const std::string a = scratch("pcl.pcd"), b = scratch("tframe.pcd");
            // R of q = (0.5, 0.5, 0.5, 0.5) (w first): the cyclic permutation x -> y -> z.
            const float rt[12] = {0, 0, 1, 1, 0, 0, 0, 1, 0, 1, 2, 3};
            try {
                paired(st, n, 1.0, [&] { pcl_transform_pcd_file(in, a, rt); }, [&] { tframe_transform(in, b); });
            } catch (const std::exception& e) {
                st.SkipWithError(e.what());
            }
            std::filesystem::remove(a);
            std::filesystem::remove(b);
        })->MinTime(n >= 10'000'000 ? 8.0 : 2.0)->UseRealTime();
        benchmark::RegisterBenchmark(("pair/pcd_compressed_of_lzf" + sz).c_str(), [n](benchmark::State& st) {
            const std::string& in = pcd_file(n, "binary_compressed");
            const std::string b = scratch("tframe_c.pcd");
            const auto compressed = lzf_block(in);  // not a structured binding: clang 14 cannot capture one
            const auto& block = compressed.first;
            const auto raw_size = compressed.second;
            std::vector<char> raw(raw_size), again(raw_size + raw_size / 16 + 64);
            try {
                paired(
                    st, n, 1.0,
                    [&] {
                        if (lzf_decompress(block.data(), unsigned(block.size()), raw.data(), unsigned(raw.size())) != raw.size() ||
                            lzf_compress(raw.data(), unsigned(raw.size()), again.data(), unsigned(again.size())) == 0)
                            throw std::runtime_error("LZF failed");
                    },
                    [&] { tframe_transform(in, b); });
            } catch (const std::exception& e) {
                st.SkipWithError(e.what());
            }
            std::filesystem::remove(b);
            st.counters["compressed_bytes"] = double(block.size());
        })->MinTime(10.0)->UseRealTime();  // rounds of ~1.3 s: about 8 of them
        benchmark::RegisterBenchmark(("pair/file_transform_vs_open3d" + sz).c_str(), [n](benchmark::State& st) {
            if (!open3d_available()) {
                st.SkipWithError("Open3D was not found when the benchmark was built (Debian libopen3d-dev)");
                return;
            }
            const std::string& in = cloud_file(n);
            const std::string a = scratch("open3d.ply"), b = scratch("tframe.ply");
            try {
                paired(st, n, 1.0, [&] { open3d_transform_file(in, a, kPos, kRot); }, [&] { tframe_transform(in, b); });
            } catch (const std::exception& e) {
                st.SkipWithError(e.what());
            }
            std::filesystem::remove(a);
            std::filesystem::remove(b);
        })->MinTime(n >= 10'000'000 ? 8.0 : 2.0)->UseRealTime();  // (at least 5 rounds of Open3D's 1.3 s)
    }
}

}  // namespace tframe::bench
