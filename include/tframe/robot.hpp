// tframe/robot.hpp - robots: kinematic trees whose edges are frames (fixed frames, and
// joints whose frame is a function of the joint's q, q̇, q̈), evaluated for M samples at
// once with the batch engine (docs/robots.md).
//
//   tframe::Robot<double> r = tframe::load_urdf<double>("ur5.urdf");
//   tframe::JointStates<double> s(r, M);          // M samples, all zero
//   s.q("elbow_joint")[i] = 0.3;                  // std::span<T> of M values per joint
//   tframe::MovingFrameBatch<double> tool = r.forward(s, "tool0");         // χ_{tool0,(root)}
//   r.forward(s, "tool0", tool);                                          // into tool's storage
//   tframe::MovingFrameBatch<double> rel = r.forward(s, "tool0", "link3"); // χ_{tool0,(link3)}
//
// The model. Every link is a node of a FrameTree (frame_tree.hpp); the edge of a link c
// with parent p is its joint,
//
//   χ_{c,(p)} = tip >> J(θ, θ̇, θ̈)        J = χ_{joint frame moved by θ,(p)}
//
// where J is the moving frame of the joint's value: for a revolute (or continuous) joint
// with unit axis n (in the joint frame) and origin o = χ_{joint frame,(p)},
// J = MovingFrame(r_o, q_o ⊗ (cos θ/2, sin θ/2 n), 0, θ̇ n, 0, θ̈ n) (ω and α local);
// for a prismatic one J = MovingFrame(r_o + θ R_o n, q_o, θ̇ R_o n, 0, θ̈ R_o n, 0); for a
// fixed one J = o at rest. `tip` is a fixed frame (the identity for URDF joints; the
// x-offset and twist of a standard DH row). Evaluating a frame is >> along the tree:
// χ_{c,(root)} = χ_{c,(p)} >> χ_{p,(root)}, with every velocity and acceleration term,
// the batch chains' composition in rates form evaluated in one SIMD sweep per block of
// samples that keeps the links nobody asked for in registers (docs/robots.md,
// "Evaluation and cost"). Accelerations are classical (docs/notation.md), as everywhere
// in tframe.
//
// Mimic joints (θ = multiplier · θ_master + offset, and the rates scaled by the
// multiplier) are not columns of JointStates. Errors are RobotError, naming the source
// (file), the joint or frame and what was expected.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <array>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tframe/batch.hpp"
#include "tframe/checked.hpp"
#include "tframe/frame.hpp"
#include "tframe/frame_tree.hpp"
#include "tframe/joint_kind.hpp"
#include "tframe/moving_frame.hpp"

namespace tframe {

/// A robot model that cannot be built or a request it cannot answer: a file that does
/// not parse, an unsupported joint type, a cycle, two roots, an unknown link or joint,
/// joint states of another robot.
class RobotError : public FrameTreeError {
public:
    using FrameTreeError::FrameTreeError;
};

/// "revolute", "continuous", "prismatic", "fixed", "floating" or "planar" (joint_kind.hpp).
inline std::string_view joint_type_name(JointType type) { return joint_kind(type).name; }

/// One joint: the edge from `parent` to `child`,
/// χ_{child,(parent)} = tip >> (motion by θ along/about `axis` in the joint frame) >> origin.
struct JointDescription {
    std::string name;
    JointType type = JointType::fixed;
    std::string parent, child;
    /// χ_{joint frame,(parent)} (URDF: the joint's <origin xyz rpy>).
    Frame<double> origin;
    /// The joint axis in the joint frame (any non-zero finite length; normalized); a
    /// planar joint's normal.
    Vec3<double> axis = Vec3<double>::UnitZ();
    /// χ_{child,(moved joint frame)}: the identity in URDF, Tx(a)·Rx(α) in a standard DH row.
    Frame<double> tip;
    /// For a mimic joint: the joint it follows, θ = multiplier·θ_master + offset.
    std::string mimic;
    double multiplier = 1, offset = 0;
};

/// A robot as lists of links and joints, in any order (URDF, DH tables, or by hand).
struct RobotDescription {
    std::string name;
    /// Where it came from, for messages ("ur5.urdf"); may be empty.
    std::string source;
    std::vector<std::string> links;
    std::vector<JointDescription> joints;
};

/// DH conventions (docs/robots.md). Row i gives frame i relative to frame i−1:
///   standard (Denavit–Hartenberg):   T_i = Rz(θ_i) · Tz(d_i) · Tx(a_i) · Rx(α_i)
///   modified (Craig 1989):           T_i = Rx(α_{i−1}) · Tx(a_{i−1}) · Rz(θ_i) · Tz(d_i)
/// A modified row holds (a_{i−1}, α_{i−1}, d_i, θ_i). The joint variable adds to θ
/// (revolute) or d (prismatic); a fixed row is a constant frame.
enum class DhConvention { standard, modified };
struct DhRow {
    double a = 0, alpha = 0, d = 0, theta = 0;
    JointType type = JointType::revolute;
};

/// Parses URDF text with urdfdom; `source` names it in messages.
RobotDescription parse_urdf_description(const std::string& xml, const std::string& source = "<urdf>");
/// Reads a URDF file (the messages start with the path).
RobotDescription load_urdf_description(const std::string& path);

template <class T>
class JointStates;

/// The 6 × n geometric Jacobian of one frame's origin for M samples: J(i) maps the joint
/// rates of sample i to (ṙ, ω_par) of the frame relative to the base, both in base
/// coordinates: rows 0–2 linear, rows 3–5 angular; column j is joint j of JointStates
/// (a mimic joint adds its multiplier times its own column to its master's).
template <class T>
class JacobianBatch {
public:
    JacobianBatch() = default;
    JacobianBatch(std::size_t samples, std::size_t joints) { resize(samples, joints); }
    JacobianBatch(const JacobianBatch& o) : JacobianBatch(o.m_, o.n_) {
        if (o.data_) std::copy(o.data_.get(), o.data_.get() + 6 * n_ * stride_, data_.get());
    }
    JacobianBatch(JacobianBatch&&) noexcept = default;
    JacobianBatch& operator=(const JacobianBatch& o) {
        if (this != &o) {
            JacobianBatch c(o);
            *this = std::move(c);
        }
        return *this;
    }
    JacobianBatch& operator=(JacobianBatch&&) noexcept = default;
    /// New storage of zeros (each entry's M values 64-byte aligned, padded to an odd
    /// number of cache lines, as the batches' arrays).
    void resize(std::size_t samples, std::size_t joints) {
        constexpr std::size_t per_line = 64 / sizeof(T);
        std::size_t lines = (samples + per_line - 1) / per_line;
        if (lines % 2 == 0 && lines > 0) ++lines;
        const std::size_t stride = lines * per_line;
        if (joints != 0 && stride > std::numeric_limits<std::size_t>::max() / sizeof(T) / 6 / joints)
            throw std::bad_alloc();
        std::unique_ptr<T[], Free> mem;
        if (stride * joints > 0) {
            mem.reset(static_cast<T*>(std::aligned_alloc(64, 6 * joints * stride * sizeof(T))));
            if (!mem) throw std::bad_alloc();
            std::fill_n(mem.get(), 6 * joints * stride, T(0));
        }
        data_ = std::move(mem);
        m_ = samples, n_ = joints, stride_ = stride;
    }
    std::size_t samples() const { return m_; }
    /// Columns: one per velocity coordinate of JointStates.
    std::size_t joints() const { return n_; }
    std::size_t columns() const { return n_; }
    /// Entry (row, col) for every sample: M values.
    std::span<T> entry(std::size_t row, std::size_t col) { return {data_.get() + (row * n_ + col) * stride_, m_}; }
    std::span<const T> entry(std::size_t row, std::size_t col) const {
        return {data_.get() + (row * n_ + col) * stride_, m_};
    }
    /// The matrix of sample i.
    Eigen::Matrix<T, 6, Eigen::Dynamic> get(std::size_t i) const {
        Eigen::Matrix<T, 6, Eigen::Dynamic> J(6, Eigen::Index(n_));
        for (std::size_t r = 0; r < 6; ++r)
            for (std::size_t c = 0; c < n_; ++c) J(Eigen::Index(r), Eigen::Index(c)) = entry(r, c)[i];
        return J;
    }

private:
    struct Free {
        void operator()(T* p) const { std::free(p); }
    };
    std::size_t m_ = 0, n_ = 0, stride_ = 0;
    std::unique_ptr<T[], Free> data_;
};

namespace detail {
/// The joints with states (moving, not mimics), shared by the robot and its JointStates:
/// names, kinds, each joint's first coordinate (or floating frame) and first velocity
/// coordinate (Jacobian column). The storage holds M values per array: every coordinate's
/// q (in joint order), then every q̇, then every q̈, then the floating joints' frames (21
/// arrays each).
struct JointIndex {
    std::vector<std::string> names;
    std::vector<JointType> types;
    std::vector<std::size_t> first, first_velocity;
    std::size_t coordinates = 0, frames = 0, dof = 0;
    std::string source;
    /// Mimic joints, by name, and the joints they follow (masters[k] of mimics[k]); fixed
    /// joints: a clear message when one is given a value.
    std::vector<std::string> mimics, masters, fixed;
    std::size_t index(std::string_view name) const;
    void add(const std::string& name, JointType type) {
        names.push_back(name);
        types.push_back(type);
        first.push_back(type == JointType::floating ? frames : coordinates);
        first_velocity.push_back(dof);
        (type == JointType::floating ? frames : coordinates) += type == JointType::floating ? 1 : joint_kind(type).positions;
        dof += joint_kind(type).velocities;
    }
    std::size_t arrays() const { return 3 * coordinates + 21 * frames; }
    /// The storage array of array k of joint j (joint_state_arrays' order: coordinate c's
    /// q, q̇, q̈ at 3c, 3c + 1, 3c + 2; a frame's 21 components).
    std::size_t array(std::size_t j, std::size_t k) const {
        return types[j] == JointType::floating ? 3 * coordinates + 21 * first[j] + k
                                               : (k % 3) * coordinates + first[j] + k / 3;
    }
};
}  // namespace detail

/// A kinematic tree of links evaluated over many samples; T is float or double.
template <class T>
class Robot {
public:
    using Scalar = T;

    /// Builds the model; throws RobotError for a joint whose parent or child is not a
    /// link, a link with two parents, a cycle, no root or two roots, a zero or
    /// non-finite axis, a non-finite origin, a mimic joint whose master is unknown, fixed
    /// or a mimic cycle.
    explicit Robot(const RobotDescription& description);

    /// A serial chain from a DH table: frames "link0" (the base) … "linkN", joints
    /// "joint1" … "jointN" (fixed rows are fixed joints and are not in joint_names()).
    static Robot from_dh(std::span<const DhRow> rows, DhConvention convention, std::string name = "dh");
    static Robot from_dh(std::initializer_list<DhRow> rows, DhConvention convention, std::string name = "dh") {
        return from_dh(std::span<const DhRow>(rows.begin(), rows.size()), convention, std::move(name));
    }

    const std::string& name() const { return description_.name; }
    const RobotDescription& description() const { return description_; }
    /// The moving joints that are not mimics, in the order of JointStates' columns: a
    /// joint comes after the joints on its path from the root; siblings by name.
    const std::vector<std::string>& joint_names() const { return index_->names; }
    /// Every link, in FrameTree id order.
    std::vector<std::string> frame_names() const;
    std::size_t joint_count() const { return index_->names.size(); }
    /// Degrees of freedom: the velocity coordinates of the moving joints, one column each
    /// in a Jacobian.
    std::size_t dof() const { return index_->dof; }
    /// The kind of the joint of column j.
    JointType joint_type(std::size_t j) const { return index_->types.at(j); }
    /// The first velocity coordinate (Jacobian column) of joint j: its columns are
    /// velocity_index(j) … + joint_kind(joint_type(j)).velocities − 1.
    std::size_t velocity_index(std::size_t j) const { return index_->first_velocity.at(j); }
    std::size_t frame_count() const { return tree_.size(); }
    /// The column of a joint; throws RobotError naming it (and saying so for a mimic).
    std::size_t joint_index(std::string_view joint) const { return index_->index(joint); }
    /// Throws RobotError "no link 'x' in the robot 'name'".
    FrameId frame_id(std::string_view frame) const;
    FrameId root() const { return root_; }
    const std::string& root_name() const { return tree_.name(root_); }
    /// The parent link of link n (its joint's parent), none for the root: the topology.
    /// (Every frame of a robot comes from forward(); the robot exposes no tree of poses.)
    std::optional<FrameId> parent(FrameId n) const { return tree_.parent(n); }
    /// The name of link n (FrameId order, as frame_names()).
    const std::string& frame_name(FrameId n) const { return tree_.name(n); }
    /// For a mimic joint, the joint it follows (its master); for a fixed joint, itself
    /// with `fixed`; nothing for a joint with a column or no joint of that name: why a
    /// joint has no column, from the joint index.
    struct NoColumn {
        bool fixed = false;
        std::string master;
    };
    std::optional<NoColumn> without_column(std::string_view joint) const;

    /// χ_{frame,(root)} for every sample. Cost ∝ the length of frame's path.
    MovingFrameBatch<T> forward(const JointStates<T>& s, std::string_view frame) const;
    /// The same into out (resized only when its size is not s.samples(): otherwise no
    /// allocation of the result).
    void forward(const JointStates<T>& s, std::string_view frame, MovingFrameBatch<T>& out) const;
    /// χ_{frame,(base)}, base any link (moving or not): the two paths from their lowest
    /// common ancestor, then χ_{frame,(c)} << χ_{base,(c)}.
    MovingFrameBatch<T> forward(const JointStates<T>& s, std::string_view frame, std::string_view base) const;
    void forward(const JointStates<T>& s, std::string_view frame, std::string_view base,
                 MovingFrameBatch<T>& out) const;
    /// Several frames relative to base (the root when empty) in one sweep: every link on
    /// their paths is evaluated once.
    std::vector<MovingFrameBatch<T>> forward(const JointStates<T>& s, const std::vector<std::string>& frames,
                                             std::string_view base = {}) const;
    std::vector<MovingFrameBatch<T>> forward(const JointStates<T>& s, std::initializer_list<std::string_view> frames,
                                             std::string_view base = {}) const;
    /// The general form: out[k] = χ_{frames[k],(base)}, each resized to s.samples() if needed.
    void forward(const JointStates<T>& s, std::span<const FrameId> frames, FrameId base,
                 std::span<MovingFrameBatch<T>* const> out) const;
    /// χ_{link,(root)} for every link (index = FrameId; the root's is the identity), in
    /// one sweep that shares every parent's result: cost ∝ the number of links.
    std::vector<MovingFrameBatch<T>> forward_all(const JointStates<T>& s) const;
    void forward_all(const JointStates<T>& s, std::vector<MovingFrameBatch<T>>& out) const;
    /// Poses only: forward's poses {r, q} of χ_{frame,(base)} (base the root when empty),
    /// the same values (bit for bit where the backend has no FMA; to a few roundings where
    /// the compiler may fuse the two sweeps' a*b+c apart), in a sweep that neither reads the
    /// states' q̇, q̈ nor computes a rate (about half forward's work).
    FrameBatch<T> forward_poses(const JointStates<T>& s, std::string_view frame, std::string_view base = {}) const;
    void forward_poses(const JointStates<T>& s, std::string_view frame, std::string_view base,
                       FrameBatch<T>& out) const;
    void forward_poses(const JointStates<T>& s, std::span<const FrameId> frames, FrameId base,
                       std::span<FrameBatch<T>* const> out) const;
    /// χ_{frame,(base)} carrying the two names, for the checked algebra (checked.hpp).
    Named<MovingFrameBatch<T>> forward_named(const JointStates<T>& s, std::string_view frame,
                                             std::string_view base = {}) const;

    /// The geometric Jacobian of frame's origin relative to base (root when empty), in
    /// base coordinates (see JacobianBatch).
    JacobianBatch<T> jacobian(const JointStates<T>& s, std::string_view frame, std::string_view base = {}) const;
    void jacobian(const JointStates<T>& s, std::string_view frame, std::string_view base, JacobianBatch<T>& out) const;

    /// The per-call state of an evaluation, apart from the model (the robot, read-only
    /// and shareable): the steps of the sweep and of the Jacobian, the plans of its last
    /// few requests (a block's scratch is each TBB thread's own, shared by every call). The
    /// overloads below take one explicitly; every other call takes a per-thread default
    /// (a call nested on a thread while TBB waits takes another). A workspace serves any
    /// Robot<T> (a plan is reused only for the same request of the same model), one call
    /// at a time: a call with a workspace already in use (nested, or on another thread)
    /// throws RobotError and leaves it as it was. Warm (its requests seen once), a call
    /// into existing storage allocates nothing. Movable, not copyable; moved from, it is
    /// empty and fills again on its next call.
    class Workspace;
    void forward(const JointStates<T>& s, std::string_view frame, MovingFrameBatch<T>& out, Workspace& ws) const;
    void forward(const JointStates<T>& s, std::string_view frame, std::string_view base, MovingFrameBatch<T>& out,
                 Workspace& ws) const;
    void forward(const JointStates<T>& s, std::span<const FrameId> frames, FrameId base,
                 std::span<MovingFrameBatch<T>* const> out, Workspace& ws) const;
    void forward_all(const JointStates<T>& s, std::vector<MovingFrameBatch<T>>& out, Workspace& ws) const;
    void jacobian(const JointStates<T>& s, std::string_view frame, std::string_view base, JacobianBatch<T>& out,
                  Workspace& ws) const;

    /// Samples per block of the evaluation (fixed, so results do not depend on threads).
    static constexpr std::size_t kBlock = 256;

    /// One edge as evaluated (for tests and tools).
    struct Edge {
        bool moving = false;
        JointType type = JointType::fixed;
        std::string joint;
        /// JointStates column of the joint (of the master for a mimic); -1 when fixed.
        std::ptrdiff_t column = -1;
        T multiplier = 1, offset = 0;
        Frame<T> origin;  ///< χ_{joint frame,(parent)}
        Vec3<T> axis = Vec3<T>::UnitZ();  ///< unit, in the joint frame
        Vec3<T> axis_parent = Vec3<T>::UnitZ();  ///< R_o axis
        /// A planar joint's plane axes u, v in the joint frame (docs/robots.md).
        Vec3<T> u = Vec3<T>::UnitX(), v = Vec3<T>::UnitY();
        bool has_tip = false;
        Frame<T> tip;
    };
    const Edge& edge(FrameId n) const { return edges_.at(n); }

private:
    friend class JointStates<T>;
    struct Plan;
    Plan plan(std::span<const FrameId> frames, FrameId base) const;
    /// plan(frames, base), or the same request's plan that ws made last for this model.
    const Plan& last_plan(std::span<const FrameId> frames, FrameId base, Workspace& ws) const;
    /// B: MovingFrameBatch<T> (forward) or FrameBatch<T> (forward_poses).
    template <class B>
    void run(const JointStates<T>& s, const Plan& p, std::span<B* const> out, Workspace& ws) const;
    /// forward(s, frames, base, out, ws) with ws already held by the call.
    void evaluate(const JointStates<T>& s, std::span<const FrameId> frames, FrameId base,
                  std::span<MovingFrameBatch<T>* const> out, Workspace& ws) const;
    void check_states(const JointStates<T>& s) const;

    RobotDescription description_;
    FrameTree<T> tree_;
    FrameId root_ = 0;
    std::vector<Edge> edges_;             // by FrameId (the root's is unused)
    std::vector<std::uint32_t> depth_;    // by FrameId
    std::shared_ptr<const detail::JointIndex> index_;
};

template <class T>
class Robot<T>::Workspace {
public:
    Workspace();
    Workspace(Workspace&&) noexcept;
    Workspace& operator=(Workspace&&) noexcept;
    Workspace(const Workspace&) = delete;
    Workspace& operator=(const Workspace&) = delete;
    ~Workspace();

private:
    friend class Robot<T>;
    struct State;  // src/robot/robot.cpp
    std::unique_ptr<State> state_;
};

/// Joint positions, velocities and accelerations of one robot for M samples: one array
/// of M values per coordinate and quantity (zero on construction; a floating joint's
/// frame the identity at rest). Values are not checked: a NaN gives NaN results.
///
/// A joint of one coordinate (revolute, continuous, prismatic) is q(j), qd(j), qdd(j); a
/// planar one q(j, k), qd(j, k), qdd(j, k), k = 0, 1, 2 for x, y, θ; a floating one is the
/// moving frame frame(j) = χ_{moved joint frame,(joint frame)} (writable, 21 arrays: a
/// trajectory's eval or another robot's forward can write into it).
template <class T>
class JointStates {
public:
    /// Throws RobotError when the values cannot be counted in a size_t (std::bad_alloc
    /// when they cannot be allocated).
    JointStates(const Robot<T>& robot, std::size_t samples)
        : index_(robot.index_), m_(samples), data_(storage_size(*index_, samples), T(0)) {
        for (std::size_t j = 0; j < joint_count(); ++j)
            if (index_->types[j] == JointType::floating) std::fill_n(array(j, detail::layout::rot), m_, T(1));
    }

    std::size_t samples() const { return m_; }
    std::size_t joint_count() const { return index_->names.size(); }
    const std::vector<std::string>& joint_names() const { return index_->names; }
    /// The column of a joint; throws RobotError naming it.
    std::size_t index(std::string_view joint) const { return index_->index(joint); }
    JointType type(std::size_t j) const { return index_->types.at(j); }

    std::span<T> q(std::size_t j) { return coordinate(j, 0, 0); }
    std::span<T> qd(std::size_t j) { return coordinate(j, 0, 1); }
    std::span<T> qdd(std::size_t j) { return coordinate(j, 0, 2); }
    std::span<const T> q(std::size_t j) const { return coordinate(j, 0, 0); }
    std::span<const T> qd(std::size_t j) const { return coordinate(j, 0, 1); }
    std::span<const T> qdd(std::size_t j) const { return coordinate(j, 0, 2); }
    std::span<T> q(std::string_view joint) { return q(index(joint)); }
    std::span<T> qd(std::string_view joint) { return qd(index(joint)); }
    std::span<T> qdd(std::string_view joint) { return qdd(index(joint)); }
    std::span<const T> q(std::string_view joint) const { return q(index(joint)); }
    std::span<const T> qd(std::string_view joint) const { return qd(index(joint)); }
    std::span<const T> qdd(std::string_view joint) const { return qdd(index(joint)); }
    /// Coordinate k of a joint (a planar one's x, y, θ: k = 0, 1, 2).
    std::span<T> q(std::size_t j, std::size_t k) { return coordinate(j, k, 0, true); }
    std::span<T> qd(std::size_t j, std::size_t k) { return coordinate(j, k, 1, true); }
    std::span<T> qdd(std::size_t j, std::size_t k) { return coordinate(j, k, 2, true); }
    std::span<const T> q(std::size_t j, std::size_t k) const { return coordinate(j, k, 0, true); }
    std::span<const T> qd(std::size_t j, std::size_t k) const { return coordinate(j, k, 1, true); }
    std::span<const T> qdd(std::size_t j, std::size_t k) const { return coordinate(j, k, 2, true); }
    std::span<T> q(std::string_view joint, std::size_t k) { return q(index(joint), k); }
    std::span<T> qd(std::string_view joint, std::size_t k) { return qd(index(joint), k); }
    std::span<T> qdd(std::string_view joint, std::size_t k) { return qdd(index(joint), k); }
    /// A floating joint's state χ_{moved joint frame,(joint frame)}: a view of its 21
    /// arrays (writable; `s.frame("base_joint") = traj.eval(t)` writes into them).
    MovingFrameBatchView<T> frame(std::size_t j) { return MovingFrameBatchView<T>(frame_arrays(j), m_); }
    MovingFrameBatchView<const T> frame(std::size_t j) const {
        std::array<const T*, 21> a;
        const std::array<T*, 21> w = const_cast<JointStates*>(this)->frame_arrays(j);
        for (std::size_t k = 0; k < 21; ++k) a[k] = w[k];
        return MovingFrameBatchView<const T>(a, m_);
    }
    MovingFrameBatchView<T> frame(std::string_view joint) { return frame(index(joint)); }
    MovingFrameBatchView<const T> frame(std::string_view joint) const { return frame(index(joint)); }

    /// Array k of joint j's joint_state_arrays (its coordinates' q, q̇, q̈ in turn, or a
    /// floating joint's 21 components), M values. Every joint's q are one block of
    /// coordinates × M values (coordinates in joint order), then the q̇, the q̈, the frames.
    T* array(std::size_t j, std::size_t k) { return data_.data() + index_->array(j, k) * m_; }
    const T* array(std::size_t j, std::size_t k) const { return data_.data() + index_->array(j, k) * m_; }

    /// Whether these are states of robot r (the same joints).
    bool belongs_to(const Robot<T>& r) const {
        return index_ == r.index_ || (index_->names == r.index_->names && index_->types == r.index_->types);
    }

private:
    static std::size_t storage_size(const detail::JointIndex& index, std::size_t samples) {
        const std::size_t arrays = index.arrays();
        if (arrays != 0 && samples > std::numeric_limits<std::size_t>::max() / sizeof(T) / arrays)
            throw RobotError("JointStates: " + std::to_string(samples) + " samples of " +
                             std::to_string(index.names.size()) + " joints are more values than memory can address");
        return arrays * samples;
    }
    std::span<T> coordinate(std::size_t j, std::size_t k, std::size_t d, bool by_coordinate = false) {
        check(j, k, by_coordinate);
        return {array(j, 3 * k + d), m_};
    }
    std::span<const T> coordinate(std::size_t j, std::size_t k, std::size_t d, bool by_coordinate = false) const {
        check(j, k, by_coordinate);
        return {array(j, 3 * k + d), m_};
    }
    std::array<T*, 21> frame_arrays(std::size_t j);
    /// Throws std::out_of_range for a joint index past the end, RobotError for a
    /// coordinate the joint does not have (naming it and what it has).
    void check(std::size_t j, std::size_t k, bool by_coordinate) const {
        if (j >= joint_count() || k >= joint_kind(index_->types[j]).positions ||
            (!by_coordinate && joint_kind(index_->types[j]).positions != 1) || index_->types[j] == JointType::floating)
            fail(j, k, by_coordinate);
    }
    [[noreturn]] void fail(std::size_t j, std::size_t k, bool by_coordinate) const;

    std::shared_ptr<const detail::JointIndex> index_;
    std::size_t m_;
    std::vector<T> data_;
};

/// A robot from a URDF file / URDF text (urdfdom).
template <class T>
Robot<T> load_urdf(const std::string& path) {
    return Robot<T>(load_urdf_description(path));
}
template <class T>
Robot<T> parse_urdf(const std::string& xml, const std::string& source = "<urdf>") {
    return Robot<T>(parse_urdf_description(xml, source));
}

extern template class Robot<float>;
extern template class Robot<double>;
extern template class JointStates<float>;
extern template class JointStates<double>;

}  // namespace tframe
