// bench/peer_bench.cpp - the libraries a user transforms point clouds with today, beside
// tframe in the same binary, on the same points, by the paired method (paired.hpp):
//
//   pair/points_vs_<peer>/<type>/t<k>/N:<n>   ratio = t(peer) / t(tframe): how many times
//                                             faster tframe's call is than the peer's,
//                                             both sides with k threads (a peer without
//                                             threads runs its one; the label says so)
//
// base = the peer's call, subject = tframe's call computing the same result (the points
// are copied into the peer's own layout once, outside the timing). Each row's label says
// what the peer's call does that tframe's does not, or the reverse; docs/performance.md
// has the table. A peer whose Debian package was absent at build time is a row that
// skips with that message. Counters as in paired(), plus peer_per_s and tframe_per_s
// (points per second of each side) for the figures.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "bench/open3d_peer.hpp"
#include "bench/paired.hpp"
#include "bench/pcl_peer.hpp"
#include "src/kernel_table.hpp"
#include "tframe/batch.hpp"
#include "tframe/tframe.hpp"

namespace tframe::bench {
namespace {

/// n points in [-50, 50]³ (and, if asked, unit normals), the same for every peer.
template <class T>
struct Cloud {
    Points<T> pts, out, nrm, nout;
    explicit Cloud(std::size_t n, bool normals = false)
        : pts(n), out(n), nrm(normals ? n : 0), nout(normals ? n : 0) {
        std::mt19937 rng(21);
        std::uniform_real_distribution<double> u(-50, 50);
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3<T> p(T(u(rng)), T(u(rng)), T(u(rng)));
            pts.set(i, p);
            if (normals) nrm.set(i, Vec3<T>(p.normalized()));
        }
    }
};

template <class T>
Frame<T> peer_frame() {
    return Frame<T>(Vec3<T>(T(1e-3), T(2e-3), T(-1e-3)), Quat<T>(T(0.9), T(0.1), T(-0.3), T(0.2)));
}

template <class T>
std::vector<const T*> arrays(const Points<T>& p) {
    return {p.component(0), p.component(1), p.component(2)};
}

void counters(benchmark::State& st, std::size_t n) {
    if (st.counters.count("base_ns") == 0) return;
    st.counters["peer_per_s"] = double(n) / (st.counters["base_ns"] * 1e-9);
    st.counters["tframe_per_s"] = double(n) / (st.counters["subject_ns"] * 1e-9);
}

/// "pair/<family>/<type>/t<threads>/N:<n>", the rows' names.
std::string row_name(const std::string& family, const char* type, int threads, std::size_t n) {
    return "pair/" + family + "/" + type + "/t" + std::to_string(threads) + "/N:" + std::to_string(n);
}

/// A peer row with tframe on `threads` TBB threads: skip with `why` when the peer is
/// absent, else run body and add counters.
template <class Body>
void peer_row(const std::string& name, const std::string& label, std::size_t n, int threads, bool present,
              const std::string& why, Body body) {
    benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& st) {
        if (!present) {
            st.SkipWithError(why.c_str());
            return;
        }
        st.SetLabel(label);
        set_isa(available_isas().back());
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
        body(st);
        counters(st, n);
    })->MinTime(0.3);
}

const std::vector<std::size_t> kPeerSizes = {1'000, 100'000, 1'000'000, 10'000'000};
/// The sizes of the 2-thread rows: those where a second thread can pay (out of cache).
const std::vector<std::size_t> kTwoThreadSizes = {1'000'000, 10'000'000};

/// (n, threads) of every peer row: each size on 1 thread, the large ones on 2 too.
std::vector<std::pair<std::size_t, int>> peer_runs() {
    std::vector<std::pair<std::size_t, int>> runs;
    for (std::size_t n : kPeerSizes) runs.emplace_back(n, 1);
    for (std::size_t n : kTwoThreadSizes) runs.emplace_back(n, 2);
    return runs;
}

void register_pcl() {
    const bool present = !pcl_version().empty();
    const std::string why = "PCL was not found when the benchmark was built (Debian libpcl-dev)";
    for (const auto& [size, thread_count] : peer_runs()) {
        const std::size_t n = size;  // (named copies: a lambda cannot capture a binding before clang 16)
        const int threads = thread_count;
        const std::string alone = threads > 1 ? " (PCL's call has no threads: it runs on one)" : "";
        peer_row(row_name("points_vs_pcl", "float", threads, n),
                 "PCL transformPointCloud: AoS PointXYZ (16 B a point), copies the cloud into out, then R p + t" +
                     alone + "; tframe: out = pts >> f, SoA (12 B a point each way)",
                 n, threads, present, why, [n](benchmark::State& st) {
                     Cloud<float> c(n);
                     const Frame<float> f = peer_frame<float>();
                     const auto rt = detail::rigid_transform(f);
                     PclClouds pcl(arrays(c.pts).data(), nullptr, n);
                     paired(st, n, 1.0, [&] { pcl.transform(rt.data()); }, [&] { c.out = c.pts >> f; });
                 });
        if (n > 1'000'000) continue;  // (1 GB of PointNormal clouds)
        peer_row(row_name("points_normals_vs_pcl", "float", threads, n),
                 "PCL transformPointCloudWithNormals: AoS PointNormal (48 B a point: xyz, normal, curvature, "
                 "padding), copies the cloud, then R p + t and R n" +
                     alone +
                     "; tframe: positions and normals, two SoA passes (out = pts >> f; nout = nrm >> rotation), as "
                     "tframe transform does",
                 n, threads, present, why, [n](benchmark::State& st) {
                     Cloud<float> c(n, true);
                     const Frame<float> f = peer_frame<float>();
                     const Frame<float> rot(Vec3<float>::Zero(), f.rot());
                     const auto rt = detail::rigid_transform(f);
                     PclClouds pcl(arrays(c.pts).data(), arrays(c.nrm).data(), n);
                     paired(st, n, 1.0, [&] { pcl.transform_with_normals(rt.data()); },
                            [&] {
                                c.out = c.pts >> f;
                                c.nout = c.nrm >> rot;
                            });
                 });
    }
}

void register_open3d() {
    const bool present = !open3d_version().empty();
    const std::string why = "Open3D was not found when the benchmark was built (Debian libopen3d-dev)";
    for (const auto& [size, thread_count] : peer_runs()) {
        const std::size_t n = size;  // (named copies: a lambda cannot capture a binding before clang 16)
        const int threads = thread_count;
        const std::string omp = std::to_string(threads) + " OpenMP thread" + (threads > 1 ? "s" : "");
        // In place on both sides: Open3D's Transform has no out-of-place form. The frame is
        // a rotation and a millimetre step, applied again in every call (values stay bounded).
        peer_row(row_name("points_inplace_vs_open3d_legacy", "double", threads, n),
                 "Open3D geometry::PointCloud::Transform (legacy, " + omp +
                     "): AoS Eigen::Vector3d, a homogeneous 4x4 product per point, in place; tframe: pts >>= f, SoA "
                     "double",
                 n, threads, present, why, [n, threads](benchmark::State& st) {
                     Cloud<double> c(n);
                     const Frame<double> f = peer_frame<double>();
                     const auto rt = detail::rigid_transform(f);
                     Open3dClouds o3d(arrays(c.pts).data(), nullptr, n);
                     paired(st, n, 1.0, [&] { o3d.transform_legacy(rt.data(), threads); }, [&] { c.pts >>= f; });
                 });
        if (n <= 1'000'000)
            peer_row(row_name("points_normals_inplace_vs_open3d_legacy", "double", threads, n),
                     "Open3D geometry::PointCloud::Transform with normals (legacy, " + omp +
                         "): AoS, points and normals through a homogeneous 4x4, in place; tframe: pts >>= f; "
                         "nrm >>= rotation (SoA double)",
                     n, threads, present, why, [n, threads](benchmark::State& st) {
                         Cloud<double> c(n, true);
                         const Frame<double> f = peer_frame<double>();
                         const Frame<double> rot(Vec3<double>::Zero(), f.rot());
                         const auto rt = detail::rigid_transform(f);
                         Open3dClouds o3d(arrays(c.pts).data(), arrays(c.nrm).data(), n);
                         paired(st, n, 1.0, [&] { o3d.transform_legacy(rt.data(), threads); },
                                [&] {
                                    c.pts >>= f;
                                    c.nrm >>= rot;
                                });
                     });
        peer_row(row_name("points_inplace_vs_open3d_tensor", "float", threads, n),
                 "Open3D t::geometry::PointCloud::Transform (tensor, float32, CPU, " + omp +
                     "): an (N, 3) row-major tensor, in place, with its dispatch per call; tframe: pts >>= f, SoA "
                     "float",
                 n, threads, present, why, [n, threads](benchmark::State& st) {
                     Cloud<float> c(n);
                     const Frame<float> f = peer_frame<float>();
                     const auto rt = detail::rigid_transform(f);
                     Open3dClouds o3d(arrays(c.pts).data(), n);
                     paired(st, n, 1.0, [&] { o3d.transform_tensor(rt.data(), threads); }, [&] { c.pts >>= f; });
                 });
    }
}

/// Eigen 3.4 on a Matrix3Xf (the idioms of the transform rows), paired; 1 thread only
/// (Eigen's products are single-threaded without OpenMP).
void register_eigen() {
    for (std::size_t n : kPeerSizes) {
        const auto eigen = [n](bool noalias) {
            return [n, noalias](benchmark::State& st) {
                Cloud<float> c(n);
                const Frame<float> f = peer_frame<float>();
                Eigen::Matrix3Xf P = export_matrix(c.pts), Q(3, Eigen::Index(n));
                const Mat3<float> R = f.rotmat();
                const Vec3<float> t = f.pos();
                paired(st, n, 1.0,
                       [&] {
                           if (noalias) {
                               Q.noalias() = R * P;
                               Q.colwise() += t;
                           } else {
                               Q = (R * P).colwise() + t;
                           }
                       },
                       [&] { c.out = c.pts >> f; });
            };
        };
        peer_row(row_name("points_vs_eigen_colwise", "float", 1, n),
                 "Eigen Q = (R * P).colwise() + t on a Matrix3Xf: AoS columns, a temporary per call; "
                 "tframe: out = pts >> f, SoA",
                 n, 1, true, "", eigen(false));
        peer_row(row_name("points_vs_eigen_noalias", "float", 1, n),
                 "Eigen Q.noalias() = R * P; Q.colwise() += t on a Matrix3Xf: AoS columns, two passes; "
                 "tframe: out = pts >> f, SoA",
                 n, 1, true, "", eigen(true));
    }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> peer_versions() {
    const std::string pcl = pcl_version(), o3d = open3d_version();
    return {{"pcl", pcl.empty() ? "absent (Debian libpcl-dev)" : pcl},
            {"open3d", o3d.empty() ? "absent (Debian libopen3d-dev)" : o3d},
            {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                          std::to_string(EIGEN_MINOR_VERSION)}};
}

void register_peers() {
    register_pcl();
    register_open3d();
    register_eigen();
}

}  // namespace tframe::bench
