// src/trajectory/trajectory.cpp - Trajectory<T>: construction (the splines, in double),
// TUM files, the batched evaluation driver (segment lookup, staging, ISA dispatch, TBB)
// and deskew. The formulas are detail/trajectory_math.hpp's.
#include "tframe/detail/messages.hpp"
#include "tframe/detail/read_number.hpp"
#include "tframe/trajectory.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <xsimd/xsimd.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "src/backend.hpp"
#include "src/input_file.hpp"
#include "src/threads.hpp"
#include "src/trajectory/kernel.hpp"
#include "tframe/detail/eigen_bridge.hpp"

namespace tframe::detail::traj {

/// Deskew's points through the evaluated poses (kernel.hpp's PointBlockFn): in and out
/// hold n points each (out may be in); shift_back as PointBlockFn says.
template <class T>
struct PointJob {
    const T* in[3];
    T* out[3];
    T shift_back[6];
    bool directions;
};

/// Segment records other than a trajectory's own (deskew's folded ones): the interior
/// segments first .. first + interior − 1, then the two records at rest at the ends.
template <class T>
struct RecordMap {
    const T* data;
    std::size_t first, interior;
    /// Which record of data stands for record r of the trajectory (N segments).
    std::size_t index(std::size_t r, std::size_t N) const { return r < N ? r - first : interior + (r - N); }
};

}  // namespace tframe::detail::traj

namespace tframe {

using detail::Q4;
using detail::V3;
namespace tr = detail::traj;

const char* interp_name(Interp i) { return i == Interp::linear ? "linear" : "cubic"; }

Interp parse_interp(const std::string& name) {
    if (name == "linear") return Interp::linear;
    if (name == "cubic") return Interp::cubic;
    throw TrajectoryError("unknown interpolation '" + name + "' (expected linear or cubic)");
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v) {
    std::ostringstream o;
    o << std::setprecision(17) << v;
    return o.str();
}

const char* extrapolation_name(Extrapolation e) {
    switch (e) {
        case Extrapolation::none: return "none";
        case Extrapolation::clamp: return "clamp";
        case Extrapolation::extend: return "extend";
    }
    return "?";
}

/// x rounded to T. Out of line: inlined into build(), GCC 12 -O3 dropped the round
/// trip double(static_cast<float>(x)) (tests/trajectory_test.cpp checks the result).
template <class T>
[[gnu::noinline]] double rounded_to(double x) {
    const T y = static_cast<T>(x);
    return double(y);
}

/// 3x3 matrix of the linear map v -> f(v).
template <class F>
Eigen::Matrix3d matrix_of(F f) {
    Eigen::Matrix3d m;
    for (int c = 0; c < 3; ++c) {
        V3<double> e{c == 0 ? 1.0 : 0.0, c == 1 ? 1.0 : 0.0, c == 2 ? 1.0 : 0.0};
        const V3<double> r = f(e);
        m(0, c) = r.x, m(1, c) = r.y, m(2, c) = r.z;
    }
    return m;
}

Eigen::Vector3d ev(const V3<double>& v) { return {v.x, v.y, v.z}; }
V3<double> lv(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// Solves the block-tridiagonal system of m 3x3 blocks, L_i x_i−1 + D_i x_i + U_i x_i+1 = r_i
/// (L_0, U_m−1 unused), by block Gaussian elimination (block Thomas) with a pivoted LU of
/// each 3x3 pivot. Returns false where a pivot is singular or a result not finite.
bool solve_block_tridiagonal(const std::vector<Eigen::Matrix3d>& L, std::vector<Eigen::Matrix3d> D,
                             const std::vector<Eigen::Matrix3d>& U, std::vector<Eigen::Vector3d> r,
                             std::vector<Eigen::Vector3d>& x) {
    const std::size_t m = D.size();
    std::vector<Eigen::Matrix3d> C(m);
    x.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
        if (i > 0) {
            D[i] -= L[i] * C[i - 1];
            r[i] -= L[i] * x[i - 1];
        }
        const Eigen::FullPivLU<Eigen::Matrix3d> lu(D[i]);
        if (!lu.isInvertible()) return false;
        if (i + 1 < m) C[i] = lu.solve(U[i]);
        x[i] = lu.solve(r[i]);
    }
    for (std::size_t i = m - 1; i-- > 0;) x[i] -= C[i] * x[i + 1];
    for (const auto& v : x)
        if (!v.allFinite()) return false;
    return true;
}

/// The rotation spline's C² conditions (SciPy's RotationSpline). On segment k, θ_k(s) is
/// the cubic Hermite curve with θ(0) = 0, θ'(0) = ω_k, θ(h_k) = Δ_k = Log(R_kᵀR_k+1),
/// θ'(h_k) = J⁻¹(Δ_k) ω_k+1; ω_0 and ω_N are the chord rates Δ/h of the end segments. At
/// each inner pose k the angular acceleration at the end of segment k−1,
/// J(Δ)θ''(h) + n(Δ, θ'(h)) (n: detail::traj::jacobian_rate_term), must equal θ_k''(0)
/// (J(0) = I, no rate term at θ = 0). With θ''(0) = (6Δ − 4hω_k − 2hb)/h²,
/// θ''(h) = (−6Δ + 2hω_k + 4hb)/h², J(Δ)Δ = Δ and J J⁻¹ = I, the jump of α at pose k is
///   F_k = (2/h_k−1) J(Δ_k−1) ω_k−1 + (4/h_k−1 + 4/h_k) ω_k + (2/h_k) J⁻¹(Δ_k) ω_k+1
///         + n(Δ_k−1, J⁻¹(Δ_k−1) ω_k) − 6Δ_k−1/h_k−1² − 6Δ_k/h_k²,
/// block-tridiagonal in the rates ω_1 .. ω_N−1, nonlinear through n alone (which depends
/// on ω_k only: the Jacobian's diagonal blocks are (4/h_k−1 + 4/h_k) I + ∂n/∂v J⁻¹(Δ_k−1),
/// analytic, detail::traj::jacobian_rate_term_derivative).
struct RotationSplineSystem {
    const std::vector<double>& h;
    const std::vector<V3<double>>& d;
    std::vector<Eigen::Matrix3d> J, Jinv;
    std::vector<tr::So3Coeffs<double>> coeffs;
    std::vector<tr::So3Coeffs<long double>> coeffs_ld;
    std::vector<V3<long double>> d_ld;
    std::vector<Eigen::Matrix3d> L, U;  // the linear blocks, unknown i = pose i + 1
    std::vector<double> diag;

    RotationSplineSystem(const std::vector<double>& h_, const std::vector<V3<double>>& d_) : h(h_), d(d_) {
        const std::size_t N = h.size(), m = N - 1;
        J.resize(N), Jinv.resize(N), coeffs.resize(N), coeffs_ld.resize(N), d_ld.resize(N);
        for (std::size_t k = 0; k < N; ++k) {
            coeffs[k] = tr::so3_coeffs<tr::ScalarMath<double>>(d[k]);
            d_ld[k] = {d[k].x, d[k].y, d[k].z};
            coeffs_ld[k] = tr::so3_coeffs<tr::ScalarMath<long double>>(d_ld[k]);
            J[k] = matrix_of([&](const V3<double>& v) { return tr::jacobian_apply(coeffs[k], d[k], v); });
            Jinv[k] = matrix_of([&](const V3<double>& v) { return tr::jacobian_inverse_apply_d(d[k], v); });
        }
        L.resize(m), U.resize(m), diag.resize(m);
        for (std::size_t i = 0; i < m; ++i) {
            const std::size_t k = i + 1;
            L[i] = (2 / h[k - 1]) * J[k - 1];
            U[i] = (2 / h[k]) * Jinv[k];
            diag[i] = 4 / h[k - 1] + 4 / h[k];
        }
    }
    /// F_k at the rates w (w[0], w[N] the end rates) with λ times the nonlinear term (λ = 1:
    /// the spline's conditions), and the size of its terms (the α scale at the pose: F_k
    /// is zero to rounding when |F_k| is ε of it). In long double: the terms of a pose
    /// beside a segment much shorter than its neighbours (1e-5 s beside 10 s) are 10⁶
    /// times its α, and their rounding in double alone would exceed the tolerance (the
    /// Newton steps are iterative refinement: as accurate as the residual).
    void residual(const std::vector<Eigen::Vector3d>& w, double lambda, std::vector<Eigen::Vector3d>& F,
                  std::vector<double>& scale) const {
        using LD = long double;
        using V = Eigen::Matrix<LD, 3, 1>;
        const std::size_t m = diag.size();
        F.resize(m), scale.resize(m);
        const auto vd = [](const V3<double>& v) { return V(v.x, v.y, v.z); };
        for (std::size_t i = 0; i < m; ++i) {
            const std::size_t k = i + 1;
            const V wl = w[k - 1].cast<LD>(), wk = w[k].cast<LD>(), wr = w[k + 1].cast<LD>();
            const V b = Jinv[k - 1].cast<LD>() * wk;
            const V3<LD> n = tr::jacobian_rate_term(coeffs_ld[k - 1], d_ld[k - 1], V3<LD>{b.x(), b.y(), b.z()});
            const LD hl = h[k - 1], hr = h[k];
            const V terms[6] = {(LD(2) / hl) * (J[k - 1].cast<LD>() * wl),
                                (LD(4) / hl + LD(4) / hr) * wk,
                                (LD(2) / hr) * (Jinv[k].cast<LD>() * wr),
                                LD(lambda) * V(n.x, n.y, n.z),
                                (LD(-6) / hl) * vd(d[k - 1]) / hl,
                                (LD(-6) / hr) * vd(d[k]) / hr};
            V f = V::Zero();
            LD sc = 0;
            for (const auto& t : terms) f += t, sc += t.norm();
            F[i] = f.cast<double>();
            scale[i] = double(sc);
        }
    }
    /// The Jacobian's diagonal blocks at w (λ times the nonlinear term's).
    std::vector<Eigen::Matrix3d> diagonal(const std::vector<Eigen::Vector3d>& w, double lambda) const {
        std::vector<Eigen::Matrix3d> D(diag.size());
        for (std::size_t i = 0; i < D.size(); ++i) {
            const std::size_t k = i + 1;
            const V3<double> b = lv(Jinv[k - 1] * w[k]);
            const Eigen::Matrix3d dn = matrix_of([&](const V3<double>& v) {
                return tr::jacobian_rate_term_derivative(coeffs[k - 1], d[k - 1], b, v);
            });
            D[i] = diag[i] * Eigen::Matrix3d::Identity() + lambda * dn * Jinv[k - 1];
        }
        return D;
    }
};

/// The largest relative residual max_k |F_k|/scale_k, and its pose k (1-based; NaN: any
/// non-finite residual gives +inf).
struct Worst {
    double rel;
    std::size_t pose;
};
Worst worst_of(const std::vector<Eigen::Vector3d>& F, const std::vector<double>& scale) {
    Worst w{0, 1};
    for (std::size_t i = 0; i < F.size(); ++i) {
        const double n = F[i].norm();
        const double r = !std::isfinite(n) || !std::isfinite(scale[i]) ? kInf : scale[i] > 0 ? n / scale[i] : n;
        if (!(r <= w.rel)) w = {r, i + 1};
    }
    return w;
}

/// The tolerance of the solve: every pose's α jump within this fraction of its α scale.
constexpr double kRateTolerance = 1e-12;

/// Newton's method on F(w) (with λ), from w, with a backtracking line search on
/// Σ |F_k|²/scale_k² (the scales of the step's start). Stops at rounding level, or when a
/// step no longer helps; returns the worst relative residual reached (w holds its rates).
Worst newton(const RotationSplineSystem& sys, std::vector<Eigen::Vector3d>& w, double lambda, int max_steps) {
    const std::size_t m = sys.diag.size();
    std::vector<Eigen::Vector3d> F, F2, step, trial;
    std::vector<double> scale, scale2;
    sys.residual(w, lambda, F, scale);
    Worst now = worst_of(F, scale);
    for (int it = 0; it < max_steps && std::isfinite(now.rel); ++it) {
        if (now.rel <= 4 * std::numeric_limits<double>::epsilon()) break;
        std::vector<Eigen::Vector3d> rhs(m);
        for (std::size_t i = 0; i < m; ++i) rhs[i] = -F[i];
        if (!solve_block_tridiagonal(sys.L, sys.diagonal(w, lambda), sys.U, rhs, step)) break;
        const auto merit = [&](const std::vector<Eigen::Vector3d>& G) {
            double phi = 0;
            for (std::size_t i = 0; i < m; ++i) phi += G[i].squaredNorm() / (scale[i] * scale[i]);
            return phi;
        };
        const double phi = merit(F);
        double t = 1;
        bool moved = false;
        for (int halvings = 0; halvings < 40; ++halvings, t /= 2) {
            trial = w;
            for (std::size_t i = 0; i < m; ++i) trial[i + 1] += t * step[i];
            sys.residual(trial, lambda, F2, scale2);
            const double phi2 = merit(F2);
            if (std::isfinite(phi2) && phi2 < (1 - 1e-4 * t) * phi) {
                moved = true;
                break;
            }
        }
        if (!moved) break;
        const Worst next = worst_of(F2, scale2);
        // Below the tolerance, a step that does not halve the residual is rounding.
        if (now.rel <= kRateTolerance && !(next.rel < 0.5 * now.rel)) break;
        w = trial, F = F2, scale = scale2, now = next;
    }
    return now;
}

/// Body angular rates at the poses of SciPy's RotationSpline (the C² rotation spline),
/// F_k = 0 above, solved to |F_k| ≤ kRateTolerance · scale_k at every inner pose:
///   1. SciPy's own start and iteration (the chord rates of the segments before the poses,
///      then 10 fixed-point steps: the linear part solved with n at the previous rates),
///      keeping the best iterate: where SciPy's iteration converges, this is its spline;
///   2. Newton's method from there (block-tridiagonal Jacobian, block Thomas, line search);
///   3. where that stalls (a minimum of |F| that is not a root: large rotations between
///      poses), continuation in the nonlinear term, λ from 0 (the linear system) to 1,
///      Newton at each λ from the previous solution.
/// Throws TrajectoryError naming the pose and its segments where none converges.
std::vector<V3<double>> rotation_spline_rates(const std::vector<double>& h, const std::vector<V3<double>>& d,
                                              const std::vector<double>& times) {
    const std::size_t N = h.size();
    std::vector<V3<double>> out(N + 1);
    out[0] = (1.0 / h[0]) * d[0];
    out[N] = (1.0 / h[N - 1]) * d[N - 1];
    if (N < 2) return out;
    const std::size_t m = N - 1;
    const RotationSplineSystem sys(h, d);
    std::vector<Eigen::Vector3d> w(N + 1), F, step;
    std::vector<double> scale;
    w[0] = ev(out[0]), w[N] = ev(out[N]);
    for (std::size_t k = 1; k < N; ++k) w[k] = (1.0 / h[k - 1]) * ev(d[k - 1]);
    std::vector<Eigen::Vector3d> best = w;
    sys.residual(w, 1, F, scale);
    Worst best_res = worst_of(F, scale);
    std::vector<Eigen::Matrix3d> D(m);
    for (std::size_t i = 0; i < m; ++i) D[i] = sys.diag[i] * Eigen::Matrix3d::Identity();
    for (int iter = 0; iter < 10 && best_res.rel > kRateTolerance; ++iter) {
        std::vector<Eigen::Vector3d> rhs(m);
        for (std::size_t i = 0; i < m; ++i) rhs[i] = -F[i];
        if (!solve_block_tridiagonal(sys.L, D, sys.U, rhs, step)) break;
        for (std::size_t i = 0; i < m; ++i) w[i + 1] += step[i];
        sys.residual(w, 1, F, scale);
        const Worst r = worst_of(F, scale);
        if (!std::isfinite(r.rel)) break;
        if (r.rel < best_res.rel) best = w, best_res = r;
    }
    w = best;
    Worst res = newton(sys, w, 1, 50);
    if (!(res.rel <= kRateTolerance)) {
        std::vector<Eigen::Vector3d> c(N + 1, Eigen::Vector3d::Zero());
        c[0] = w[0], c[N] = w[N];
        Worst r{kInf, 1};
        constexpr int kSteps = 64;
        for (int j = 0; j <= kSteps; ++j) {
            r = newton(sys, c, double(j) / kSteps, 30);
            if (!(r.rel <= kRateTolerance)) break;
        }
        if (r.rel <= kRateTolerance) w = c, res = r;
    }
    if (!(res.rel <= kRateTolerance)) {
        sys.residual(w, 1, F, scale);
        const std::size_t k = res.pose;
        std::ostringstream o;
        o << std::setprecision(3) << "tframe::Trajectory: the cubic rotation spline has no solution within its "
          << "tolerance at pose " << k << " (t = " << num(times[k]) << ", between segment " << k - 1 << " from t = "
          << num(times[k - 1]) << " and segment " << k << " to t = " << num(times[k + 1])
          << "): the angular acceleration jumps there by " << F[k - 1].norm() << " rad/s² (" << res.rel
          << " of the size of its terms; the tolerance is " << kRateTolerance
          << "); the rotations between the poses are too large for their time steps "
          << "(angles " << std::sqrt(dot(d[k - 1], d[k - 1])) << " and " << std::sqrt(dot(d[k], d[k]))
          << " rad): add poses between them or use Interp::linear";
        throw TrajectoryError(o.str());
    }
    for (std::size_t k = 0; k <= N; ++k) out[k] = lv(w[k]);
    return out;
}

}  // namespace

template <class T>
Trajectory<T>::Trajectory(std::vector<double> times, const std::vector<Frame<T>>& poses, Interp interp,
                          Extrapolation extrapolation)
    : Trajectory(std::move(times),
                 [&] {
                     std::vector<Frame<double>> d;
                     d.reserve(poses.size());
                     for (const auto& p : poses) d.push_back(p.template cast<double>());
                     return d;
                 }(),
                 interp, extrapolation, 0) {}

template <class T>
Trajectory<T>::Trajectory(std::vector<double> times, const SoaRef<T, 7>& poses, Interp interp,
                          Extrapolation extrapolation)
    : Trajectory(std::move(times), poses.to_vector(), interp, extrapolation) {}

template <class T>
Trajectory<T>::Trajectory(std::vector<double> times, const std::vector<Frame<double>>& poses, Interp interp,
                          Extrapolation extrapolation, int)
    : times_(std::move(times)), interp_(interp), extrapolation_(extrapolation) {
    const char* fn = "tframe::Trajectory";
    if (times_.size() != poses.size())
        throw TrajectoryError(std::string(fn) + ": " + std::to_string(times_.size()) + " times but " +
                                std::to_string(poses.size()) + " poses");
    if (times_.size() < 2)
        throw TrajectoryError(std::string(fn) + ": a trajectory needs at least 2 poses, got " +
                                std::to_string(times_.size()));
    for (std::size_t i = 0; i < times_.size(); ++i) {
        if (!std::isfinite(times_[i]))
            throw TrajectoryError(std::string(fn) + ": time " + std::to_string(i) + " is " + num(times_[i]));
        if (i > 0 && !(times_[i] > times_[i - 1]))
            throw TrajectoryError(std::string(fn) + ": times are not increasing: time " + std::to_string(i) +
                                    " = " + num(times_[i]) + " follows " + num(times_[i - 1]));
    }
    if (!std::isfinite(times_.back() - times_.front()))
        throw TrajectoryError(std::string(fn) + ": the time range overflows");
    build(poses);
}

template <class T>
void Trajectory<T>::build(const std::vector<Frame<double>>& poses) {
    const std::size_t n = poses.size(), N = n - 1;
    poses_.clear();
    for (const auto& p : poses) poses_.push_back(p.template cast<T>());
    std::vector<double> h(N);
    for (std::size_t k = 0; k < N; ++k) h[k] = times_[k + 1] - times_[k];
    std::vector<V3<double>> P(n);
    std::vector<Q4<double>> Q(n);
    for (std::size_t k = 0; k < n; ++k) P[k] = detail::lanes(poses[k].pos()), Q[k] = detail::lanes(poses[k].rot());

    // Positions relative to the first, rounded to T (exact in T, so adding it back rounds
    // once): a float trajectory at 4e5 m keeps millimetres in local evaluations.
    origin_ = Vec3<double>(rounded_to<T>(P[0].x), rounded_to<T>(P[0].y), rounded_to<T>(P[0].z));
    const V3<double> o = detail::lanes(origin_);
    std::vector<tr::Segment<double>> seg(N + 2);
    const V3<double> zero{0, 0, 0};
    // Positions. Natural cubic spline: second derivatives M_k with M_0 = M_N = 0 and
    //   h_k−1 M_k−1 + 2(h_k−1 + h_k) M_k + h_k M_k+1 = 6 (d_k/h_k − d_k−1/h_k−1), d_k = P_k+1 − P_k
    // (tridiagonal, diagonally dominant: Thomas algorithm); on segment k
    //   p1 = d_k/h_k − h_k (2M_k + M_k+1)/6, p2 = M_k/2, p3 = (M_k+1 − M_k)/(6 h_k).
    std::vector<V3<double>> M(n, zero);
    if (interp_ == Interp::cubic && n > 2) {
        const std::size_t m = n - 2;
        std::vector<double> cp(m);
        std::vector<V3<double>> rp(m);
        for (std::size_t i = 0; i < m; ++i) {
            const std::size_t k = i + 1;
            const V3<double> r = 6.0 * ((1 / h[k]) * (P[k + 1] - P[k]) - (1 / h[k - 1]) * (P[k] - P[k - 1]));
            double diag = 2 * (h[k - 1] + h[k]);
            V3<double> ri = r;
            if (i > 0) {
                diag -= h[k - 1] * cp[i - 1];
                ri = ri - h[k - 1] * rp[i - 1];
            }
            cp[i] = h[k] / diag;
            rp[i] = (1 / diag) * ri;
        }
        M[m] = rp[m - 1];
        for (std::size_t i = m - 1; i-- > 0;) M[i + 1] = rp[i] - cp[i] * M[i + 2];
    }
    // In u = s/h (detail::traj::Segment): the coefficients in s times h, h², h³.
    for (std::size_t k = 0; k < N; ++k) {
        const V3<double> dk = P[k + 1] - P[k];
        const double h2 = h[k] * h[k];
        seg[k].p0 = P[k] - o;
        seg[k].p1 = dk - (h2 / 6) * (2.0 * M[k] + M[k + 1]);
        seg[k].p2 = (h2 / 2) * M[k];
        seg[k].p3 = (h2 / 6) * (M[k + 1] - M[k]);
        seg[k].q0 = Q[k];
        seg[k].inv_h = 1 / h[k];
    }
    // Rotations: Δ_k = Log(q_k* ⊗ q_k+1); linear: θ = u Δ; cubic: the Hermite cubic of
    // rotation_spline_rates, θ = ha u + (3Δ − 2ha − hb) u² + (−2Δ + ha + hb) u³ with
    // a = ω_k, b = J⁻¹(Δ_k) ω_k+1.
    std::vector<V3<double>> d(N);
    for (std::size_t k = 0; k < N; ++k) d[k] = tr::log_quat_d(detail::qmul(detail::conj(Q[k]), Q[k + 1]));
    const auto fail = [&](std::size_t k, const std::string& what, const std::string& why) {
        return TrajectoryError("tframe::Trajectory: the " + what + " spline of segment " + std::to_string(k) +
                                     " (t = " + num(times_[k]) + " to " + num(times_[k + 1]) + ") overflows a " +
                                     detail::scalar_name<T>() + why);
    };
    const std::string too_far = ": the poses are too far apart for their time step";
    const double big = double(std::numeric_limits<T>::max());
    // A rotation whose rate r (a bound, rad/s) overflows: its |ω|² first (q̈ holds it).
    const auto rotation_overflow = [&](std::size_t k, double rate) {
        if (rate * rate < big) return fail(k, "rotation", too_far);
        std::ostringstream why;
        why << std::setprecision(3) << ": its angular velocity reaches " << rate
            << " rad/s, whose square (in the quaternion's second derivative) a " << detail::scalar_name<T>()
            << " cannot hold; the poses turn too far for their time step";
        return fail(k, "rotation", why.str());
    };
    if (interp_ == Interp::linear) {
        for (std::size_t k = 0; k < N; ++k) seg[k].r1 = d[k], seg[k].r2 = zero, seg[k].r3 = zero;
    } else {
        // The rates' equations hold terms of size |Δ|/h²: where that overflows, so do the
        // spline's angular accelerations (an error naming the segment, not a failed solve).
        for (std::size_t k = 0; k < N; ++k)
            if (!std::isfinite(6 / h[k] * std::sqrt(dot(d[k], d[k])) / h[k]))
                throw rotation_overflow(k, std::sqrt(dot(d[k], d[k])) / h[k]);
        const std::vector<V3<double>> w = rotation_spline_rates(h, d, times_);
        for (std::size_t k = 0; k < N; ++k) {
            const V3<double> a = h[k] * w[k], b = h[k] * tr::jacobian_inverse_apply_d(d[k], w[k + 1]);
            seg[k].r1 = a;
            seg[k].r2 = 3.0 * d[k] - 2.0 * a - b;
            seg[k].r3 = (-2.0) * d[k] + a + b;
        }
    }
    // Every sample within the time range must fit T. Bounds over u ∈ [0, 1], in double:
    // |r| ≤ |o| + Σ|p_j|, |ṙ| ≤ (|p1| + 2|p2| + 3|p3|)/h, |r̈| ≤ (2|p2| + 6|p3|)/h², the
    // same for θ̇, θ̈, |ω| ≤ |θ̇| (‖J‖ ≤ 1), |ω|² (q̈ stores it), and
    // |α| ≤ |θ̈| + 1.2|θ̇|² (|rate term| ≤ (|c₁|x² + |c₂|x³ + k₂x)|θ̇|², whose factor is
    // at most 1.18 for every x). A constant segment (every rate zero) stores inv_h = 0, so
    // that a segment too short for T's 1/h (10⁻³⁹ s in float) is no error then.
    const auto norm = [](const V3<double>& v) { return std::sqrt(dot(v, v)); };
    for (std::size_t k = 0; k < N; ++k) {
        tr::Segment<double>& g = seg[k];
        const double ih = g.inv_h;
        const double p1 = norm(g.p1), p2 = norm(g.p2), p3 = norm(g.p3);
        const double r1 = norm(g.r1), r2 = norm(g.r2), r3 = norm(g.r3);
        if (p1 == 0 && p2 == 0 && p3 == 0 && r1 == 0 && r2 == 0 && r3 == 0) {
            g.inv_h = 0;
            continue;
        }
        const double pos = norm(o) + norm(g.p0) + p1 + p2 + p3;
        const double vel = (p1 + 2 * p2 + 3 * p3) * ih, acc = (2 * p2 + 6 * p3) * ih * ih;
        const double rate = (r1 + 2 * r2 + 3 * r3) * ih;
        const double ang_acc = (2 * r2 + 6 * r3) * ih * ih + 1.2 * rate * rate;
        if (!(pos < big && vel < big && acc < big)) throw fail(k, "position", too_far);
        if (!(rate * rate < big && ang_acc < big && r1 + r2 + r3 < big)) throw rotation_overflow(k, rate);
        if (!(ih < big))
            throw TrajectoryError("tframe::Trajectory: segment " + std::to_string(k) + " (t = " + num(times_[k]) +
                                  " to " + num(times_[k + 1]) + ", " + num(h[k]) + " s) is too short for a " +
                                  detail::scalar_name<T>() + ": 1/h overflows it");
    }
    // At rest at the ends (clamp).
    for (std::size_t e = 0; e < 2; ++e) {
        tr::Segment<double>& g = seg[N + e];
        const std::size_t k = e == 0 ? 0 : N;
        g.p0 = P[k] - o, g.q0 = Q[k];
        g.p1 = g.p2 = g.p3 = g.r1 = g.r2 = g.r3 = zero;
        g.inv_h = 0;
    }
    if (N + 2 > std::size_t(std::numeric_limits<std::int32_t>::max()) / tr::kSegmentScalars)
        throw TrajectoryError("tframe::Trajectory: more than 82 million poses");
    segments_.assign((N + 2) * tr::kSegmentScalars, T(0));
    for (std::size_t k = 0; k < N + 2; ++k) tr::segment_to(seg[k], segments_.data() + k * tr::kSegmentScalars);
    // (The bounds above keep every scalar within T's range, so that rounding to T is
    // defined; a last guard all the same.)
    for (std::size_t i = 0; i < segments_.size(); ++i)
        if (!std::isfinite(segments_[i])) {
            const std::size_t k = std::min(i / tr::kSegmentScalars, N - 1), j = i % tr::kSegmentScalars;
            throw fail(k, j < 12 ? "position" : "rotation", too_far);
        }
    // Lookup: 4 buckets per segment.
    const std::size_t buckets = std::min<std::size_t>(4 * N, std::size_t(1) << 24);
    bucket_scale_ = double(buckets) / (times_.back() - times_.front());
    lookup_.resize(buckets + 1);
    for (std::size_t b = 0; b < buckets; ++b) {
        const double t = times_.front() + double(b) / bucket_scale_;
        const auto it = std::upper_bound(times_.begin(), times_.end(), t);
        lookup_[b] = std::min<std::size_t>(std::size_t(std::max<std::ptrdiff_t>(it - times_.begin() - 1, 0)), N - 1);
    }
    lookup_[buckets] = N - 1;
    lookup_buckets_.resize(buckets);
    for (std::size_t b = 0; b < buckets; ++b) {
        const std::size_t k = lookup_[b];
        lookup_buckets_[b] = {times_[k], times_[k + 1], times_[std::min(k + 2, N)], double(k)};
    }
}

namespace {

struct TimeRange {
    double lo, hi;
};

/// The baseline register of doubles (SSE2 on x86-64, NEON on aarch64: 2 lanes).
using Doubles = xsimd::batch<double>;

/// m lane by lane replaced where a is below (min_keep) or above (max_keep) it: a NaN in a
/// keeps m (SSE2's minpd and maxpd; NEON's propagate NaN, hence the selects there).
Doubles min_keep(const Doubles& a, const Doubles& m) {
#if defined(__SSE2__)
    return xsimd::min(a, m);
#else
    return xsimd::select(a < m, a, m);
#endif
}
Doubles max_keep(const Doubles& a, const Doubles& m) {
#if defined(__SSE2__)
    return xsimd::max(a, m);
#else
    return xsimd::select(a > m, a, m);
#endif
}

/// Whether every one of n times lies in [lo, hi) (NaN does not): one branch-free pass
/// (the baseline registers; GCC does not vectorize this reduction).
bool all_within(const double* t, std::size_t n, double lo, double hi) {
    constexpr std::size_t W = Doubles::size;
    const Doubles l(lo), h(hi);
    xsimd::batch_bool<double> in_a(true), in_b(true);
    std::size_t j = 0;
    for (; j + 2 * W <= n; j += 2 * W) {
        const Doubles a = Doubles::load_unaligned(t + j), b = Doubles::load_unaligned(t + j + W);
        in_a = in_a & (a >= l) & (a < h);
        in_b = in_b & (b >= l) & (b < h);
    }
    bool all = xsimd::all(in_a & in_b);
    for (; j < n; ++j) all &= t[j] >= lo && t[j] < hi;
    return all;
}

/// The times a deskew is given, in one pass: their range and whether every one lies in
/// [t0, t1] (none NaN). n ≥ 1.
struct TimeScan {
    TimeRange range;
    bool inside;
};
TimeScan scan_times(const double* t, std::size_t n, double t0, double t1) {
    // 4 independent accumulators of a register: one chain of min/max would wait a
    // latency per register.
    constexpr std::size_t A = 4, W = Doubles::size;
    Doubles lo[A], hi[A];
    xsimd::batch_bool<double> nan[A];
    for (std::size_t k = 0; k < A; ++k) lo[k] = hi[k] = Doubles(t[0]), nan[k] = xsimd::batch_bool<double>(false);
    std::size_t j = 0;
    for (; j + W * A <= n; j += W * A)
        for (std::size_t k = 0; k < A; ++k) {
            const Doubles a = Doubles::load_unaligned(t + j + W * k);
            lo[k] = min_keep(a, lo[k]), hi[k] = max_keep(a, hi[k]);
            nan[k] = nan[k] | xsimd::isnan(a);
        }
    for (std::size_t k = 1; k < A; ++k)
        lo[0] = min_keep(lo[k], lo[0]), hi[0] = max_keep(hi[k], hi[0]), nan[0] = nan[k] | nan[0];
    alignas(64) double l[W], h[W];
    lo[0].store_aligned(l), hi[0].store_aligned(h);
    TimeRange r{l[0], h[0]};
    for (std::size_t k = 1; k < W; ++k) r.lo = std::min(r.lo, l[k]), r.hi = std::max(r.hi, h[k]);
    bool any_nan = xsimd::any(nan[0]);
    for (; j < n; ++j) r.lo = std::min(r.lo, t[j]), r.hi = std::max(r.hi, t[j]), any_nan |= std::isnan(t[j]);
    return {r, !any_nan && r.lo >= t0 && r.hi <= t1};
}

/// Record index and s for time t (t checked: not NaN, in range or covered by the policy).
struct Resolved {
    std::size_t record;
    double s;
};

template <class T>
struct Resolver {
    const double* t;
    std::size_t n;  // poses
    const std::size_t* lookup;
    std::size_t buckets;
    double scale;
    Extrapolation ex;

    Resolved operator()(double x) const {
        const std::size_t N = n - 1;
        if (x < t[0]) return ex == Extrapolation::clamp ? Resolved{N, 0.0} : Resolved{0, x - t[0]};
        if (x > t[N]) return ex == Extrapolation::clamp ? Resolved{N + 1, 0.0} : Resolved{N - 1, x - t[N - 1]};
        const double fb = (x - t[0]) * scale;
        const std::size_t b = fb >= double(buckets) ? buckets - 1 : std::size_t(fb);
        // A bucket is a quarter of the mean segment: the segment is the bucket's first one
        // or mostly the next (one step without a branch: unsorted times mispredict).
        std::size_t k = lookup[b];
        k += std::size_t(k + 1 < N) & std::size_t(x >= t[std::min(k + 1, N - 1)]);
        // Segments much shorter than the mean (a dense stretch beside a long gap), or the
        // rounding of the bucket index: a binary search, so that no time costs more than
        // log N steps whatever the spacing of the poses.
        if ((k + 1 < N && x >= t[k + 1]) || (k > 0 && x < t[k])) [[unlikely]]
            k = std::size_t(std::upper_bound(t + 1, t + N, x) - (t + 1));
        return {k, x - t[k]};
    }
};

}  // namespace

template <class T>
void Trajectory<T>::check_times(std::span<const double> times, const char* fn, const char* what) const {
    const double t0 = times_.front(), t1 = times_.back();
    // One pass; the loop below finds the culprit. NaN is outside.
    if (all_within(times.data(), times.size(), t0, std::nextafter(t1, kInf))) return;
    const auto where = [&](std::size_t i) {
        return std::string(fn) + ": " +
               (what ? std::string(what) + " " + num(times[i])
                     : "time " + num(times[i]) + " (index " + std::to_string(i) + ")");
    };
    const char* policy = extrapolation_name(extrapolation_);
    const std::size_t none = times.size();
    std::size_t earliest = none, latest = none;  // the times extended farthest (extend)
    for (std::size_t i = 0; i < times.size(); ++i) {
        const double x = times[i];
        if (x >= t0 && x <= t1) continue;
        if (std::isnan(x)) throw TrajectoryError(where(i) + " is not a number");
        if (extrapolation_ == Extrapolation::none)
            throw TrajectoryError(where(i) + " is outside the trajectory's time range [" + num(t0) + ", " + num(t1) +
                                  "] (extrapolation: " + policy + ")");
        if (std::isinf(x) && extrapolation_ == Extrapolation::extend)
            throw TrajectoryError(where(i) + " cannot be extrapolated (extrapolation: " + policy + ")");
        if (x < t0 && (earliest == none || x < times[earliest])) earliest = i;
        if (x > t1 && (latest == none || x > times[latest])) latest = i;
    }
    if (extrapolation_ != Extrapolation::extend) return;
    // The end segments' polynomials, continued, grow as s³: far enough out a sample
    // overflows T (NaN rotations). The farthest time on each side decides, by the
    // scalar evaluation (the same formulas).
    const auto finite = [](const MovingFrame<T>& f) {
        return f.pos().allFinite() && f.rot().coeffs().allFinite() && f.vel().allFinite() &&
               f.ang_vel_local().allFinite() && f.acc().allFinite() && f.ang_acc_local().allFinite();
    };
    for (const std::size_t i : {earliest, latest})
        if (i != none && !(finite(sample_at(times[i], false)) && finite(sample_at(times[i], true))))
            throw TrajectoryError(
                where(i) + " cannot be extrapolated: the end segment continued that far overflows a " +
                detail::scalar_name<T>() + " (extrapolation: " + policy + ")");
}

template <class T>
void Trajectory<T>::run(std::span<const double> times, T* const* out, bool motion, bool local,
                        const tr::RecordMap<T>* records, const tr::PointJob<T>* points) const {
    const std::size_t n = times.size();
    if (n == 0) return;
    const int kind = (interp_ == Interp::cubic ? 2 : 0) + (motion ? 1 : 0);
    const tr::BlockKernels<T>& kernels = *detail::active_backend<T>().trajectory;
    const tr::BlockFn<T> fn = kernels.fn[kind], uniform = kernels.uniform[kind];
    const int point_kind = (interp_ == Interp::cubic ? 2 : 0) + (points != nullptr && points->directions ? 1 : 0);
    const tr::PointBlockFn<T> point_fn = kernels.points[point_kind], point_uniform = kernels.points_uniform[point_kind];
    const std::size_t ncomp = motion ? 21 : 7;
    const std::size_t N = times_.size() - 1;
    const Resolver<T> resolve{times_.data(), times_.size(), lookup_.data(), lookup_.size() - 1, bucket_scale_,
                              extrapolation_};
    const T* rec = records != nullptr ? records->data : segments_.data();
    const auto offset = [&](std::size_t r) {
        return static_cast<tr::RecordIndex<T>>((records != nullptr ? records->index(r, N) : r) * tr::kSegmentScalars);
    };
    static_assert(sizeof(tr::LookupBucket) == 4 * sizeof(double));
    const tr::LookupArgs lookup{times_.data(), &lookup_buckets_.data()->t_k, lookup_buckets_.size(), N,
                                records != nullptr ? records->first : 0, bucket_scale_};
    // The times resolve() gives record r for: [lo, hi).
    const bool extend = extrapolation_ == Extrapolation::extend;
    const double after_end = std::nextafter(times_[N], kInf);
    const auto times_of = [&](std::size_t r) -> TimeRange {
        if (r == N) return {-kInf, times_[0]};  // clamped at the start
        if (r == N + 1) return {after_end, kInf};
        return {r == 0 && extend ? -kInf : times_[r], r + 1 < N ? times_[r + 1] : extend ? kInf : after_end};
    };
    const T origin[3] = {local ? T(0) : static_cast<T>(origin_.x()), local ? T(0) : static_cast<T>(origin_.y()),
                         local ? T(0) : static_cast<T>(origin_.z())};
    constexpr std::size_t B = tr::kBlock;
    // One contiguous range of whole blocks of 4096 samples per task: every sample is
    // computed by the same instructions whatever the split (bit-identical for any
    // thread count).
    const auto body = [&](std::size_t begin, std::size_t end) {
        alignas(64) T s[B];
        alignas(64) tr::RecordIndex<T> idx[B];
        alignas(64) T tmp[21 * B];
        for (std::size_t b = begin; b < end; b += B) {
            const std::size_t count = std::min(B, end - b);
            const double* tb = times.data() + b;
            // A block whose times all lie where the first one's record holds (sorted,
            // dense times: a scan) takes that record, broadcast, and s = t − t_k for
            // every sample, exactly as resolve() gives it. (The last time first:
            // unsorted blocks stop there.)
            const Resolved rl = resolve(tb[0]);
            const TimeRange span = times_of(rl.record);
            const double last = tb[count - 1];
            const bool one_segment = last >= span.lo && last < span.hi && all_within(tb, count, span.lo, span.hi);
            if (one_segment) {
                idx[0] = offset(rl.record);
                if (rl.record < N) {
                    const double tk = times_[rl.record];
                    for (std::size_t i = 0; i < count; ++i) s[i] = static_cast<T>(tb[i] - tk);
                } else {
                    std::fill_n(s, count, T(0));  // clamped: at rest at an end
                }
                std::fill(s + count, s + B, s[count - 1]);
            } else if (count < B || !kernels.lookup(tb, lookup, s, idx)) {
                for (std::size_t i = 0; i < count; ++i) {
                    const Resolved r = resolve(tb[i]);
                    s[i] = static_cast<T>(r.s);
                    idx[i] = offset(r.record);
                }
                // The lanes past count repeat the last sample (the kernel's last register).
                std::fill(s + count, s + B, s[count - 1]);
                std::fill(idx + count, idx + B, idx[count - 1]);
            }
            // A short last block goes through scratch (points padded with zeros).
            if (points != nullptr) {
                const tr::PointBlockFn<T> f = one_segment ? point_uniform : point_fn;
                const T* in[3];
                T* o[3];
                for (std::size_t k = 0; k < 3; ++k) {
                    in[k] = points->in[k] + b, o[k] = points->out[k] + b;
                    if (count < B) {
                        std::copy_n(in[k], count, tmp + k * B);
                        std::fill(tmp + k * B + count, tmp + (k + 1) * B, T(0));
                        in[k] = o[k] = tmp + k * B;
                    }
                }
                f(count, s, idx, rec, in, o, points->shift_back);
                if (count < B)
                    for (std::size_t k = 0; k < 3; ++k) std::copy_n(tmp + k * B, count, points->out[k] + b);
                continue;
            }
            const tr::BlockFn<T> f = one_segment ? uniform : fn;
            T* o[21];
            for (std::size_t k = 0; k < ncomp; ++k) o[k] = count == B ? out[k] + b : tmp + k * B;
            f(count, s, idx, rec, origin, o);
            if (count < B)
                for (std::size_t k = 0; k < ncomp; ++k) std::copy_n(tmp + k * B, count, out[k] + b);
        }
    };
    constexpr std::size_t chunk = 4096;
    const std::size_t chunks = (n + chunk - 1) / chunk;
    if (chunks < 2 || detail::threads_available() == 1) return body(0, n);
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, chunks),
        [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin() * chunk, std::min(n, r.end() * chunk)); },
        tbb::static_partitioner());
}

template <class T>
MovingFrameBatch<T> Trajectory<T>::eval(std::span<const double> times) const {
    check_times(times, "tframe::Trajectory::eval");
    MovingFrameBatch<T> out(times.size());
    run(times, out.components(), true, false);
    return out;
}

template <class T>
void Trajectory<T>::eval(std::span<const double> times, SoaRef<T, 21>& out) const {
    if (out.size() != times.size()) detail::throw_size_mismatch("tframe::Trajectory::eval output", out.size(), times.size());
    check_times(times, "tframe::Trajectory::eval");
    run(times, out.components(), true, false);
}

template <class T>
void Trajectory<T>::eval(std::span<const double> times, MovingFrameBatch<T>& out) const {
    check_times(times, "tframe::Trajectory::eval");
    if (out.size() != times.size()) out = MovingFrameBatch<T>(times.size());
    run(times, out.components(), true, false);
}

template <class T>
FrameBatch<T> Trajectory<T>::eval_poses(std::span<const double> times) const {
    check_times(times, "tframe::Trajectory::eval_poses");
    FrameBatch<T> out(times.size());
    run(times, out.components(), false, false);
    return out;
}

template <class T>
void Trajectory<T>::eval_poses(std::span<const double> times, SoaRef<T, 7>& out) const {
    if (out.size() != times.size())
        detail::throw_size_mismatch("tframe::Trajectory::eval_poses output", out.size(), times.size());
    check_times(times, "tframe::Trajectory::eval_poses");
    run(times, out.components(), false, false);
}

template <class T>
void Trajectory<T>::eval_poses(std::span<const double> times, FrameBatch<T>& out) const {
    check_times(times, "tframe::Trajectory::eval_poses");
    if (out.size() != times.size()) out = FrameBatch<T>(times.size());
    run(times, out.components(), false, false);
}

template <class T>
void Trajectory<T>::eval_local(std::span<const double> times, SoaRef<T, 21>& out) const {
    if (out.size() != times.size()) detail::throw_size_mismatch("tframe::Trajectory::eval_local output", out.size(), times.size());
    check_times(times, "tframe::Trajectory::eval_local");
    run(times, out.components(), true, true);
}

template <class T>
void Trajectory<T>::eval_poses_local(std::span<const double> times, SoaRef<T, 7>& out) const {
    if (out.size() != times.size())
        detail::throw_size_mismatch("tframe::Trajectory::eval_poses_local output", out.size(), times.size());
    check_times(times, "tframe::Trajectory::eval_poses_local");
    run(times, out.components(), false, true);
}

template <class T>
MovingFrame<T> Trajectory<T>::at(double t) const {
    return at_impl(t, false);
}

template <class T>
MovingFrame<T> Trajectory<T>::at_local(double t) const {
    return at_impl(t, true);
}

template <class T>
MovingFrame<T> Trajectory<T>::at_impl(double t, bool local) const {
    check_times(std::span<const double>(&t, 1), "tframe::Trajectory::at");
    return sample_at(t, local);
}

template <class T>
MovingFrame<T> Trajectory<T>::sample_at(double t, bool local) const {
    const Resolver<T> resolve{times_.data(), times_.size(), lookup_.data(), lookup_.size() - 1, bucket_scale_,
                              extrapolation_};
    const Resolved r = resolve(t);
    const tr::Segment<T> g = tr::segment_from<T>(segments_.data() + r.record * tr::kSegmentScalars);
    const T s = static_cast<T>(r.s);
    using M = tr::ScalarMath<T>;
    const V3<T> o = local ? V3<T>{T(0), T(0), T(0)} : detail::lanes(Vec3<T>(origin_.cast<T>()));
    const detail::MovingState<T> st = interp_ == Interp::cubic
                                          ? tr::eval_segment<M, tr::SampleKind::cubic_motion>(g, s, o)
                                          : tr::eval_segment<M, tr::SampleKind::linear_motion>(g, s, o);
    return detail::to_moving_frame(st);
}

template <class T>
Frame<T> Trajectory<T>::pose(std::size_t i) const {
    if (i >= poses_.size())
        throw std::out_of_range("tframe::Trajectory::pose: index " + std::to_string(i) + " out of range for " +
                                std::to_string(poses_.size()) + " poses");
    return poses_[i];
}

// ---- TUM files ----

template <class T>
Trajectory<T> Trajectory<T>::read_tum(const std::string& path, Interp interp, Extrapolation extrapolation) {
    if (const std::string why = detail::not_a_regular_file(path); !why.empty())
        throw InputFileError(path + ": " + why + ", not a trajectory file");
    std::ifstream in(path);
    if (!in) throw InputFileError(path + ": cannot open the trajectory file");
    return parse_tum(in, path, interp, extrapolation);
}

template <class T>
Trajectory<T> Trajectory<T>::parse_tum(std::istream& in, const std::string& name, Interp interp,
                                       Extrapolation extrapolation) {
    std::vector<double> times;
    std::vector<Frame<double>> poses;
    std::string line, time_text, previous_text;
    std::size_t lineno = 0;
    while (std::getline(in, line)) {
        ++lineno;
        const auto fail = [&](const std::string& what) -> TrajectoryError {
            return TrajectoryError(name + ":" + std::to_string(lineno) + ": " + what);
        };
        if (!line.empty() && line.back() == '\r') line.pop_back();
        // A UTF-8 byte-order mark before the first line (as the CSV readers take it).
        if (lineno == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
        std::size_t p = line.find_first_not_of(" \t");
        if (p == std::string::npos || line[p] == '#') continue;
        double v[8];
        std::size_t count = 0;
        if (line[p] == ',') throw fail("an empty value before value 1 (values are apart by blanks or by one comma)");
        while (p != std::string::npos && p < line.size()) {
            std::size_t e = line.find_first_of(" \t,", p);
            if (e == std::string::npos) e = line.size();
            if (count == 8) throw fail("more than 8 values (expected: timestamp tx ty tz qx qy qz qw)");
            const std::string_view field = std::string_view(line).substr(p, e - p);
            if (const auto read = detail::read_number(field, v[count]); read != detail::NumberText::number) {
                std::string text(1, '\'');  // (appended: GCC 12 -Wrestrict misfires on "'" + string)
                throw fail(text.append(detail::excerpt(field)).append("' is not ").append(detail::number_problem(read)));
            }
            if (!std::isfinite(v[count])) throw fail("value " + std::to_string(count + 1) + " is not finite");
            if (count == 0) time_text.assign(line, p, e - p);
            ++count;
            // Values are apart by blanks, or by one comma with blanks around it: two commas
            // in a row (an empty value) or a comma at the end would shift or drop a value.
            p = line.find_first_not_of(" \t", e);
            if (p != std::string::npos && line[p] == ',') {
                p = line.find_first_not_of(" \t", p + 1);
                if (p == std::string::npos || line[p] == ',')
                    throw fail("an empty value after value " + std::to_string(count) +
                               " (values are apart by blanks or by one comma)");
            }
        }
        if (count < 8)
            throw fail(std::to_string(count) + " values, expected 8 (timestamp tx ty tz qx qy qz qw)");
        if (!times.empty() && !(v[0] > times.back())) {
            // Times written apart that round to one double (ns digits of a Unix time):
            // say so, with the text, rather than print the same number twice.
            const std::string same = v[0] == times.back() && time_text != previous_text
                                         ? " (" + detail::excerpt(time_text) + " and " +
                                               detail::excerpt(previous_text) +
                                               " are the same double; its step at this time is " +
                                               num(std::nextafter(v[0], kInf) - v[0]) + " s)"
                                         : std::string();
            throw fail("time " + num(v[0]) + " is not greater than the previous " + num(times.back()) + same);
        }
        previous_text = time_text;
        try {
            poses.emplace_back(Vec3<double>(v[1], v[2], v[3]), Quat<double>(v[7], v[4], v[5], v[6]));
        } catch (const std::invalid_argument& e) {
            throw fail(e.what());
        }
        times.push_back(v[0]);
    }
    if (in.bad()) throw InputFileError(name + ": read error");
    if (times.size() < 2)
        throw TrajectoryError(name + ": " + std::to_string(times.size()) + " poses; a trajectory needs at least 2");
    try {
        return Trajectory(std::move(times), poses, interp, extrapolation, 0);
    } catch (const TrajectoryError& e) {  // what the poses give (their rates): name the file
        std::string what = e.message();
        const std::string prefix = "Trajectory: ";
        if (what.rfind(prefix, 0) == 0) what.erase(0, prefix.size());
        throw TrajectoryError(name + ": " + what);
    }
}

template class Trajectory<float>;
template class Trajectory<double>;

// ---- deskew ----

namespace {

constexpr std::size_t kDeskewChunk = 4096;

template <class F>
void for_chunks(std::size_t n, F f) {
    const std::size_t chunks = (n + kDeskewChunk - 1) / kDeskewChunk;
    if (chunks < 2) {
        if (n > 0) f(0, n);
        return;
    }
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, chunks),
        [&](const tbb::blocked_range<std::size_t>& r) { f(r.begin() * kDeskewChunk, std::min(n, r.end() * kDeskewChunk)); },
        tbb::static_partitioner());
}

}  // namespace

namespace detail::traj {

/// Deskew's access to a trajectory: its segments folded with fixed frames, evaluated.
struct Access {
    /// Trajectory::check_times under the name of the deskew entry point `fn`.
    template <class T>
    static void check_times(const Trajectory<T>& traj, std::span<const double> times, const char* fn) {
        traj.check_times(times, fn);
    }
    /// χ_{s,(w')}(t_ref) = sensor_in_body >> χ_{b,(w')}(t_ref) (local), its time checked
    /// under the name of the deskew entry point `fn`.
    template <class T>
    static MovingFrame<T> reference(const Trajectory<T>& traj, const Frame<T>& sensor_in_body, double t_ref,
                                    const char* fn) {
        traj.check_times(std::span<const double>(&t_ref, 1), fn, "the reference time t_ref =");
        return MovingFrame<T>(sensor_in_body) >> traj.sample_at(t_ref, true);
    }
    /// The records of the segments the times in [lo, hi] fall on (and the two at rest),
    /// each folded by fold_segment_d with (q_l, r_l) and q_r; map describes them.
    template <class T>
    static std::vector<T> fold(const Trajectory<T>& traj, double lo, double hi, const Q4<double>& q_l,
                               const V3<double>& r_l, const Q4<double>& q_r, RecordMap<T>& map) {
        const std::size_t N = traj.times_.size() - 1;
        const Resolver<T> resolve{traj.times_.data(), traj.times_.size(), traj.lookup_.data(),
                                  traj.lookup_.size() - 1, traj.bucket_scale_, traj.extrapolation_};
        const std::size_t kl = resolve(lo).record, kh = resolve(hi).record;  // N, N + 1: clamped
        const std::size_t a = kl < N ? kl : kl == N ? 0 : N - 1;
        const std::size_t b = std::max(a, kh < N ? kh : kh == N + 1 ? N - 1 : 0);
        std::vector<T> rec((b - a + 3) * kSegmentScalars);
        T* o = rec.data();
        const auto put = [&](std::size_t k) {
            const Segment<double> g = segment_from<double>(traj.segments_.data() + k * kSegmentScalars);
            segment_to(fold_segment_d(g, q_l, r_l, q_r), o);
            o += kSegmentScalars;
        };
        for (std::size_t k = a; k <= b; ++k) put(k);
        put(N), put(N + 1);
        map = {nullptr, a, b - a + 1};
        return rec;
    }
    /// The job's points through the poses of the folded records, evaluated locally.
    template <class T>
    static void eval_points(const Trajectory<T>& traj, std::span<const double> times, const PointJob<T>& job,
                            const RecordMap<T>& map) {
        traj.run(times, nullptr, false, true, &map, &job);
    }
};

}  // namespace detail::traj

namespace {

/// The sizes, then the times (one pass: their range, and whether all lie inside the
/// trajectory; if not, check_times names the first culprit unless the policy covers it).
/// Returns the times' range ({0, 0} for none).
template <class T>
TimeRange check_deskew(const SoaRef<T, 3>& points, std::span<const double> times, const Trajectory<T>& traj,
                       std::size_t out_size, const char* fn) {
    if (points.size() != times.size())
        throw std::invalid_argument(std::string(fn) + ": " + std::to_string(points.size()) + " points but " +
                                    std::to_string(times.size()) + " point times");
    if (out_size != points.size()) detail::throw_size_mismatch(fn, out_size, points.size());
    if (times.empty()) return {0, 0};
    const TimeScan scan = scan_times(times.data(), times.size(), traj.start_time(), traj.end_time());
    if (!scan.inside) detail::traj::Access::check_times(traj, times, fn);
    return scan.range;
}


/// Deskew, every point through χ_{s,(w)}(t_i) = χ_{s,(b)} >> χ_{b,(w')}(t_i) and then
/// `<< ref` (or back to world). With χ_{s,(b)} = (c, I) >> (0, q_sb), c = R_sbᵀ t_sb,
/// everything but the shift by c is folded into the trajectory's segment records once
/// (fold_segment_d: the segments of (0, q_sb) >> χ_{b,(w')}(t) >> !ref), so per point
/// there is one pose evaluation and the chain `p >> (c, I) >> χ'(t_i) [>> (origin, I)]`,
/// both in registers (kernel.hpp's PointBlockFn: the pose is never stored). For
/// directions, rotations alone.
template <class T>
void deskew_impl(const SoaRef<T, 3>& points, std::span<const double> times, const TimeRange& range,
                 const Trajectory<T>& traj, const Frame<T>& sensor_in_body, const Frame<T>* ref, SoaRef<T, 3>& out,
                 bool directions) {
    if (points.size() == 0) return;
    const Frame<double> sb = sensor_in_body.template cast<double>();
    const Q4<double> q_r = detail::lanes(sb.rot());
    const V3<double> t_sb = detail::lanes(sb.pos());
    const V3<double> c = detail::rotate_back(detail::rotmat(q_r), t_sb);
    Q4<double> q_l{1, 0, 0, 0};
    V3<double> r_l{0, 0, 0};
    if (ref != nullptr) {
        const Frame<double> inv = !ref->template cast<double>();
        q_l = detail::lanes(inv.rot()), r_l = detail::lanes(inv.pos());
    }
    tr::RecordMap<T> map{};
    const std::vector<T> rec = tr::Access::fold(traj, range.lo, range.hi, q_l, r_l, q_r, map);
    map.data = rec.data();
    // To world: in the world translated to traj.origin() (exact in T, float keeps its
    // digits), and the translation back last.
    const bool back = ref == nullptr && !directions;
    const Vec3<T> o = traj.origin().template cast<T>();
    tr::PointJob<T> job{{points.component(0), points.component(1), points.component(2)},
                        {out.component(0), out.component(1), out.component(2)},
                        {directions ? T(0) : T(c.x), directions ? T(0) : T(c.y), directions ? T(0) : T(c.z),
                         back ? o.x() : T(0), back ? o.y() : T(0), back ? o.z() : T(0)},
                        directions};
    tr::Access::eval_points(traj, times, job, map);
}

template <class T>
MovingPoints<T> deskew_moving_impl(const SoaRef<T, 3>& points, std::span<const double> times,
                                   const Trajectory<T>& traj, const Frame<T>& sensor_in_body,
                                   const MovingFrame<T>* ref, const char* fn) {
    MovingPoints<T> out(points.size());
    check_deskew(points, times, traj, points.size(), fn);
    const Frame<T> to_world = Frame<T>::from_unit(traj.origin().template cast<T>(), Quat<T>::Identity());
    const std::vector<T> zeros(kDeskewChunk, T(0));
    const T* z = zeros.data();  // the points' velocity and acceleration
    for_chunks(points.size(), [&](std::size_t begin, std::size_t end) {
        MovingFrameBatch<T> body(std::min(kDeskewChunk, end - begin));
        for (std::size_t b = begin; b < end; b += kDeskewChunk) {
            const std::size_t len = std::min(kDeskewChunk, end - b);
            if (body.size() != len) body = MovingFrameBatch<T>(len);
            traj.eval_local(times.subspan(b, len), body);
            const MovingPointsView<const T> in(
                {points.component(0) + b, points.component(1) + b, points.component(2) + b, z, z, z, z, z, z}, len);
            MovingPointsView<T> o = subview(out, b, len);
            if (ref != nullptr) o = in >> sensor_in_body >> body << *ref;
            else o = in >> sensor_in_body >> body >> to_world;
        }
    });
    return out;
}

}  // namespace

template <class T>
void deskew(const SoaRef<T, 3>& points, std::span<const double> point_times, const Trajectory<T>& traj,
            const Frame<T>& sensor_in_body, double t_ref, SoaRef<T, 3>& out) {
    const TimeRange range = check_deskew(points, point_times, traj, out.size(), "tframe::deskew");
    const Frame<T> ref = detail::traj::Access::reference(traj, sensor_in_body, t_ref, "tframe::deskew").frame();
    deskew_impl(points, point_times, range, traj, sensor_in_body, &ref, out, false);
}

template <class T>
Points<T> deskew(const SoaRef<T, 3>& points, std::span<const double> point_times, const Trajectory<T>& traj,
                 const Frame<T>& sensor_in_body, double t_ref) {
    Points<T> out(points.size());
    deskew(points, point_times, traj, sensor_in_body, t_ref, out);
    return out;
}

template <class T>
void deskew_to_world(const SoaRef<T, 3>& points, std::span<const double> point_times, const Trajectory<T>& traj,
                     const Frame<T>& sensor_in_body, SoaRef<T, 3>& out) {
    const TimeRange range = check_deskew(points, point_times, traj, out.size(), "tframe::deskew_to_world");
    deskew_impl<T>(points, point_times, range, traj, sensor_in_body, nullptr, out, false);
}

template <class T>
Points<T> deskew_to_world(const SoaRef<T, 3>& points, std::span<const double> point_times,
                          const Trajectory<T>& traj, const Frame<T>& sensor_in_body) {
    Points<T> out(points.size());
    deskew_to_world(points, point_times, traj, sensor_in_body, out);
    return out;
}

template <class T>
MovingPoints<T> deskew_moving(const SoaRef<T, 3>& points, std::span<const double> point_times,
                              const Trajectory<T>& traj, const Frame<T>& sensor_in_body, double t_ref) {
    const MovingFrame<T> ref = detail::traj::Access::reference(traj, sensor_in_body, t_ref, "tframe::deskew_moving");
    return deskew_moving_impl(points, point_times, traj, sensor_in_body, &ref, "tframe::deskew_moving");
}

template <class T>
MovingPoints<T> deskew_moving_to_world(const SoaRef<T, 3>& points, std::span<const double> point_times,
                                       const Trajectory<T>& traj, const Frame<T>& sensor_in_body) {
    return deskew_moving_impl<T>(points, point_times, traj, sensor_in_body, nullptr,
                                 "tframe::deskew_moving_to_world");
}

template <class T>
void deskew_directions(const SoaRef<T, 3>& dirs, std::span<const double> times, const Trajectory<T>& traj,
                       const Frame<T>& sensor_in_body, double t_ref, SoaRef<T, 3>& out) {
    const TimeRange range = check_deskew(dirs, times, traj, out.size(), "tframe::deskew_directions");
    const Frame<T> ref =
        detail::traj::Access::reference(traj, sensor_in_body, t_ref, "tframe::deskew_directions").frame();
    deskew_impl(dirs, times, range, traj, sensor_in_body, &ref, out, true);
}

template <class T>
void deskew_directions_to_world(const SoaRef<T, 3>& dirs, std::span<const double> times, const Trajectory<T>& traj,
                                const Frame<T>& sensor_in_body, SoaRef<T, 3>& out) {
    const TimeRange range = check_deskew(dirs, times, traj, out.size(), "tframe::deskew_directions_to_world");
    deskew_impl<T>(dirs, times, range, traj, sensor_in_body, nullptr, out, true);
}

#define TFRAME_DESKEW(T)                                                                                         \
    template void deskew<T>(const SoaRef<T, 3>&, std::span<const double>, const Trajectory<T>&, const Frame<T>&, \
                            double, SoaRef<T, 3>&);                                                              \
    template Points<T> deskew<T>(const SoaRef<T, 3>&, std::span<const double>, const Trajectory<T>&,             \
                                 const Frame<T>&, double);                                                       \
    template void deskew_to_world<T>(const SoaRef<T, 3>&, std::span<const double>, const Trajectory<T>&,         \
                                     const Frame<T>&, SoaRef<T, 3>&);                                            \
    template Points<T> deskew_to_world<T>(const SoaRef<T, 3>&, std::span<const double>, const Trajectory<T>&,    \
                                          const Frame<T>&);                                                      \
    template MovingPoints<T> deskew_moving<T>(const SoaRef<T, 3>&, std::span<const double>,                      \
                                              const Trajectory<T>&, const Frame<T>&, double);                    \
    template MovingPoints<T> deskew_moving_to_world<T>(const SoaRef<T, 3>&, std::span<const double>,             \
                                                       const Trajectory<T>&, const Frame<T>&);      \
    template void deskew_directions<T>(const SoaRef<T, 3>&, std::span<const double>, const Trajectory<T>&,       \
                                       const Frame<T>&, double, SoaRef<T, 3>&);                                  \
    template void deskew_directions_to_world<T>(const SoaRef<T, 3>&, std::span<const double>,                    \
                                                const Trajectory<T>&, const Frame<T>&, SoaRef<T, 3>&);
TFRAME_DESKEW(float)
TFRAME_DESKEW(double)
#undef TFRAME_DESKEW

}  // namespace tframe
