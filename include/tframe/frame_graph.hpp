// tframe/frame_graph.hpp - one tree of named frames that move: static frames, robots
// driven by joint tables and bodies driven by pose trajectories, looked up in batch over
// many times with velocity and acceleration (docs/frame_graph.md).
//
//   auto g = tframe::FrameGraph<double>::load("rig.json");   // a chain file with robots, trajectories
//   tframe::MovingFrameBatch<double> m = g.lookup("camera", "world", times);  // χ_{camera,(world)}(t_i)
//   g.lookup("camera", "world", times, m);                   // into m's storage
//   tframe::FrameBatch<double> p = g.lookup_poses("camera", "world", times);  // poses only (cheaper)
//
// Each frame has at most one parent, and its edge χ_{frame,(parent)}(t) is one of
//   static      a fixed frame (a chain file's frames; a robot's mount on its parent);
//   robot       a link of a robot (a URDF mounted under any frame: its root link gets the
//               mount as its edge; its other links are the robot's joints), the joints
//               driven by a JointTrajectory (joint_trajectory.hpp);
//   trajectory  a pose trajectory (trajectory.hpp: TUM, linear or cubic).
// A robot's links are frames of the graph under its prefix ("left/" + link name), so a
// robot may be added twice.
//
// Lookup. χ_{a,(b)} is the path from a up to the lowest common ancestor c of a and b,
// then down to b: χ_{a,(b)} = e(a) >> e(parent of a) >> … >> !e(…) >> … >> !e(b), each edge
// a batch over the times. The path is planned once per (a, b) and cached: a run of static
// edges is one frame (composed once); a run of one robot's links is one call of the
// robot's forward(s, from, to) (its joints evaluated once at the times); a trajectory
// edge is one eval. The pieces are then composed by the batch engine's chain
// (batch/expr.hpp: >>, << and !) in one pass; a lookup that is a single piece writes
// straight into the result. Times: any order, double seconds; outside an edge's range
// that edge's extrapolation policy applies (none: TrajectoryError naming the frame,
// the file and the time). The batches the pieces are evaluated into are a workspace per
// thread: a repeated lookup of the same size allocates nothing.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tframe/batch.hpp"
#include "tframe/frame_tree.hpp"
#include "tframe/joint_trajectory.hpp"
#include "tframe/robot.hpp"
#include "tframe/trajectory.hpp"

namespace tframe {

/// A frame graph that cannot be built or a lookup it cannot answer; what() names the
/// file (if any) and the frame.
class FrameGraphError : public FrameTreeError {
public:
    using FrameTreeError::FrameTreeError;
};

enum class EdgeKind { root, fixed, robot, trajectory };
/// "root", "static", "robot", "trajectory".
const char* edge_kind_name(EdgeKind k);

// ---- the graph file ----
//
//   {"frames": [...],                                   (as a chain file: frame_tree.hpp)
//    "robots": [{"urdf": "ur5.urdf", "parent": "base", "joints": "arm.csv",
//                "interp": "cubic", "prefix": "left/", "pos": [...], "rpy": [...]}],
//    "trajectories": [{"tum": "odom.tum", "frame": "base", "parent": "world", "interp": "cubic"}],
//    "from": "camera", "to": "world"}
//
// Robots: "urdf", "parent" and "joints" (a JointTrajectory CSV naming every moving joint)
// required; "interp" ("linear" | "cubic", default cubic), "extrapolation" ("none" |
// "clamp" | "extend", default none), "prefix" (default none), the mount χ_{root link,
// (parent)} as a frame's "pos" and one rotation key ("quat_wxyz", "rpy", ...: frame_tree.hpp; default the
// identity), "comment". Trajectories: "tum", "frame", "parent" required; "interp",
// "extrapolation", "comment". Paths are relative to the graph file's folder. The rules of
// chain files hold (screened JSON, at most 16 MiB, 64 levels, each key once, nothing
// unknown); at most kMaxGraphEntries robots and as many trajectories.

inline constexpr std::size_t kMaxGraphEntries = 4096;

/// A robot entry of a graph file, as read (paths as written).
struct GraphRobotEntry {
    std::string urdf, parent, joints, prefix;
    Interp interp = Interp::cubic;
    Extrapolation extrapolation = Extrapolation::none;
    Frame<double> mount;
    std::string where;  ///< "rig.json: robots[0]" for messages
};
/// A trajectory entry of a graph file, as read.
struct GraphTrajectoryEntry {
    std::string tum, frame, parent;
    Interp interp = Interp::cubic;
    Extrapolation extrapolation = Extrapolation::none;
    std::string where;
};
/// A graph file's parts: the static frames (a chain file) and the entries.
struct GraphFile {
    ChainFile chain;
    std::vector<GraphRobotEntry> robots;
    std::vector<GraphTrajectoryEntry> trajectories;
};
/// Parses a graph file's text (src/frame_tree.cpp, the chain files' reader); `source`
/// names it in messages. Throws FrameTreeError.
GraphFile parse_graph_file(std::string_view text, const std::string& source = "<graph>");
/// A chain or graph file's text, read with the chain files' checks (a regular file, at
/// most kMaxChainFileBytes). Throws FrameTreeError naming the path.
std::string read_graph_text(const std::string& path);

/// The texts a graph was loaded from: the graph file and every file it names (by the
/// path as written in it). Enough to build the graph again elsewhere (pickling).
struct GraphSources {
    std::string name;  ///< the graph file's path (messages; the folder of relative paths)
    std::string text;
    std::map<std::string, std::string> files;
};

template <class T>
class FrameGraph {
public:
    using Scalar = T;

    explicit FrameGraph(std::string source = {});
    FrameGraph(const FrameGraph&);
    FrameGraph(FrameGraph&&) noexcept;
    FrameGraph& operator=(const FrameGraph&);
    FrameGraph& operator=(FrameGraph&&) noexcept;
    ~FrameGraph();

    /// A graph file (see above) and the files it names.
    static FrameGraph load(const std::string& path);
    /// The same from texts (GraphSources::files holds every file the graph names).
    static FrameGraph from_sources(const GraphSources& sources);
    /// What load read (empty for a graph built by hand).
    const GraphSources& sources() const { return sources_; }

    /// χ_{name,(parent)} = frame. Errors as FrameTree::add (a frame with two parents, a
    /// cycle, a bad name), naming the frame and the source.
    void add_static(std::string_view name, std::string_view parent, const Frame<T>& frame);
    /// A robot under `parent`: its root link (prefix + root_name()) gets the edge
    /// χ_{root,(parent)} = mount, its other links are frames prefix + link; `joints` drives
    /// every moving joint (a column per joint name; an unknown column or a joint without
    /// one is an error). Returns the robot's index.
    std::size_t add_robot(std::shared_ptr<const Robot<T>> robot, std::string_view parent,
                          std::shared_ptr<const JointTrajectory<T>> joints, const Frame<T>& mount = Frame<T>(),
                          std::string_view prefix = {});
    /// χ_{frame,(parent)}(t) = traj(t). Returns the trajectory's index.
    std::size_t add_trajectory(std::string_view frame, std::string_view parent,
                               std::shared_ptr<const Trajectory<T>> traj);

    const std::string& source() const { return tree_.source(); }
    std::size_t size() const { return tree_.size(); }
    /// Every frame, in id order (the order they were first named).
    std::vector<std::string> frames() const;
    bool has_frame(std::string_view name) const { return tree_.find(name).has_value(); }
    /// Throws FrameGraphError naming the frame and the source.
    FrameId id(std::string_view name) const;
    const std::string& name(FrameId n) const { return tree_.name(n); }
    std::optional<std::string> parent(std::string_view frame) const;
    EdgeKind edge_kind(std::string_view frame) const;
    const FrameTree<T>& tree() const { return tree_; }
    std::size_t robot_count() const { return robots_.size(); }
    std::size_t trajectory_count() const { return trajectories_.size(); }
    const Robot<T>& robot(std::size_t i) const { return *robots_.at(i).robot; }
    const JointTrajectory<T>& joints(std::size_t i) const { return *robots_.at(i).joints; }
    const Trajectory<T>& trajectory(std::size_t i) const { return *trajectories_.at(i).traj; }
    /// The frame trajectory i moves; the prefix of robot i's frames.
    const std::string& trajectory_frame(std::size_t i) const { return tree_.name(trajectories_.at(i).node); }
    const std::string& robot_prefix(std::size_t i) const { return robots_.at(i).prefix; }
    /// The file's default ends ("from", "to"), if it gave them.
    const std::optional<std::string>& default_from() const { return from_; }
    const std::optional<std::string>& default_to() const { return to_; }

    /// χ_{frame,(base)}(t_i) for every time, with velocity and acceleration (ṙ, r̈ in
    /// base coordinates, ω, α local: docs/notation.md).
    MovingFrameBatch<T> lookup(std::string_view frame, std::string_view base, std::span<const double> times) const;
    /// Into out (resized to times.size() if it has another size: then no allocation).
    void lookup(std::string_view frame, std::string_view base, std::span<const double> times,
                MovingFrameBatch<T>& out) const;
    void lookup(FrameId frame, FrameId base, std::span<const double> times, MovingFrameBatch<T>& out) const;
    /// Poses only.
    FrameBatch<T> lookup_poses(std::string_view frame, std::string_view base, std::span<const double> times) const;
    void lookup_poses(std::string_view frame, std::string_view base, std::span<const double> times,
                      FrameBatch<T>& out) const;
    void lookup_poses(FrameId frame, FrameId base, std::span<const double> times, FrameBatch<T>& out) const;
    /// One time.
    MovingFrame<T> lookup(std::string_view frame, std::string_view base, double t) const;

    /// The times a lookup of χ_{frame,(base)} answers: the intersection of the time ranges
    /// of its edges whose extrapolation is none ([−∞, ∞] when there are none).
    std::pair<double, double> time_range(std::string_view frame, std::string_view base) const;

    /// How a lookup is composed (for tests and tools): its pieces in order, e.g.
    /// "trajectory(base) >> static(2) >> robot(ur5: wrist_3_link -> base_link) ...".
    std::string describe(std::string_view frame, std::string_view base) const;

    /// The steps of a planned lookup (src/graph/frame_graph.cpp).
    struct Plan;

private:
    struct RobotEdge {
        std::shared_ptr<const Robot<T>> robot;
        std::shared_ptr<const JointTrajectory<T>> joints;
        typename JointTrajectory<T>::Binding binding;  // table columns -> JointStates
        std::string prefix;
        std::vector<FrameId> node_of_link;   // robot FrameId -> graph FrameId
    };
    struct TrajectoryEdge {
        std::shared_ptr<const Trajectory<T>> traj;
        FrameId node;
    };
    struct Edge {
        EdgeKind kind = EdgeKind::root;
        std::size_t source = 0;  // robot or trajectory index
        FrameId link = 0;        // robot: the link's id in its robot
    };
    struct PlanCache;

    FrameGraphError error(const std::string& message) const;
    std::shared_ptr<const Plan> plan(FrameId frame, FrameId base) const;
    template <bool Moving, class Out>
    void run(const Plan& p, std::span<const double> times, Out& out) const;
    void invalidate();
    Edge& edge_of(FrameId n);

    FrameTree<T> tree_;
    std::vector<Edge> edges_;  // by FrameId
    std::vector<RobotEdge> robots_;
    std::vector<TrajectoryEdge> trajectories_;
    std::optional<std::string> from_, to_;
    GraphSources sources_;
    std::shared_ptr<PlanCache> cache_;
};

extern template class FrameGraph<float>;
extern template class FrameGraph<double>;

}  // namespace tframe
