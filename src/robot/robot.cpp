// src/robot/robot.cpp - Robot<T>: the model (checks, joint order, mimics), DH tables,
// and the evaluation of frames over M samples with the batch engine.
//
// Evaluation. A request (frames relative to a base) becomes a Plan: the links on the
// paths from the frames and the base up to their lowest common ancestor `top`, depth
// first, each written to an output, to a pinned scratch batch or nowhere. The samples
// are cut into blocks of kBlock (fixed, so no result depends on the thread count; the
// last block takes the remainder); for each block, one sweep (src/robot/sweep.hpp)
// takes every register of samples through every link c with parent p:
//
//   X_c = [tip >>] J_c >> X_p          (X_top = identity: X_c = [tip >>] J_c)
//
// J_c the joint's frame (or the fixed frame of a fixed joint), X_p in registers, read
// back from p's output or kept in a slot, every >> the batch chains' composition in
// rates form (compose() of
// detail/kinematics.hpp). Frames relative to a base other than top are then the batch
// engine's X_f << X_base on the pinned blocks. Blocks run on TBB's threads, each with its
// thread's block scratch; the steps and plans are the call's workspace's
// (Robot::Workspace: the per-call state, apart from the model; the calls without one take
// a per-thread default).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory_resource>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <type_traits>
#include <unordered_set>

#include "src/backend.hpp"
#include "src/robot/sweep.hpp"
#include "src/thread_held.hpp"
#include "tframe/detail/kinematics.hpp"
#include "tframe/robot.hpp"

namespace tframe {

namespace detail {
std::size_t JointIndex::index(std::string_view name) const {
    for (std::size_t j = 0; j < names.size(); ++j)
        if (names[j] == name) return j;
    const std::string where = source.empty() ? std::string() : source + ": ";
    if (std::find(mimics.begin(), mimics.end(), name) != mimics.end())
        throw RobotError(where + "joint '" + std::string(name) +
                         "' is a mimic joint: its value follows its master's, it has no column of its own");
    if (std::find(fixed.begin(), fixed.end(), name) != fixed.end())
        throw RobotError(where + "joint '" + std::string(name) + "' is fixed: it has no column");
    throw RobotError(where + "no moving joint '" + std::string(name) + "' in the robot");
}
}  // namespace detail

template <class T>
void JointStates<T>::fail(std::size_t j, std::size_t k, bool by_coordinate) const {
    (void)by_coordinate;  // (check() tells the cases apart; the messages say what the joint has)
    if (j >= joint_count())
        throw std::out_of_range("tframe::JointStates: joint index " + std::to_string(j) + " out of range for " +
                                std::to_string(joint_count()) + " joints");
    const JointKind& kind = joint_kind(index_->types[j]);
    const std::string where = index_->source.empty() ? std::string() : index_->source + ": ";
    const std::string name = "joint '" + index_->names[j] + "'";
    if (kind.type == JointType::floating)
        throw RobotError(where + name + " is floating: its state is a moving frame, JointStates::frame(\"" +
                         index_->names[j] + "\")");
    if (k >= kind.positions)
        throw RobotError(where + name + " (" + std::string(kind.name) + ") has " + std::to_string(kind.positions) +
                         " coordinate" + (kind.positions == 1 ? "" : "s") + ", not " + std::to_string(k + 1));
    throw RobotError(where + name + " is " + std::string(kind.name) + ": it has " + std::to_string(kind.positions) +
                     " coordinates (x, y, theta): q(joint, k) with k = 0, 1, 2");
}

template <class T>
std::array<T*, 21> JointStates<T>::frame_arrays(std::size_t j) {
    if (j >= joint_count())
        throw std::out_of_range("tframe::JointStates: joint index " + std::to_string(j) + " out of range for " +
                                std::to_string(joint_count()) + " joints");
    if (index_->types[j] != JointType::floating)
        throw RobotError((index_->source.empty() ? std::string() : index_->source + ": ") + "joint '" +
                         index_->names[j] + "' is " + std::string(joint_type_name(index_->types[j])) +
                         ": only a floating joint's state is a frame");
    std::array<T*, 21> a;
    for (std::size_t k = 0; k < 21; ++k) a[k] = array(j, k);
    return a;
}

namespace {

bool is_identity(const Frame<double>& f) {
    return f.pos() == Vec3<double>::Zero() && f.rot().w() == 1 && f.rot().vec() == Vec3<double>::Zero();
}

/// Elements [i0, i0 + n) of b's first K components (a moving frame's first 7: its pose).
template <std::size_t K, class T, std::size_t N>
SoaView<T, K> sub(SoaRef<T, N>& b, std::size_t i0, std::size_t n) {
    static_assert(K <= N);
    std::array<T*, K> a;
    for (std::size_t k = 0; k < K; ++k) a[k] = b.component(k) + i0;
    return SoaView<T, K>(a, n);
}

/// The identity (at rest): every component 0 but the quaternion's w.
template <class T, std::size_t K>
void fill_identity(SoaRef<T, K>& out) {
    for (std::size_t k = 0; k < K; ++k) std::fill_n(out.component(k), out.size(), T(k == detail::layout::rot ? 1 : 0));
}

}  // namespace

namespace detail {
/// A block's scratch, one per thread that runs blocks (block_scratch), kept between
/// calls (so a call that writes into existing storage allocates nothing after the first):
/// the sweep's slots (a chunk of frames in rates form each), the pinned links of relative
/// requests (a block's length each) and the Jacobian kernel's registers.
template <class T>
struct RobotScratch {
    std::vector<T> slot_values;
    T* slots = nullptr;  // slot_values, 64-byte aligned
    std::vector<MovingFrameBatch<T>> pins;
    std::vector<T*> pin_arrays;  // 21 per pin
    std::vector<T> work_values;
    /// n_pins batches of at least `block` elements (the block's length, at most kBlock:
    /// a relative request over few samples keeps little).
    void ensure(std::size_t n_slots, std::size_t n_pins, std::size_t block) {
        constexpr std::size_t align = 64 / sizeof(T);
        if (slot_values.size() < n_slots * 19 * detail::kSweepSlotStride<T> + align) {
            slot_values.assign(n_slots * 19 * detail::kSweepSlotStride<T> + align, T(0));
            const auto at = reinterpret_cast<std::uintptr_t>(slot_values.data());
            slots = slot_values.data() + (align - at / sizeof(T) % align) % align;
        }
        bool moved = pins.size() < n_pins;
        while (pins.size() < n_pins) pins.emplace_back(block);
        for (std::size_t k = 0; k < n_pins; ++k)
            if (pins[k].size() < block) pins[k] = MovingFrameBatch<T>(block), moved = true;
        if (moved) {
            pin_arrays.clear();
            for (MovingFrameBatch<T>& b : pins)
                for (std::size_t c = 0; c < 21; ++c) pin_arrays.push_back(b.component(c));
        }
    }
    /// The Jacobian kernel's scratch of n values (64-byte aligned).
    T* work(std::size_t n) {
        constexpr std::size_t align = 64 / sizeof(T);
        if (work_values.size() < n + align) work_values.assign(n + align, T(0));
        const auto at = reinterpret_cast<std::uintptr_t>(work_values.data());
        return work_values.data() + (align - at / sizeof(T) % align) % align;
    }
};
}  // namespace detail

namespace {

/// The workspace of one call, taken for its length: a second call with it (nested, or on
/// another thread) is refused with a RobotError, before it touches anything.
template <class State>
class Busy {
public:
    Busy(std::unique_ptr<State>& state, const char* what) {
        if (!state) state = std::make_unique<State>();  // moved from: empty, fills again
        if (state->busy.exchange(true, std::memory_order_acquire))
            throw RobotError(std::string("tframe::Robot::") + what +
                             ": the workspace is in use by another call (nested, or on another thread): a workspace "
                             "serves one call at a time; give each concurrent call its own Robot<T>::Workspace");
        state_ = state.get();
    }
    ~Busy() { state_->busy.store(false, std::memory_order_release); }
    Busy(const Busy&) = delete;
    Busy& operator=(const Busy&) = delete;
    State& operator*() const { return *state_; }
    State* operator->() const { return state_; }

private:
    State* state_;
};

/// A step's joint (src/robot/sweep.hpp, the StepJoint of a SweepStep or a JacobianStep)
/// from its edge: the constants of detail/joint_motion.hpp and the arrays of its state in s.
template <class Edge, class T>
void fill_step(detail::StepJoint<T>& st, const Edge& e, const JointStates<T>& s) {
    for (int c = 0; c < 3; ++c) st.r[c] = e.origin.pos()[c];
    const Quat<T>& qo = e.origin.rot();
    st.qo[0] = qo.w(), st.qo[1] = qo.x(), st.qo[2] = qo.y(), st.qo[3] = qo.z();
    if (!e.moving) return;
    st.kind = e.type;
    const Quat<T> qn = qo * Quat<T>(T(0), e.axis.x(), e.axis.y(), e.axis.z());
    st.qn[0] = qn.w(), st.qn[1] = qn.x(), st.qn[2] = qn.y(), st.qn[3] = qn.z();
    const Eigen::Matrix<T, 3, 3> Ro = qo.toRotationMatrix();
    const Vec3<T> u = Ro * e.u, v = Ro * e.v;
    for (int c = 0; c < 3; ++c) st.n[c] = e.axis_parent[c], st.u[c] = u[c], st.v[c] = v[c];
    st.mult = e.multiplier, st.off = e.offset;
    const auto col = std::size_t(e.column);
    if (e.type == JointType::floating) {
        st.origin_identity = is_identity(e.origin.template cast<double>());
        for (std::size_t k = 0; k < 21; ++k) st.frame[k] = s.array(col, k);
    } else {
        for (std::size_t k = 0; k < 3 * joint_kind(e.type).positions; ++k) st.c[k] = s.array(col, k);
    }
    if (e.has_tip) {
        st.has_tip = true;
        for (int c = 0; c < 3; ++c) st.tip_r[c] = e.tip.pos()[c];
        st.tip_q[0] = e.tip.rot().w(), st.tip_q[1] = e.tip.rot().x(), st.tip_q[2] = e.tip.rot().y(),
        st.tip_q[3] = e.tip.rot().z();
    }
}

/// The calling thread's block scratch. Per thread, not per workspace: a block never waits
/// inside TBB (nothing else runs on its thread while it runs), so one scratch per thread
/// serves every workspace's blocks, and the scratch kept stays P (threads), not P per
/// workspace. It carries nothing between blocks but its capacity.
template <class T>
detail::RobotScratch<T>& block_scratch() {
    thread_local detail::RobotScratch<T> scratch;
    return scratch;
}

/// run_block(b, scratch) for b in [0, blocks): on the calling thread for one block, else
/// over TBB's threads, one contiguous range of blocks each (the sweep and the Jacobian
/// alike), each thread with its block scratch.
template <class T, class F>
void for_each_block(std::size_t blocks, const F& run_block) {
    if (blocks == 1) return run_block(0, block_scratch<T>());
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, blocks, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
            detail::RobotScratch<T>& sc = block_scratch<T>();
            for (std::size_t b = r.begin(); b != r.end(); ++b) run_block(b, sc);
        },
        tbb::static_partitioner());
}

}  // namespace

// ---------------------------------------------------------------------------------
// The model

template <class T>
Robot<T>::Robot(const RobotDescription& d) : description_(d) {
    const std::string where = d.source.empty() ? "robot '" + d.name + "': " : d.source + ": ";
    const auto fail = [&](const std::string& what) { return RobotError(where + what); };
    if (d.links.empty()) throw fail("the robot has no links");
    std::unordered_set<std::string> links;
    for (const std::string& l : d.links) {
        if (!links.insert(l).second) throw fail("link '" + l + "' is defined twice");
        try {
            tree_.add_root(l);
        } catch (const FrameTreeError& e) {
            throw fail(std::string("link name: ") + e.message());
        }
    }
    std::unordered_map<std::string, std::size_t> joint_of;
    for (std::size_t k = 0; k < d.joints.size(); ++k)
        if (!joint_of.emplace(d.joints[k].name, k).second)
            throw fail("joint '" + d.joints[k].name + "' is defined twice");
    edges_.resize(tree_.size());
    std::vector<std::string> joint_name_of(tree_.size());
    for (const JointDescription& j : d.joints) {
        if (j.name.empty()) throw fail("a joint has no name");
        if (!links.count(j.parent))
            throw fail("joint '" + j.name + "' names parent link '" + j.parent + "', which is not in the model");
        if (!links.count(j.child))
            throw fail("joint '" + j.name + "' names child link '" + j.child + "', which is not in the model");
        if (!j.origin.pos().allFinite() || !j.tip.pos().allFinite())
            throw fail("joint '" + j.name + "': its origin is not finite");
        FrameId c;
        try {
            c = tree_.add(j.child, j.parent, j.origin.template cast<T>());
        } catch (const FrameTreeError& e) {
            const std::string other = tree_.find(j.child) && tree_.parent(*tree_.find(j.child))
                                          ? " (joint '" + joint_name_of[*tree_.find(j.child)] + "' already ends there)"
                                          : std::string();
            throw fail("joint '" + j.name + "': " + e.message() + other);
        }
        joint_name_of[c] = j.name;
        Edge& e = edges_[c];
        e.joint = j.name;
        e.type = j.type;
        e.moving = j.type != JointType::fixed;
        if (static_cast<std::size_t>(j.type) >= std::size(kJointKinds)) throw fail("joint '" + j.name + "' has an unknown type");
        if ((j.type == JointType::floating || j.type == JointType::planar) && !j.mimic.empty())
            throw fail(std::string(joint_type_name(j.type)) + " joint '" + j.name + "' cannot mimic '" + j.mimic +
                       "' (a mimic follows one coordinate)");
        if (e.moving) {
            const Vec3<double> given = j.type == JointType::floating ? Vec3<double>::UnitZ() : j.axis;
            const double s = given.allFinite() ? given.cwiseAbs().maxCoeff() : 0.0;
            if (!(s > 0))
                throw fail("joint '" + j.name + "': its axis (" + std::to_string(j.axis.x()) + ", " +
                           std::to_string(j.axis.y()) + ", " + std::to_string(j.axis.z()) +
                           ") is zero or not finite");
            const Vec3<double> u = given / s;
            const Vec3<double> n = u / u.norm();
            e.axis = n.template cast<T>();
            e.axis_parent = (j.origin.rotmat() * n).template cast<T>();
            // A planar joint's plane: the joint frame's x and y turned by the shortest
            // rotation that takes z to the normal n (about x by π when n = −z).
            const Eigen::Matrix3d Rn =
                n.z() < -1 + 1e-12 ? Eigen::Matrix3d(Eigen::AngleAxisd(std::numbers::pi, Vec3<double>::UnitX()))
                                   : Eigen::Matrix3d(Eigen::Quaterniond::FromTwoVectors(Vec3<double>::UnitZ(), n));
            e.u = (Rn * Vec3<double>::UnitX()).template cast<T>();
            e.v = (Rn * Vec3<double>::UnitY()).template cast<T>();
            e.origin = j.origin.template cast<T>();
            e.has_tip = !is_identity(j.tip);
            e.tip = j.tip.template cast<T>();
        } else {
            if (!j.mimic.empty()) throw fail("fixed joint '" + j.name + "' cannot mimic '" + j.mimic + "'");
            e.origin = (j.tip >> j.origin).template cast<T>();  // a constant edge: tip >> origin
        }
        // Finite in double, but maybe not in T (or composed: tip >> origin): never inf frames.
        if (!e.origin.pos().allFinite() || !e.tip.pos().allFinite())
            throw fail("joint '" + j.name + "': its " + (e.origin.pos().allFinite() ? "tip" : "origin") +
                       " overflows a " + detail::scalar_name<T>());
    }
    // One root.
    std::vector<FrameId> roots;
    for (FrameId n = 0; n < tree_.size(); ++n)
        if (!tree_.parent(n)) roots.push_back(n);
    if (roots.size() != 1)  // (0 is impossible: the tree refuses cycles)
        throw fail("two roots: links '" + tree_.name(roots[0]) + "' and '" + tree_.name(roots[1]) +
                   "' have no parent joint (a robot is one tree)" +
                   (roots.size() > 2 ? " (and " + std::to_string(roots.size() - 2) + " more)" : std::string()));
    root_ = roots[0];
    // Depth-first order from the root, children by joint name: depths and the columns.
    std::vector<std::vector<FrameId>> children(tree_.size());
    for (FrameId n = 0; n < tree_.size(); ++n)
        if (const auto p = tree_.parent(n)) children[*p].push_back(n);
    for (auto& c : children)
        std::sort(c.begin(), c.end(), [&](FrameId a, FrameId b) { return edges_[a].joint < edges_[b].joint; });
    depth_.assign(tree_.size(), 0);
    auto index = std::make_shared<detail::JointIndex>();
    index->source = d.source;
    std::vector<FrameId> stack{root_};
    std::unordered_map<std::string, std::size_t> column_of;
    while (!stack.empty()) {
        const FrameId n = stack.back();
        stack.pop_back();
        if (n != root_) {
            depth_[n] = depth_[*tree_.parent(n)] + 1;
            const JointDescription& j = d.joints[joint_of.at(edges_[n].joint)];
            if (!edges_[n].moving) index->fixed.push_back(j.name);
            if (edges_[n].moving && j.mimic.empty()) {
                edges_[n].column = std::ptrdiff_t(index->names.size());
                column_of.emplace(j.name, index->names.size());
                index->add(j.name, j.type);
            }
        }
        for (auto it = children[n].rbegin(); it != children[n].rend(); ++it) stack.push_back(*it);
    }
    // Mimic joints: follow masters (a mimic of a mimic composes) to a joint with a column.
    for (FrameId n = 0; n < tree_.size(); ++n) {
        if (n == root_ || !edges_[n].moving) continue;
        const JointDescription* j = &d.joints[joint_of.at(edges_[n].joint)];
        if (j->mimic.empty()) continue;
        index->mimics.push_back(j->name);
        index->masters.push_back(j->mimic);
        double mult = 1, off = 0;
        std::unordered_set<std::string> seen{j->name};
        while (!j->mimic.empty()) {
            if (!std::isfinite(j->multiplier) || !std::isfinite(j->offset))
                throw fail("mimic joint '" + j->name + "': its multiplier or offset is not finite");
            const auto m = joint_of.find(j->mimic);
            if (m == joint_of.end())
                throw fail("mimic joint '" + j->name + "' follows joint '" + j->mimic + "', which is not in the model");
            off = mult * j->offset + off;  // θ = mult·(m_j θ_master + o_j) + off
            mult = mult * j->multiplier;
            j = &d.joints[m->second];
            if (joint_kind(j->type).positions != 1)
                throw fail("mimic joint '" + edges_[n].joint + "' follows " + std::string(joint_type_name(j->type)) +
                           " joint '" + j->name + "'" +
                           (j->type == JointType::fixed ? "" : " (a mimic follows a joint of one coordinate)"));
            if (!seen.insert(j->name).second)
                throw fail("mimic joint '" + edges_[n].joint + "': its masters form a cycle through '" + j->name + "'");
        }
        edges_[n].column = std::ptrdiff_t(column_of.at(j->name));
        edges_[n].multiplier = T(mult);
        edges_[n].offset = T(off);
        if (!std::isfinite(edges_[n].multiplier) || !std::isfinite(edges_[n].offset))
            throw fail("mimic joint '" + edges_[n].joint +
                       "': its multiplier and offset, composed along its masters, overflow a " + detail::scalar_name<T>());
    }
    index_ = std::move(index);
}

template <class T>
Robot<T> Robot<T>::from_dh(std::span<const DhRow> rows, DhConvention convention, std::string name) {
    RobotDescription d;
    d.name = name;
    d.links.push_back("link0");
    const auto rx = [](double a) { return Quat<double>(std::cos(a / 2), std::sin(a / 2), 0, 0); };
    const auto rz = [](double a) { return Quat<double>(std::cos(a / 2), 0, 0, std::sin(a / 2)); };
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const DhRow& r = rows[i];
        const std::string at = "DH row " + std::to_string(i + 1);
        if (!(std::isfinite(r.a) && std::isfinite(r.alpha) && std::isfinite(r.d) && std::isfinite(r.theta)))
            throw RobotError(name + ": " + at + " is not finite");
        if (r.type == JointType::continuous) throw RobotError(name + ": " + at + ": use revolute for DH rows");
        if (joint_kind(r.type).velocities > 1)
            throw RobotError(name + ": " + at + ": a DH row is revolute, prismatic or fixed, not " +
                             std::string(joint_type_name(r.type)));
        JointDescription j;
        j.name = "joint" + std::to_string(i + 1);
        j.type = r.type;
        j.parent = "link" + std::to_string(i);
        j.child = "link" + std::to_string(i + 1);
        j.axis = Vec3<double>::UnitZ();
        if (convention == DhConvention::standard) {
            // Rz(θ + q) Tz(d) Tx(a) Rx(α) = [Tz(d) Rz(θ)] · Rz(q) · [Tx(a) Rx(α)]: Rz and Tz commute.
            j.origin = Frame<double>(Vec3<double>(0, 0, r.d), rz(r.theta));
            j.tip = Frame<double>(Vec3<double>(r.a, 0, 0), rx(r.alpha));
        } else {
            // Rx(α) Tx(a) Rz(θ + q) Tz(d + q) = [Rx(α) Tx(a) Rz(θ) Tz(d)] · (motion along/about z)
            j.origin = Frame<double>(Vec3<double>(r.a, -std::sin(r.alpha) * r.d, std::cos(r.alpha) * r.d),
                                     rx(r.alpha) * rz(r.theta));
        }
        d.links.push_back(j.child);
        d.joints.push_back(std::move(j));
    }
    return Robot(d);
}

template <class T>
std::vector<std::string> Robot<T>::frame_names() const {
    std::vector<std::string> out;
    out.reserve(tree_.size());
    for (FrameId n = 0; n < tree_.size(); ++n) out.push_back(tree_.name(n));
    return out;
}

template <class T>
std::optional<typename Robot<T>::NoColumn> Robot<T>::without_column(std::string_view joint) const {
    for (std::size_t k = 0; k < index_->mimics.size(); ++k)
        if (index_->mimics[k] == joint) return NoColumn{false, index_->masters[k]};
    if (std::find(index_->fixed.begin(), index_->fixed.end(), joint) != index_->fixed.end()) return NoColumn{true, {}};
    return std::nullopt;
}

template <class T>
FrameId Robot<T>::frame_id(std::string_view frame) const {
    if (const auto n = tree_.find(frame)) return *n;
    const std::string where = description_.source.empty() ? std::string() : description_.source + ": ";
    throw RobotError(where + "no link '" + std::string(frame) + "' in the robot '" + description_.name + "'");
}

template <class T>
void Robot<T>::check_states(const JointStates<T>& s) const {
    if (!s.belongs_to(*this))
        throw RobotError("tframe::Robot: joint states of another robot (" + std::to_string(s.joint_count()) +
                         " joints; '" + description_.name + "' has " + std::to_string(joint_count()) + ")");
}

// ---------------------------------------------------------------------------------
// Plans and their evaluation

template <class T>
struct Robot<T>::Plan {
    /// A link of the sweep (src/robot/sweep.hpp), parents before children: X = its edge
    /// >> B, with B the previous node's X (in registers), the parent's output, a slot,
    /// or the identity (a link of top).
    struct Node {
        FrameId id = 0;
        int base = detail::SweepStep<T>::kTop;
        int save = -1;             ///< slot for a later child, or -1
        std::ptrdiff_t out = -1;   ///< output written directly, or -1
        int pin = -1;              ///< pinned scratch (read after the sweep), or -1
        std::size_t from = 0;      ///< base == kOutput: the node whose output is read
    };
    enum class Kind { identity, direct, copy, relative, inverse };
    struct Output {
        Kind kind;
        std::ptrdiff_t a = -1, b = -1;  ///< pins (relative: a << b; inverse: !b), or the output copied
    };
    FrameId top = 0;
    std::vector<Node> nodes;
    std::vector<Output> outputs;
    std::size_t slots = 0, pins = 0;
};

template <class T>
struct Robot<T>::Workspace::State {
    /// Taken by the call that uses the workspace (Busy).
    std::atomic<bool> busy{false};
    /// The plans of the last few requests (last_plan). The model is told by its joint
    /// index's control block, which the weak_ptr keeps alive: a robot made later cannot
    /// take its address (copies of a robot share it, and have the same links).
    struct Last {
        std::weak_ptr<const detail::JointIndex> model;
        FrameId base = 0;
        std::vector<FrameId> frames;
        std::unique_ptr<const Plan> plan;
    };
    static constexpr std::size_t kKept = 8;
    std::array<Last, kKept> kept;
    std::size_t next = 0;  // the entry replaced next (the oldest)
    /// A call's steps (src/robot/sweep.hpp): the sweep's, the Jacobian's and its columns.
    std::vector<detail::SweepStep<T>> steps;
    std::vector<detail::JacobianStep<T>> jacobian_steps;
    std::vector<detail::JacobianColumn<T>> columns;
    std::vector<FrameId> ids;
    std::vector<char> touched;
    std::vector<MovingFrameBatch<T>*> outputs;  // forward_all's
};

template <class T>
Robot<T>::Workspace::Workspace() : state_(std::make_unique<State>()) {}
template <class T>
Robot<T>::Workspace::Workspace(Workspace&&) noexcept = default;
template <class T>
typename Robot<T>::Workspace& Robot<T>::Workspace::operator=(Workspace&&) noexcept = default;
template <class T>
Robot<T>::Workspace::~Workspace() = default;

template <class T>
typename Robot<T>::Plan Robot<T>::plan(std::span<const FrameId> frames, FrameId base) const {
    Plan p;
    // The lowest common ancestor of the base and every frame.
    FrameId top = base;
    for (const FrameId f : frames) {
        FrameId a = f, b = top;
        while (depth_[a] > depth_[b]) a = *tree_.parent(a);
        while (depth_[b] > depth_[a]) b = *tree_.parent(b);
        while (a != b) a = *tree_.parent(a), b = *tree_.parent(b);
        top = a;
    }
    p.top = top;
    // The links on the paths from top to the base and to every frame, top first: each
    // has a local index (local[id]; -1 off the paths), a parent's (-1 for top) and its
    // children among them (kids, by parent: children[k] .. children[k + 1]). Flat arrays
    // in a stack arena, not maps on the heap: a call for a few samples costs about what
    // its plan costs (the UR5's tool frame at M = 1: 2.7 µs a call with maps).
    std::array<std::byte, 16384> buffer;
    std::pmr::monotonic_buffer_resource arena(buffer.data(), buffer.size(), std::pmr::new_delete_resource());
    std::pmr::vector<int> local(frame_count(), -1, &arena);
    std::pmr::vector<FrameId> ids({top}, &arena);
    local[top] = 0;
    const auto collect = [&](FrameId f) {
        for (FrameId n = f; local[n] < 0; n = *tree_.parent(n)) local[n] = int(ids.size()), ids.push_back(n);
    };
    collect(base);
    for (const FrameId f : frames) collect(f);
    const std::size_t K = ids.size();
    std::pmr::vector<int> parent(K, -1, &arena);
    std::pmr::vector<std::size_t> children(K + 1, 0, &arena);
    for (std::size_t k = 1; k < K; ++k) ++children[std::size_t(parent[k] = local[*tree_.parent(ids[k])]) + 1];
    for (std::size_t k = 0; k < K; ++k) children[k + 1] += children[k];
    std::pmr::vector<int> kids(K - 1, &arena);
    {
        std::pmr::vector<std::size_t> fill(children.begin(), children.end() - 1, &arena);
        for (std::size_t k = 1; k < K; ++k) kids[fill[std::size_t(parent[k])]++] = int(k);
    }
    const auto n_children = [&](int k) { return children[std::size_t(k) + 1] - children[std::size_t(k)]; };
    // The links whose frames are written: outputs, or pinned for a relative frame.
    std::pmr::vector<char> written(K, 0, &arena), pinned(K, 0, &arena);
    for (const FrameId f : frames) (base == top ? written : pinned)[std::size_t(local[f])] = 1;
    if (base != top) pinned[std::size_t(local[base])] = 1;
    // Depth first from top: each node's first child follows it and takes its X from
    // registers; a node with more children, or written out, saves X in a slot, which its
    // last child frees (a slot is read before the step that reads it saves its own X, so
    // that step may take the same slot: in place). Children go smallest subtree first (then
    // by id): a slot stays taken only while its node's smaller subtrees run, so at most
    // log2(links) slots are taken at once (a comb of n links and n leaves takes one, where
    // the long branch first would keep n).
    std::pmr::vector<std::size_t> size(K, 1, &arena);  // links in the subtree on the paths
    {
        std::pmr::vector<std::pair<int, bool>> todo({{0, false}}, &arena);
        while (!todo.empty()) {
            const auto [k, done] = todo.back();
            todo.pop_back();
            if (!done) {
                todo.push_back({k, true});
                for (std::size_t c = children[std::size_t(k)]; c < children[std::size_t(k) + 1]; ++c)
                    todo.push_back({kids[c], false});
            } else if (k > 0) {
                size[std::size_t(parent[std::size_t(k)])] += size[std::size_t(k)];
            }
        }
    }
    std::pmr::vector<std::size_t> node_of(K, 0, &arena);
    std::pmr::vector<int> free_slots(&arena), slot_of(K, -1, &arena);
    std::pmr::vector<std::size_t> pending(K, 0, &arena);  // children not yet visited
    std::pmr::vector<int> stack(&arena);
    const auto push_children = [&](int k) {
        const auto first = kids.begin() + std::ptrdiff_t(children[std::size_t(k)]);
        const auto last = kids.begin() + std::ptrdiff_t(children[std::size_t(k) + 1]);
        std::sort(first, last, [&](int a, int b) {
            return std::pair(size[std::size_t(a)], ids[std::size_t(a)]) < std::pair(size[std::size_t(b)], ids[std::size_t(b)]);
        });
        pending[std::size_t(k)] = n_children(k);
        for (auto c = last; c != first;) stack.push_back(*--c);
    };
    push_children(0);
    while (!stack.empty()) {
        const int k = stack.back();
        stack.pop_back();
        const int par = parent[std::size_t(k)];
        const std::size_t pu = std::size_t(par);
        typename Plan::Node node;
        node.id = ids[std::size_t(k)];
        if (par == 0) {
            node.base = detail::SweepStep<T>::kTop;
        } else if (!p.nodes.empty() && p.nodes.back().id == ids[pu] && p.nodes.back().save < 0 && !written[pu]) {
            node.base = detail::SweepStep<T>::kPrevious;
        } else if (written[pu] && !pinned[pu] && n_children(par) == 1) {
            node.base = detail::SweepStep<T>::kOutput;  // read back from the parent's output
            node.from = node_of[pu];
        } else {
            node.base = slot_of[pu];
            if (node.base < 0) throw std::logic_error("tframe::Robot: internal error: a parent without a slot");
        }
        if (par != 0 && --pending[pu] == 0 && node.base >= 0) free_slots.push_back(node.base);
        // A link written to an output ends its run: its only child reads it back from there
        // (so each run's outputs stream alone, src/robot/sweep_kernels.cpp); a pinned one,
        // or one with several children, keeps it in a slot.
        if (n_children(k) > 1 || (n_children(k) > 0 && pinned[std::size_t(k)])) {
            if (free_slots.empty()) {
                node.save = int(p.slots++);
            } else {
                node.save = free_slots.back();
                free_slots.pop_back();
            }
            slot_of[std::size_t(k)] = node.save;
        }
        node_of[std::size_t(k)] = p.nodes.size();
        p.nodes.push_back(node);
        push_children(k);
    }
    // Outputs: a link of the top is written directly (base == top: χ_{f,(top)} is the
    // answer); relative frames read pinned links after the sweep.
    p.outputs.resize(frames.size());
    const auto pin = [&](FrameId n) {
        typename Plan::Node& node = p.nodes[node_of[std::size_t(local[n])]];
        if (node.pin < 0) node.pin = int(p.pins++);
        return std::ptrdiff_t(node.pin);
    };
    for (std::size_t k = 0; k < frames.size(); ++k) {
        const FrameId f = frames[k];
        auto& o = p.outputs[k];
        if (base == top) {
            if (f == top) {
                o.kind = Plan::Kind::identity;
            } else if (typename Plan::Node& node = p.nodes[node_of[std::size_t(local[f])]]; node.out < 0) {
                node.out = std::ptrdiff_t(k);
                o.kind = Plan::Kind::direct;
            } else {
                o.kind = Plan::Kind::copy;
                o.a = node.out;
            }
        } else if (f == base) {
            o.kind = Plan::Kind::identity;
        } else if (f == top) {
            o.kind = Plan::Kind::inverse;
            o.b = pin(base);
        } else {
            o.kind = Plan::Kind::relative;
            o.a = pin(f), o.b = pin(base);
        }
    }
    return p;
}

template <class T>
template <class B>
void Robot<T>::run(const JointStates<T>& s, const Plan& p, std::span<B* const> out, Workspace& ws) const {
    constexpr bool rates = std::is_same_v<B, MovingFrameBatch<T>>;
    static_assert(rates || std::is_same_v<B, FrameBatch<T>>);
    constexpr std::size_t K = B::component_count;
    check_states(s);
    const std::size_t m = s.samples();
    for (B* o : out)
        if (o->size() != m) *o = B(m);
    if (m == 0) return;
    // The sweep's steps (src/robot/sweep.hpp), once per call, in the workspace's buffer (a
    // repeated call allocates nothing).
    using Step = detail::SweepStep<T>;
    typename Workspace::State& w = *ws.state_;
    std::vector<Step>& steps = w.steps;
    steps.assign(p.nodes.size(), Step{});
    for (std::size_t k = 0; k < p.nodes.size(); ++k) {
        const auto& node = p.nodes[k];
        const Edge& e = edges_[node.id];
        Step& st = steps[k];
        st.base = node.base, st.save = node.save, st.pin = node.pin;
        fill_step(st, e, s);
        if (node.out >= 0)
            for (std::size_t c = 0; c < K; ++c) st.out[c] = out[std::size_t(node.out)]->component(c);
    }
    for (std::size_t k = 0; k < p.nodes.size(); ++k)
        if (steps[k].base == Step::kOutput)
            for (std::size_t c = 0; c < K; ++c) steps[k].in[c] = steps[p.nodes[k].from].out[c];
    const detail::SweepFn<T> sweep = rates ? detail::active_backend<T>().sweep : detail::active_backend<T>().sweep_poses;
    const std::size_t blocks = std::max<std::size_t>(1, m / kBlock);
    const auto run_block = [&](std::size_t b, detail::RobotScratch<T>& sc) {
        sc.ensure(p.slots, p.pins, std::min(m, kBlock));
        const std::size_t i0 = b * kBlock;
        const std::size_t n = b + 1 == blocks ? m - i0 : kBlock;
        // The last block may be longer than the scratch (up to 2·kBlock − 1): in parts.
        for (std::size_t j0 = 0; j0 < n; j0 += kBlock) {
            const std::size_t len = std::min(kBlock, n - j0);
            const std::size_t at = i0 + j0;
            sweep(steps.data(), steps.size(), at, len, sc.slots, sc.pin_arrays.data());
            for (std::size_t k = 0; k < p.outputs.size(); ++k) {
                const auto& o = p.outputs[k];
                if (o.kind == Plan::Kind::direct) continue;
                SoaView<T, K> dst = sub<K>(*out[k], at, len);
                const auto pinned = [&](std::ptrdiff_t q) { return sub<K>(sc.pins[std::size_t(q)], 0, len); };
                switch (o.kind) {
                    case Plan::Kind::identity: fill_identity(dst); break;
                    case Plan::Kind::copy: dst = sub<K>(*out[std::size_t(o.a)], at, len); break;
                    case Plan::Kind::relative: dst = pinned(o.a) << pinned(o.b); break;
                    case Plan::Kind::inverse: dst = !pinned(o.b); break;
                    case Plan::Kind::direct: break;
                }
            }
        }
    };
    for_each_block<T>(blocks, run_block);
}

// ---------------------------------------------------------------------------------
// forward

namespace {

/// A request of frames relative to base into outputs, checked before anything runs (what:
/// the call, for the message).
template <class Tree>
void check_request(const Tree& tree, std::span<const FrameId> frames, FrameId base, std::size_t outputs,
                   const char* what) {
    if (outputs != frames.size())
        throw std::invalid_argument(std::string("tframe::Robot::") + what + ": " + std::to_string(frames.size()) +
                                    " frames and " + std::to_string(outputs) + " outputs");
    for (const FrameId f : frames)
        if (f >= tree.size())
            throw RobotError(std::string("tframe::Robot::") + what + ": no frame with id " + std::to_string(f));
    if (base >= tree.size())
        throw RobotError(std::string("tframe::Robot::") + what + ": no frame with id " + std::to_string(base));
}

}  // namespace

template <class T>
void Robot<T>::forward(const JointStates<T>& s, std::span<const FrameId> frames, FrameId base,
                       std::span<MovingFrameBatch<T>* const> out, Workspace& ws) const {
    check_request(tree_, frames, base, out.size(), "forward");
    const Busy<typename Workspace::State> busy(ws.state_, "forward");
    evaluate(s, frames, base, out, ws);
}

template <class T>
void Robot<T>::forward_poses(const JointStates<T>& s, std::span<const FrameId> frames, FrameId base,
                             std::span<FrameBatch<T>* const> out) const {
    check_request(tree_, frames, base, out.size(), "forward_poses");
    const detail::ThreadHeld<Workspace> ws;  // the default
    const Busy<typename Workspace::State> busy((*ws).state_, "forward_poses");
    run(s, last_plan(frames, base, *ws), out, *ws);
}

template <class T>
void Robot<T>::forward_poses(const JointStates<T>& s, std::string_view frame, std::string_view base,
                             FrameBatch<T>& out) const {
    const FrameId f = frame_id(frame);
    FrameBatch<T>* o = &out;
    forward_poses(s, std::span<const FrameId>(&f, 1), base.empty() ? root_ : frame_id(base),
                  std::span<FrameBatch<T>* const>(&o, 1));
}

template <class T>
FrameBatch<T> Robot<T>::forward_poses(const JointStates<T>& s, std::string_view frame, std::string_view base) const {
    FrameBatch<T> out(s.samples());
    forward_poses(s, frame, base, out);
    return out;
}

template <class T>
void Robot<T>::evaluate(const JointStates<T>& s, std::span<const FrameId> frames, FrameId base,
                        std::span<MovingFrameBatch<T>* const> out, Workspace& ws) const {
    run(s, last_plan(frames, base, ws), out, ws);
}

template <class T>
void Robot<T>::forward(const JointStates<T>& s, std::span<const FrameId> frames, FrameId base,
                       std::span<MovingFrameBatch<T>* const> out) const {
    const detail::ThreadHeld<Workspace> ws;  // the default
    forward(s, frames, base, out, *ws);
}

template <class T>
const typename Robot<T>::Plan& Robot<T>::last_plan(std::span<const FrameId> frames, FrameId base,
                                                   Workspace& ws) const {
    // A control loop asks for the same frames every tick: the plan costs about as much as
    // a call for one sample, so each workspace keeps its last few (a frame graph's lookup
    // through two robots asks each in turn for every chunk of times). The call holds the
    // workspace: no other call replaces the plan while it runs.
    using Last = typename Workspace::State::Last;
    typename Workspace::State& w = *ws.state_;
    for (Last& last : w.kept) {
        if (last.model.expired()) {  // its robot is gone: so is its plan
            if (last.plan) last = Last{};
            continue;
        }
        const bool same_model = !last.model.owner_before(index_) && !index_.owner_before(last.model);
        if (same_model && last.base == base && std::equal(frames.begin(), frames.end(), last.frames.begin(), last.frames.end()))
            return *last.plan;
    }
    auto p = std::make_unique<const Plan>(plan(frames, base));
    std::vector<FrameId> f(frames.begin(), frames.end());
    // Nothing below throws: an entry never pairs one request with another's plan.
    Last& last = w.kept[w.next];
    w.next = (w.next + 1) % w.kept.size();
    last.model = index_, last.base = base, last.frames.swap(f), last.plan = std::move(p);
    return *last.plan;
}

template <class T>
void Robot<T>::forward(const JointStates<T>& s, std::string_view frame, MovingFrameBatch<T>& out,
                       Workspace& ws) const {
    const FrameId f = frame_id(frame);
    MovingFrameBatch<T>* o = &out;
    forward(s, std::span<const FrameId>(&f, 1), root_, std::span<MovingFrameBatch<T>* const>(&o, 1), ws);
}

template <class T>
void Robot<T>::forward(const JointStates<T>& s, std::string_view frame, MovingFrameBatch<T>& out) const {
    const detail::ThreadHeld<Workspace> ws;  // the default
    forward(s, frame, out, *ws);
}

template <class T>
MovingFrameBatch<T> Robot<T>::forward(const JointStates<T>& s, std::string_view frame) const {
    MovingFrameBatch<T> out(s.samples());
    forward(s, frame, out);
    return out;
}

template <class T>
void Robot<T>::forward(const JointStates<T>& s, std::string_view frame, std::string_view base,
                       MovingFrameBatch<T>& out, Workspace& ws) const {
    const FrameId f = frame_id(frame);
    MovingFrameBatch<T>* o = &out;
    forward(s, std::span<const FrameId>(&f, 1), frame_id(base), std::span<MovingFrameBatch<T>* const>(&o, 1), ws);
}

template <class T>
void Robot<T>::forward(const JointStates<T>& s, std::string_view frame, std::string_view base,
                       MovingFrameBatch<T>& out) const {
    const detail::ThreadHeld<Workspace> ws;  // the default
    forward(s, frame, base, out, *ws);
}

template <class T>
MovingFrameBatch<T> Robot<T>::forward(const JointStates<T>& s, std::string_view frame, std::string_view base) const {
    MovingFrameBatch<T> out(s.samples());
    forward(s, frame, base, out);
    return out;
}

template <class T>
std::vector<MovingFrameBatch<T>> Robot<T>::forward(const JointStates<T>& s, const std::vector<std::string>& frames,
                                                   std::string_view base) const {
    std::vector<FrameId> ids;
    for (const std::string& f : frames) ids.push_back(frame_id(f));
    std::vector<MovingFrameBatch<T>> out(frames.size());
    std::vector<MovingFrameBatch<T>*> ptr;
    for (auto& o : out) ptr.push_back(&o);
    forward(s, ids, base.empty() ? root_ : frame_id(base), ptr);
    return out;
}

template <class T>
std::vector<MovingFrameBatch<T>> Robot<T>::forward(const JointStates<T>& s,
                                                   std::initializer_list<std::string_view> frames,
                                                   std::string_view base) const {
    std::vector<std::string> names;
    for (const std::string_view f : frames) names.emplace_back(f);
    return forward(s, names, base);
}

template <class T>
void Robot<T>::forward_all(const JointStates<T>& s, std::vector<MovingFrameBatch<T>>& out, Workspace& ws) const {
    const Busy<typename Workspace::State> busy(ws.state_, "forward_all");
    out.resize(tree_.size());
    std::vector<FrameId>& ids = busy->ids;
    std::vector<MovingFrameBatch<T>*>& ptr = busy->outputs;
    ids.resize(tree_.size()), ptr.resize(tree_.size());
    for (FrameId n = 0; n < tree_.size(); ++n) ids[n] = n, ptr[n] = &out[n];
    evaluate(s, ids, root_, ptr, ws);
}

template <class T>
void Robot<T>::forward_all(const JointStates<T>& s, std::vector<MovingFrameBatch<T>>& out) const {
    const detail::ThreadHeld<Workspace> ws;  // the default
    forward_all(s, out, *ws);
}

template <class T>
std::vector<MovingFrameBatch<T>> Robot<T>::forward_all(const JointStates<T>& s) const {
    std::vector<MovingFrameBatch<T>> out;
    forward_all(s, out);
    return out;
}

template <class T>
Named<MovingFrameBatch<T>> Robot<T>::forward_named(const JointStates<T>& s, std::string_view frame,
                                                   std::string_view base) const {
    const std::string_view b = base.empty() ? std::string_view(root_name()) : base;
    return Named<MovingFrameBatch<T>>(forward(s, frame, b), frame, b);
}

// ---------------------------------------------------------------------------------
// Jacobians

template <class T>
void Robot<T>::jacobian(const JointStates<T>& s, std::string_view frame, std::string_view base,
                        JacobianBatch<T>& out) const {
    const detail::ThreadHeld<Workspace> ws;  // the default
    jacobian(s, frame, base, out, *ws);
}

template <class T>
void Robot<T>::jacobian(const JointStates<T>& s, std::string_view frame, std::string_view base,
                        JacobianBatch<T>& out, Workspace& ws) const {
    check_states(s);
    const FrameId f = frame_id(frame);
    const FrameId b = base.empty() ? root_ : frame_id(base);
    const Busy<typename Workspace::State> busy(ws.state_, "jacobian");
    const std::size_t m = s.samples(), nj = dof();
    if (out.samples() != m || out.columns() != nj) out.resize(m, nj);
    // The lowest common ancestor: the joints above it move f and b alike (no column).
    FrameId top = f;
    {
        FrameId c = b;
        while (depth_[top] > depth_[c]) top = *tree_.parent(top);
        while (depth_[c] > depth_[top]) c = *tree_.parent(c);
        while (top != c) top = *tree_.parent(top), c = *tree_.parent(c);
    }
    using Step = detail::JacobianStep<T>;
    using Column = detail::JacobianColumn<T>;
    // The steps and columns (src/robot/sweep.hpp) in the workspace's buffers (a repeated
    // call allocates nothing).
    struct {
        std::vector<Step>& steps;
        std::vector<Column>& columns;
        std::vector<FrameId>& ids;
        std::vector<char>& touched;
    } buf{busy->jacobian_steps, busy->columns, busy->ids, busy->touched};
    buf.steps.clear(), buf.columns.clear();
    buf.touched.assign(nj, 0);
    int slots = 0;
    // The chain from top down to `to`: a joint on f's side moves f by (a×(p_f − p_k), a);
    // one on b's side moves b, and −a×(p_b − p_k) − a×(p_f − p_b) = −a×(p_f − p_k): the
    // same column with the sign −1 (in top coordinates, then rotated into b's axes).
    const auto chain = [&](FrameId to, typename Step::Ends ends, T sign) {
        buf.ids.clear();
        for (FrameId n = to; n != top; n = *tree_.parent(n)) buf.ids.push_back(n);
        for (std::size_t k = buf.ids.size(); k-- > 0;) {
            const Edge& e = edges_[buf.ids[k]];
            Step st;
            st.base = k + 1 == buf.ids.size() ? Step::kTop : Step::kPrevious;
            st.ends = k == 0 ? ends : Step::Ends::none;
            fill_step(st, e, s);
            if (e.moving) {
                // One column per velocity coordinate (joint_kind.hpp), its axis in the
                // joint's parent's axes.
                st.slot = slots++;
                const JointKind& kind = joint_kind(e.type);
                const std::size_t first = index_->first_velocity[std::size_t(e.column)];
                const Eigen::Matrix<T, 3, 3> Ro = e.origin.rot().toRotationMatrix();
                for (std::size_t v = 0; v < kind.velocities; ++v) {
                    Column c;
                    c.slot = st.slot;
                    c.rotation = kind.columns[v].rotation;
                    c.w = sign * e.multiplier;
                    const char a = kind.columns[v].axis;
                    const Vec3<T> axis = a == 'n' ? e.axis_parent
                                         : a == 'u' ? Vec3<T>(Ro * e.u)
                                         : a == 'v' ? Vec3<T>(Ro * e.v)
                                                    : Vec3<T>(Ro.col(a - 'x'));
                    for (int r = 0; r < 3; ++r) c.axis[r] = axis[r];
                    const std::size_t col = first + v;
                    c.add = buf.touched[col] != 0;
                    buf.touched[col] = 1;
                    for (std::size_t r = 0; r < 6; ++r) c.out[r] = out.entry(r, col).data();
                    buf.columns.push_back(c);
                }
            }
            buf.steps.push_back(st);
        }
    };
    chain(f, Step::Ends::frame, T(1));
    chain(b, Step::Ends::base, T(-1));
    for (std::size_t c = 0; c < nj; ++c)
        if (!buf.touched[c])
            for (std::size_t r = 0; r < 6; ++r) std::fill(out.entry(r, c).begin(), out.entry(r, c).end(), T(0));
    if (m == 0 || buf.columns.empty()) return;
    detail::JacobianRequest<T> rq;
    rq.steps = buf.steps.data(), rq.count = buf.steps.size();
    rq.columns = buf.columns.data(), rq.n_cols = buf.columns.size();
    rq.to_base = b != top;
    const detail::JacobianFn<T> kernel = detail::active_backend<T>().jacobian;
    const std::size_t blocks = std::max<std::size_t>(1, m / kBlock);
    const std::size_t work_size = 12 * std::size_t(slots) * (64 / sizeof(T));
    const auto run_block = [&](std::size_t k, detail::RobotScratch<T>& sc) {
        // The kernel's scratch: 12 registers per joint, this thread's (64-byte aligned).
        detail::JacobianRequest<T> r = rq;
        r.work = sc.work(work_size);
        const std::size_t i0 = k * kBlock;
        kernel(r, i0, k + 1 == blocks ? m - i0 : kBlock);
    };
    for_each_block<T>(blocks, run_block);
}

template <class T>
JacobianBatch<T> Robot<T>::jacobian(const JointStates<T>& s, std::string_view frame, std::string_view base) const {
    JacobianBatch<T> out;
    jacobian(s, frame, base, out);
    return out;
}

template class Robot<float>;
template class Robot<double>;
template class JointStates<float>;
template class JointStates<double>;

}  // namespace tframe
