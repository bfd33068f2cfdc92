// src/robot/robot.cpp - Robot<T>: the model (checks, joint order, mimics), DH tables,
// and the evaluation of frames over M samples with the batch engine.
//
// Evaluation. A request (frames relative to a base) becomes a Plan: the links on the
// paths from the frames and the base up to their lowest common ancestor `top`, in
// depth-first order, each with a scratch slot or an output. The samples are cut into
// blocks of kBlock (fixed, so no result depends on the thread count; the last block
// takes the remainder); for each block and link c with parent p:
//
//   J_c = the joint's MovingFrame for the block's samples (fill_joint)
//   X_c = [tip >>] J_c >> X_p          (X_top = identity: X_c = [tip >>] J_c)
//
// with the batch engine's >> on views of the block (one fused pass, the block in
// cache). Blocks run on TBB's threads, each with thread-local scratch batches.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <atomic>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "src/robot/fill.hpp"
#include "tframe/detail/kinematics.hpp"
#include "tframe/robot.hpp"

namespace tframe {

std::string_view joint_type_name(JointType type) {
    switch (type) {
        case JointType::revolute: return "revolute";
        case JointType::continuous: return "continuous";
        case JointType::prismatic: return "prismatic";
        case JointType::fixed: return "fixed";
    }
    return "unknown";
}

namespace detail {
std::size_t JointIndex::index(std::string_view name) const {
    for (std::size_t j = 0; j < names.size(); ++j)
        if (names[j] == name) return j;
    const std::string where = source.empty() ? std::string() : source + ": ";
    if (std::find(mimics.begin(), mimics.end(), name) != mimics.end())
        throw RobotError(where + "joint '" + std::string(name) +
                         "' is a mimic joint: its value follows its master's, it has no column of its own");
    throw RobotError(where + "no moving joint '" + std::string(name) + "' in the robot");
}
}  // namespace detail

template <class T>
void JointStates<T>::check(std::size_t j) const {
    if (j >= joint_count())
        throw std::out_of_range("tframe::JointStates: joint index " + std::to_string(j) + " out of range for " +
                                std::to_string(joint_count()) + " joints");
}

namespace {

bool is_identity(const Frame<double>& f) {
    return f.pos() == Vec3<double>::Zero() && f.rot().w() == 1 && f.rot().vec() == Vec3<double>::Zero();
}

template <class T>
MovingFrameBatchView<T> sub(SoaRef<T, 21>& b, std::size_t i0, std::size_t n) {
    std::array<T*, 21> a;
    for (std::size_t k = 0; k < 21; ++k) a[k] = b.component(k) + i0;
    return MovingFrameBatchView<T>(a, n);
}

template <class T>
void fill_constant(SoaRef<T, 21>& out, const MovingFrame<T>& f) {
    T v[21];
    T* p[21];
    for (std::size_t k = 0; k < 21; ++k) p[k] = &v[k];
    detail::put(p, 0, f);
    for (std::size_t k = 0; k < 21; ++k) std::fill_n(out.component(k), out.size(), v[k]);
}

/// Scratch batches of kBlock elements, one set per thread, kept between calls (so a
/// call that writes into existing storage allocates nothing after the first).
template <class T>
struct Scratch {
    std::vector<MovingFrameBatch<T>> joints, slots;
    std::vector<MovingFrameBatchView<T>> views;
    /// The revolute joint (robot uid, link) whose constant components (pos = r_o, vel =
    /// acc = 0) joints[k] holds over its whole length, so its fills write only q, q̇, q̈.
    std::vector<std::pair<std::uint64_t, FrameId>> constants_of;
    void ensure(std::size_t n_slots, std::size_t n_joints, std::size_t block) {
        while (slots.size() < n_slots) slots.emplace_back(block);
        while (joints.size() < n_joints) joints.emplace_back(block);
        constants_of.resize(joints.size(), {0, 0});
    }
};
template <class T>
Scratch<T>& scratch() {
    thread_local Scratch<T> s;
    return s;
}

constexpr std::ptrdiff_t kTop = -1;

}  // namespace

// ---------------------------------------------------------------------------------
// The model

namespace {
std::uint64_t next_uid() {
    static std::atomic<std::uint64_t> uid{0};
    return ++uid;
}
}  // namespace

template <class T>
Robot<T>::Robot(const RobotDescription& d) : description_(d), uid_(next_uid()) {
    const std::string where = d.source.empty() ? "robot '" + d.name + "': " : d.source + ": ";
    const auto fail = [&](const std::string& what) { return RobotError(where + what); };
    if (d.links.empty()) throw fail("the robot has no links");
    std::unordered_set<std::string> links;
    for (const std::string& l : d.links) {
        if (!links.insert(l).second) throw fail("link '" + l + "' is defined twice");
        try {
            tree_.add_root(l);
        } catch (const FrameTreeError& e) {
            throw fail(std::string("link name: ") + e.what());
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
            throw fail("joint '" + j.name + "': " + e.what() + other);
        }
        joint_name_of[c] = j.name;
        Edge& e = edges_[c];
        e.joint = j.name;
        e.type = j.type;
        e.moving = j.type != JointType::fixed;
        if (e.moving) {
            const double s = j.axis.allFinite() ? j.axis.cwiseAbs().maxCoeff() : 0.0;
            if (!(s > 0))
                throw fail("joint '" + j.name + "': its axis (" + std::to_string(j.axis.x()) + ", " +
                           std::to_string(j.axis.y()) + ", " + std::to_string(j.axis.z()) +
                           ") is zero or not finite");
            const Vec3<double> u = j.axis / s;
            const Vec3<double> n = u / u.norm();
            e.axis = n.template cast<T>();
            e.axis_parent = (j.origin.rotmat() * n).template cast<T>();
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
            if (edges_[n].moving && j.mimic.empty()) {
                edges_[n].column = std::ptrdiff_t(index->names.size());
                column_of.emplace(j.name, index->names.size());
                index->names.push_back(j.name);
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
            if (j->type == JointType::fixed)
                throw fail("mimic joint '" + edges_[n].joint + "' follows fixed joint '" + j->name + "'");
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
// The joint's frame, for samples [i0, i0 + n)

template <class T>
void Robot<T>::fill_joint(const Edge& e, const JointStates<T>& s, std::size_t i0, std::size_t n,
                          SoaRef<T, 21>& out, bool constants_there, bool rates) const {
    // The joint's frame J from (θ, θ̇, θ̈) (src/robot/fill.hpp), on the batch engine's path.
    detail::JointFill<T> j;
    for (int k = 0; k < 3; ++k)
        j.r[k] = e.origin.pos()[k], j.axis[k] = e.axis[k], j.axis_parent[k] = e.axis_parent[k];
    j.qo[0] = e.origin.rot().w(), j.qo[1] = e.origin.rot().x(), j.qo[2] = e.origin.rot().y(),
    j.qo[3] = e.origin.rot().z();
    j.mult = e.multiplier, j.off = e.offset;
    j.prismatic = e.type == JointType::prismatic;
    j.constants_there = constants_there && !j.prismatic;
    j.rates = rates;
    const auto col = std::size_t(e.column);
    detail::fill_for<T>(active_isa())(j, s.q(col).data() + i0, s.qd(col).data() + i0, s.qdd(col).data() + i0, n,
                                      out.components());
}

// ---------------------------------------------------------------------------------
// Plans and their evaluation

template <class T>
struct Robot<T>::Plan {
    /// One pass: X of `nodes[0]` = edge(nodes[0]) >> edge(nodes[1]) >> … >> X of step
    /// `base` (or of top): a run of links whose intermediate frames nobody reads is one
    /// fused expression of the batch engine.
    struct Step {
        std::vector<FrameId> nodes;  ///< the link, then its fused ancestors, upwards
        std::vector<std::size_t> joints;  ///< the joint scratch of each moving one (in order)
        std::ptrdiff_t base;         ///< the step read last, or kTop
        std::ptrdiff_t slot;         ///< scratch slot, or -1 when written to an output
        std::ptrdiff_t out;          ///< output written directly, or -1
    };
    enum class Kind { identity, direct, copy, relative, inverse };
    struct Output {
        Kind kind;
        std::ptrdiff_t a = -1, b = -1;  ///< steps (relative: a << b; inverse: !b), or the output copied
    };
    FrameId top = 0;
    std::vector<Step> steps;
    std::vector<Output> outputs;
    std::size_t slots = 0;
    std::size_t joints = 0;  ///< joint scratch batches (the most moving links in one step)
};

namespace {
/// The most links one fused step holds (each gives at most two operands: tip and J).
constexpr std::size_t kMaxRun = (detail::kMaxOperands - 1) / 2;
/// The most joint scratch batches per thread (beyond, joints share them).
constexpr std::size_t kMaxJointScratch = 64;
}  // namespace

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
    p.joints = 0;
    // The links below top on the paths, parents first (by depth, then id).
    std::unordered_map<FrameId, std::size_t> index_of;
    std::vector<FrameId> nodes;
    const auto collect = [&](FrameId n) {
        for (; n != top && !index_of.count(n); n = *tree_.parent(n)) {
            index_of.emplace(n, 0);
            nodes.push_back(n);
        }
    };
    collect(base);
    for (const FrameId f : frames) collect(f);
    std::sort(nodes.begin(), nodes.end(),
              [&](FrameId a, FrameId b) { return depth_[a] != depth_[b] ? depth_[a] < depth_[b] : a < b; });
    for (std::size_t k = 0; k < nodes.size(); ++k) index_of[nodes[k]] = k;
    const std::size_t none = ~std::size_t(0);
    const auto parent_of = [&](std::size_t k) {
        const FrameId par = *tree_.parent(nodes[k]);
        return par == top ? none : index_of.at(par);
    };
    // Outputs; which links are written directly (base == top: χ_{f,(top)} is the answer)
    // and which are read after the sweep (pinned).
    std::vector<std::ptrdiff_t> direct(nodes.size(), -1);
    std::vector<bool> pinned(nodes.size(), false);
    p.outputs.resize(frames.size());
    std::vector<std::size_t> out_node(frames.size(), none), base_node(frames.size(), none);
    for (std::size_t k = 0; k < frames.size(); ++k) {
        const FrameId f = frames[k];
        auto& o = p.outputs[k];
        if (base == top) {
            if (f == top) {
                o.kind = Plan::Kind::identity;
            } else if (direct[index_of[f]] < 0) {
                direct[index_of[f]] = std::ptrdiff_t(k);
                o.kind = Plan::Kind::direct;
            } else {
                o.kind = Plan::Kind::copy;
                o.a = direct[index_of[f]];
            }
        } else if (f == base) {
            o.kind = Plan::Kind::identity;
        } else if (f == top) {
            o.kind = Plan::Kind::inverse;
            base_node[k] = index_of[base];
            pinned[index_of[base]] = true;
        } else {
            o.kind = Plan::Kind::relative;
            out_node[k] = index_of[f], base_node[k] = index_of[base];
            pinned[index_of[f]] = pinned[index_of[base]] = true;
        }
    }
    // Fusion: a link nobody reads but its only child goes into the child's pass.
    std::vector<std::size_t> children(nodes.size(), 0), run(nodes.size(), 1);
    for (std::size_t k = 0; k < nodes.size(); ++k)
        if (const std::size_t par = parent_of(k); par != none) ++children[par];
    std::vector<bool> fused(nodes.size(), false);
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        const std::size_t par = parent_of(k);
        run[k] = par != none && fused[par] ? run[par] + 1 : 1;
        fused[k] = direct[k] < 0 && !pinned[k] && children[k] == 1 && run[k] < kMaxRun;
    }
    // The steps (materialized links), each reading its first unfused ancestor; slots
    // are freed after their last reader, and a last reader not written to an output
    // takes the slot over (in place: X = … >> X).
    std::vector<std::size_t> readers(nodes.size(), 0), base_of(nodes.size(), none);
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        std::size_t b = parent_of(k);
        while (b != none && fused[b]) b = parent_of(b);
        base_of[k] = b;
        if (!fused[k] && b != none) ++readers[b];
    }
    std::vector<std::ptrdiff_t> free_slots, slot_of(nodes.size(), -1), step_of(nodes.size(), -1);
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        if (fused[k]) continue;
        typename Plan::Step st;
        for (std::size_t n = k;; n = parent_of(n)) {
            st.nodes.push_back(nodes[n]);
            if (n != k && !fused[n]) {  // (not reached: the loop stops at base_of)
                st.nodes.pop_back();
                break;
            }
            const std::size_t up = parent_of(n);
            if (up == none || up == base_of[k]) break;
        }
        // Each moving link its own joint scratch (up to kMaxJointScratch, then shared), so
        // the constant components written there stay valid from block to block.
        for (const FrameId n : st.nodes)
            if (edges_[n].moving) st.joints.push_back(p.joints++ % kMaxJointScratch);
        const std::size_t b = base_of[k];
        st.base = b == none ? kTop : step_of[b];
        std::ptrdiff_t freed = -1;
        if (b != none && --readers[b] == 0 && !pinned[b] && direct[b] < 0) freed = slot_of[b];
        std::ptrdiff_t s = -1;
        if (direct[k] < 0) {
            if (freed >= 0) {
                s = freed, freed = -1;
            } else if (!free_slots.empty()) {
                s = free_slots.back(), free_slots.pop_back();
            } else {
                s = std::ptrdiff_t(p.slots++);
            }
        }
        if (freed >= 0) free_slots.push_back(freed);
        slot_of[k] = s;
        st.slot = s;
        st.out = direct[k];
        step_of[k] = std::ptrdiff_t(p.steps.size());
        p.steps.push_back(std::move(st));
    }
    for (std::size_t k = 0; k < frames.size(); ++k) {
        if (out_node[k] != none) p.outputs[k].a = step_of[out_node[k]];
        if (base_node[k] != none) p.outputs[k].b = step_of[base_node[k]];
    }
    return p;
}

namespace {

/// One operand of a step's chain: a fixed frame, a joint's scratch batch or the X of an
/// earlier step.
template <class T>
struct Operand {
    bool single = false;
    Frame<T> frame;
    std::ptrdiff_t joint = -1;  ///< joint scratch index
    bool base = false;          ///< the step's base
    detail::Step<T> step{};     ///< a fixed frame as the batch engine holds it
};

}  // namespace

template <class T>
void Robot<T>::run(const JointStates<T>& s, const Plan& p, std::span<MovingFrameBatch<T>* const> out) const {
    check_states(s);
    const std::size_t m = s.samples();
    for (MovingFrameBatch<T>* o : out)
        if (o->size() != m) *o = MovingFrameBatch<T>(m);
    if (m == 0) return;
    // Each step's operands, consecutive fixed frames folded into one (once per call).
    std::vector<std::vector<Operand<T>>> ops(p.steps.size());
    for (std::size_t k = 0; k < p.steps.size(); ++k) {
        std::ptrdiff_t joint = 0;
        const auto push_single = [&](const Frame<T>& f) {
            if (!ops[k].empty() && ops[k].back().single)
                ops[k].back().frame = ops[k].back().frame >> f;
            else
                ops[k].push_back({true, f, -1, false, {}});
            ops[k].back().step = detail::step_of(detail::pose(ops[k].back().frame));
        };
        for (const FrameId n : p.steps[k].nodes) {
            const Edge& e = edges_[n];
            if (!e.moving) {
                push_single(e.origin);
                continue;
            }
            if (e.has_tip) push_single(e.tip);
            ops[k].push_back({false, Frame<T>(), joint++, false, {}});
        }
        if (p.steps[k].base != kTop) ops[k].push_back({false, Frame<T>(), -1, true, {}});
    }
    const std::size_t blocks = std::max<std::size_t>(1, m / kBlock);
    const std::size_t block = std::min(m, kBlock);
    const auto run_block = [&](std::size_t b) {
        Scratch<T>& sc = scratch<T>();
        sc.ensure(p.slots, std::min(p.joints, kMaxJointScratch), kBlock);
        const std::size_t i0 = b * kBlock;
        const std::size_t n = b + 1 == blocks ? m - i0 : kBlock;
        // The last block may be longer than the scratch (up to 2·kBlock − 1): in parts.
        for (std::size_t j0 = 0; j0 < n; j0 += block) {
            const std::size_t len = std::min(block, n - j0);
            const std::size_t at = i0 + j0;
            std::vector<MovingFrameBatchView<T>>& x = sc.views;  // one per step (capacity kept)
            x.clear();
            for (std::size_t k = 0; k < p.steps.size(); ++k) {
                const auto& st = p.steps[k];
                x.push_back(st.out >= 0 ? sub<T>(*out[std::size_t(st.out)], at, len)
                                        : sub<T>(sc.slots[std::size_t(st.slot)], 0, len));
                MovingFrameBatchView<T>& dst = x.back();
                const std::vector<Operand<T>>& o = ops[k];
                if (o.size() == 1 && o[0].single) {  // a fixed link of top
                    fill_constant<T>(dst, MovingFrame<T>(o[0].frame));
                    continue;
                }
                if (o.size() == 1) {  // a joint of top: its frame is the result
                    fill_joint(edges_[st.nodes[0]], s, at, len, dst);
                    continue;
                }
                std::size_t jn = 0;
                for (const FrameId node : st.nodes)
                    if (edges_[node].moving) {
                        const Edge& e = edges_[node];
                        const std::size_t js = st.joints[jn++];
                        MovingFrameBatch<T>& scratch_j = sc.joints[js];
                        auto& key = sc.constants_of[js];
                        const bool there = key == std::pair<std::uint64_t, FrameId>(uid_, node);
                        if (!there && e.type != JointType::prismatic) {  // once per joint and thread
                            for (std::size_t c = 0; c < 3; ++c) {
                                std::fill_n(scratch_j.component(detail::layout::pos + c), scratch_j.size(),
                                            e.origin.pos()[Eigen::Index(c)]);
                                std::fill_n(scratch_j.component(detail::layout::vel + c), scratch_j.size(), T(0));
                                std::fill_n(scratch_j.component(detail::layout::acc + c), scratch_j.size(), T(0));
                            }
                            key = {uid_, node};
                        } else if (e.type == JointType::prismatic) {
                            key = {0, 0};
                        }
                        MovingFrameBatchView<T> j = sub<T>(scratch_j, 0, len);
                        fill_joint(e, s, at, len, j, e.type != JointType::prismatic, true);
                    }
                // dst = o[0] >> o[1] >> …: one chain of the batch engine (the kernel of its
                // >>), the joints given in rates form (ω, α: no q̇, q̈ to fill and convert).
                // dst may be exactly the base (in place), which the chain allows.
                detail::Operand<T> chain[detail::kMaxOperands];
                std::size_t joint = 0;
                for (std::size_t q = 0; q < o.size(); ++q) {
                    if (o[q].single) {
                        chain[q] = detail::to_operand(o[q].step);
                    } else if (o[q].base) {
                        chain[q] = detail::to_operand(detail::step_of(x[std::size_t(st.base)]));
                    } else {
                        chain[q] = detail::to_operand(detail::step_of(sub<T>(sc.joints[st.joints[joint++]], 0, len)));
                        chain[q].rates = true;
                    }
                }
                detail::run_chain_moving_frames(chain, o.size(), dst.components(), len);
            }
            for (std::size_t k = 0; k < p.outputs.size(); ++k) {
                const auto& o = p.outputs[k];
                if (o.kind == Plan::Kind::direct) continue;
                MovingFrameBatchView<T> dst = sub<T>(*out[k], at, len);
                switch (o.kind) {
                    case Plan::Kind::identity: fill_constant<T>(dst, MovingFrame<T>()); break;
                    case Plan::Kind::copy: dst = sub<T>(*out[std::size_t(o.a)], at, len); break;
                    case Plan::Kind::relative: dst = x[std::size_t(o.a)] << x[std::size_t(o.b)]; break;
                    case Plan::Kind::inverse: dst = !x[std::size_t(o.b)]; break;
                    case Plan::Kind::direct: break;
                }
            }
        }
    };
    if (blocks == 1) {
        run_block(0);
    } else {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, blocks, 1),
            [&](const tbb::blocked_range<std::size_t>& r) {
                for (std::size_t b = r.begin(); b != r.end(); ++b) run_block(b);
            },
            tbb::static_partitioner());
    }
}

// ---------------------------------------------------------------------------------
// forward

template <class T>
void Robot<T>::forward(const JointStates<T>& s, std::span<const FrameId> frames, FrameId base,
                       std::span<MovingFrameBatch<T>* const> out) const {
    if (out.size() != frames.size())
        throw std::invalid_argument("tframe::Robot::forward: " + std::to_string(frames.size()) + " frames and " +
                                    std::to_string(out.size()) + " outputs");
    for (const FrameId f : frames)
        if (f >= tree_.size()) throw RobotError("tframe::Robot::forward: no frame with id " + std::to_string(f));
    if (base >= tree_.size()) throw RobotError("tframe::Robot::forward: no frame with id " + std::to_string(base));
    run(s, plan(frames, base), out);
}

template <class T>
void Robot<T>::forward(const JointStates<T>& s, std::string_view frame, MovingFrameBatch<T>& out) const {
    const FrameId f = frame_id(frame);
    MovingFrameBatch<T>* o = &out;
    forward(s, std::span<const FrameId>(&f, 1), root_, std::span<MovingFrameBatch<T>* const>(&o, 1));
}

template <class T>
MovingFrameBatch<T> Robot<T>::forward(const JointStates<T>& s, std::string_view frame) const {
    MovingFrameBatch<T> out(s.samples());
    forward(s, frame, out);
    return out;
}

template <class T>
void Robot<T>::forward(const JointStates<T>& s, std::string_view frame, std::string_view base,
                       MovingFrameBatch<T>& out) const {
    const FrameId f = frame_id(frame);
    MovingFrameBatch<T>* o = &out;
    forward(s, std::span<const FrameId>(&f, 1), frame_id(base), std::span<MovingFrameBatch<T>* const>(&o, 1));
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
void Robot<T>::forward_all(const JointStates<T>& s, std::vector<MovingFrameBatch<T>>& out) const {
    out.resize(tree_.size());
    std::vector<FrameId> ids(tree_.size());
    std::vector<MovingFrameBatch<T>*> ptr(tree_.size());
    for (FrameId n = 0; n < tree_.size(); ++n) ids[n] = n, ptr[n] = &out[n];
    forward(s, ids, root_, ptr);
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
    check_states(s);
    const FrameId f = frame_id(frame);
    const FrameId b = base.empty() ? root_ : frame_id(base);
    const std::size_t m = s.samples(), nj = joint_count();
    // The joints between f and b; each moves f (relative to b) with the sign of its side.
    const FramePath path = tree_.path(f, b);
    struct Col {
        FrameId link;  // the joint's child
        T sign;        // +1 on f's side, −1 on b's side
    };
    std::vector<Col> cols;
    for (const FrameId n : path.up)
        if (edges_[n].moving) cols.push_back({n, T(1)});
    for (const FrameId n : path.down)
        if (edges_[n].moving) cols.push_back({n, T(-1)});
    // The frames needed, relative to the root: f, b and every such joint's parent.
    std::vector<FrameId> need{f, b};
    for (const Col& c : cols) need.push_back(*tree_.parent(c.link));
    std::vector<MovingFrameBatch<T>> x(need.size());
    std::vector<MovingFrameBatch<T>*> ptr;
    for (auto& v : x) ptr.push_back(&v);
    forward(s, need, root_, ptr);
    if (out.samples() != m || out.joints() != nj) out.resize(m, nj);
    else
        for (std::size_t r = 0; r < 6; ++r)
            for (std::size_t c = 0; c < nj; ++c) std::fill(out.entry(r, c).begin(), out.entry(r, c).end(), T(0));
    using namespace detail;
    const auto get3 = [](const MovingFrameBatch<T>& v, std::size_t k, std::size_t i) {
        return V3<T>{v.component(k)[i], v.component(k + 1)[i], v.component(k + 2)[i]};
    };
    const auto get4 = [](const MovingFrameBatch<T>& v, std::size_t k, std::size_t i) {
        return Q4<T>{v.component(k)[i], v.component(k + 1)[i], v.component(k + 2)[i], v.component(k + 3)[i]};
    };
    for (std::size_t k = 0; k < cols.size(); ++k) {
        const Edge& e = edges_[cols[k].link];
        const MovingFrameBatch<T>& xp = x[2 + k];
        const V3<T> ro = lanes(e.origin.pos()), ap = lanes(e.axis_parent);
        const T w = cols[k].sign * e.multiplier;
        const std::size_t c = std::size_t(e.column);
        T* J[6];
        for (std::size_t r = 0; r < 6; ++r) J[r] = out.entry(r, c).data();
        for (std::size_t i = 0; i < m; ++i) {
            // In root coordinates: the axis a = R_p (R_o n) and a point on it, p = r_p + R_p r_o.
            const M3<T> Rp = rotmat(get4(xp, layout::rot, i));
            const V3<T> a = rotate(Rp, ap);
            const V3<T> pk = get3(xp, layout::pos, i) + rotate(Rp, ro);
            const V3<T> pf = get3(x[0], layout::pos, i);
            // Relative to b, in b coordinates: v = R_bᵀ(ṗ_f − ṗ_b − ω_b×(p_f − p_b)),
            // ω = R_bᵀ(ω_f − ω_b). A joint on f's side moves f by (a×(p_f − p_k), a); one
            // on b's side moves b, and −a×(p_b − p_k) − a×(p_f − p_b) = −a×(p_f − p_k): the
            // same column with the sign −1 (joints above the common ancestor cancel).
            const M3<T> Rb = rotmat(get4(x[1], layout::rot, i));
            const V3<T> zero{T(0), T(0), T(0)};
            const bool prismatic = e.type == JointType::prismatic;
            const V3<T> lin = prismatic ? a : cross(a, pf - pk);
            const V3<T> ang = prismatic ? zero : a;
            const V3<T> lb = rotate_back(Rb, lin), ab = rotate_back(Rb, ang);
            J[0][i] += w * lb.x, J[1][i] += w * lb.y, J[2][i] += w * lb.z;
            J[3][i] += w * ab.x, J[4][i] += w * ab.y, J[5][i] += w * ab.z;
        }
    }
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
