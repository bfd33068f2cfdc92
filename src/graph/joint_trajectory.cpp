// src/graph/joint_trajectory.cpp - joint tables: the splines (natural cubic, as SciPy's
// CubicSpline(bc_type="natural"), or linear), their evaluation, and the CSV reader.
#include "tframe/joint_trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <istream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "src/input_file.hpp"
#include "tframe/detail/messages.hpp"
#include "tframe/detail/read_number.hpp"

namespace tframe {

namespace {

std::string number_text(double x) {
    std::string s(32, '\0');
    s.resize(std::size_t(std::snprintf(s.data(), s.size(), "%.17g", x)));
    return s;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
}

}  // namespace

template <class T>
JointTrajectory<T>::JointTrajectory(std::vector<double> times, std::vector<Column> columns, Interp interp,
                                    Extrapolation extrapolation)
    : times_(std::move(times)), interp_(interp), extrapolation_(extrapolation) {
    const std::size_t n = times_.size();
    if (n < 2) throw std::invalid_argument("tframe::JointTrajectory: " + std::to_string(n) + " rows (at least 2)");
    if (n > kMaxJointTableRows)
        throw std::invalid_argument("tframe::JointTrajectory: " + std::to_string(n) + " rows (at most " +
                                    std::to_string(kMaxJointTableRows) + ")");
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(times_[i]))
            throw std::invalid_argument("tframe::JointTrajectory: time " + std::to_string(i) + " is not finite");
        if (i > 0 && !(times_[i] > times_[i - 1]))
            throw std::invalid_argument("tframe::JointTrajectory: time " + std::to_string(i) + " (" +
                                        number_text(times_[i]) + ") is not greater than time " +
                                        std::to_string(i - 1) + " (" + number_text(times_[i - 1]) + ")");
    }
    if (columns.size() > kMaxJointTableColumns)
        throw std::invalid_argument("tframe::JointTrajectory: " + std::to_string(columns.size()) +
                                    " coordinates (at most " + std::to_string(kMaxJointTableColumns) + ")");
    const auto check = [&](const Column& c, const std::vector<double>& v, const char* what) {
        if (v.size() != n)
            throw std::invalid_argument("tframe::JointTrajectory: the " + std::string(what) + " of '" + c.name +
                                        "' has " + std::to_string(v.size()) + " values for " + std::to_string(n) +
                                        " times");
        for (std::size_t i = 0; i < n; ++i)
            if (!std::isfinite(v[i]))
                throw std::invalid_argument("tframe::JointTrajectory: the " + std::string(what) + " of '" + c.name +
                                            "' at time " + std::to_string(i) + " is not finite");
    };
    for (const Column& c : columns) {
        if (c.name.empty()) throw std::invalid_argument("tframe::JointTrajectory: a coordinate without a name");
        if (std::find(names_.begin(), names_.end(), c.name) != names_.end())
            throw std::invalid_argument("tframe::JointTrajectory: the coordinate '" + c.name + "' appears twice");
        check(c, c.pos, "position");
        names_.push_back(c.name);
    }
    // Channels: every position first (channels_[c] is coordinate c), then the given rates.
    for (const Column& c : columns) channels_.push_back(build_channel(c.pos));
    for (const Column& c : columns) {
        vel_.push_back(kNone), acc_.push_back(kNone);
        if (!c.vel.empty()) {
            check(c, c.vel, "velocity");
            vel_.back() = channels_.size();
            channels_.push_back(build_channel(c.vel));
        }
        if (!c.acc.empty()) {
            check(c, c.acc, "acceleration");
            acc_.back() = channels_.size();
            channels_.push_back(build_channel(c.acc));
        }
    }
    build_groups(columns);
}

namespace {

/// A floating joint's columns, as `tframe fk` names a frame's: the pose, then the rate groups.
constexpr const char* kPoseSuffix[7] = {"px", "py", "pz", "qw", "qx", "qy", "qz"};
constexpr const char* kRateSuffix[4][3] = {
    {"vx", "vy", "vz"}, {"wx", "wy", "wz"}, {"ax", "ay", "az"}, {"alphax", "alphay", "alphaz"}};
constexpr const char* kRateName[4] = {"velocity", "angular velocity", "acceleration", "angular acceleration"};

/// "J" for "J.px" and so on: the owner of a name that ends in ".suffix", if it does.
std::string_view owner_of(std::string_view name, std::string_view suffix) {
    if (name.size() <= suffix.size() + 1 || name.substr(name.size() - suffix.size()) != suffix ||
        name[name.size() - suffix.size() - 1] != '.')
        return {};
    return name.substr(0, name.size() - suffix.size() - 1);
}

}  // namespace

template <class T>
void JointTrajectory<T>::build_groups(const std::vector<Column>& columns) {
    // Every P with all of P.px … P.qz: a pose trajectory of the rows (Trajectory's own
    // interpolation of poses: one source of the formulas).
    for (const std::string& name : names_) {
        const std::string_view p = owner_of(name, "px");
        if (p.empty()) continue;
        std::size_t pose[7];
        bool all = true;
        for (std::size_t k = 0; k < 7 && all; ++k) {
            const auto it = std::find(names_.begin(), names_.end(), std::string(p) + "." + kPoseSuffix[k]);
            all = it != names_.end();
            if (all) pose[k] = std::size_t(it - names_.begin());
        }
        if (!all) continue;
        const std::string what = "tframe::JointTrajectory: the pose '" + std::string(p) + "'";
        for (const std::size_t c : pose)
            if (!columns[c].vel.empty() || !columns[c].acc.empty())
                throw std::invalid_argument(what + ": its column '" + names_[c] +
                                            "' has rates (a floating joint's rates are the columns " +
                                            std::string(p) + ".vx … " + std::string(p) + ".alphaz)");
        std::vector<Frame<T>> poses;
        poses.reserve(times_.size());
        for (std::size_t i = 0; i < times_.size(); ++i) {
            const auto v = [&](std::size_t k) { return columns[pose[k]].pos[i]; };
            const Quat<double> q(v(3), v(4), v(5), v(6));
            if (!(q.norm() > 0))
                throw std::invalid_argument(what + ": the quaternion at time " + std::to_string(i) + " (" +
                                            number_text(times_[i]) + ") is zero");
            poses.push_back(Frame<double>(Vec3<double>(v(0), v(1), v(2)), q.normalized()).template cast<T>());
        }
        FrameGroup g{std::string(p), Trajectory<T>(times_, poses, interp_, extrapolation_), {}, {}};
        std::copy_n(pose, 7, g.pose);
        for (std::size_t r = 0; r < 4; ++r) {
            std::size_t found = 0;
            for (std::size_t k = 0; k < 3; ++k) {
                const auto it = std::find(names_.begin(), names_.end(), std::string(p) + "." + kRateSuffix[r][k]);
                g.rates[r][k] = it == names_.end() ? kNone : std::size_t(it - names_.begin());
                found += it != names_.end();
                if (it != names_.end() && (!columns[g.rates[r][k]].vel.empty() || !columns[g.rates[r][k]].acc.empty()))
                    throw std::invalid_argument(what + ": its column '" + *it + "' has rates of its own");
            }
            if (found != 0 && found != 3)
                throw std::invalid_argument(what + ": its " + std::string(kRateName[r]) + " needs the three columns " +
                                            std::string(p) + "." + kRateSuffix[r][0] + ", ." + kRateSuffix[r][1] +
                                            ", ." + kRateSuffix[r][2]);
        }
        groups_.push_back(std::move(g));
    }
}

template <class T>
std::vector<double> JointTrajectory<T>::build_channel(const std::vector<double>& y) const {
    const std::size_t n = times_.size(), segs = n - 1;
    std::vector<double> c(4 * segs, 0.0);
    if (interp_ == Interp::linear || n == 2) {  // (a natural spline through two points is their line)
        for (std::size_t k = 0; k < segs; ++k) {
            c[4 * k] = y[k];
            c[4 * k + 1] = (y[k + 1] - y[k]) / (times_[k + 1] - times_[k]);
        }
        return c;
    }
    // The natural cubic spline: second derivatives m_0 = m_{n−1} = 0 and, inside,
    // h_{k−1} m_{k−1} + 2 (h_{k−1} + h_k) m_k + h_k m_{k+1} = 6 (d_k − d_{k−1}),
    // d_k = (y_{k+1} − y_k) / h_k: a tridiagonal system, solved by the Thomas algorithm
    // (diagonally dominant: no pivoting needed).
    std::vector<double> h(segs), d(segs);
    for (std::size_t k = 0; k < segs; ++k) {
        h[k] = times_[k + 1] - times_[k];
        d[k] = (y[k + 1] - y[k]) / h[k];
    }
    const std::size_t m_inner = n - 2;
    std::vector<double> diag(m_inner), upper(m_inner), rhs(m_inner), m(n, 0.0);
    for (std::size_t i = 0; i < m_inner; ++i) {  // row i is knot i + 1
        diag[i] = 2 * (h[i] + h[i + 1]);
        upper[i] = h[i + 1];
        rhs[i] = 6 * (d[i + 1] - d[i]);
    }
    for (std::size_t i = 1; i < m_inner; ++i) {  // lower[i] = h[i]
        const double w = h[i] / diag[i - 1];
        diag[i] -= w * upper[i - 1];
        rhs[i] -= w * rhs[i - 1];
    }
    for (std::size_t i = m_inner; i-- > 0;)
        m[i + 1] = (rhs[i] - (i + 1 < m_inner ? upper[i] * m[i + 2] : 0.0)) / diag[i];
    for (std::size_t k = 0; k < segs; ++k) {
        c[4 * k] = y[k];
        c[4 * k + 1] = d[k] - h[k] * (2 * m[k] + m[k + 1]) / 6;
        c[4 * k + 2] = m[k] / 2;
        c[4 * k + 3] = (m[k + 1] - m[k]) / (6 * h[k]);
    }
    return c;
}

template <class T>
std::size_t JointTrajectory<T>::index(std::string_view name) const {
    const auto it = std::find(names_.begin(), names_.end(), name);
    if (it == names_.end())
        throw std::invalid_argument((source_.empty() ? std::string("the joint table") : source_) + ": no column '" +
                                    std::string(name) + "'");
    return std::size_t(it - names_.begin());
}

template <class T>
void JointTrajectory<T>::check_times(std::span<const double> times) const {
    // (the message's text only when there is one: a check allocates nothing)
    const auto where = [&] { return source_.empty() ? std::string("tframe::JointTrajectory::eval") : source_; };
    for (std::size_t i = 0; i < times.size(); ++i) {
        const double t = times[i];
        if (std::isnan(t)) throw TrajectoryError(where() + ": time " + std::to_string(i) + " is NaN");
        if (extrapolation_ == Extrapolation::none && !(t >= times_.front() && t <= times_.back()))
            throw TrajectoryError(where() + ": time " + number_text(t) + " (index " + std::to_string(i) +
                                  ") is outside the joint table's time range [" + number_text(times_.front()) +
                                  ", " + number_text(times_.back()) + "]");
    }
}

template <class T>
template <bool Rates>
void JointTrajectory<T>::run(std::span<const double> times, std::size_t ncols, T* const* q, T* const* qd,
                             T* const* qdd, const std::size_t* coords) const {
    const std::size_t n = times_.size(), last = n - 2;
    const double t0 = times_.front(), tn = times_.back();
    // A block of times at a time: first each time's segment k and offset s (shared by every
    // coordinate), then each coordinate's polynomials over the block in a tight loop.
    constexpr std::size_t kBlock = 256;
    std::uint32_t seg[kBlock];
    double off[kBlock];
    bool rest[kBlock];
    bool any_rest = false;
    std::size_t k = 0;  // the segment of the time before: sorted times find theirs at once
    for (std::size_t b = 0; b < times.size(); b += kBlock) {
        const std::size_t m = std::min(kBlock, times.size() - b);
        any_rest = false;
        for (std::size_t i = 0; i < m; ++i) {
            const double t = times[b + i];
            bool at_rest = false;
            if (t >= times_[k] && t < times_[k + 1]) {
            } else if (k < last && t >= times_[k + 1] && t < times_[k + 2]) {
                ++k;
            } else if (t < t0 || t >= tn) {
                k = t < t0 ? 0 : last;
                at_rest = extrapolation_ == Extrapolation::clamp && t != tn;
            } else {
                k = std::size_t(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
            }
            seg[i] = std::uint32_t(4 * k);
            off[i] = at_rest ? (t < t0 ? 0.0 : tn - times_[k]) : t - times_[k];
            rest[i] = at_rest;
            any_rest = any_rest || at_rest;
        }
        // Runs of times in one segment (sorted times: long runs), so that a run's
        // coefficients are read once and its loop is plain arithmetic.
        std::uint32_t run_end[kBlock + 1];
        std::size_t runs = 0;
        for (std::size_t i = 1; i <= m; ++i)
            if (i == m || seg[i] != seg[i - 1]) run_end[runs++] = std::uint32_t(i);
        const auto poly = [&](const double* P, T* o, int d) {  // the d-th derivative of a channel
            std::size_t i = 0;
            for (std::size_t r = 0; r < runs; ++r) {
                const double* p = P + seg[i];
                const double c0 = p[0], c1 = p[1], c2 = p[2], c3 = p[3];
                const std::size_t e = run_end[r];
                if (d == 0)
                    for (; i < e; ++i) o[i] = T(c0 + off[i] * (c1 + off[i] * (c2 + off[i] * c3)));
                else if (d == 1)
                    for (; i < e; ++i) o[i] = T(c1 + off[i] * (2 * c2 + 3 * off[i] * c3));
                else
                    for (; i < e; ++i) o[i] = T(2 * c2 + 6 * off[i] * c3);
            }
        };
        for (std::size_t j = 0; j < ncols; ++j) {
            const std::size_t c = coords[j];
            poly(channels_[c].data(), q[j] + b, 0);
            if constexpr (Rates) {
                T* vo = qd[j] + b;
                T* ao = qdd[j] + b;
                if (vel_[c] == kNone) {
                    poly(channels_[c].data(), vo, 1);
                    if (acc_[c] == kNone) poly(channels_[c].data(), ao, 2);
                } else {
                    poly(channels_[vel_[c]].data(), vo, 0);
                    if (acc_[c] == kNone) poly(channels_[vel_[c]].data(), ao, 1);
                }
                if (acc_[c] != kNone) poly(channels_[acc_[c]].data(), ao, 0);
                if (any_rest)
                    for (std::size_t i = 0; i < m; ++i)
                        if (rest[i]) vo[i] = T(0), ao[i] = T(0);
            }
        }
    }
}

template <class T>
void JointTrajectory<T>::eval(std::span<const double> times, std::size_t c, std::span<T> q, std::span<T> qd,
                              std::span<T> qdd) const {
    if (c >= names_.size())
        throw std::out_of_range("tframe::JointTrajectory::eval: coordinate " + std::to_string(c) + " of " +
                                std::to_string(names_.size()));
    for (const std::span<T>* x : {&q, &qd, &qdd})
        if (!x->empty() && x->size() != times.size())
            throw std::invalid_argument("tframe::JointTrajectory::eval: a span of " + std::to_string(x->size()) +
                                        " values for " + std::to_string(times.size()) + " times");
    check_times(times);
    if (q.empty() && qd.empty() && qdd.empty()) return;
    // Unwanted outputs go to a scratch column.
    std::vector<T> scratch;
    const auto ptr = [&](std::span<T> x) -> T* {
        if (!x.empty()) return x.data();
        if (scratch.empty()) scratch.resize(times.size());
        return scratch.data();
    };
    T* qp = ptr(q);
    T* qdp = ptr(qd);
    T* qddp = ptr(qdd);
    if (qd.empty() && qdd.empty())
        run<false>(times, 1, &qp, nullptr, nullptr, &c);
    else
        run<true>(times, 1, &qp, &qdp, &qddp, &c);
}

template <class T>
template <class Names, class Types>
typename JointTrajectory<T>::Binding JointTrajectory<T>::bind_to(const Names& names, const Types& type_of,
                                                                 const std::string& what) const {
    const std::string table = source_.empty() ? std::string("the joint table") : source_;
    Binding b;
    b.joint_names.assign(names.begin(), names.end());
    std::vector<bool> used(names_.size(), false);
    const auto find = [&](const std::string& name) -> std::size_t {
        const auto it = std::find(names_.begin(), names_.end(), name);
        return it == names_.end() ? kNone : std::size_t(it - names_.begin());
    };
    for (std::size_t j = 0; j < b.joint_names.size(); ++j) {
        const std::string& jn = b.joint_names[j];
        const JointKind& kind = joint_kind(type_of(j));
        if (kind.type == JointType::floating) {
            std::size_t g = 0;
            while (g < groups_.size() && groups_[g].name != jn) ++g;
            if (g == groups_.size()) {
                std::string missing;
                for (const char* sfx : kPoseSuffix)
                    if (find(jn + "." + sfx) == kNone) missing += (missing.empty() ? "'" : ", '") + jn + "." + sfx + "'";
                throw std::invalid_argument(table + ": no column " + missing + " for the floating joint '" + jn +
                                            "' of " + what + " (its pose: " + jn + ".px, .py, .pz, .qw, .qx, .qy, .qz)");
            }
            for (const std::size_t c : groups_[g].pose) used[c] = true;
            for (const auto& r : groups_[g].rates)
                for (const std::size_t c : r)
                    if (c != kNone) used[c] = true;
            b.floating.push_back({g, j});
            continue;
        }
        for (std::size_t k = 0; k < kind.positions; ++k) {
            const std::string name = kind.positions == 1 ? jn : jn + "." + std::string(kind.coordinates[k]);
            const std::size_t c = find(name);
            if (c == kNone)
                throw std::invalid_argument(table + ": no column " +
                                            (kind.positions == 1 ? std::string() : "'" + name + "' ") +
                                            "for the " + (kind.positions == 1 ? std::string() : std::string(kind.name) + " ") +
                                            "joint '" + jn + "' of " + what);
            used[c] = true;
            b.coordinates.push_back({c, j, k});
        }
    }
    for (std::size_t c = 0; c < names_.size(); ++c)
        if (!used[c])
            throw std::invalid_argument(table + ": the column '" + names_[c] + "' is not a moving joint of " + what);
    return b;
}

template <class T>
typename JointTrajectory<T>::Binding JointTrajectory<T>::bind(const Robot<T>& r) const {
    const std::string what = "the robot '" + r.name() + "'" +
                             (r.description().source.empty() ? std::string() : " (" + r.description().source + ")");
    return bind_to(r.joint_names(), [&](std::size_t j) { return r.joint_type(j); }, what);
}

template <class T>
void JointTrajectory<T>::eval(std::span<const double> times, JointStates<T>& s, bool rates) const {
    eval(times, s, bind_to(s.joint_names(), [&](std::size_t j) { return s.type(j); }, "the joint states"), rates);
}

template <class T>
void JointTrajectory<T>::eval(std::span<const double> times, JointStates<T>& s, const Binding& b, bool rates) const {
    if (s.samples() != times.size())
        throw std::invalid_argument("tframe::JointTrajectory::eval: joint states of " + std::to_string(s.samples()) +
                                    " samples for " + std::to_string(times.size()) + " times");
    if (s.joint_names() != b.joint_names)
        throw std::invalid_argument("tframe::JointTrajectory::eval: joint states of another robot than the binding's");
    check_times(times);
    eval_at_checked_times(times, s, b, rates);
}

template <class T>
void JointTrajectory<T>::eval_at_checked_times(std::span<const double> times, JointStates<T>& s, const Binding& b,
                                               bool rates) const {
    // A few coordinates at a time, so that the pointers stay on the stack.
    constexpr std::size_t kAtOnce = 16;
    T* q[kAtOnce];
    T* qd[kAtOnce];
    T* qdd[kAtOnce];
    std::size_t coords[kAtOnce];
    for (std::size_t c0 = 0; c0 < b.coordinates.size(); c0 += kAtOnce) {
        const std::size_t m = std::min(kAtOnce, b.coordinates.size() - c0);
        for (std::size_t i = 0; i < m; ++i) {
            const auto& x = b.coordinates[c0 + i];
            coords[i] = x.coordinate;
            q[i] = s.array(x.joint, 3 * x.k), qd[i] = s.array(x.joint, 3 * x.k + 1), qdd[i] = s.array(x.joint, 3 * x.k + 2);
        }
        if (rates)
            run<true>(times, m, q, qd, qdd, coords);
        else
            run<false>(times, m, q, nullptr, nullptr, coords);
    }
    for (const auto& f : b.floating) {
        std::array<T*, 21> a;
        for (std::size_t k = 0; k < 21; ++k) a[k] = s.array(f.joint, k);
        SoaView<T, 21> view(a, times.size());
        eval_frame(times, f.group, view, rates);
    }
}

template <class T>
void JointTrajectory<T>::eval_frame(std::span<const double> times, std::size_t g, SoaRef<T, 21>& out,
                                    bool rates) const {
    const FrameGroup& fg = groups_.at(g);
    if (out.size() != times.size())
        throw std::invalid_argument("tframe::JointTrajectory::eval_frame: " + std::to_string(out.size()) +
                                    " frames for " + std::to_string(times.size()) + " times");
    if (!rates) {
        std::array<T*, 7> a;
        for (std::size_t k = 0; k < 7; ++k) a[k] = out.component(k);
        SoaView<T, 7> poses(a, times.size());
        fg.traj.eval_poses(times, poses);
        return;
    }
    fg.traj.eval(times, out);
    bool given = false;
    for (const auto& r : fg.rates) given = given || r[0] != kNone;
    if (!given) return;
    // The given rate groups instead of the trajectory's, a block of times at a time: each
    // given column's value and derivative (its run), then the frames rebuilt with them
    // (ω, α given in the joint frame's axes: turned into the moved frame's, as stored).
    constexpr std::size_t kBlock = 128;
    T value[4][3][kBlock], slope[4][3][kBlock], scratch[kBlock];
    const double t0 = times_.front(), tn = times_.back();
    for (std::size_t b0 = 0; b0 < times.size(); b0 += kBlock) {
        const std::size_t m = std::min(kBlock, times.size() - b0);
        const std::span<const double> ts = times.subspan(b0, m);
        for (std::size_t r = 0; r < 4; ++r) {
            if (fg.rates[r][0] == kNone) continue;
            T* q[3] = {value[r][0], value[r][1], value[r][2]};
            T* qd[3] = {slope[r][0], slope[r][1], slope[r][2]};
            T* qdd[3] = {scratch, scratch, scratch};
            run<true>(ts, 3, q, qd, qdd, fg.rates[r]);
        }
        const auto vec = [&](const T (&x)[3][kBlock], std::size_t i) { return Vec3<T>(x[0][i], x[1][i], x[2][i]); };
        const bool v = fg.rates[0][0] != kNone, w = fg.rates[1][0] != kNone, a = fg.rates[2][0] != kNone,
                   al = fg.rates[3][0] != kNone;
        for (std::size_t i = 0; i < m; ++i) {
            const double t = ts[i];
            if (extrapolation_ == Extrapolation::clamp && (t < t0 || t > tn)) continue;  // (at rest: the trajectory's)
            const MovingFrame<T> f = out.get(b0 + i);
            const Quat<T>& R = f.rot();
            const Vec3<T> vel = v ? vec(value[0], i) : f.vel();
            const Vec3<T> acc = a ? vec(value[2], i) : v ? vec(slope[0], i) : f.acc();
            const Vec3<T> w_par = w ? vec(value[1], i) : f.ang_vel_parent();
            const Vec3<T> al_par = al ? vec(value[3], i) : w ? vec(slope[1], i) : f.ang_acc_parent();
            out.set(b0 + i, MovingFrame<T>(f.pos(), R, vel, R.conjugate() * w_par, acc, R.conjugate() * al_par));
        }
    }
}

// ---- the CSV reader ----

template <class T>
JointTrajectory<T> JointTrajectory<T>::read_csv(const std::string& path, Interp interp, Extrapolation extrapolation) {
    if (const std::string why = detail::not_a_regular_file(path); !why.empty())
        throw std::runtime_error(path + ": " + why + ", not a joint table");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open the joint table");
    return parse_csv(in, path, interp, extrapolation);
}

template <class T>
JointTrajectory<T> JointTrajectory<T>::parse_csv(std::istream& in, const std::string& name, Interp interp,
                                                 Extrapolation extrapolation) {
    std::string line;
    std::size_t line_no = 0;
    const auto at = [&](std::size_t l) { return name + ":" + std::to_string(l); };
    const auto next = [&]() -> bool {
        while (std::getline(in, line)) {
            ++line_no;
            if (line_no == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
            const std::string_view v = trim(line);
            if (v.empty() || v.front() == '#') continue;
            return true;
        }
        return false;
    };
    const auto split = [](std::string_view s, std::vector<std::string_view>& out) {
        out.clear();
        std::size_t b = 0;
        for (;;) {
            const std::size_t e = s.find(',', b);
            out.push_back(trim(s.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b)));
            if (e == std::string_view::npos) return;
            b = e + 1;
        }
    };
    if (!next()) throw std::runtime_error(name + ": no header line (expected 't,<joint>,...')");
    std::vector<std::string_view> cells;
    split(line, cells);
    const std::size_t header_line = line_no;
    if (cells.size() - 1 > 3 * kMaxJointTableColumns)
        throw std::runtime_error(at(header_line) + ": " + std::to_string(cells.size()) + " columns (at most " +
                                 std::to_string(3 * kMaxJointTableColumns + 1) + ")");
    if (cells[0] != "t")
        throw std::runtime_error(at(header_line) + ": the first column must be 't' (got '" +
                                 detail::excerpt(cells[0]) + "')");
    // What each column is: (coordinate, 0 pos / 1 vel / 2 acc).
    std::vector<Column> columns;
    std::map<std::string, std::size_t, std::less<>> coord_of;
    std::vector<std::pair<std::size_t, int>> role(cells.size());
    std::vector<std::string> header(cells.begin(), cells.end());
    for (std::size_t k = 1; k < header.size(); ++k) {
        std::string base = header[k];
        int kind = 0;
        for (const auto& [suffix, kd] : {std::pair<const char*, int>{".vel", 1}, {".acc", 2}})
            if (base.size() > 4 && base.compare(base.size() - 4, 4, suffix) == 0) {
                base.resize(base.size() - 4);
                kind = kd;
            }
        if (base.empty())
            throw std::runtime_error(at(header_line) + ": column " + std::to_string(k + 1) + " has no name");
        if (base == "t") throw std::runtime_error(at(header_line) + ": the column 't' appears twice");
        auto it = coord_of.find(base);
        if (it == coord_of.end()) {
            it = coord_of.emplace(base, columns.size()).first;
            columns.push_back(Column{base, {}, {}, {}});
        }
        role[k] = {it->second, kind};
        for (std::size_t j = 1; j < k; ++j)
            if (role[j] == role[k])
                throw std::runtime_error(at(header_line) + ": the column '" + detail::excerpt(header[k]) +
                                         "' appears twice");
    }
    std::vector<bool> has(3 * columns.size(), false);
    for (std::size_t k = 1; k < header.size(); ++k) has[3 * role[k].first + std::size_t(role[k].second)] = true;
    for (std::size_t c = 0; c < columns.size(); ++c)
        if (!has[3 * c])
            throw std::runtime_error(at(header_line) + ": '" + detail::excerpt(columns[c].name) +
                                     ".vel' or '.acc' without the position column '" +
                                     detail::excerpt(columns[c].name) + "'");
    if (columns.size() > kMaxJointTableColumns)
        throw std::runtime_error(at(header_line) + ": " + std::to_string(columns.size()) + " joints (at most " +
                                 std::to_string(kMaxJointTableColumns) + ")");
    std::vector<double> times;
    while (next()) {
        split(line, cells);
        if (cells.size() != header.size())
            throw std::runtime_error(at(line_no) + ": " + std::to_string(cells.size()) + " values (the header has " +
                                     std::to_string(header.size()) + " columns)");
        if (times.size() >= kMaxJointTableRows)
            throw std::runtime_error(at(line_no) + ": more than " + std::to_string(kMaxJointTableRows) + " rows");
        for (std::size_t k = 0; k < cells.size(); ++k) {
            double x = 0;
            const auto r = detail::read_number(cells[k], x);
            const std::string where = at(line_no) + ": column '" + detail::excerpt(header[k]) + "'";
            if (r != detail::NumberText::number)
                throw std::runtime_error(where + ": '" + detail::excerpt(cells[k]) + "' is not " +
                                         detail::number_problem(r));
            if (!std::isfinite(x)) throw std::runtime_error(where + ": a value that is not finite");
            if (k == 0) {
                if (!times.empty() && !(x > times.back()))
                    throw std::runtime_error(where + ": time " + number_text(x) +
                                             " is not greater than the one before (" + number_text(times.back()) +
                                             ")");
                times.push_back(x);
                continue;
            }
            Column& col = columns[role[k].first];
            (role[k].second == 0 ? col.pos : role[k].second == 1 ? col.vel : col.acc).push_back(x);
        }
    }
    if (in.bad()) throw std::runtime_error(name + ": read error");
    if (times.size() < 2)
        throw std::runtime_error(name + ": " + std::to_string(times.size()) + " rows of joint values (at least 2)");
    try {
        JointTrajectory j(std::move(times), std::move(columns), interp, extrapolation);
        j.set_source(name);
        return j;
    } catch (const std::invalid_argument& e) {  // (what the rows give: a pose's quaternion, its rates)
        std::string what = e.what();
        for (const std::string prefix : {"tframe::JointTrajectory: ", "tframe::Trajectory: "})
            if (what.rfind(prefix, 0) == 0) what.erase(0, prefix.size());
        throw std::runtime_error(name + ": " + what);
    }
}

template class JointTrajectory<float>;
template class JointTrajectory<double>;

}  // namespace tframe
