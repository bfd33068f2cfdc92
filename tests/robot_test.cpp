// Robots (robot.hpp): URDF and DH models evaluated over many samples, checked against
// independent references:
//   - Orocos KDL (ChainFkSolverPos_recursive, ChainFkSolverVel_recursive,
//     ChainJntToJacSolver) on chains built from the same DH tables;
//   - a long-double forward kinematics written here from the URDF rules (4×4 transforms,
//     velocities as Σ joint rate × twist), and long-double central finite differences of
//     its velocities along q(t) = q + q̇t + q̈t²/2 for the accelerations;
//   - the paper's Fig. 2 robot composed with the scalar algebra (examples/robot_model.hpp).
// Every typed test runs over float and double; the observed maximum errors are printed.
#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainfksolvervel_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntarrayvel.hpp>
#include <kdl/segment.hpp>

#include <pthread.h>
#include <unistd.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <array>
#include <limits>
#include <map>
#include <new>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "examples/robot_model.hpp"
#include "support/errors.hpp"
#include "tframe/robot.hpp"

/// Heap allocations made through operator new on this thread: this test binary replaces
/// every form of the global operator new and delete (plain, array, nothrow, aligned) to
/// count them, on malloc/aligned_alloc and free, so that no pair is ever mixed (also
/// under AddressSanitizer). For ARepeatedCallIntoExistingStorageAllocatesNothing.
/// t_on_allocation, when set, is called (once: cleared first) by the next allocation on
/// this thread: a call made from inside a library call (AWorkspaceServesOneCallAtATime).
namespace {
thread_local std::size_t t_allocations = 0;
thread_local const std::function<void()>* t_on_allocation = nullptr;
void* counted(std::size_t n, std::size_t align) noexcept {
    ++t_allocations;
    if (const std::function<void()>* f = t_on_allocation) {
        t_on_allocation = nullptr;
        (*f)();
    }
    if (n == 0) n = 1;
    if (align <= alignof(std::max_align_t)) return std::malloc(n);
    return std::aligned_alloc(align, (n + align - 1) / align * align);
}
void* counted_or_throw(std::size_t n, std::size_t align) {
    for (;;) {
        if (void* p = counted(n, align)) return p;
        const std::new_handler h = std::get_new_handler();
        if (h == nullptr) throw std::bad_alloc();
        h();
    }
}
}  // namespace
// Out of line: inlined, GCC 12 takes malloc() and free() for a mismatch with new and delete.
#define TFRAME_TEST_NEW(...) __attribute__((noinline)) void* operator __VA_ARGS__
#define TFRAME_TEST_DELETE(...) __attribute__((noinline)) void operator __VA_ARGS__ noexcept { std::free(p); }
TFRAME_TEST_NEW(new(std::size_t n)) { return counted_or_throw(n, 0); }
TFRAME_TEST_NEW(new[](std::size_t n)) { return counted_or_throw(n, 0); }
TFRAME_TEST_NEW(new(std::size_t n, const std::nothrow_t&) noexcept) { return counted(n, 0); }
TFRAME_TEST_NEW(new[](std::size_t n, const std::nothrow_t&) noexcept) { return counted(n, 0); }
TFRAME_TEST_NEW(new(std::size_t n, std::align_val_t a)) { return counted_or_throw(n, std::size_t(a)); }
TFRAME_TEST_NEW(new[](std::size_t n, std::align_val_t a)) { return counted_or_throw(n, std::size_t(a)); }
TFRAME_TEST_NEW(new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept) { return counted(n, std::size_t(a)); }
TFRAME_TEST_NEW(new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept) { return counted(n, std::size_t(a)); }
TFRAME_TEST_DELETE(delete(void* p))
TFRAME_TEST_DELETE(delete[](void* p))
TFRAME_TEST_DELETE(delete(void* p, std::size_t))
TFRAME_TEST_DELETE(delete[](void* p, std::size_t))
TFRAME_TEST_DELETE(delete(void* p, const std::nothrow_t&))
TFRAME_TEST_DELETE(delete[](void* p, const std::nothrow_t&))
TFRAME_TEST_DELETE(delete(void* p, std::align_val_t))
TFRAME_TEST_DELETE(delete[](void* p, std::align_val_t))
TFRAME_TEST_DELETE(delete(void* p, std::size_t, std::align_val_t))
TFRAME_TEST_DELETE(delete[](void* p, std::size_t, std::align_val_t))
TFRAME_TEST_DELETE(delete(void* p, std::align_val_t, const std::nothrow_t&))
TFRAME_TEST_DELETE(delete[](void* p, std::align_val_t, const std::nothrow_t&))
#undef TFRAME_TEST_NEW
#undef TFRAME_TEST_DELETE

namespace tframe::test {
namespace {

constexpr double pi = std::numbers::pi;
const std::string kData = TFRAME_ROBOT_DATA_DIR;

/// The message of the RobotError that f must throw (tests/support/errors.hpp).
template <class E = RobotError, class F>
std::string error_of(F&& f) {
    return tframe::test::error_of<E>(f);
}

// ---------------------------------------------------------------------------------
// Published DH tables and KDL chains built from them

const std::vector<DhRow> kUr5 = {{0, pi / 2, 0.089159, 0},   {-0.425, 0, 0, 0},         {-0.39225, 0, 0, 0},
                                 {0, pi / 2, 0.10915, 0},    {0, -pi / 2, 0.09465, 0},  {0, 0, 0.0823, 0}};
const std::vector<DhRow> kPanda = {{0, 0, 0.333, 0},        {0, -pi / 2, 0, 0},       {0, pi / 2, 0.316, 0},
                                   {0.0825, pi / 2, 0, 0},  {-0.0825, -pi / 2, 0.384, 0}, {0, pi / 2, 0, 0},
                                   {0.088, pi / 2, 0, 0},   {0, 0, 0.107, 0, JointType::fixed}};

/// KUKA LBR iiwa 14 R820, standard DH (a = 0): also tests/data/robots/iiwa14.urdf.
const std::vector<DhRow> kIiwa14 = {{0, -pi / 2, 0.36, 0}, {0, pi / 2, 0, 0},  {0, pi / 2, 0.42, 0}, {0, -pi / 2, 0, 0},
                                    {0, -pi / 2, 0.4, 0},  {0, pi / 2, 0, 0},  {0, 0, 0.126, 0}};

KDL::Chain kdl_standard(const std::vector<DhRow>& rows) {
    KDL::Chain c;
    for (const DhRow& r : rows)
        c.addSegment(KDL::Segment(KDL::Joint(r.type == JointType::prismatic ? KDL::Joint::TransZ : KDL::Joint::RotZ),
                                  KDL::Frame::DH(r.a, r.alpha, r.d, r.theta)));
    return c;
}
/// Modified DH: T = C_1 · M(q_1) · C_2 · M(q_2) …, with C_i = Rx(α) Tx(a) Rz(θ) Tz(d) of row
/// i: a segment without a joint for C_1, then each joint followed by the next row's C.
KDL::Chain kdl_modified(const std::vector<DhRow>& rows) {
    KDL::Chain c;
    KDL::Joint::JointType pending = KDL::Joint::None;
    for (const DhRow& r : rows) {
        c.addSegment(KDL::Segment(KDL::Joint(pending), KDL::Frame::DH_Craig1989(r.a, r.alpha, r.d, r.theta)));
        pending = r.type == JointType::fixed       ? KDL::Joint::None
                  : r.type == JointType::prismatic ? KDL::Joint::TransZ
                                                   : KDL::Joint::RotZ;
    }
    if (pending != KDL::Joint::None) c.addSegment(KDL::Segment(KDL::Joint(pending), KDL::Frame::Identity()));
    return c;
}

/// Random joint states (fixed seed): q in ±π, q̇ in ±2, q̈ in ±5.
template <class T>
void randomize(JointStates<T>& s, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::size_t j = 0; j < s.joint_count(); ++j) {
        if (s.type(j) == JointType::floating) {
            for (std::size_t i = 0; i < s.samples(); ++i) {
                const auto v = [&](double scale) { return Vec3<T>(T(scale * u(rng)), T(scale * u(rng)), T(scale * u(rng))); };
                const Quat<T> q = Quat<T>(T(u(rng)), T(u(rng)), T(u(rng)), T(u(rng))).normalized();
                s.frame(j).set(i, MovingFrame<T>(v(1), q, v(2), v(2), v(5), v(5)));
            }
            continue;
        }
        for (std::size_t k = 0; k < joint_kind(s.type(j)).positions; ++k)
            for (std::size_t i = 0; i < s.samples(); ++i) {
                s.q(j, k)[i] = T(pi * u(rng));
                s.qd(j, k)[i] = T(2 * u(rng));
                s.qdd(j, k)[i] = T(5 * u(rng));
            }
    }
}

/// The largest error seen per check, printed at exit (budgets can be tightened).
struct Observed {
    std::map<std::string, double> max;
    void note(const std::string& what, double e) { max[what] = std::max(max[what], e); }
    ~Observed() {
        for (const auto& [k, v] : max) std::printf("observed max error %-52s %.3g\n", k.c_str(), v);
    }
};
Observed observed;

template <class T>
std::string tname() {
    return std::is_same_v<T, float> ? "float" : "double";
}
/// Relative-to-one error budget: a few hundred ulp of the scalar type, times the chain.
template <class T>
double budget(double ulps) {
    return ulps * double(std::numeric_limits<T>::epsilon());
}

template <class T>
Vec3<double> vec(const MovingFrameBatch<T>& b, std::size_t k, std::size_t i) {
    return Vec3<double>(double(b.component(k)[i]), double(b.component(k + 1)[i]), double(b.component(k + 2)[i]));
}
Vec3<double> vec(const KDL::Vector& v) { return Vec3<double>(v.x(), v.y(), v.z()); }
Eigen::Matrix3d mat(const KDL::Rotation& r) {
    Eigen::Matrix3d m;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) m(a, b) = r(a, b);
    return m;
}

// ---------------------------------------------------------------------------------
// The long-double reference: the URDF rules written out with 4×4 transforms

using LD = long double;
using V3L = Eigen::Matrix<LD, 3, 1>;
using M3L = Eigen::Matrix<LD, 3, 3>;

struct RefLink {
    M3L R = M3L::Identity();
    V3L p = V3L::Zero();
    V3L v = V3L::Zero(), w = V3L::Zero();  // in root coordinates
};

/// The rotation Exp(φ) and the left Jacobian J_l(φ) (R(t) = Exp(φ(t)) R_0 turns at
/// ω = J_l(φ) φ̇ in the parent's axes), in long double; series below |φ| = 1e-3, where
/// 1 − cos |φ| would cancel.
std::pair<M3L, M3L> exp_and_left_jacobian(const V3L& phi) {
    const LD t = phi.norm();
    M3L K;
    K << 0, -phi.z(), phi.y(), phi.z(), 0, -phi.x(), -phi.y(), phi.x(), 0;
    const LD t2 = t * t;
    const LD a = t < 1e-3L ? 0.5L - t2 / 24 + t2 * t2 / 720 : (1 - std::cos(t)) / t2;
    const LD b = t < 1e-3L ? 1.0L / 6 - t2 / 120 + t2 * t2 / 5040 : (t - std::sin(t)) / (t2 * t);
    const LD c = t < 1e-3L ? 1 - t2 / 6 + t2 * t2 / 120 : std::sin(t) / t;
    return {M3L::Identity() + c * K + a * K * K, M3L::Identity() + a * K + b * K * K};
}

/// A floating joint's coordinates in the reference (sample()'s keys): its position
/// "J.r.x" … (path r + ṙt + r̈t²/2 by Reference::at like any coordinate), and its rotation
/// Exp(φ) R_0 with φ "J.phi.x" … = 0 at the sample (path ωt + αt²/2: angular velocity ω and
/// angular acceleration α there, in the joint frame's axes) and R_0 "J.q.w" … constant.
const char* const kFloatingKeys[] = {"r.x", "r.y", "r.z", "phi.x", "phi.y", "phi.z"};
const char* const kFloatingRotation[] = {"q.w", "q.x", "q.y", "q.z"};

/// Every link of `d` relative to the root, for joint values by name (θ, θ̇ of the
/// master; mimics applied here), in long double.
struct Reference {
    const RobotDescription& d;
    std::string root;

    std::map<std::string, RefLink> eval(const std::map<std::string, std::pair<LD, LD>>& joints) const {
        std::map<std::string, const JointDescription*> by_child, by_name;
        for (const auto& j : d.joints) by_child[j.child] = &j, by_name[j.name] = &j;
        std::map<std::string, RefLink> out;
        out[root] = RefLink{};
        std::function<const RefLink&(const std::string&)> link = [&](const std::string& name) -> const RefLink& {
            if (const auto it = out.find(name); it != out.end()) return it->second;
            const JointDescription& j = *by_child.at(name);
            const RefLink P = link(j.parent);
            LD th = 0, thd = 0;
            LD x = 0, xd = 0, y = 0, yd = 0;
            // A floating joint's frame F: position and rotation, velocity and angular velocity.
            M3L RF = M3L::Identity();
            V3L rF = V3L::Zero(), vF = V3L::Zero(), wF = V3L::Zero();
            if (j.type == JointType::floating) {
                V3L phi, phid;
                for (int k = 0; k < 3; ++k) {
                    std::tie(rF[k], vF[k]) = joints.at(j.name + "." + kFloatingKeys[k]);
                    std::tie(phi[k], phid[k]) = joints.at(j.name + "." + kFloatingKeys[3 + k]);
                }
                LD q[4];
                for (int k = 0; k < 4; ++k) q[k] = joints.at(j.name + "." + kFloatingRotation[k]).first;
                const auto [E, Jl] = exp_and_left_jacobian(phi);
                RF = E * Eigen::Quaternion<LD>(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
                wF = Jl * phid;
            } else if (j.type == JointType::planar) {
                std::tie(x, xd) = joints.at(j.name + ".x");
                std::tie(y, yd) = joints.at(j.name + ".y");
                std::tie(th, thd) = joints.at(j.name + ".theta");
            } else if (j.type != JointType::fixed) {
                const JointDescription* m = &j;
                LD mult = 1, off = 0;
                while (!m->mimic.empty()) {
                    off += mult * LD(m->offset);
                    mult *= LD(m->multiplier);
                    m = by_name.at(m->mimic);
                }
                const auto [q, qd] = joints.at(m->name);
                th = mult * q + off, thd = mult * qd;
            }
            const auto rot = [](const Quat<double>& q) { return q.cast<LD>().normalized().toRotationMatrix(); };
            const M3L Ro = rot(j.origin.rot());
            const V3L ro = j.origin.pos().cast<LD>();
            const V3L n = j.axis.cast<LD>().normalized();
            M3L Rm = M3L::Identity();
            V3L rm = V3L::Zero();
            // A planar joint's plane axes: x and y turned by the rotation about z × n that
            // takes z to n (about x by π when n = −z).
            V3L pu = V3L::UnitX(), pv = V3L::UnitY();
            if (j.type == JointType::planar) {
                const V3L k = V3L::UnitZ().cross(n);
                const M3L Rn = k.norm() < 1e-15L ? (n.z() > 0 ? M3L(M3L::Identity())
                                                                : M3L(Eigen::AngleAxis<LD>(std::numbers::pi_v<LD>, V3L::UnitX())))
                                                  : M3L(Eigen::AngleAxis<LD>(std::atan2(k.norm(), n.z()), k.normalized()));
                pu = Rn * V3L::UnitX(), pv = Rn * V3L::UnitY();
                rm = x * pu + y * pv;
            }
            if (j.type == JointType::revolute || j.type == JointType::continuous || j.type == JointType::planar)
                Rm = Eigen::AngleAxis<LD>(th, n).toRotationMatrix();
            else if (j.type == JointType::prismatic)
                rm = th * n;
            const M3L Rt = rot(j.tip.rot());
            const V3L rt = j.tip.pos().cast<LD>();
            // child = parent · origin · motion · tip
            RefLink c;
            const M3L Rj = P.R * Ro * RF * Rm;      // the moved joint frame in the root
            const V3L pj = P.p + P.R * (ro + Ro * (rF + rm));  // its origin (on the axis)
            c.R = Rj * Rt;
            c.p = pj + Rj * rt;
            const V3L a = P.R * Ro * n;  // the axis in the root
            // Velocity: the parent's motion carried to c's origin, plus the joint's own.
            c.w = P.w;
            c.v = P.v + P.w.cross(c.p - P.p);
            if (j.type == JointType::planar) c.v += P.R * Ro * (xd * pu + yd * pv);
            if (j.type == JointType::floating) {
                c.w += P.R * Ro * wF;
                c.v += P.R * Ro * (vF + wF.cross(Ro.transpose() * P.R.transpose() * (c.p - pj)));
            }
            if (j.type == JointType::prismatic) {
                c.v += thd * a;
            } else if (j.type != JointType::fixed && j.type != JointType::floating) {
                c.w += thd * a;
                c.v += thd * a.cross(c.p - pj);
            }
            return out[name] = c;
        };
        for (const auto& l : d.links) link(l);
        return out;
    }

    /// Links at time t along q(t) = q + q̇t + q̈t²/2 (velocity q̇ + q̈t).
    std::map<std::string, RefLink> at(const std::map<std::string, std::array<LD, 3>>& s, LD t) const {
        std::map<std::string, std::pair<LD, LD>> j;
        for (const auto& [k, v] : s) j[k] = {v[0] + v[1] * t + v[2] * t * t / 2, v[1] + v[2] * t};
        return eval(j);
    }
};

struct RefState {
    RefLink x;
    V3L a, alpha;  // classical: d²p/dt², dω/dt (root coordinates)
};

/// χ_{link,(root)} of sample i with accelerations by central differences of velocities.
std::map<std::string, RefState> reference(const Reference& ref, const std::map<std::string, std::array<LD, 3>>& s) {
    const LD h = 1e-6L;
    const auto x0 = ref.at(s, 0), xp = ref.at(s, h), xm = ref.at(s, -h);
    std::map<std::string, RefState> out;
    for (const auto& [k, v] : x0) out[k] = {v, (xp.at(k).v - xm.at(k).v) / (2 * h), (xp.at(k).w - xm.at(k).w) / (2 * h)};
    return out;
}

/// The reference's name of coordinate k of a joint: its name, or "name.x" … for planar.
/// (Appended, not `"." + …`: GCC 12's -Wrestrict misfires.)
std::string coordinate_key(const std::string& joint, const JointKind& kind, std::size_t k) {
    std::string key = joint;
    if (kind.positions != 1) key.append(".").append(kind.coordinates[k]);
    return key;
}

template <class T>
std::map<std::string, std::array<LD, 3>> sample(const Robot<T>& r, const JointStates<T>& s, std::size_t i) {
    std::map<std::string, std::array<LD, 3>> out;
    for (std::size_t j = 0; j < r.joint_count(); ++j) {
        const JointKind& kind = joint_kind(r.joint_type(j));
        if (kind.type == JointType::floating) {
            const MovingFrame<T> f = s.frame(j).get(i);
            const std::string& n = r.joint_names()[j];
            const Vec3<T> w = f.ang_vel_parent(), al = f.ang_acc_parent();
            for (int k = 0; k < 3; ++k) {
                out[n + "." + kFloatingKeys[k]] = {LD(f.pos()[k]), LD(f.vel()[k]), LD(f.acc()[k])};
                out[n + "." + kFloatingKeys[3 + k]] = {0, LD(w[k]), LD(al[k])};
            }
            const T q[4] = {f.rot().w(), f.rot().x(), f.rot().y(), f.rot().z()};
            for (int k = 0; k < 4; ++k) out[n + "." + kFloatingRotation[k]] = {LD(q[k]), 0, 0};
            continue;
        }
        for (std::size_t k = 0; k < kind.positions; ++k)
            out[coordinate_key(r.joint_names()[j], kind, k)] = {
                LD(s.q(j, k)[i]), LD(s.qd(j, k)[i]), LD(s.qdd(j, k)[i])};
    }
    return out;
}

/// Largest difference between χ (batch element i) and the reference, by quantity,
/// relative to max(1, |reference|).
template <class T>
void compare(const std::string& what, const MovingFrameBatch<T>& b, std::size_t i, const RefState& r, double tol) {
    const MovingFrame<T> f = b.get(i);
    const auto err = [](const Vec3<double>& x, const V3L& y) {
        return double((x.cast<LD>() - y).cwiseAbs().maxCoeff() / std::max<LD>(1, y.cwiseAbs().maxCoeff()));
    };
    const Eigen::Matrix3d R = f.rotmat().template cast<double>();
    const double e_pos = err(f.pos().template cast<double>(), r.x.p);
    const double e_rot = double((R.cast<LD>() - r.x.R).cwiseAbs().maxCoeff());
    const double e_vel = err(f.vel().template cast<double>(), r.x.v);
    const double e_w = err(f.ang_vel_parent().template cast<double>(), r.x.w);
    const double e_acc = err(f.acc().template cast<double>(), r.a);
    const double e_al = err(f.ang_acc_parent().template cast<double>(), r.alpha);
    observed.note(what + " pos/rot " + tname<T>(), std::max(e_pos, e_rot));
    observed.note(what + " vel/ang_vel " + tname<T>(), std::max(e_vel, e_w));
    observed.note(what + " acc/ang_acc " + tname<T>(), std::max(e_acc, e_al));
    EXPECT_LE(e_pos, tol) << what << " sample " << i;
    EXPECT_LE(e_rot, tol) << what << " sample " << i;
    EXPECT_LE(e_vel, tol) << what << " sample " << i;
    EXPECT_LE(e_w, tol) << what << " sample " << i;
    EXPECT_LE(e_acc, tol) << what << " sample " << i;
    EXPECT_LE(e_al, tol) << what << " sample " << i;
}

template <class T>
void expect_matches_reference(const Robot<T>& r, const std::string& what, std::size_t m, double tol);

template <class T>
class RobotTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(RobotTyped, Scalars);

// ---------------------------------------------------------------------------------
// Against KDL

/// χ_{tool,(base)} of every sample equals KDL's pose and velocity (twist of the tool's
/// origin, in base coordinates) for the chain built from the same table.
template <class T>
void expect_matches_kdl(const Robot<T>& r, const std::string& tool, const KDL::Chain& chain, const std::string& what,
                        std::size_t m) {
    ASSERT_EQ(chain.getNrOfJoints(), r.joint_count());
    JointStates<T> s(r, m);
    randomize(s, 7);
    const MovingFrameBatch<T> x = r.forward(s, tool);
    KDL::ChainFkSolverPos_recursive pos(chain);
    KDL::ChainFkSolverVel_recursive vel(chain);
    const unsigned n = chain.getNrOfJoints();
    KDL::JntArray q(n), qd(n);
    double e_pose = 0, e_vel = 0;
    for (std::size_t i = 0; i < m; ++i) {
        for (unsigned j = 0; j < n; ++j) q(j) = double(s.q(j)[i]), qd(j) = double(s.qd(j)[i]);
        KDL::Frame f;
        KDL::FrameVel fv;
        ASSERT_GE(pos.JntToCart(q, f), 0);
        ASSERT_GE(vel.JntToCart(KDL::JntArrayVel(q, qd), fv), 0);
        const MovingFrame<T> g = x.get(i);
        e_pose = std::max({e_pose, (g.pos().template cast<double>() - vec(f.p)).cwiseAbs().maxCoeff(),
                           (g.rotmat().template cast<double>() - mat(f.M)).cwiseAbs().maxCoeff()});
        const KDL::Twist t = fv.GetTwist();
        const double sv = std::max(1.0, vec(t.vel).cwiseAbs().maxCoeff());
        e_vel = std::max({e_vel, (g.vel().template cast<double>() - vec(t.vel)).cwiseAbs().maxCoeff() / sv,
                          (g.ang_vel_parent().template cast<double>() - vec(t.rot)).cwiseAbs().maxCoeff() / sv});
    }
    observed.note(what + " vs KDL pose " + tname<T>(), e_pose);
    observed.note(what + " vs KDL velocity " + tname<T>(), e_vel);
    EXPECT_LE(e_pose, budget<T>(64)) << what;
    EXPECT_LE(e_vel, budget<T>(128)) << what;
}

TYPED_TEST(RobotTyped, Ur5FromStandardDhMatchesKdl) {
    const auto r = Robot<TypeParam>::from_dh(kUr5, DhConvention::standard, "ur5");
    EXPECT_EQ(r.joint_count(), 6u);
    EXPECT_EQ(r.joint_names().front(), "joint1");
    expect_matches_kdl(r, "link6", kdl_standard(kUr5), "ur5 DH", 2500);
}

TYPED_TEST(RobotTyped, Ur5UrdfMatchesKdl) {
    const auto r = load_urdf<TypeParam>(kData + "/ur5.urdf");
    EXPECT_EQ(r.joint_names(), (std::vector<std::string>{"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                                         "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"}));
    EXPECT_EQ(r.root_name(), "base_link");
    expect_matches_kdl(r, "tool0", kdl_standard(kUr5), "ur5 URDF", 1100);
}

TYPED_TEST(RobotTyped, PandaFromModifiedDhMatchesKdl) {
    const auto r = Robot<TypeParam>::from_dh(kPanda, DhConvention::modified, "panda");
    EXPECT_EQ(r.joint_count(), 7u);
    expect_matches_kdl(r, "link8", kdl_modified(kPanda), "panda DH", 2049);
}

TYPED_TEST(RobotTyped, PandaUrdfMatchesKdl) {
    const auto r = load_urdf<TypeParam>(kData + "/panda.urdf");
    EXPECT_EQ(r.joint_count(), 7u);
    expect_matches_kdl(r, "panda_link8", kdl_modified(kPanda), "panda URDF", 700);
}

TYPED_TEST(RobotTyped, PrismaticAndOffsetDhRowsMatchKdl) {
    const std::vector<DhRow> rows = {{0.1, 0.3, 0.2, 0.4},
                                     {0.2, -0.7, 0.15, -0.2, JointType::prismatic},
                                     {-0.3, 1.1, 0.05, 0.9},
                                     {0.05, 0.2, -0.1, 0.3, JointType::prismatic}};
    expect_matches_kdl(Robot<TypeParam>::from_dh(rows, DhConvention::standard), "link4", kdl_standard(rows),
                       "prismatic DH standard", 300);
    expect_matches_kdl(Robot<TypeParam>::from_dh(rows, DhConvention::modified), "link4", kdl_modified(rows),
                       "prismatic DH modified", 300);
}

/// A third arm, from its DH table and from a URDF written from the same table with the
/// joints listed from the tool down: both are KDL's chain, and every link is the
/// long-double reference's.
TYPED_TEST(RobotTyped, Iiwa14FromStandardDhAndFromUrdfMatchKdlAndTheReference) {
    using T = TypeParam;
    const auto dh = Robot<T>::from_dh(kIiwa14, DhConvention::standard, "iiwa14");
    const auto urdf = load_urdf<T>(kData + "/iiwa14.urdf");
    EXPECT_EQ(urdf.root_name(), "iiwa_link_0");
    EXPECT_EQ(urdf.joint_names().front(), "iiwa_joint_1");
    EXPECT_EQ(urdf.joint_names().back(), "iiwa_joint_7");
    expect_matches_kdl(dh, "link7", kdl_standard(kIiwa14), "iiwa14 DH", 700);
    expect_matches_kdl(urdf, "tool0", kdl_standard(kIiwa14), "iiwa14 URDF", 700);
    const double tol = std::is_same_v<T, float> ? 2e-5 : 1e-9;
    expect_matches_reference(dh, "iiwa14 DH", 300, tol);
    expect_matches_reference(urdf, "iiwa14 URDF", 300, tol);
}

/// Every link of a standard DH model: link i is the tip of KDL's segment i (its joint,
/// then its DH frame).
TYPED_TEST(RobotTyped, EveryDhLinkMatchesKdlSegments) {
    using T = TypeParam;
    const auto r = Robot<T>::from_dh(kUr5, DhConvention::standard);
    JointStates<T> s(r, 50);
    randomize(s, 3);
    const auto all = r.forward_all(s);
    const KDL::Chain chain = kdl_standard(kUr5);
    KDL::ChainFkSolverPos_recursive pos(chain);
    KDL::JntArray q(6);
    for (std::size_t i = 0; i < 50; ++i) {
        for (unsigned j = 0; j < 6; ++j) q(j) = double(s.q(j)[i]);
        for (int link = 1; link <= 6; ++link) {
            KDL::Frame f;
            ASSERT_GE(pos.JntToCart(q, f, link), 0);
            const MovingFrame<T> g = all[r.frame_id("link" + std::to_string(link))].get(i);
            EXPECT_LE((g.pos().template cast<double>() - vec(f.p)).cwiseAbs().maxCoeff(), budget<T>(64));
            EXPECT_LE((g.rotmat().template cast<double>() - mat(f.M)).cwiseAbs().maxCoeff(), budget<T>(64));
        }
    }
}

// ---------------------------------------------------------------------------------
// Against the long-double reference: positions, velocities and finite-difference
// accelerations, every link

template <class T>
void expect_matches_reference(const Robot<T>& r, const std::string& what, std::size_t m, double tol) {
    JointStates<T> s(r, m);
    randomize(s, 11);
    // Every link at once (each read back from its parent's output or kept in a slot), and
    // each alone (its path in registers), relative to the root; the last link relative to
    // the first below the root (both pinned), against the scalar algebra of the two.
    const auto all = r.forward_all(s);
    std::vector<MovingFrameBatch<T>> alone;
    for (FrameId n = 0; n < r.frame_count(); ++n) alone.push_back(r.forward(s, r.frame_name(n)));
    const FrameId last = FrameId(r.frame_count() - 1), first = r.root() == 0 ? 1 : 0;
    const auto rel = r.forward(s, r.frame_name(last), r.frame_name(first));
    const Reference ref{r.description(), r.root_name()};
    std::vector<std::size_t> at;
    for (std::size_t i = 0; i < m; i += std::max<std::size_t>(1, m / 40)) at.push_back(i);
    for (std::size_t i = m - std::min<std::size_t>(m, 3); i < m; ++i) at.push_back(i);  // the last register's tail
    for (const std::size_t i : at) {
        const auto x = reference(ref, sample(r, s, i));
        for (FrameId n = 0; n < r.frame_count(); ++n) {
            compare(what + ", all links", all[n], i, x.at(r.frame_name(n)), tol);
            compare(what + ", " + r.frame_name(n) + " alone", alone[n], i, x.at(r.frame_name(n)), tol);
        }
        const MovingFrame<T> want = all[last].get(i) << all[first].get(i);
        EXPECT_LE(double((rel.get(i).pos() - want.pos()).norm()), budget<T>(256)) << what << ", relative, " << i;
        EXPECT_LE(double((rel.get(i).acc() - want.acc()).norm()), budget<T>(4096)) << what << ", relative, " << i;
    }
}

TYPED_TEST(RobotTyped, BranchedUrdfMatchesTheReferenceWithFiniteDifferenceAccelerations) {
    using T = TypeParam;
    const auto r = load_urdf<T>(kData + "/branched.urdf");
    EXPECT_EQ(r.root_name(), "base");
    EXPECT_EQ(r.frame_count(), 11u);
    // Depth-first from the root, siblings by joint name; fixed and mimic joints have no column.
    EXPECT_EQ(r.joint_names(), (std::vector<std::string>{"pan", "slide", "shoulder", "elbow", "wrist", "finger_left"}));
    expect_matches_reference(r, "branched", 1500, std::is_same_v<T, float> ? 2e-5 : 1e-9);
}

TYPED_TEST(RobotTyped, ArmsMatchTheReferenceWithFiniteDifferenceAccelerations) {
    using T = TypeParam;
    const double tol = std::is_same_v<T, float> ? 2e-5 : 1e-9;
    expect_matches_reference(load_urdf<T>(kData + "/ur5.urdf"), "ur5 URDF", 1030, tol);
    expect_matches_reference(Robot<T>::from_dh(kUr5, DhConvention::standard), "ur5 DH (with tips)", 300, tol);
    expect_matches_reference(Robot<T>::from_dh(kPanda, DhConvention::modified), "panda DH", 300, tol);
}

/// A serial chain of `links` links whose joints cycle through revolute, prismatic,
/// continuous and fixed, with general origins and axes of any length and direction
/// (seeded), listed from the tip down.
/// A serial chain l0 … l<links> with random origins, axes and joint types; with `comb`,
/// every chain link l<i> also carries a leaf f<i> on a revolute joint k<i>.
std::string long_chain_urdf(std::size_t links, unsigned seed, bool comb = false) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    const char* types[] = {"revolute", "prismatic", "continuous", "fixed"};
    std::ostringstream o;
    o.precision(17);
    o << "<?xml version=\"1.0\"?><robot name=\"chain\">";
    for (std::size_t i = links; i-- > 0;) {
        o << "<joint name=\"j" << i << "\" type=\"" << types[i % 4] << "\"><parent link=\"l" << i
          << "\"/><child link=\"l" << i + 1 << "\"/><origin xyz=\"" << 0.2 * u(rng) << " " << 0.2 * u(rng) << " "
          << 0.2 * u(rng) << "\" rpy=\"" << u(rng) << " " << u(rng) << " " << u(rng) << "\"/><axis xyz=\""
          << 3 * u(rng) << " " << 3 * u(rng) << " " << 3 * u(rng)
          << "\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>";
    }
    for (std::size_t i = 0; i <= links; ++i) o << "<link name=\"l" << i << "\"/>";
    if (comb)
        for (std::size_t i = 0; i <= links; ++i)
            o << "<link name=\"f" << i << "\"/><joint name=\"k" << i << "\" type=\"revolute\"><parent link=\"l" << i
              << "\"/><child link=\"f" << i << "\"/><origin xyz=\"0.1 " << 0.1 * u(rng) << " 0\" rpy=\"" << u(rng)
              << " 0 0\"/><axis xyz=\"0 1 0\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>";
    return o.str() + "</robot>";
}

/// A comb: a 300-link chain with a leaf on every link. Every link at once (a slot per
/// branch point, each freed by its last child), a frame relative to a leaf (pinned
/// links) and the last leaf alone all match the long-double reference. (The leaves go
/// first, the smaller subtree, so the chain holds one slot at a time, not 300: a
/// property of the plan this test does not see.)
TYPED_TEST(RobotTyped, ACombOfBranchesMatchesTheReference) {
    using T = TypeParam;
    const auto r = parse_urdf<T>(long_chain_urdf(300, 5, true), "comb.urdf");
    ASSERT_EQ(r.frame_count(), 602u);
    const std::size_t m = 40;
    JointStates<T> s(r, m);
    randomize(s, 3);
    const auto all = r.forward_all(s);
    const auto leaf = r.forward(s, "f300");
    const auto rel = r.forward(s, "f250", "f7");
    const Reference ref{r.description(), r.root_name()};
    const double tol = std::is_same_v<T, float> ? 2e-3 : 1e-9;
    for (std::size_t i = 0; i < m; i += 7) {
        const auto x = reference(ref, sample(r, s, i));
        for (const char* f : {"l1", "f1", "l150", "f150", "l300", "f300"})
            compare(std::string("comb, all: ") + f, all[r.frame_id(f)], i, x.at(f), tol);
        compare("comb, f300 alone", leaf, i, x.at("f300"), tol);
        const MovingFrame<T> want = all[r.frame_id("f250")].get(i) << all[r.frame_id("f7")].get(i);
        EXPECT_LE(double((rel.get(i).pos() - want.pos()).norm()), (std::is_same_v<T, float> ? 1e-3 : 1e-9)) << i;
        EXPECT_LE(double((rel.get(i).acc() - want.acc()).norm() / std::max<T>(1, want.acc().norm())),
                  (std::is_same_v<T, float> ? 1e-2 : 1e-9))
            << i;
    }
}

/// A 100-link chain (75 moving joints): the tip alone (one run of 100 links in
/// registers), a list (a run read back from its first output) and every link (each read
/// back from its parent's output) match the long-double reference.
TYPED_TEST(RobotTyped, LongChainsMatchTheReferenceInOneRunAndLinkByLink) {
    using T = TypeParam;
    const auto r = parse_urdf<T>(long_chain_urdf(100, 21), "chain100.urdf");
    ASSERT_EQ(r.joint_count(), 75u);
    const std::size_t m = Robot<T>::kBlock + 45;
    JointStates<T> s(r, m);
    randomize(s, 13);
    const auto tip = r.forward(s, "l100");
    const auto list = r.forward(s, {"l37", "l100"});
    const auto all = r.forward_all(s);
    const Reference ref{r.description(), r.root_name()};
    const double tol = std::is_same_v<T, float> ? 3e-4 : 1e-9;
    for (std::size_t i = 0; i < m; i += 13) {
        const auto x = reference(ref, sample(r, s, i));
        compare("100-link chain, tip", tip, i, x.at("l100"), tol);
        compare("100-link chain, list", list[0], i, x.at("l37"), tol);
        compare("100-link chain, list", list[1], i, x.at("l100"), tol);
        compare("100-link chain, all", all[r.frame_id("l100")], i, x.at("l100"), tol);
        compare("100-link chain, all", all[r.frame_id("l64")], i, x.at("l64"), tol);
    }
}

/// Every ISA path of this CPU (the sweep and the batch kernels): the same reference, for
/// 301 samples (a block, whole registers and a partial last one on every path: 301 − 256
/// = 45 is odd), every link at once, each alone, and one relative to another.
TYPED_TEST(RobotTyped, EveryIsaPathMatchesTheReference) {
    using T = TypeParam;
    const Isa before = active_isa();
    const auto r = load_urdf<T>(kData + "/branched.urdf");
    for (const Isa isa : available_isas()) {
        set_isa(isa);
        expect_matches_reference(r, std::string("branched on ") + std::string(isa_name(isa)), 301,
                                 std::is_same_v<T, float> ? 2e-5 : 1e-9);
    }
    set_isa(before);
}

TYPED_TEST(RobotTyped, MimicFollowsItsMasterWithMultiplierAndOffset) {
    using T = TypeParam;
    const auto r = load_urdf<T>(kData + "/branched.urdf");
    JointStates<T> s(r, 3);
    s.q("finger_left")[1] = T(0.02);
    s.qd("finger_left")[1] = T(0.5);
    const auto left = r.forward(s, "finger_r", "palm");
    // θ_r = −1.5·0.02 + 0.01 = −0.02 along the unit axis (0, −1, 0) of the joint frame:
    // the finger sits 0.02 along +y of the joint frame, moving at +0.75·(−(−1)) …
    const auto& e = r.edge(r.frame_id("finger_r"));
    EXPECT_EQ(e.column, std::ptrdiff_t(r.joint_index("finger_left")));
    EXPECT_NEAR(double(e.multiplier), -1.5, 0);
    EXPECT_NEAR(double(e.offset), 0.01, 1e-7);
    const Vec3<double> o = e.origin.pos().template cast<double>();
    const Vec3<double> ap = e.axis_parent.template cast<double>();
    const MovingFrame<T> f = left.get(1);
    EXPECT_LE((f.pos().template cast<double>() - (o + (-1.5 * 0.02 + 0.01) * ap)).norm(), budget<T>(16));
    EXPECT_LE((f.vel().template cast<double>() - (-1.5 * 0.5) * ap).norm(), budget<T>(16));
    EXPECT_CONTAINS(error_of([&] { (void)s.q("finger_right"); }), "'finger_right' is a mimic joint");
}

// ---------------------------------------------------------------------------------
// The paper's Fig. 2 robot

/// The robot exposes its topology (parents and names), not a tree of poses: a tree of the
/// joints' origins without their motion (and without a DH row's tip) resolved a wrong pose.
template <class R>
concept HasTree = requires(const R& r) { r.tree(); };
static_assert(!HasTree<Robot<double>>);
TEST(Robot, TheTopologyIsParentsAndNames) {
    const auto r = Robot<double>::from_dh(kUr5, DhConvention::standard);
    EXPECT_FALSE(r.parent(r.root()));
    for (std::size_t i = 1; i <= kUr5.size(); ++i) {
        const FrameId n = r.frame_id("link" + std::to_string(i));
        ASSERT_TRUE(r.parent(n));
        EXPECT_EQ(r.frame_name(*r.parent(n)), "link" + std::to_string(i - 1));
    }
}

TEST(Robot, PaperFigure2RobotMatchesTheExample) {
    const RobotAndConveyor m;
    RobotDescription d;
    d.name = "fig2";
    d.links = {"0", "1", "2", "3", "4", "5", "6"};
    const auto joint = [&](const char* name, const char* parent, const char* child, const Vec3<double>& offset,
                           const Vec3<double>& axis) {
        JointDescription j;
        j.name = name, j.parent = parent, j.child = child, j.type = JointType::revolute;
        j.origin = Frame<double>(offset, Quat<double>::Identity());
        j.axis = axis;
        d.joints.push_back(j);
    };
    // Listed from the tool down, as in the paper's chain.
    d.joints.push_back({"tool", JointType::fixed, "5", "6", m.x65.frame(), Vec3<double>::UnitZ(), {}, "", 1, 0});
    d.joints.push_back({"flange", JointType::fixed, "4", "5", m.x54.frame(), Vec3<double>::UnitZ(), {}, "", 1, 0});
    joint("wrist", "3", "4", {0.70, 0, 0}, RobotAndConveyor::Y);
    joint("elbow", "2", "3", {0.80, 0, 0}, RobotAndConveyor::Y);
    joint("shoulder", "1", "2", {0, 0, 0.30}, RobotAndConveyor::Y);
    joint("turret", "0", "1", {0, 0, 0.40}, RobotAndConveyor::Z);
    const Robot<double> r(d);
    JointStates<double> s(r, 1);
    const double deg = RobotAndConveyor::deg;
    const std::map<std::string, std::array<double, 3>> q = {{"turret", {30 * deg, 0.8, 0.5}},
                                                            {"shoulder", {-40 * deg, -0.6, 1.2}},
                                                            {"elbow", {65 * deg, 1.1, -0.4}},
                                                            {"wrist", {-25 * deg, 0.3, 0.9}}};
    for (const auto& [name, v] : q) s.q(name)[0] = v[0], s.qd(name)[0] = v[1], s.qdd(name)[0] = v[2];
    const MovingFrame<double> x60 = m.x65 >> m.x54 >> m.x43 >> m.x32 >> m.x21 >> m.x10;
    EXPECT_TRUE(approx_equal(r.forward(s, "6").get(0), x60, 1e-13)) << r.forward(s, "6").get(0) << "\n" << x60;
    // The example's answer, χ_{8,(6)} = χ_{8,(0)} << χ_{6,(0)}, from the robot's χ_{6,(0)}.
    const MovingFrame<double> x80 = m.x87 >> m.x70;
    EXPECT_TRUE(approx_equal(x80 << r.forward(s, "6").get(0), x80 << x60, 1e-13));
    // And a link relative to another: χ_{6,(2)} = χ_{6,(5)} >> … >> χ_{3,(2)}.
    EXPECT_TRUE(approx_equal(r.forward(s, "6", "2").get(0), m.x65 >> m.x54 >> m.x43 >> m.x32, 1e-13));
    EXPECT_TRUE(approx_equal(r.forward(s, "2", "6").get(0), !(m.x65 >> m.x54 >> m.x43 >> m.x32), 1e-13));
}

// ---------------------------------------------------------------------------------
// Evaluation rules

/// One frame, a list (with a repeat and the root) and all links give the same frames: a
/// link nobody asked for stays in registers where a written one is read back through
/// q̇, q̈, so they agree to rounding, and a request repeated gives the same bits.
TYPED_TEST(RobotTyped, OneFrameListsAndAllLinksAgree) {
    using T = TypeParam;
    const auto r = load_urdf<T>(kData + "/branched.urdf");
    JointStates<T> s(r, 2 * Robot<T>::kBlock + 77);
    randomize(s, 5);
    const auto all = r.forward_all(s);
    const auto list = r.forward(s, {"finger_r", "camera", "finger_r", "base", "elbow_mount"});
    const auto close = [](const MovingFrameBatch<T>& a, const MovingFrameBatch<T>& b) {
        if (a.size() != b.size()) return false;
        double e = 0;
        for (std::size_t k = 0; k < 21; ++k)
            for (std::size_t i = 0; i < a.size(); ++i)
                e = std::max(e, std::abs(double(a.component(k)[i]) - double(b.component(k)[i])) /
                                    std::max(1.0, std::abs(double(b.component(k)[i]))));
        observed.note("one frame vs all links " + tname<T>(), e);
        return e <= budget<T>(1024);
    };
    const auto same = [](const MovingFrameBatch<T>& a, const MovingFrameBatch<T>& b) {
        for (std::size_t k = 0; k < 21; ++k)
            if (!std::equal(a.component(k), a.component(k) + a.size(), b.component(k))) return false;
        return a.size() == b.size();
    };
    for (FrameId n = 0; n < r.frame_count(); ++n) {
        EXPECT_TRUE(close(r.forward(s, r.frame_name(n)), all[n])) << r.frame_name(n);
        EXPECT_TRUE(same(r.forward(s, r.frame_name(n)), r.forward(s, r.frame_name(n)))) << r.frame_name(n);
    }
    EXPECT_TRUE(same(list[0], list[2]));
    EXPECT_TRUE(close(list[1], all[r.frame_id("camera")]));
    EXPECT_TRUE(same(list[3], all[r.frame_id("base")]));
    EXPECT_TRUE(close(list[4], all[r.frame_id("elbow_mount")]));
    EXPECT_TRUE(approx_equal(all[r.root()].get(0), MovingFrame<T>(), T(0)));
}

TYPED_TEST(RobotTyped, RelativeFramesAreTheScalarAlgebraOfTheLinks) {
    using T = TypeParam;
    const auto r = load_urdf<T>(kData + "/branched.urdf");
    const std::size_t m = 1100;
    JointStates<T> s(r, m);
    randomize(s, 9);
    const auto all = r.forward_all(s);
    const std::vector<std::pair<std::string, std::string>> pairs = {
        {"finger_r", "finger_l"}, {"finger_r", "camera"}, {"camera", "finger_l"}, {"forearm", "upper"},
        {"upper", "forearm"},     {"base", "palm"},       {"palm", "palm"},       {"camera", "mast"}};
    for (const auto& [f, b] : pairs) {
        const auto x = r.forward(s, f, b);
        const auto named = r.forward_named(s, f, b);
        EXPECT_EQ(named.child(), f);
        EXPECT_EQ(named.parent(), b);
        double e = 0;
        for (std::size_t i = 0; i < m; i += 7) {
            const MovingFrame<T> want = all[r.frame_id(f)].get(i) << all[r.frame_id(b)].get(i);
            const MovingFrame<T> got = x.get(i);
            const auto d = [](const Vec3<T>& a, const Vec3<T>& c) {
                return double((a - c).cwiseAbs().maxCoeff()) / std::max(1.0, double(c.cwiseAbs().maxCoeff()));
            };
            e = std::max({e, d(got.pos(), want.pos()), d(got.vel(), want.vel()), d(got.acc(), want.acc()),
                          d(got.ang_vel_local(), want.ang_vel_local()), d(got.ang_acc_local(), want.ang_acc_local())});
        }
        observed.note("relative vs scalar << of links " + tname<T>(), e);
        EXPECT_LE(e, budget<T>(4096)) << f << " in " << b;
    }
    // The checked algebra: χ_{finger_r,(palm)} >> χ_{palm,(base)} is χ_{finger_r,(base)}.
    const auto chained = MovingFrameBatch<T>(
        (r.forward_named(s, "finger_r", "palm") >> r.forward_named(s, "palm", "base")).value());
    EXPECT_LE(double((chained.get(5).pos() - all[r.frame_id("finger_r")].get(5).pos()).norm()), budget<T>(64));
    EXPECT_THROW((void)(r.forward_named(s, "finger_r", "palm") >> r.forward_named(s, "upper", "base")), FrameMismatch);
}

TYPED_TEST(RobotTyped, ResultsAreBitIdenticalForOneAndTwoThreads) {
    using T = TypeParam;
    const auto r = load_urdf<T>(kData + "/ur5.urdf");
    JointStates<T> s(r, 10007);
    randomize(s, 1);
    MovingFrameBatch<T> one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = r.forward(s, "tool0", "upper_arm_link");
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = r.forward(s, "tool0", "upper_arm_link");
    }
    for (std::size_t k = 0; k < 21; ++k)
        EXPECT_TRUE(std::equal(one.component(k), one.component(k) + one.size(), two.component(k))) << k;
}

/// A control loop's tick: the same request into the same storage again allocates nothing
/// (no plan, no steps, no scratch, no result), for one sample and for a block, for a
/// link of the root and for a frame relative to a link of another branch.
TYPED_TEST(RobotTyped, ARepeatedCallIntoExistingStorageAllocatesNothing) {
    using T = TypeParam;
    const auto r = load_urdf<T>(kData + "/branched.urdf");
    for (const std::size_t m : {std::size_t(1), std::size_t(100)})
        for (const std::string& base : {r.root_name(), std::string("camera")}) {
            JointStates<T> s(r, m);
            randomize(s, 4);
            MovingFrameBatch<T> out(m);
            r.forward(s, "finger_r", base, out);  // plans, and sizes the default workspace
            const std::size_t before = t_allocations;
            for (int k = 0; k < 10; ++k) r.forward(s, "finger_r", base, out);
            EXPECT_EQ(t_allocations - before, 0u) << "M = " << m << ", base '" << base << "'";
        }
    // A request of more links than a stack buffer would hold (41 on a 40-link chain).
    const auto chain = parse_urdf<T>(long_chain_urdf(40, 3));
    JointStates<T> cs(chain, 50);
    randomize(cs, 4);
    MovingFrameBatch<T> tip(50);
    chain.forward(cs, "l40", tip);
    const std::size_t before_chain = t_allocations;
    for (int k = 0; k < 10; ++k) chain.forward(cs, "l40", tip);
    EXPECT_EQ(t_allocations - before_chain, 0u) << "a chain of 40 links";
    // The counter counts: a request not planned yet allocates its plan (the batches'
    // arrays come from aligned_alloc, which this counter does not see).
    JointStates<T> s(r, 10);
    const std::size_t before = t_allocations;
    (void)r.forward(s, "finger_l");
    const std::size_t after = t_allocations;
    EXPECT_GT(after, before);
}

TYPED_TEST(RobotTyped, IntoExistingStorageKeepsIt) {
    using T = TypeParam;
    const auto r = load_urdf<T>(kData + "/ur5.urdf");
    JointStates<T> s(r, 3000);
    randomize(s, 2);
    MovingFrameBatch<T> out(3000);
    const T* before = out.component(0);
    r.forward(s, "tool0", out);
    EXPECT_EQ(out.component(0), before);
    const auto fresh = r.forward(s, "tool0");
    EXPECT_TRUE(std::equal(fresh.component(9), fresh.component(9) + 3000, out.component(9)));
    MovingFrameBatch<T> wrong(5);
    r.forward(s, "tool0", wrong);  // resized to the samples
    EXPECT_EQ(wrong.size(), 3000u);
}

/// A sample gives the same bits in the last, partial register of a call as in a whole
/// register of a longer call, on every ISA path: 37 samples end in a partial register on
/// every width (16, 8, 4, 2), 53 take the same samples through whole ones.
TYPED_TEST(RobotTyped, ThePartialRegisterGivesTheBitsOfAWholeOne) {
    using T = TypeParam;
    const Isa before = active_isa();
    const auto r = load_urdf<T>(kData + "/branched.urdf");
    JointStates<T> s(r, 53), t(r, 37);
    randomize(s, 9);
    for (std::size_t j = 0; j < s.joint_count(); ++j)
        for (std::size_t i = 0; i < 37; ++i)
            t.q(j)[i] = s.q(j)[i], t.qd(j)[i] = s.qd(j)[i], t.qdd(j)[i] = s.qdd(j)[i];
    const std::string tip = r.frame_name(FrameId(r.frame_count() - 1));
    for (const Isa isa : available_isas()) {
        set_isa(isa);
        const auto long_all = r.forward_all(s), short_all = r.forward_all(t);
        const auto long_tip = r.forward(s, tip), short_tip = r.forward(t, tip);
        for (std::size_t c = 0; c < 21; ++c) {
            for (FrameId n = 0; n < r.frame_count(); ++n)
                EXPECT_TRUE(std::equal(short_all[n].component(c), short_all[n].component(c) + 37,
                                       long_all[n].component(c)))
                    << isa_name(isa) << " " << r.frame_name(n) << " component " << c;
            EXPECT_TRUE(std::equal(short_tip.component(c), short_tip.component(c) + 37, long_tip.component(c)))
                << isa_name(isa) << " " << tip << " alone, component " << c;
        }
    }
    set_isa(before);
}

TYPED_TEST(RobotTyped, SizesAroundTheBlockAndTheRegister) {
    using T = TypeParam;
    const auto r = load_urdf<T>(kData + "/panda.urdf");
    for (const std::size_t m : {std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(17), Robot<T>::kBlock - 1,
                                Robot<T>::kBlock, Robot<T>::kBlock + 1, 3 * Robot<T>::kBlock - 1}) {
        JointStates<T> s(r, m);
        randomize(s, unsigned(m));
        const auto x = r.forward(s, "panda_link8", "panda_link2");
        ASSERT_EQ(x.size(), m);
        const auto all = r.forward_all(s);
        for (std::size_t i = 0; i < m; i += std::max<std::size_t>(1, m / 9)) {
            const MovingFrame<T> want = all[r.frame_id("panda_link8")].get(i) << all[r.frame_id("panda_link2")].get(i);
            EXPECT_LE(double((x.get(i).pos() - want.pos()).norm()), budget<T>(256)) << m << " " << i;
            EXPECT_LE(double((x.get(i).acc() - want.acc()).norm()), budget<T>(4096)) << m << " " << i;
        }
    }
}

// ---------------------------------------------------------------------------------
// Jacobians

/// Each thread keeps the plan of its last request (Robot::last_plan): it is used again
/// only for the same frames and base of the same model. Requests that alternate, two
/// robots whose link ids mean different links, robots made where others were destroyed,
/// and calls nested on a thread while run() waits for TBB all give the bits of a call
/// on a fresh thread (whose first call makes its plan).
TYPED_TEST(RobotTyped, AThreadsLastPlanServesOnlyTheSameRequestOfTheSameModel) {
    using T = TypeParam;
    const std::string branched = kData + "/branched.urdf";
    const auto make = [&](int k) {
        return k == 0 ? load_urdf<T>(branched) : Robot<T>::from_dh(kUr5, DhConvention::standard, "ur5");
    };
    struct Request {
        std::vector<FrameId> frames;
        FrameId base;
    };
    const std::vector<Request> requests = {{{3}, 0}, {{5}, 0}, {{5}, 2}, {{3, 5}, 0}, {{5, 3}, 0}, {{5, 3}, 1}, {{6}, 4}};
    const std::size_t m = 3 * Robot<T>::kBlock + 5;
    const auto eval = [&](const Robot<T>& r, const JointStates<T>& s, const Request& q) {
        std::vector<MovingFrameBatch<T>> out(q.frames.size());
        std::vector<MovingFrameBatch<T>*> ptr;
        for (auto& o : out) ptr.push_back(&o);
        r.forward(s, q.frames, q.base, ptr);
        return out;
    };
    const auto same = [](const std::vector<MovingFrameBatch<T>>& a, const std::vector<MovingFrameBatch<T>>& b) {
        if (a.size() != b.size()) return false;
        for (std::size_t j = 0; j < a.size(); ++j)
            for (std::size_t k = 0; k < 21; ++k)
                if (a[j].size() != b[j].size() ||
                    !std::equal(a[j].component(k), a[j].component(k) + a[j].size(), b[j].component(k)))
                    return false;
        return true;
    };
    std::vector<Robot<T>> robots = {make(0), make(1)};
    std::vector<JointStates<T>> states;
    for (const auto& r : robots) {
        ASSERT_GE(r.frame_count(), 7u);
        states.emplace_back(r, m);
        randomize(states.back(), 11);
    }
    // The reference: every request's first call on a thread of its own.
    std::vector<std::vector<std::vector<MovingFrameBatch<T>>>> want(2);
    for (int k = 0; k < 2; ++k)
        for (const Request& q : requests)
            std::thread([&] { want[std::size_t(k)].push_back(eval(robots[std::size_t(k)], states[std::size_t(k)], q)); }).join();
    // The same thread: one robot, the requests in turn (the next differs in its base, or in
    // its frames' order, or in its frames); then both robots, each request in turn.
    for (int round = 0; round < 2; ++round) {
        for (std::size_t k = 0; k < 2; ++k)
            for (std::size_t j = 0; j < requests.size(); ++j)
                EXPECT_TRUE(same(eval(robots[k], states[k], requests[j]), want[k][j])) << k << " " << j;
        for (std::size_t j = 0; j < requests.size(); ++j)
            for (std::size_t k = 0; k < 2; ++k)
                EXPECT_TRUE(same(eval(robots[k], states[k], requests[j]), want[k][j])) << k << " " << j;
    }
    // Robots made where others were destroyed, asked what the last one was asked.
    for (int round = 0; round < 6; ++round) {
        const std::size_t k = std::size_t(round % 2);
        auto r = std::make_unique<Robot<T>>(make(int(k)));
        JointStates<T> s(*r, m);
        randomize(s, 11);
        EXPECT_TRUE(same(eval(*r, s, requests[2]), want[k][2])) << round;
    }
    // Nested: outer tasks whose calls run blocks on TBB's threads; a thread that waits may
    // run another outer task, with another request, in between.
    std::vector<std::vector<MovingFrameBatch<T>>> got(64);
    tbb::parallel_for(std::size_t(0), got.size(), [&](std::size_t t) {
        got[t] = eval(robots[t % 2], states[t % 2], requests[(t / 2) % requests.size()]);
    });
    for (std::size_t t = 0; t < got.size(); ++t)
        EXPECT_TRUE(same(got[t], want[t % 2][(t / 2) % requests.size()])) << t;
}

TYPED_TEST(RobotTyped, JacobianMatchesKdlAndTheVelocities) {
    using T = TypeParam;
    for (const bool panda : {false, true}) {
        const auto r = panda ? load_urdf<T>(kData + "/panda.urdf") : load_urdf<T>(kData + "/ur5.urdf");
        const KDL::Chain chain = panda ? kdl_modified(kPanda) : kdl_standard(kUr5);
        const std::string tool = panda ? "panda_link8" : "tool0";
        const std::size_t m = 1500;
        JointStates<T> s(r, m);
        randomize(s, 4);
        const JacobianBatch<T> J = r.jacobian(s, tool);
        const auto x = r.forward(s, tool);
        KDL::ChainJntToJacSolver solver(chain);
        const unsigned n = chain.getNrOfJoints();
        KDL::JntArray q(n);
        KDL::Jacobian jk(n);
        double e_kdl = 0, e_vel = 0;
        for (std::size_t i = 0; i < m; i += 3) {
            for (unsigned j = 0; j < n; ++j) q(j) = double(s.q(j)[i]);
            ASSERT_GE(solver.JntToJac(q, jk), 0);
            const Eigen::MatrixXd mine = J.get(i).template cast<double>();
            e_kdl = std::max(e_kdl, (mine - jk.data).cwiseAbs().maxCoeff());
            Eigen::VectorXd qd(n);
            for (unsigned j = 0; j < n; ++j) qd(j) = double(s.qd(j)[i]);
            const Eigen::Matrix<double, 6, 1> twist = mine * qd;
            const MovingFrame<T> f = x.get(i);
            e_vel = std::max({e_vel, (twist.head<3>() - f.vel().template cast<double>()).cwiseAbs().maxCoeff(),
                              (twist.tail<3>() - f.ang_vel_parent().template cast<double>()).cwiseAbs().maxCoeff()});
        }
        observed.note(std::string(panda ? "panda" : "ur5") + " Jacobian vs KDL " + tname<T>(), e_kdl);
        observed.note(std::string(panda ? "panda" : "ur5") + " J q̇ vs forward velocity " + tname<T>(), e_vel);
        EXPECT_LE(e_kdl, budget<T>(64));
        EXPECT_LE(e_vel, budget<T>(256));
    }
}

/// Relative to a moving base, with mimic and prismatic joints on both sides: J q̇ is the
/// velocity of χ_{f,(b)} (in b), and J matches central differences of its pose.
TYPED_TEST(RobotTyped, RelativeJacobianIsTheRelativeVelocityAndTheDerivativeOfThePose) {
    using T = TypeParam;
    const auto r = load_urdf<T>(kData + "/branched.urdf");
    const std::size_t m = 40;
    JointStates<T> s(r, m);
    randomize(s, 8);
    for (const auto& [f, b] : std::vector<std::pair<std::string, std::string>>{
             {"finger_r", "base"}, {"finger_r", "camera"}, {"finger_l", "finger_r"}, {"camera", "forearm"}}) {
        const auto J = r.jacobian(s, f, b);
        const auto x = r.forward(s, f, b);
        double e = 0, e_fd = 0;
        for (std::size_t i = 0; i < m; ++i) {
            Eigen::Matrix<double, Eigen::Dynamic, 1> qd(r.joint_count());
            for (std::size_t j = 0; j < r.joint_count(); ++j) qd(Eigen::Index(j)) = double(s.qd(j)[i]);
            const Eigen::Matrix<double, 6, 1> tw = J.get(i).template cast<double>() * qd;
            const MovingFrame<T> g = x.get(i);
            e = std::max({e, (tw.head<3>() - g.vel().template cast<double>()).cwiseAbs().maxCoeff(),
                          (tw.tail<3>() - g.ang_vel_parent().template cast<double>()).cwiseAbs().maxCoeff()});
        }
        // Central differences of the position, in double, of column 0 (a joint nudged).
        if constexpr (std::is_same_v<T, double>) {
            for (std::size_t j = 0; j < r.joint_count(); ++j) {
                JointStates<double> a(r, 1), c(r, 1);
                for (std::size_t k = 0; k < r.joint_count(); ++k) a.q(k)[0] = c.q(k)[0] = s.q(k)[0];
                const double h = 1e-6;
                a.q(j)[0] += h, c.q(j)[0] -= h;
                const Vec3<double> d = (r.forward(a, f, b).get(0).pos() -
                                        r.forward(c, f, b).get(0).pos()) / (2 * h);
                e_fd = std::max(e_fd, (d - J.get(0).col(Eigen::Index(j)).template head<3>()).cwiseAbs().maxCoeff());
            }
            observed.note("relative Jacobian vs central differences double", e_fd);
            EXPECT_LE(e_fd, 1e-8) << f << " in " << b;
        }
        observed.note("relative J q̇ vs forward velocity " + tname<T>(), e);
        EXPECT_LE(e, budget<T>(512)) << f << " in " << b;
    }
}

/// The reference's names of the coordinates (sample()'s keys), in velocity order.
template <class T>
std::vector<std::string> coordinate_keys(const Robot<T>& r) {
    std::vector<std::string> keys;
    for (std::size_t j = 0; j < r.joint_count(); ++j) {
        const JointKind& kind = joint_kind(r.joint_type(j));
        if (kind.type == JointType::floating) {
            for (const char* k : kFloatingKeys) keys.push_back(r.joint_names()[j] + "." + k);
            continue;
        }
        for (std::size_t k = 0; k < kind.positions; ++k)
            keys.push_back(coordinate_key(r.joint_names()[j], kind, k));
    }
    return keys;
}

/// Column j of the long-double Jacobian of χ_{f,(b)} by central differences of the
/// reference's poses: d/dq_j of R_bᵀ(p_f − p_b) and vee(Ṙ_fb R_fbᵀ), in b's axes.
Eigen::Matrix<LD, 6, Eigen::Dynamic> reference_jacobian(const Reference& ref, const std::vector<std::string>& joints,
                                                        const std::map<std::string, std::array<LD, 3>>& at,
                                                        const std::string& f, const std::string& b) {
    Eigen::Matrix<LD, 6, Eigen::Dynamic> J(6, Eigen::Index(joints.size()));
    const LD h = 1e-7L;
    for (std::size_t j = 0; j < joints.size(); ++j) {
        const auto pose = [&](LD dq) {
            std::map<std::string, std::pair<LD, LD>> v;
            for (const auto& [k, x] : at) v[k] = {x[0] + (k == joints[j] ? dq : 0), 0};
            const auto links = ref.eval(v);
            const RefLink& F = links.at(f);
            const RefLink& B = links.at(b);
            return std::pair<V3L, M3L>(B.R.transpose() * (F.p - B.p), B.R.transpose() * F.R);
        };
        const auto [pp, Rp] = pose(h);
        const auto [pm, Rm] = pose(-h);
        const auto [p0, R0] = pose(0);
        const M3L W = (Rp - Rm) / (2 * h) * R0.transpose();
        J.col(Eigen::Index(j)).template head<3>() = (pp - pm) / (2 * h);
        J.col(Eigen::Index(j)).template tail<3>() = V3L(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2;
    }
    return J;
}

/// On every ISA path, over 37 samples (a partial last register on every width) and a
/// block and a half: the Jacobian of a frame relative to the root and to links of other
/// branches (mimic and prismatic joints on both sides, the base above the frame and the
/// frame above the base) against central differences of the long-double reference.
TYPED_TEST(RobotTyped, JacobianOnEveryIsaPathIsTheDerivativeOfTheLongDoublePose) {
    using T = TypeParam;
    const Isa before = active_isa();
    const auto r = load_urdf<T>(kData + "/branched.urdf");
    const Reference ref{r.description(), r.root_name()};
    const double tol = std::is_same_v<T, float> ? 2e-5 : 1e-8;
    for (const std::size_t m : {std::size_t(37), Robot<T>::kBlock + Robot<T>::kBlock / 2 + 3}) {
        JointStates<T> s(r, m);
        randomize(s, unsigned(m));
        for (const Isa isa : available_isas()) {
            set_isa(isa);
            for (const auto& [f, b] : std::vector<std::pair<std::string, std::string>>{{"finger_r", "base"},
                                                                                        {"finger_r", "camera"},
                                                                                        {"finger_l", "finger_r"},
                                                                                        {"upper", "finger_l"},
                                                                                        {"base", "forearm"}}) {
                const JacobianBatch<T> J = r.jacobian(s, f, b);
                ASSERT_EQ(J.columns(), r.dof());
                double e = 0;
                for (std::size_t i = 0; i < m; i += (i + 5 < m ? 7 : 1)) {
                    const auto want = reference_jacobian(ref, coordinate_keys(r), sample(r, s, i), f, b);
                    const Eigen::Matrix<LD, 6, Eigen::Dynamic> got = J.get(i).template cast<LD>();
                    e = std::max(e, double((got - want).cwiseAbs().maxCoeff()));
                }
                observed.note("Jacobian vs long-double differences " + tname<T>(), e);
                EXPECT_LE(e, tol) << isa_name(isa) << " M = " << m << " " << f << " in " << b;
            }
        }
    }
    set_isa(before);
}

/// J̇ q̇ is the acceleration at q̈ = 0: forward's r̈ and α (in b's axes) at q̈ = 0 equal
/// the central difference of J along q(t) = q + q̇ t, times q̇.
TYPED_TEST(RobotTyped, JacobianRateTimesRatesIsTheAccelerationAtZeroJointAcceleration) {
    using T = TypeParam;
    const auto r = load_urdf<T>(kData + "/branched.urdf");
    const std::size_t m = 20, n = r.dof();
    JointStates<T> s(r, m), ahead(r, m), behind(r, m);
    randomize(s, 6);
    const double h = std::is_same_v<T, float> ? 1e-3 : 1e-6;
    for (std::size_t j = 0; j < n; ++j)
        for (std::size_t i = 0; i < m; ++i) {
            s.qdd(j)[i] = 0;
            ahead.q(j)[i] = T(double(s.q(j)[i]) + h * double(s.qd(j)[i]));
            behind.q(j)[i] = T(double(s.q(j)[i]) - h * double(s.qd(j)[i]));
        }
    for (const auto& [f, b] : std::vector<std::pair<std::string, std::string>>{{"finger_r", "base"}, {"finger_l", "camera"}}) {
        const auto x = r.forward(s, f, b);
        const auto Ja = r.jacobian(ahead, f, b), Jb = r.jacobian(behind, f, b);
        double e = 0;
        for (std::size_t i = 0; i < m; ++i) {
            Eigen::VectorXd qd{Eigen::Index(n)};
            for (std::size_t j = 0; j < n; ++j) qd(Eigen::Index(j)) = double(s.qd(j)[i]);
            const Eigen::Matrix<double, 6, 1> jdqd =
                (Ja.get(i).template cast<double>() - Jb.get(i).template cast<double>()) / (2 * h) * qd;
            const MovingFrame<T> g = x.get(i);
            const double scale = std::max(1.0, jdqd.cwiseAbs().maxCoeff());
            e = std::max({e, (jdqd.head<3>() - g.acc().template cast<double>()).cwiseAbs().maxCoeff() / scale,
                          (jdqd.tail<3>() - g.ang_acc_parent().template cast<double>()).cwiseAbs().maxCoeff() / scale});
        }
        observed.note("J̇ q̇ vs acceleration at q̈ = 0 " + tname<T>(), e);
        EXPECT_LE(e, (std::is_same_v<T, float> ? 2e-2 : 1e-7)) << f << " in " << b;
    }
}

/// The same Jacobian request into the same storage again allocates nothing, for one
/// sample and for several blocks, relative to the root and to another branch's link.
TYPED_TEST(RobotTyped, ARepeatedJacobianIntoExistingStorageAllocatesNothing) {
    using T = TypeParam;
    const auto r = load_urdf<T>(kData + "/branched.urdf");
    for (const std::size_t m : {std::size_t(1), std::size_t(1000)})
        for (const std::string& base : {r.root_name(), std::string("camera")}) {
            JointStates<T> s(r, m);
            randomize(s, 4);
            JacobianBatch<T> J;
            r.jacobian(s, "finger_r", base, J);
            const T* storage = J.entry(0, 0).data();
            const std::size_t before = t_allocations;
            for (int k = 0; k < 10; ++k) r.jacobian(s, "finger_r", base, J);
            EXPECT_EQ(t_allocations - before, 0u) << "M = " << m << ", base '" << base << "'";
            EXPECT_EQ(J.entry(0, 0).data(), storage);
        }
    // Storage of another shape is replaced (through aligned_alloc, which the counter does
    // not see).
    JointStates<T> s(r, 10);
    JacobianBatch<T> wrong(5, 1);
    r.jacobian(s, "finger_r", {}, wrong);
    EXPECT_EQ(wrong.samples(), 10u);
    EXPECT_EQ(wrong.columns(), r.dof());
}

// ---------------------------------------------------------------------------------
// Workspaces (Robot::Workspace: the per-call state, apart from the model)

template <class T>
bool same_bits(const MovingFrameBatch<T>& a, const MovingFrameBatch<T>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < 21; ++k)
        if (!std::equal(a.component(k), a.component(k) + a.size(), b.component(k))) return false;
    return true;
}
template <class T>
bool same_bits(const JacobianBatch<T>& a, const JacobianBatch<T>& b) {
    if (a.samples() != b.samples() || a.columns() != b.columns()) return false;
    for (std::size_t r = 0; r < 6; ++r)
        for (std::size_t c = 0; c < a.columns(); ++c)
            if (!std::equal(a.entry(r, c).begin(), a.entry(r, c).end(), b.entry(r, c).begin())) return false;
    return true;
}

/// One robot's requests for the workspace tests: the frames relative to the root and to a
/// link of another branch, several frames at once, every link, and the Jacobians; by
/// default or with ws.
template <class T>
struct Requests {
    const Robot<T>* r;
    std::string frame, other;
    struct Results {
        MovingFrameBatch<T> root, relative;
        std::vector<MovingFrameBatch<T>> many, all;
        JacobianBatch<T> J, J_relative;
    };
    void run(const JointStates<T>& s, Results& x, typename Robot<T>::Workspace* ws) const {
        const std::array<FrameId, 2> ids = {r->frame_id(frame), r->frame_id(other)};
        x.many.resize(2);
        std::array<MovingFrameBatch<T>*, 2> many = {&x.many[0], &x.many[1]};
        if (ws) {
            r->forward(s, frame, x.root, *ws);
            r->forward(s, frame, other, x.relative, *ws);
            r->forward(s, ids, r->root(), many, *ws);
            r->forward_all(s, x.all, *ws);
            r->jacobian(s, frame, {}, x.J, *ws);
            r->jacobian(s, frame, other, x.J_relative, *ws);
        } else {
            r->forward(s, frame, x.root);
            r->forward(s, frame, other, x.relative);
            r->forward(s, ids, r->root(), many);
            r->forward_all(s, x.all);
            r->jacobian(s, frame, {}, x.J);
            r->jacobian(s, frame, other, x.J_relative);
        }
    }
    static bool same(const Results& a, const Results& b) {
        bool ok = same_bits(a.root, b.root) && same_bits(a.relative, b.relative) && same_bits(a.J, b.J) &&
                  same_bits(a.J_relative, b.J_relative) && a.many.size() == b.many.size() &&
                  a.all.size() == b.all.size();
        for (std::size_t k = 0; ok && k < a.many.size(); ++k) ok = same_bits(a.many[k], b.many[k]);
        for (std::size_t k = 0; ok && k < a.all.size(); ++k) ok = same_bits(a.all[k], b.all[k]);
        return ok;
    }
};

/// An explicit workspace gives the bits of the per-thread default, for any robot (one
/// workspace serves two robots in turn: a plan is reused only for its own model), for one
/// sample, a partial register and several blocks; warm, its calls into existing storage
/// allocate nothing (on one thread, so every block's scratch is this thread's).
TYPED_TEST(RobotTyped, AnExplicitWorkspaceGivesTheDefaultsBitsAndWarmAllocatesNothing) {
    using T = TypeParam;
    const auto branched = load_urdf<T>(kData + "/branched.urdf");
    const auto ur5 = load_urdf<T>(kData + "/ur5.urdf");
    const std::vector<Requests<T>> requests = {{&branched, "finger_r", "camera"}, {&ur5, "tool0", "forearm_link"}};
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    for (const std::size_t m : {std::size_t(1), std::size_t(37), 3 * Robot<T>::kBlock + 5}) {
        std::vector<JointStates<T>> states;
        std::vector<typename Requests<T>::Results> want(2), got(2);
        for (std::size_t k = 0; k < 2; ++k) {
            states.emplace_back(*requests[k].r, m);
            randomize(states[k], unsigned(m + k));
            requests[k].run(states[k], want[k], nullptr);
        }
        typename Robot<T>::Workspace ws;
        for (int round = 0; round < 3; ++round) {
            const std::size_t before = t_allocations;
            for (std::size_t k = 0; k < 2; ++k) {
                requests[k].run(states[k], got[k], &ws);
                EXPECT_TRUE(Requests<T>::same(got[k], want[k])) << requests[k].frame << ", M = " << m << ", round " << round;
            }
            if (round > 0) {
                EXPECT_EQ(t_allocations - before, 0u) << "M = " << m << ", round " << round;
            }
        }
        // Moved from, a workspace is empty and fills again.
        typename Robot<T>::Workspace moved = std::move(ws);
        requests[0].run(states[0], got[0], &ws);
        requests[0].run(states[0], got[1], &moved);
        EXPECT_TRUE(Requests<T>::same(got[0], want[0]));
        EXPECT_TRUE(Requests<T>::same(got[1], want[0]));
    }
}

/// Two threads, each with its own workspace, calling in turn on two robots (several blocks
/// a call, on TBB's threads too), give the bits of the default on this thread.
TYPED_TEST(RobotTyped, TwoWorkspacesOnTwoThreadsGiveTheDefaultsBits) {
    using T = TypeParam;
    const auto branched = load_urdf<T>(kData + "/branched.urdf");
    const auto ur5 = load_urdf<T>(kData + "/ur5.urdf");
    const std::vector<Requests<T>> requests = {{&branched, "finger_r", "camera"}, {&ur5, "tool0", "forearm_link"}};
    const std::size_t m = 3 * Robot<T>::kBlock + 5;
    std::vector<JointStates<T>> states;
    std::vector<typename Requests<T>::Results> want(2);
    for (std::size_t k = 0; k < 2; ++k) {
        states.emplace_back(*requests[k].r, m);
        randomize(states[k], unsigned(k + 9));
        requests[k].run(states[k], want[k], nullptr);
    }
    std::array<int, 2> differ = {0, 0};
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < 2; ++t)
        threads.emplace_back([&, t] {
            typename Robot<T>::Workspace ws;
            typename Requests<T>::Results got;
            for (int round = 0; round < 4; ++round)
                for (std::size_t k = 0; k < 2; ++k) {
                    const std::size_t q = (k + t) % 2;  // the threads in opposite orders
                    requests[q].run(states[q], got, &ws);
                    differ[t] += !Requests<T>::same(got, want[q]);
                }
        });
    for (std::thread& th : threads) th.join();
    EXPECT_EQ(differ[0], 0);
    EXPECT_EQ(differ[1], 0);
}

/// A workspace serves one call at a time: a call with a workspace that a call is using,
/// made from inside it (the first allocation of the outer call runs it: nested on its
/// thread, or on another thread while it waits), is refused with a RobotError saying so;
/// the outer call is not disturbed and the workspace serves the next call (also after a
/// call that threw).
TYPED_TEST(RobotTyped, AWorkspaceServesOneCallAtATime) {
    using T = TypeParam;
    const auto r = load_urdf<T>(kData + "/branched.urdf");
    JointStates<T> s(r, 40);
    randomize(s, 6);
    const MovingFrameBatch<T> want = r.forward(s, "finger_r", "camera");
    const JacobianBatch<T> want_J = r.jacobian(s, "finger_r", "camera");
    for (const bool jacobian : {false, true})
        for (const bool other_thread : {false, true}) {
            typename Robot<T>::Workspace ws;  // new: the outer call's plan or buffers allocate
            std::string message;
            int inner = 0;
            const std::function<void()> nested = [&] {
                const auto call = [&] {
                    MovingFrameBatch<T> x(40);
                    JacobianBatch<T> J;
                    ++inner;
                    message = error_of([&] {  // the other kind of call
                        jacobian ? r.forward(s, "finger_l", x, ws) : r.jacobian(s, "finger_l", {}, J, ws);
                    });
                };
                if (other_thread)
                    std::thread(call).join();
                else
                    call();
            };
            MovingFrameBatch<T> out(40);
            JacobianBatch<T> J(40, r.dof());
            t_on_allocation = &nested;
            if (jacobian)
                r.jacobian(s, "finger_r", "camera", J, ws);
            else
                r.forward(s, "finger_r", "camera", out, ws);
            t_on_allocation = nullptr;
            const std::string what = std::string(jacobian ? "jacobian" : "forward") + (other_thread ? ", other thread" : "");
            EXPECT_EQ(inner, 1) << what;
            EXPECT_NE(message.find("the workspace is in use by another call"), std::string::npos) << what << ": " << message;
            EXPECT_TRUE(jacobian ? same_bits(J, want_J) : same_bits(out, want)) << what;
            // Free again, also after a call that threw (states of another robot).
            const auto ur5 = load_urdf<T>(kData + "/ur5.urdf");
            const JointStates<T> foreign(ur5, 40);
            EXPECT_NE(error_of([&] { r.forward(foreign, "finger_r", "camera", out, ws); }).find("another robot"),
                      std::string::npos);
            EXPECT_NE(error_of([&] { r.jacobian(foreign, "finger_r", "camera", J, ws); }).find("another robot"),
                      std::string::npos);
            r.forward(s, "finger_r", "camera", out, ws);
            r.jacobian(s, "finger_r", "camera", J, ws);
            EXPECT_TRUE(same_bits(out, want)) << what;
            EXPECT_TRUE(same_bits(J, want_J)) << what;
        }
}

// ---------------------------------------------------------------------------------
// Floating and planar joints

/// A chain with two planar joints (normal x after a turned origin, and normal −z), a
/// prismatic and two revolute joints.
const std::string kPlanarChain = R"(<?xml version="1.0"?><robot name="planar">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/><link name="l5"/>
  <joint name="turn" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0.1 0 0.2" rpy="0 0 0.3"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="wall" type="planar"><parent link="l1"/><child link="l2"/><origin xyz="0 0.2 0.1" rpy="0.4 -0.3 0.2"/>
    <axis xyz="2 0 0"/></joint>
  <joint name="slide" type="prismatic"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0" rpy="0 0.5 0"/>
    <axis xyz="0 1 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="floor" type="planar"><parent link="l3"/><child link="l4"/><origin xyz="0 0 0.1" rpy="0.1 0 0"/>
    <axis xyz="0 0 -1"/></joint>
  <joint name="wrist" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="0.05 0.1 0" rpy="0 0 0"/>
    <axis xyz="1 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)";

/// ur5.urdf under a floating joint "base_joint" from a new root "world" (origin given).
std::string floating_ur5(const std::string& origin) {
    std::ifstream in(kData + "/ur5.urdf");
    std::ostringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    const std::size_t end = s.rfind("</robot>");
    return s.substr(0, end) + "<link name=\"world\"/><joint name=\"base_joint\" type=\"floating\"><parent link=\"world\"/>" +
           "<child link=\"base_link\"/>" + origin + "</joint></robot>";
}

/// The velocity coordinates of sample i (Jacobian order): q̇, a planar joint's ẋ, ẏ, θ̇, a
/// floating joint's ṙ and ω (parent axes) of its frame.
template <class T>
Eigen::VectorXd rates_of(const Robot<T>& r, const JointStates<T>& s, std::size_t i) {
    Eigen::VectorXd v{Eigen::Index(r.dof())};
    for (std::size_t j = 0; j < r.joint_count(); ++j) {
        const auto at = Eigen::Index(r.velocity_index(j));
        if (r.joint_type(j) == JointType::floating) {
            const MovingFrame<T> f = s.frame(j).get(i);
            v.segment<3>(at) = f.vel().template cast<double>();
            v.segment<3>(at + 3) = f.ang_vel_parent().template cast<double>();
        } else {
            for (std::size_t k = 0; k < joint_kind(r.joint_type(j)).velocities; ++k)
                v(at + Eigen::Index(k)) = double(s.qd(j, k)[i]);
        }
    }
    return v;
}

/// Central differences in double of χ_{f,(b)}'s pose along each velocity coordinate of
/// sample i: a coordinate moved by ±h, a floating joint's frame moved by ±h along (its
/// linear columns) or turned by ±h about (its angular ones) its joint frame's axes.
Eigen::Matrix<double, 6, Eigen::Dynamic> differenced_jacobian(const Robot<double>& r, const JointStates<double>& s,
                                                              std::size_t i, const std::string& f, const std::string& b) {
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, Eigen::Index(r.dof()));
    const double h = 1e-6;
    const auto pose = [&](std::size_t joint, std::size_t k, double d) {
        JointStates<double> a(r, 1);
        for (std::size_t j = 0; j < r.joint_count(); ++j) {
            if (r.joint_type(j) == JointType::floating) {
                MovingFrame<double> x = s.frame(j).get(i);
                if (j == joint) {
                    const Vec3<double> e = Vec3<double>::Unit(Eigen::Index(k % 3));
                    x = k < 3 ? MovingFrame<double>(x.pos() + d * e, x.rot())
                              : MovingFrame<double>(x.pos(), Quat<double>(Eigen::AngleAxisd(d, e)) * x.rot());
                }
                a.frame(j).set(0, x);
            } else {
                for (std::size_t c = 0; c < joint_kind(r.joint_type(j)).positions; ++c)
                    a.q(j, c)[0] = s.q(j, c)[i] + (j == joint && c == k ? d : 0);
            }
        }
        const MovingFrame<double> x = r.forward(a, f, b).get(0);
        return std::pair<Vec3<double>, Eigen::Matrix3d>(x.pos(), x.rotmat());
    };
    for (std::size_t j = 0; j < r.joint_count(); ++j)
        for (std::size_t k = 0; k < joint_kind(r.joint_type(j)).velocities; ++k) {
            const auto [pp, Rp] = pose(j, k, h);
            const auto [pm, Rm] = pose(j, k, -h);
            const Eigen::Matrix3d W = (Rp - Rm) / (2 * h) * ((Rp + Rm) / 2).transpose();
            const auto c = Eigen::Index(r.velocity_index(j) + k);
            J.col(c).head<3>() = (pp - pm) / (2 * h);
            J.col(c).tail<3>() = Vec3<double>(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2;
        }
    return J;
}

/// Planar joints (normal x after a turned origin; normal −z) among revolute and
/// prismatic ones: every link against the long-double reference (the plane's axes from
/// the rotation about z × n, accelerations by central differences), on every ISA path;
/// 3 coordinates and 3 Jacobian columns each, and the Jacobian against the reference's
/// differences, relative to the root and to a link of the chain.
TYPED_TEST(RobotTyped, PlanarJointsMatchTheLongDoubleReference) {
    using T = TypeParam;
    const Isa before = active_isa();
    const auto r = parse_urdf<T>(kPlanarChain, "planar.urdf");
    EXPECT_EQ(r.joint_names(), (std::vector<std::string>{"turn", "wall", "slide", "floor", "wrist"}));
    EXPECT_EQ(r.dof(), 9u);
    EXPECT_EQ(r.velocity_index(3), 5u);
    const double tol = std::is_same_v<T, float> ? 2e-5 : 1e-9;
    const Reference ref{r.description(), r.root_name()};
    for (const Isa isa : available_isas()) {
        set_isa(isa);
        expect_matches_reference(r, std::string("planar on ") + std::string(isa_name(isa)), 301, tol);
        JointStates<T> s(r, 37);
        randomize(s, 12);
        for (const auto& [f, b] : std::vector<std::pair<std::string, std::string>>{{"l5", "base"}, {"l5", "l2"}, {"l1", "l4"}}) {
            const JacobianBatch<T> J = r.jacobian(s, f, b);
            const auto x = r.forward(s, f, b);
            double e = 0, e_v = 0;
            for (std::size_t i = 0; i < 37; i += 4) {
                const auto want = reference_jacobian(ref, coordinate_keys(r), sample(r, s, i), f, b);
                e = std::max(e, double((J.get(i).template cast<LD>() - want).cwiseAbs().maxCoeff()));
                const Eigen::Matrix<double, 6, 1> tw = J.get(i).template cast<double>() * rates_of(r, s, i);
                const MovingFrame<T> g = x.get(i);
                e_v = std::max({e_v, (tw.head<3>() - g.vel().template cast<double>()).cwiseAbs().maxCoeff(),
                                (tw.tail<3>() - g.ang_vel_parent().template cast<double>()).cwiseAbs().maxCoeff()});
            }
            observed.note("planar Jacobian vs long-double differences " + tname<T>(), e);
            observed.note("planar J q̇ vs forward velocity " + tname<T>(), e_v);
            EXPECT_LE(e, (std::is_same_v<T, float> ? 2e-5 : 1e-8)) << isa_name(isa) << " " << f << " in " << b;
            EXPECT_LE(e_v, budget<T>(512)) << isa_name(isa) << " " << f << " in " << b;
        }
    }
    set_isa(before);
}

/// kPlanarChain under a floating joint "float" from a new root "world" (a turned origin).
std::string floating_planar_chain() {
    const std::size_t end = kPlanarChain.rfind("</robot>");
    return kPlanarChain.substr(0, end) +
           "<link name=\"world\"/><joint name=\"float\" type=\"floating\"><parent link=\"world\"/><child "
           "link=\"base\"/><origin xyz=\"0.3 -0.1 0.2\" rpy=\"-0.2 0.4 0.1\"/></joint></robot>";
}

/// A floating joint above the planar chain: every link against the long-double reference,
/// whose floating frame moves along r + ṙt + r̈t²/2 and Exp(ωt + αt²/2) R_0 (its angular
/// velocity J_l(φ) φ̇ in closed form, the accelerations of every link by central
/// differences of the velocities), on every ISA path; the Jacobian (6 + 9 columns)
/// against central differences of the reference's poses, relative to the root, to a link
/// below the floating joint, and for the root relative to a link.
TYPED_TEST(RobotTyped, FloatingAndPlanarJointsMatchTheLongDoubleReference) {
    using T = TypeParam;
    const Isa before = active_isa();
    const auto r = parse_urdf<T>(floating_planar_chain(), "floating_planar.urdf");
    ASSERT_EQ(r.joint_names()[0], "float");
    EXPECT_EQ(r.dof(), 15u);
    const double tol = std::is_same_v<T, float> ? 5e-5 : 1e-9;
    const Reference ref{r.description(), r.root_name()};
    for (const Isa isa : available_isas()) {
        set_isa(isa);
        expect_matches_reference(r, std::string("floating above planar on ") + std::string(isa_name(isa)), 301, tol);
        JointStates<T> s(r, 37);
        randomize(s, 17);
        for (const auto& [f, b] :
             std::vector<std::pair<std::string, std::string>>{{"l5", "world"}, {"l5", "l2"}, {"world", "l4"}}) {
            const JacobianBatch<T> J = r.jacobian(s, f, b);
            double e = 0;
            for (std::size_t i = 0; i < 37; i += 6) {
                const auto want = reference_jacobian(ref, coordinate_keys(r), sample(r, s, i), f, b);
                e = std::max(e, double((J.get(i).template cast<LD>() - want).cwiseAbs().maxCoeff()));
            }
            observed.note("floating Jacobian vs long-double differences " + tname<T>(), e);
            EXPECT_LE(e, (std::is_same_v<T, float> ? 5e-5 : 1e-8)) << isa_name(isa) << " " << f << " in " << b;
        }
    }
    set_isa(before);
}

/// forward_poses is forward's poses on every ISA path (bit for bit without FMA, to a few
/// roundings with it): every link at once
/// (slots, outputs read back by their children), each link alone, and every link relative
/// to a link below the top (pinned links: relative, inverse, identity); 301 samples (a
/// block, whole registers and a partial last one). It reads no rate: with every q̇, q̈
/// and a floating joint's rates NaN, the poses do not change.
TYPED_TEST(RobotTyped, ForwardPosesAreForwardsPosesOnEveryIsaPath) {
    using T = TypeParam;
    const Isa before = active_isa();
    const std::size_t m = 301;
    const std::vector<std::pair<Robot<T>, std::string>> robots = {
        {load_urdf<T>(kData + "/branched.urdf"), "palm"},
        {parse_urdf<T>(floating_planar_chain(), "floating_planar.urdf"), "l3"}};
    for (const auto& [r, below] : robots) {
        JointStates<T> s(r, m);
        randomize(s, 29);
        JointStates<T> poses_only = s;
        const T nan = std::numeric_limits<T>::quiet_NaN();
        for (std::size_t j = 0; j < s.joint_count(); ++j) {
            if (s.type(j) == JointType::floating) {
                for (std::size_t k = detail::layout::vel; k < 21; ++k)
                    if (k < detail::layout::rot || k >= detail::layout::rot + 4) std::fill_n(poses_only.array(j, k), m, nan);
                continue;
            }
            for (std::size_t k = 0; k < joint_kind(s.type(j)).positions; ++k)
                for (auto* a : {poses_only.array(j, 3 * k + 1), poses_only.array(j, 3 * k + 2)}) std::fill_n(a, m, nan);
        }
        std::vector<FrameId> ids(r.frame_count());
        for (FrameId n = 0; n < r.frame_count(); ++n) ids[n] = n;
        for (const Isa isa : available_isas()) {
            set_isa(isa);
            const std::string at = r.name() + " on " + std::string(isa_name(isa));
            for (const FrameId base : {r.root(), r.frame_id(below)}) {
                std::vector<MovingFrameBatch<T>> moving(ids.size());
                std::vector<FrameBatch<T>> poses(ids.size());
                std::vector<MovingFrameBatch<T>*> mp;
                std::vector<FrameBatch<T>*> pp;
                for (std::size_t k = 0; k < ids.size(); ++k) mp.push_back(&moving[k]), pp.push_back(&poses[k]);
                r.forward(s, ids, base, mp);
                r.forward_poses(poses_only, ids, base, pp);
                // Bit for bit where the backend has no fused multiply-add; where it has one, the
                // compiler may fuse a*b+c differently in the two sweeps (GCC does on aarch64):
                // within a few roundings (a NaN read from a rate still fails).
                const bool fused = isa == Isa::avx2 || isa == Isa::avx512 || isa == Isa::neon;
                const T tol = fused ? T(64) * std::numeric_limits<T>::epsilon() : T(0);
                const auto same = [tol](const T* a, const T* b, std::size_t count) {
                    for (std::size_t i = 0; i < count; ++i)
                        if (tol == T(0) ? !(a[i] == b[i]) : !(std::abs(a[i] - b[i]) <= tol * (1 + std::abs(b[i]))))
                            return false;
                    return true;
                };
                for (FrameId n = 0; n < r.frame_count(); ++n) {
                    const FrameBatch<T> alone = r.forward_poses(poses_only, r.frame_name(n), r.frame_name(base));
                    const MovingFrameBatch<T> alone_moving = r.forward(s, r.frame_name(n), r.frame_name(base));
                    for (std::size_t c = 0; c < 7; ++c) {
                        ASSERT_EQ(poses[n].size(), m);
                        EXPECT_TRUE(same(poses[n].component(c), moving[n].component(c), m))
                            << at << ": " << r.frame_name(n) << " in " << r.frame_name(base) << " component " << c;
                        EXPECT_TRUE(same(alone.component(c), alone_moving.component(c), m))
                            << at << ": " << r.frame_name(n) << " alone in " << r.frame_name(base) << " component " << c;
                    }
                }
            }
        }
    }
    set_isa(before);
}

/// The plane of a planar joint (docs/robots.md): normal z gives x, y; normal x gives
/// u = (0, 0, −1), v = (0, 1, 0) (z turned onto x about y); normal −z gives x, −y.
TEST(Robot, ThePlaneOfAPlanarJoint) {
    const auto plane = [](const std::string& axis) {
        const auto r = parse_urdf<double>(
            "<robot name=\"p\"><link name=\"a\"/><link name=\"b\"/><joint name=\"p\" type=\"planar\"><parent "
            "link=\"a\"/><child link=\"b\"/><axis xyz=\"" + axis + "\"/></joint></robot>");
        JointStates<double> s(r, 1);
        s.q("p", 0)[0] = 1;  // x
        const Vec3<double> u = r.forward(s, "b").get(0).pos();
        s.q("p", 0)[0] = 0, s.q("p", 1)[0] = 1;  // y
        const Vec3<double> v = r.forward(s, "b").get(0).pos();
        return std::pair(u, v);
    };
    const auto near = [](const Vec3<double>& a, const Vec3<double>& b) { return (a - b).norm() < 1e-15; };
    auto [u, v] = plane("0 0 1");
    EXPECT_TRUE(near(u, Vec3<double>::UnitX()) && near(v, Vec3<double>::UnitY())) << u.transpose() << " " << v.transpose();
    std::tie(u, v) = plane("3 0 0");
    EXPECT_TRUE(near(u, -Vec3<double>::UnitZ()) && near(v, Vec3<double>::UnitY())) << u.transpose() << " " << v.transpose();
    std::tie(u, v) = plane("0 0 -1");
    EXPECT_TRUE(near(u, Vec3<double>::UnitX()) && near(v, -Vec3<double>::UnitY())) << u.transpose() << " " << v.transpose();
}

/// A floating joint under the UR5's base_link: every link is the arm's own χ_{link,(base_link)}
/// composed by the scalar algebra with the joint's frame and origin, F >> o (a hand
/// composition), with and without an origin, on every ISA path; its state is a frame view
/// that forward reads and a batch can be assigned to; the Jacobian has 6 + 6 columns, maps
/// the rates to forward's velocities, and matches central differences of the pose.
TYPED_TEST(RobotTyped, AFloatingJointIsItsFrameComposedWithTheRestByTheScalarAlgebra) {
    using T = TypeParam;
    const Isa before = active_isa();
    const auto arm = load_urdf<T>(kData + "/ur5.urdf");
    for (const std::string& origin : {std::string(), std::string("<origin xyz=\"0.1 -0.2 0.3\" rpy=\"0.3 -0.2 0.5\"/>")}) {
        const auto r = parse_urdf<T>(floating_ur5(origin), "floating_ur5.urdf");
        ASSERT_EQ(r.joint_names()[0], "base_joint");
        EXPECT_EQ(r.joint_type(0), JointType::floating);
        EXPECT_EQ(r.dof(), 12u);
        EXPECT_EQ(r.root_name(), "world");
        const std::size_t m = 45;
        JointStates<T> s(r, m), sa(arm, m);
        randomize(s, 31);
        for (std::size_t j = 0; j < arm.joint_count(); ++j) {
            const std::size_t k = r.joint_index(arm.joint_names()[j]);
            std::copy_n(s.q(k).begin(), m, sa.q(j).begin());
            std::copy_n(s.qd(k).begin(), m, sa.qd(j).begin());
            std::copy_n(s.qdd(k).begin(), m, sa.qdd(j).begin());
        }
        Frame<T> o;
        for (const JointDescription& j : r.description().joints)
            if (j.name == "base_joint") o = j.origin.template cast<T>();
        const double tol = std::is_same_v<T, float> ? 5e-5 : 1e-12;
        for (const Isa isa : available_isas()) {
            set_isa(isa);
            for (const char* link : {"base_link", "shoulder_link", "tool0"}) {
                const auto got = r.forward(s, link);
                const auto own = arm.forward(sa, link);
                for (std::size_t i = 0; i < m; ++i) {
                    const MovingFrame<T> want = own.get(i) >> (s.frame("base_joint").get(i) >> o);
                    const MovingFrame<T> g = got.get(i);
                    const auto err = [](const Vec3<T>& a, const Vec3<T>& b) {
                        return double((a - b).norm()) / std::max(1.0, double(b.norm()));
                    };
                    const double e = std::max({err(g.pos(), want.pos()), double((g.rotmat() - want.rotmat()).norm()),
                                               err(g.vel(), want.vel()), err(g.ang_vel_parent(), want.ang_vel_parent()),
                                               err(g.acc(), want.acc()), err(g.ang_acc_parent(), want.ang_acc_parent())});
                    observed.note("floating base vs hand composition " + tname<T>(), e);
                    EXPECT_LE(e, tol) << isa_name(isa) << " " << link << " sample " << i;
                }
            }
            const JacobianBatch<T> J = r.jacobian(s, "tool0");
            const auto x = r.forward(s, "tool0");
            for (std::size_t i = 0; i < m; i += 5) {
                const Eigen::Matrix<double, 6, 1> tw = J.get(i).template cast<double>() * rates_of(r, s, i);
                const MovingFrame<T> g = x.get(i);
                const double e = std::max((tw.head<3>() - g.vel().template cast<double>()).cwiseAbs().maxCoeff(),
                                          (tw.tail<3>() - g.ang_vel_parent().template cast<double>()).cwiseAbs().maxCoeff());
                observed.note("floating J q̇ vs forward velocity " + tname<T>(), e);
                EXPECT_LE(e, budget<T>(1024)) << isa_name(isa) << " sample " << i;
            }
        }
        set_isa(before);
        if constexpr (std::is_same_v<T, double>) {
            for (const auto& [f, b] : std::vector<std::pair<std::string, std::string>>{
                     {"tool0", "world"}, {"tool0", "forearm_link"}, {"world", "wrist_2_link"}}) {
                const JacobianBatch<T> J = r.jacobian(s, f, b);
                double e = 0;
                for (std::size_t i = 0; i < m; i += 11)
                    e = std::max(e, (J.get(i) - differenced_jacobian(r, s, i, f, b)).cwiseAbs().maxCoeff());
                observed.note("floating Jacobian vs central differences double", e);
                EXPECT_LE(e, 1e-8) << f << " in " << b;
            }
        }
        // The state is a writable view: a batch assigned to it is what forward reads.
        MovingFrameBatch<T> moved(m);
        for (std::size_t i = 0; i < m; ++i)
            moved.set(i, MovingFrame<T>(Vec3<T>(T(i), 0, 0), Quat<T>::Identity(), Vec3<T>(0, 1, 0)));
        s.frame("base_joint") = moved;
        const auto base = r.forward(s, "base_link");
        EXPECT_EQ(base.get(7).pos().x(), (o.pos() + o.rotmat() * Vec3<T>(7, 0, 0)).x());
    }
}

// ---------------------------------------------------------------------------------
// Bad models and requests

std::string urdf_with(const std::string& body) {
    return "<?xml version=\"1.0\"?><robot name=\"bad\">" + body + "</robot>";
}
std::string link(const std::string& n) { return "<link name=\"" + n + "\"/>"; }
std::string joint(const std::string& n, const std::string& type, const std::string& p, const std::string& c,
                  const std::string& extra = "") {
    return "<joint name=\"" + n + "\" type=\"" + type + "\"><parent link=\"" + p + "\"/><child link=\"" + c +
           "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>" + extra +
           "</joint>";
}

/// A mimic of a mimic composes: θ3 = 3·(2·θ1 + 0.1) + 0.2, driving a prismatic joint after
/// a continuous one, listed before its masters; every link against the reference.
TYPED_TEST(RobotTyped, AMimicOfAMimicComposesMultipliersAndOffsets) {
    using T = TypeParam;
    const auto r = parse_urdf<T>(
        urdf_with(joint("j3", "prismatic", "c", "d",
                        "<origin xyz='0.1 0 0.2' rpy='0.3 0 0'/><mimic joint='j2' multiplier='3' offset='0.2'/>") +
                  joint("j2", "continuous", "b", "c",
                        "<origin xyz='0 0.3 0' rpy='0 0.4 0'/><mimic joint='j1' multiplier='2' offset='0.1'/>") +
                  joint("j1", "continuous", "a", "b", "<origin xyz='0 0 0.5'/>") + link("d") + link("c") + link("b") +
                  link("a")),
        "mimics.urdf");
    ASSERT_EQ(r.joint_names(), std::vector<std::string>{"j1"});
    const auto& e = r.edge(r.frame_id("d"));
    EXPECT_EQ(double(e.multiplier), 6.0);
    EXPECT_NEAR(double(e.offset), 3 * 0.1 + 0.2, 1e-7);
    expect_matches_reference(r, "mimic of a mimic", 300, std::is_same_v<T, float> ? 2e-5 : 1e-9);
}

TEST(RobotErrors, MultiDofJointsRefuseMimicsAndSingleCoordinateAccess) {
    const std::string two = link("a") + link("b") + link("c");
    EXPECT_CONTAINS(error_of([&] {
                        parse_urdf<double>(urdf_with(two + joint("free", "floating", "a", "b") +
                                                     joint("m", "revolute", "b", "c", "<mimic joint=\"free\"/>")),
                                           "f.urdf");
                    }),
                    "f.urdf: mimic joint 'm' follows floating joint 'free' (a mimic follows a joint of one coordinate)");
    EXPECT_CONTAINS(error_of([&] {
                        parse_urdf<double>(urdf_with(two + joint("j", "revolute", "a", "b") +
                                                     joint("flat", "planar", "b", "c", "<mimic joint=\"j\"/>")));
                    }),
                    "planar joint 'flat' cannot mimic 'j'");
    const auto r = parse_urdf<double>(urdf_with(two + joint("free", "floating", "a", "b") + joint("flat", "planar", "b", "c")),
                                      "m.urdf");
    JointStates<double> s(r, 2);
    EXPECT_EQ(error_of([&] { (void)s.q("free"); }),
              "m.urdf: joint 'free' is floating: its state is a moving frame, JointStates::frame(\"free\")");
    EXPECT_EQ(error_of([&] { (void)s.q("flat"); }),
              "m.urdf: joint 'flat' is planar: it has 3 coordinates (x, y, theta): q(joint, k) with k = 0, 1, 2");
    EXPECT_EQ(error_of([&] { (void)s.q("flat", 3); }), "m.urdf: joint 'flat' (planar) has 3 coordinates, not 4");
    EXPECT_EQ(error_of([&] { (void)s.frame("flat"); }),
              "m.urdf: joint 'flat' is planar: only a floating joint's state is a frame");
    EXPECT_EQ(error_of([] { (void)Robot<double>::from_dh({{0, 0, 0, 0, JointType::planar}}, DhConvention::standard); }),
              "dh: DH row 1: a DH row is revolute, prismatic or fixed, not planar");
}

TEST(RobotErrors, StructureErrorsNameWhatIsWrong) {
    // Two roots.
    EXPECT_CONTAINS(error_of([] { parse_urdf<double>(urdf_with(link("a") + link("b") + link("c") + joint("j", "fixed", "a", "b")), "two.urdf"); }),
                    "two.urdf: the URDF does not parse");
    RobotDescription d;
    d.name = "r";
    d.source = "by hand";
    d.links = {"a", "b", "c"};
    d.joints = {{"j", JointType::fixed, "a", "b", {}, Vec3<double>::UnitZ(), {}, "", 1, 0}};
    EXPECT_CONTAINS(error_of([&] { Robot<double> r(d); }), "by hand: two roots: links 'a' and 'c'");
    // A cycle beside a proper root (urdfdom accepts it: a link with two parents).
    d.links = {"base", "a", "b"};
    d.joints = {{"j0", JointType::fixed, "base", "a", {}, Vec3<double>::UnitZ(), {}, "", 1, 0},
                {"j1", JointType::revolute, "a", "b", {}, Vec3<double>::UnitZ(), {}, "", 1, 0},
                {"j2", JointType::revolute, "b", "a", {}, Vec3<double>::UnitZ(), {}, "", 1, 0}};
    EXPECT_CONTAINS(error_of([&] { Robot<double> r(d); }), "joint 'j2'");
    d.joints = {{"j1", JointType::revolute, "a", "b", {}, Vec3<double>::UnitZ(), {}, "", 1, 0},
                {"j2", JointType::revolute, "b", "a", {}, Vec3<double>::UnitZ(), {}, "", 1, 0}};
    EXPECT_CONTAINS(error_of([&] { Robot<double> r(d); }), "closes a cycle");
    // Unknown links, zero axis, unknown master, fixed master, mimic cycle.
    d.joints = {{"j1", JointType::revolute, "base", "nowhere", {}, Vec3<double>::UnitZ(), {}, "", 1, 0}};
    EXPECT_CONTAINS(error_of([&] { Robot<double> r(d); }), "joint 'j1' names child link 'nowhere', which is not in the model");
    d.joints = {{"j1", JointType::revolute, "base", "a", {}, Vec3<double>::Zero(), {}, "", 1, 0},
                {"j2", JointType::revolute, "a", "b", {}, Vec3<double>::UnitZ(), {}, "", 1, 0}};
    EXPECT_CONTAINS(error_of([&] { Robot<double> r(d); }), "joint 'j1': its axis (0.000000, 0.000000, 0.000000) is zero");
    d.joints[0].axis = Vec3<double>(0, 0, 1e300);
    d.joints[1].mimic = "ghost";
    EXPECT_CONTAINS(error_of([&] { Robot<double> r(d); }), "mimic joint 'j2' follows joint 'ghost', which is not in the model");
    d.joints[1].mimic = "j2";
    EXPECT_CONTAINS(error_of([&] { Robot<double> r(d); }), "mimic joint 'j2': its masters form a cycle");
    d.joints[0].type = JointType::fixed;
    d.joints[1].mimic = "j1";
    EXPECT_CONTAINS(error_of([&] { Robot<double> r(d); }), "mimic joint 'j2' follows fixed joint 'j1'");
    d.joints[1].mimic.clear();
    d.joints[1].multiplier = std::nan("");
    EXPECT_NO_THROW({ Robot<double> r(d); });  // (the multiplier of a joint that mimics nothing is unused)
}

/// Values finite in the description but not in T (or once composed) are refused when the
/// robot is built, never turned into infinite frames.
TEST(RobotErrors, OriginsAndMimicFactorsBeyondTheScalarTypeAreRefused) {
    const std::string far = urdf_with(link("a") + link("b") + link("c") +
                                      joint("j1", "revolute", "a", "b", "<origin xyz=\"1e39 0 0\"/>") +
                                      joint("j2", "fixed", "b", "c", "<origin xyz=\"0 -1e39 0\"/>"));
    EXPECT_CONTAINS(error_of([&] { parse_urdf<float>(far, "far.urdf"); }),
                    "far.urdf: joint 'j1': its origin overflows a float");
    const auto in_double = parse_urdf<double>(far);
    EXPECT_TRUE(in_double.forward(JointStates<double>(in_double, 1), "c").get(0).pos() == Vec3<double>(1e39, -1e39, 0));
    const std::string fixed =
        urdf_with(link("a") + link("b") + joint("f", "fixed", "a", "b", "<origin xyz=\"0 0 3e38\"/>"));
    EXPECT_NO_THROW(parse_urdf<float>(fixed));
    // Three mimics, each ×1e120: the composed multiplier 1e360 overflows a double.
    const std::string m = " multiplier=\"1e120\"/>";
    const std::string mimics = urdf_with(link("a") + link("b") + link("c") + link("d") + link("e") +
                                         joint("j1", "revolute", "a", "b") +
                                         joint("j2", "revolute", "b", "c", "<mimic joint=\"j1\"" + m) +
                                         joint("j3", "revolute", "c", "d", "<mimic joint=\"j2\"" + m) +
                                         joint("j4", "prismatic", "d", "e", "<mimic joint=\"j3\"" + m));
    EXPECT_CONTAINS(error_of([&] { parse_urdf<double>(mimics, "m.urdf"); }),
                    "m.urdf: mimic joint 'j4': its multiplier and offset, composed along its masters, overflow a "
                    "double");
    EXPECT_CONTAINS(error_of([&] { parse_urdf<float>(mimics, "m.urdf"); }),
                    "mimic joint 'j2': its multiplier and offset");
}

/// f() on a thread of its own with `stack` bytes of stack (a crash, not a failure, if
/// the stack overflows).
template <class F>
void on_small_stack(std::size_t stack, F f) {
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    ASSERT_EQ(pthread_attr_setstacksize(&attr, stack), 0);
    pthread_t thread;
    const auto body = [](void* job) -> void* {
        (*static_cast<F*>(job))();
        return nullptr;
    };
    ASSERT_EQ(pthread_create(&thread, &attr, body, &f), 0);
    pthread_join(thread, nullptr);
    pthread_attr_destroy(&attr);
}

/// Whether to include the slowest cases (TFRAME_TEST_LARGE=0 skips them, as under the
/// sanitizers in CI).
bool large_sizes() {
    const char* env = std::getenv("TFRAME_TEST_LARGE");
    return env == nullptr || std::string(env) != "0";
}

std::string repeat(const std::string& s, std::size_t n) {
    std::string out;
    out.reserve(s.size() * n);
    for (std::size_t i = 0; i < n; ++i) out += s;
    return out;
}
std::size_t count_of(const std::string& text, char c) { return std::size_t(std::count(text.begin(), text.end(), c)); }
std::string numbered(const char* prefix, std::size_t i) {  // (no `"l" + …`: GCC 12's -Wrestrict misfires)
    std::string s = prefix;
    return s.append(std::to_string(i));
}

/// What parse_urdf<double>(text, source) does on a thread of 512 KiB of stack: "" and
/// the robot's link count when it parses, else the RobotError's message.
struct SmallStackParse {
    std::string error;
    std::size_t links = 0, joints = 0;
};
SmallStackParse parse_on_512_kib(const std::string& text, const std::string& source = "<urdf>") {
    SmallStackParse r;
    on_small_stack(std::size_t(512) << 10, [&] {
        try {
            const auto robot = parse_urdf<double>(text, source);
            r.links = robot.frame_count();
            r.joints = robot.description().joints.size();
        } catch (const RobotError& e) {
            r.error = e.message();
        }
    });
    return r;
}

/// A chain l0 - l1 - … - ln of fixed joints in the fewest '<' bytes (5 a joint with its
/// child link), `ws` between a joint's name and its attributes, `extra` links after it.
std::string fixed_chain(std::size_t n, const std::string& ws = " ", const std::string& extra = "") {
    std::string text = "<robot name=\"r\"><link name=\"l0\"/>" + extra;
    for (std::size_t i = 0; i < n; ++i)
        text += "<link name=\"" + numbered("l", i + 1) + "\"/><joint" + ws + "name=\"" + numbered("j", i) + "\"" + ws +
                "type=\"fixed\"" + ws + "><parent" + ws + "link=\"" + numbered("l", i) + "\"/><child" + ws + "link=\"" +
                numbered("l", i + 1) + "\"" + ws + "/></joint" + ws + ">";
    return text + "</robot>";
}

std::string too_many_tags(std::size_t n, const std::string& source = "<urdf>") {
    return source + ": the URDF has " + std::to_string(n) +
           " '<' bytes, more than tframe's limit of 16384 (XML tags: TinyXML's time and stack grow with their nesting)";
}

// What urdfdom is given is bounded by counting bytes, never by reading the XML
// (src/robot/urdf.cpp): at most 16384 '<' (every tag starts at one, so no element nests
// deeper and no robot has more joints), 32768 '=' (every attribute has one), 16 MiB;
// and all of urdfdom's work runs on a thread of its own 16 MiB stack. Whatever TinyXML
// makes of a declaration, a comment or a whitespace byte, the bounds hold; every test
// here runs on a thread of 512 KiB.

/// Issue 23's reproducers: a declaration whose quoted value holds '>' and "<!--" before
/// 10⁵ open tags (a pre-scan that ended it at the first '>' let them through to the
/// parser, which overflowed the stack), as <?xml and <?XML; 2·10⁵ joints written
/// `<joint\f`; a refused (two roots) chain as long as the bound allows.
TEST(UrdfBounds, TheReproducersOfIssue23EndInAnErrorOnA512KiBThread) {
    const std::string deep = "<robot name=\"r\">" + repeat("<a>", 100000);
    for (const char* prolog : {"<?xml version=\">\" <!-- ?>", "<?XML version=\">\" <!-- ?>"})
        EXPECT_EQ(parse_on_512_kib(prolog + deep, "x1.urdf").error, too_many_tags(100003, "x1.urdf")) << prolog;
    for (const char* ws : {"\f", "\v"}) {
        std::string joints = "<robot name=\"r\"><link name=\"l0\"/>";
        for (std::size_t i = 0; i < 200000; ++i)
            joints += std::string("<joint") + ws + "name='" + std::to_string(i) + "' type='fixed'><parent link='l0'/>" +
                      "<child link='" + std::to_string(i + 1) + "'/></joint>";
        EXPECT_EQ(parse_on_512_kib(joints + "</robot>", "ff.urdf").error, too_many_tags(800003, "ff.urdf"));
    }
    // Two roots: urdfdom frees the chain it built recursively (64 bytes a link).
    const std::string two_roots = fixed_chain(3276, " ", "<link name=\"other\"/>");
    ASSERT_EQ(count_of(two_roots, '<'), 16384u);
    EXPECT_CONTAINS(parse_on_512_kib(two_roots, "two.urdf").error, "two.urdf: the URDF does not parse");
    const SmallStackParse one_root = parse_on_512_kib(fixed_chain(3276));
    EXPECT_EQ(one_root.error, "");
    EXPECT_EQ(one_root.links, 3277u);
}

/// Nesting to the bound: 16384 '<' in all, 16383 levels open (TinyXML's error) or 8190
/// levels closed (parses); one '<' more is refused before TinyXML runs.
TEST(UrdfBounds, NestingAsDeepAsTheBoundAllowsEndsInAResultOnA512KiBThread) {
    const std::string head = "<robot name=\"r\"><link name=\"a\"/>";
    const std::string open = head + repeat("<a>", 16382);
    ASSERT_EQ(count_of(open, '<'), 16384u);
    EXPECT_CONTAINS(parse_on_512_kib(open, "deep.urdf").error, "deep.urdf: the URDF does not parse");
    const std::string closed = head + repeat("<a x='1'>", 8190) + repeat("</a>", 8190) + "</robot>";
    ASSERT_EQ(count_of(closed, '<'), 16383u);
    const SmallStackParse c = parse_on_512_kib(closed);
    EXPECT_EQ(c.error, "");
    EXPECT_EQ(c.links, 1u);
    EXPECT_EQ(parse_on_512_kib(open + "<a>", "deep.urdf").error, too_many_tags(16385, "deep.urdf"));
    // Every kind of tag counts, whatever it holds: comments, CDATA, declarations, DOCTYPE
    // subsets, quoted values with '<' and '>' in them.
    for (const std::string piece : {"<!-- <a> -->", "<![CDATA[<a>]]>", "<?x <a> ?>", "<!DOCTYPE r [<!ELEMENT r ANY>]>",
                                     "<a v=\"<a>\" w='>'/>", "<?xml version='>'?>"}) {
        const std::string body = head + repeat(piece, 16384 / count_of(piece, '<'));
        EXPECT_EQ(parse_on_512_kib(body + "</robot>").error, too_many_tags(count_of(body, '<') + 1)) << piece;
        // Far below the bound, each is TinyXML's to judge: an error or a robot, no crash.
        const SmallStackParse few = parse_on_512_kib(head + repeat(piece, 100) + "</robot>");
        EXPECT_TRUE(few.error.empty() || few.error.starts_with("<urdf>: the URDF does not parse")) << few.error;
    }
    // What is not an element does not nest: 300 "<a>" in a comment, CDATA or a quoted value.
    const std::string text = repeat("<a>", 300);
    EXPECT_EQ(parse_on_512_kib(head + "<!-- " + text + " --></robot>").error, "");
    EXPECT_EQ(parse_on_512_kib(head + "<gazebo><![CDATA[" + text + "]]></gazebo></robot>").error, "");
    EXPECT_EQ(parse_on_512_kib(head + "<gazebo note=\"" + text + " > \"/></robot>").error, "");
}

/// A joint is what TinyXML and urdfdom take for one, whatever byte of white space
/// follows its name (C's isspace: space, \t, \n, \r, \f, \v): the bound on '<' holds for
/// all of them alike, and a chain as long as it allows parses on a small stack.
TEST(UrdfBounds, JointsWrittenWithAnyWhiteSpaceAreJointsWithinTheSameBound) {
    for (const char* ws : {" ", "\t", "\n", "\r", "\f", "\v", "\r\n \f\v\t"}) {
        const std::string chain = fixed_chain(3000, ws);
        const SmallStackParse r = parse_on_512_kib(chain);
        EXPECT_EQ(r.error, "") << int(ws[0]);
        EXPECT_EQ(r.joints, 3000u) << int(ws[0]);
        EXPECT_EQ(r.links, 3001u) << int(ws[0]);
        const std::string longer = fixed_chain(3277, ws);
        EXPECT_EQ(parse_on_512_kib(longer).error, too_many_tags(count_of(longer, '<'))) << int(ws[0]);
    }
}

/// Attributes ('=' bytes, at most 32768: TinyXML checks each new one against the
/// element's others) and the size (16 MiB, of a text or a file).
TEST(UrdfBounds, AttributesAndSizeAreBounded) {
    const auto attributes = [](std::size_t n) {  // n '=' in all, n - 2 of them in one element
        std::string s = "<robot name=\"r\"><link name=\"a\"/><gazebo";
        for (std::size_t i = 2; i < n; ++i) s += numbered(" a", i) + "=''";
        return s + "/></robot>";
    };
    EXPECT_EQ(parse_on_512_kib(attributes(32769), "a.urdf").error,
              "a.urdf: the URDF has 32769 '=' bytes, more than tframe's limit of 32768 (XML attributes: TinyXML's "
              "time grows with the square of an element's attributes)");
    if (large_sizes()) {
        EXPECT_EQ(parse_on_512_kib(attributes(32768)).error, "");  // 4 s: TinyXML's worst
    }
    const std::string robot = "<robot name=\"r\"><link name=\"a\"/></robot>";
    const std::string at_limit = robot + std::string((std::size_t(16) << 20) - robot.size(), '\n');
    EXPECT_EQ(parse_on_512_kib(at_limit).links, 1u);
    EXPECT_EQ(parse_on_512_kib(at_limit + " ", "big.urdf").error,
              "big.urdf: the URDF has 16777217 bytes, more than tframe's limit of 16 MiB");
    const std::string path = ::testing::TempDir() + "tframe_big_" + std::to_string(::getpid()) + ".urdf";
    std::ofstream(path, std::ios::binary) << at_limit << ' ';
    EXPECT_EQ(error_of([&] { (void)load_urdf<double>(path); }),
              path + ": the URDF file is larger than tframe's limit of 16 MiB");
    std::ofstream(path, std::ios::binary) << at_limit;
    EXPECT_EQ(load_urdf<double>(path).frame_count(), 1u);
    std::remove(path.c_str());
}

/// urdfdom's links own their children, so freeing its model of a chain recursed once per
/// link; tframe frees them flat, and on its own thread: a chain as long as the bound on
/// '<' allows needs nothing of the caller's stack, accepted or refused.
TEST(RobotErrors, LongChainsNeedNoStack) {
    std::string chain;
    const std::size_t n = 2000;  // 7 '<' a joint with its link (joint() has an axis and limits)
    for (std::size_t i = 0; i <= n; ++i) chain += link(numbered("l", i));
    for (std::size_t i = 0; i + 1 < n; ++i)
        chain += joint(numbered("j", i), i % 100 ? "fixed" : "continuous", numbered("l", i), numbered("l", i + 1));
    const SmallStackParse ok =
        parse_on_512_kib(urdf_with(chain + joint("last", "fixed", numbered("l", n - 1), numbered("l", n))));
    EXPECT_EQ(ok.error, "");
    EXPECT_EQ(ok.links, n + 1);
    EXPECT_CONTAINS(parse_on_512_kib(urdf_with(chain + link("other") +
                                               joint("last", "fixed", numbered("l", n - 1), numbered("l", n))))
                        .error,
                    "<urdf>: the URDF does not parse: Failed to find root link: Two root links found");
}

TEST(RobotErrors, FilesAndTextThatDoNotParse) {
    EXPECT_CONTAINS(error_of([] { load_urdf<double>("/nonexistent/robot.urdf"); }),
                    "/nonexistent/robot.urdf: cannot open the URDF file");
    EXPECT_CONTAINS(error_of([] { parse_urdf<float>("<robot", "broken.urdf"); }), "broken.urdf: the URDF does not parse");
    EXPECT_CONTAINS(error_of([] { parse_urdf<float>(urdf_with(link("a") + joint("j", "revolute", "a", "zz")), "x.urdf"); }),
                    "x.urdf: the URDF does not parse");
}

TEST(RobotErrors, UnknownFramesJointsAndForeignStates) {
    const auto r = load_urdf<double>(kData + "/ur5.urdf");
    const auto p = load_urdf<double>(kData + "/panda.urdf");
    JointStates<double> s(r, 4);
    EXPECT_CONTAINS(error_of([&] { (void)r.forward(s, "tool9"); }), "no link 'tool9' in the robot 'ur5'");
    EXPECT_CONTAINS(error_of([&] { (void)r.forward(s, "tool0", "moon"); }), "no link 'moon'");
    EXPECT_CONTAINS(error_of([&] { (void)s.q("knee_joint"); }), "no moving joint 'knee_joint'");
    EXPECT_CONTAINS(error_of([&] { (void)s.q("wrist_3_tool0"); }), "joint 'wrist_3_tool0' is fixed: it has no column");
    EXPECT_FALSE(r.without_column("elbow_joint"));
    EXPECT_TRUE(r.without_column("wrist_3_tool0") && r.without_column("wrist_3_tool0")->fixed);
    EXPECT_CONTAINS(error_of([&] { (void)p.forward(s, "panda_link8"); }), "joint states of another robot");
    EXPECT_THROW((void)s.q(6), std::out_of_range);
    // 3 × 6 joints × M values overflow a size_t: refused, never a wrapped-around buffer.
    const std::size_t huge = std::numeric_limits<std::size_t>::max() / 16;
    EXPECT_CONTAINS(error_of([&] { (void)JointStates<double>(r, huge); }), "samples of 6 joints are more values than memory");
}

TEST(RobotErrors, NonFiniteJointValuesGiveNonFiniteResultsOnlyWhereTheyAct) {
    const auto r = load_urdf<double>(kData + "/ur5.urdf");
    JointStates<double> s(r, 3);
    s.q("elbow_joint")[1] = std::nan("");
    const auto all = r.forward_all(s);
    EXPECT_TRUE(std::isnan(all[r.frame_id("tool0")].get(1).pos().x()));
    EXPECT_TRUE(all[r.frame_id("tool0")].get(0).pos().allFinite());
    EXPECT_TRUE(all[r.frame_id("upper_arm_link")].get(1).pos().allFinite());
}

}  // namespace
}  // namespace tframe::test
