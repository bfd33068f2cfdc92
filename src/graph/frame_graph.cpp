// src/graph/frame_graph.cpp - the frame graph: building it (by hand or from a graph
// file), planning a lookup (the path cut into pieces: static runs, robot runs,
// trajectory edges), and running a plan over many times with the batch engine.
#include "tframe/frame_graph.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "src/input_file.hpp"
#include "src/thread_held.hpp"

namespace tframe {

const char* edge_kind_name(EdgeKind k) {
    switch (k) {
        case EdgeKind::root: return "root";
        case EdgeKind::fixed: return "static";
        case EdgeKind::robot: return "robot";
        case EdgeKind::trajectory: return "trajectory";
    }
    return "?";
}

template <class T>
struct FrameGraph<T>::Plan {
    struct Piece {
        enum Kind { fixed_run, robot_run, trajectory_edge } kind = fixed_run;
        bool inverted = false;         ///< trajectory: applied as << (its inverse)
        Frame<T> frame;                ///< fixed: the run's composition
        std::size_t source = 0;        ///< robot or trajectory index
        std::string from_link, to_link;  ///< robot: χ_{from_link,(to_link)} by forward
    };
    FrameId from = 0, to = 0;
    std::vector<Piece> pieces;
};

template <class T>
struct FrameGraph<T>::PlanCache {
    std::mutex mutex;
    std::map<std::pair<FrameId, FrameId>, std::shared_ptr<const Plan>> plans;
};

namespace {

/// The batches a lookup's pieces are evaluated into, one set per lookup in progress on a
/// thread (detail::ThreadHeld): a repeated lookup of the same size reuses them (no allocation).
template <class T>
struct Workspace {
    std::vector<std::unique_ptr<MovingFrameBatch<T>>> moving;
    std::vector<std::unique_ptr<FrameBatch<T>>> poses;
    std::vector<std::unique_ptr<JointStates<T>>> states;
    std::vector<std::unique_ptr<MovingFrameBatch<T>>> partial_moving;
    std::vector<std::unique_ptr<FrameBatch<T>>> partial_poses;

    template <class B>
    static B& slot(std::vector<std::unique_ptr<B>>& v, std::size_t k, std::size_t n) {
        while (v.size() <= k) v.push_back(std::make_unique<B>());
        if (v[k]->size() != n) *v[k] = B(n);
        return *v[k];
    }
    std::unique_ptr<JointStates<T>> whole;  // a lookup that is one robot piece: at all its times
    /// The joint states of slot k (kWhole: whole's), for n samples of robot r.
    static constexpr std::size_t kWhole = ~std::size_t(0);
    JointStates<T>& states_for(std::size_t k, const Robot<T>& r, std::size_t n) {
        if (k != kWhole)
            while (states.size() <= k) states.emplace_back();
        std::unique_ptr<JointStates<T>>& x = k == kWhole ? whole : states[k];
        if (!x || x->samples() != n || !x->belongs_to(r)) x = std::make_unique<JointStates<T>>(r, n);
        return *x;
    }
};


}  // namespace

// The index of a node that is a link of a robot (its root included) is kept beside its
// edge kind: Edge::source is the robot for kind robot; robot_of_ holds it for every link.

template <class T>
FrameGraph<T>::FrameGraph(std::string source) : tree_(std::move(source)), cache_(std::make_shared<PlanCache>()) {}
template <class T>
FrameGraph<T>::FrameGraph(const FrameGraph&) = default;
template <class T>
FrameGraph<T>::FrameGraph(FrameGraph&&) noexcept = default;
template <class T>
FrameGraph<T>& FrameGraph<T>::operator=(const FrameGraph&) = default;
template <class T>
FrameGraph<T>& FrameGraph<T>::operator=(FrameGraph&&) noexcept = default;
template <class T>
FrameGraph<T>::~FrameGraph() = default;

template <class T>
FrameGraphError FrameGraph<T>::error(const std::string& message) const {
    return FrameGraphError(source().empty() ? message : source() + ": " + message);
}

template <class T>
void FrameGraph<T>::invalidate() {
    cache_ = std::make_shared<PlanCache>();
}

template <class T>
typename FrameGraph<T>::Edge& FrameGraph<T>::edge_of(FrameId n) {
    if (edges_.size() < tree_.size()) edges_.resize(tree_.size());
    return edges_[n];
}

template <class T>
void FrameGraph<T>::add_static(std::string_view name, std::string_view parent, const Frame<T>& frame) {
    FrameId n;
    try {
        n = tree_.add(name, parent, frame);
    } catch (const FrameTreeError& e) {
        throw FrameGraphError(e.what());
    }
    invalidate();
    edge_of(n) = Edge{EdgeKind::fixed, 0, 0};
    edges_.resize(tree_.size());
}

template <class T>
std::size_t FrameGraph<T>::add_trajectory(std::string_view frame, std::string_view parent,
                                          std::shared_ptr<const Trajectory<T>> traj) {
    if (!traj) throw error("the trajectory of frame '" + std::string(frame) + "' is null");
    FrameId n;
    try {
        n = tree_.add(frame, parent, Frame<T>());
    } catch (const FrameTreeError& e) {
        throw FrameGraphError(e.what());
    }
    invalidate();
    const std::size_t index = trajectories_.size();
    trajectories_.push_back(TrajectoryEdge{std::move(traj), n});
    edge_of(n) = Edge{EdgeKind::trajectory, index, 0};
    edges_.resize(tree_.size());
    return index;
}

template <class T>
std::size_t FrameGraph<T>::add_robot(std::shared_ptr<const Robot<T>> robot, std::string_view parent,
                                     std::shared_ptr<const JointTrajectory<T>> joints, const Frame<T>& mount,
                                     std::string_view prefix) {
    if (!robot) throw error("a null robot");
    const Robot<T>& r = *robot;
    const std::string what = "the robot '" + r.name() + "'" +
                             (r.description().source.empty() ? std::string() : " (" + r.description().source + ")");
    if (!joints) throw error(what + " has no joint trajectory");
    // The table's columns against the robot's joints (by name; several columns for a
    // planar or floating joint).
    RobotEdge re;
    try {
        re.binding = joints->bind(r);
    } catch (const std::invalid_argument& e) {
        throw error(e.what());
    }
    // The links, on a copy of the tree (an error leaves the graph as it was).
    FrameTree<T> t = tree_;
    const std::string pre(prefix);
    const std::vector<std::string> links = r.frame_names();
    try {
        for (FrameId l = 0; l < FrameId(links.size()); ++l) {
            const std::optional<FrameId> p = r.parent(l);
            if (!p)
                t.add(pre + links[l], parent, mount);
            else
                t.add(pre + links[l], pre + links[*p], Frame<T>());
        }
    } catch (const FrameTreeError& e) {
        throw FrameGraphError(std::string(e.what()) + " (adding " + what + (pre.empty() ? "" : " as '" + pre + "'") +
                              ")");
    }
    tree_ = std::move(t);
    invalidate();
    const std::size_t index = robots_.size();
    re.robot = std::move(robot);
    re.joints = std::move(joints);
    re.prefix = pre;
    edges_.resize(tree_.size());
    for (FrameId l = 0; l < FrameId(links.size()); ++l) {
        const FrameId n = tree_.id(pre + links[l]);
        re.node_of_link.push_back(n);
        edges_[n] = r.parent(l) ? Edge{EdgeKind::robot, index, l} : Edge{EdgeKind::fixed, 0, 0};
    }
    robots_.push_back(std::move(re));
    return index;
}

template <class T>
std::vector<std::string> FrameGraph<T>::frames() const {
    std::vector<std::string> out;
    for (FrameId n = 0; n < FrameId(tree_.size()); ++n) out.push_back(tree_.name(n));
    return out;
}

template <class T>
FrameId FrameGraph<T>::id(std::string_view name) const {
    if (const auto i = tree_.find(name)) return *i;
    throw error("no frame '" + std::string(name) + "' in the frame graph");
}

template <class T>
std::optional<std::string> FrameGraph<T>::parent(std::string_view frame) const {
    const auto p = tree_.parent(id(frame));
    if (!p) return std::nullopt;
    return tree_.name(*p);
}

template <class T>
EdgeKind FrameGraph<T>::edge_kind(std::string_view frame) const {
    const FrameId n = id(frame);
    return n < edges_.size() ? edges_[n].kind : EdgeKind::root;
}

// ---- planning ----

template <class T>
std::shared_ptr<const typename FrameGraph<T>::Plan> FrameGraph<T>::plan(FrameId from, FrameId to) const {
    {
        std::lock_guard<std::mutex> lock(cache_->mutex);
        if (const auto it = cache_->plans.find({from, to}); it != cache_->plans.end()) return it->second;
    }
    FramePath path;
    try {
        path = tree_.path(from, to);
    } catch (const FrameTreeError& e) {
        throw FrameGraphError(e.what());
    }
    auto p = std::make_shared<Plan>();
    p->from = from, p->to = to;
    using Piece = typename Plan::Piece;
    // Each edge of the path as the step from frame a to frame b: χ_{a,(b)}.
    const auto step = [&](FrameId n, bool up) {
        const Edge& e = n < edges_.size() ? edges_[n] : Edge{};
        std::vector<Piece>& ps = p->pieces;
        switch (e.kind) {
            case EdgeKind::root: throw error("frame '" + tree_.name(n) + "' has no edge");  // (not on a path)
            case EdgeKind::fixed: {
                const Frame<T> f = up ? tree_.edge(n) : !tree_.edge(n);
                if (!ps.empty() && ps.back().kind == Piece::fixed_run)
                    ps.back().frame = ps.back().frame >> f;
                else
                    ps.push_back(Piece{Piece::fixed_run, false, f, 0, {}, {}});
                return;
            }
            case EdgeKind::robot: {
                const RobotEdge& re = robots_[e.source];
                const Robot<T>& r = *re.robot;
                const FrameId link = e.link, parent_link = *r.parent(link);
                const std::string& a = r.frame_name(up ? link : parent_link);
                const std::string& b = r.frame_name(up ? parent_link : link);
                if (!ps.empty() && ps.back().kind == Piece::robot_run && ps.back().source == e.source)
                    ps.back().to_link = b;
                else
                    ps.push_back(Piece{Piece::robot_run, false, Frame<T>(), e.source, a, b});
                return;
            }
            case EdgeKind::trajectory:
                ps.push_back(Piece{Piece::trajectory_edge, !up, Frame<T>(), e.source, {}, {}});
                return;
        }
    };
    for (const FrameId n : path.up) step(n, true);
    for (const FrameId n : path.down) step(n, false);
    // A robot run that went up and came down to where it started is the identity.
    std::erase_if(p->pieces, [](const Piece& x) { return x.kind == Piece::robot_run && x.from_link == x.to_link; });
    std::lock_guard<std::mutex> lock(cache_->mutex);
    return cache_->plans.emplace(std::pair{from, to}, std::move(p)).first->second;
}

template <class T>
std::string FrameGraph<T>::describe(std::string_view frame, std::string_view base) const {
    const FrameId f = id(frame);  // `frame` first: an error names the first unknown frame on every compiler
    const auto p = plan(f, id(base));
    std::string out;
    for (const auto& x : p->pieces) {
        if (!out.empty()) out += x.inverted ? " << " : " >> ";
        else if (x.inverted) out += "! ";
        switch (x.kind) {
            case Plan::Piece::fixed_run: out += "static"; break;
            case Plan::Piece::robot_run:
                out += "robot(" + robots_[x.source].prefix + robots_[x.source].robot->name() + ": " + x.from_link +
                       " -> " + x.to_link + ")";
                break;
            case Plan::Piece::trajectory_edge:
                out += "trajectory(" + tree_.name(trajectories_[x.source].node) + ")";
                break;
        }
    }
    return out.empty() ? "identity" : out;
}

template <class T>
std::pair<double, double> FrameGraph<T>::time_range(std::string_view frame, std::string_view base) const {
    const FrameId f = id(frame);  // `frame` first: an error names the first unknown frame on every compiler
    const auto p = plan(f, id(base));
    std::pair<double, double> r{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    for (const auto& x : p->pieces) {
        if (x.kind == Plan::Piece::trajectory_edge) {
            const Trajectory<T>& t = *trajectories_[x.source].traj;
            if (t.extrapolation() == Extrapolation::none)
                r = {std::max(r.first, t.start_time()), std::min(r.second, t.end_time())};
        } else if (x.kind == Plan::Piece::robot_run) {
            const JointTrajectory<T>& j = *robots_[x.source].joints;
            if (j.extrapolation() == Extrapolation::none)
                r = {std::max(r.first, j.start_time()), std::min(r.second, j.end_time())};
        }
    }
    return r;
}

// ---- running a plan ----

template <class T>
template <bool Moving, class Out>
void FrameGraph<T>::run(const Plan& p, std::span<const double> times, Out& out) const {
    using Piece = typename Plan::Piece;
    constexpr std::size_t K = Moving ? components(Kind::moving_frame) : components(Kind::frame);
    const std::size_t n = times.size();
    if (out.size() != n) out = Out(n);
    if (p.pieces.empty() || (p.pieces.size() == 1 && p.pieces[0].kind == Piece::fixed_run)) {
        const Frame<T> f = p.pieces.empty() ? Frame<T>() : p.pieces[0].frame;
        if constexpr (Moving) {
            const MovingFrame<T> m(f);
            for (std::size_t i = 0; i < n; ++i) out.set(i, m);
        } else {
            for (std::size_t i = 0; i < n; ++i) out.set(i, f);
        }
        return;
    }
    // Every edge's times first (before anything is written), naming the frame and the file.
    for (const Piece& x : p.pieces) {
        if (x.kind == Piece::fixed_run) continue;
        try {
            if (x.kind == Piece::trajectory_edge)
                trajectories_[x.source].traj->check_times(times);
            else
                robots_[x.source].joints->check_times(times);
        } catch (const TrajectoryError& e) {
            const std::string what = x.kind == Piece::trajectory_edge
                                         ? "the trajectory of frame '" + tree_.name(trajectories_[x.source].node) + "'"
                                         : "the joints of '" + robots_[x.source].prefix + x.from_link + "'";
            throw TrajectoryError((source().empty() ? std::string() : source() + ": ") + what + ": " + e.message());
        }
    }
    // The calling thread's workspace for this lookup (thread_held.hpp): a lookup nested on
    // the thread while TBB waits (a robot's forward runs its blocks on TBB's threads; a
    // user's parallel_for may run another lookup there) takes another.
    const detail::ThreadHeld<Workspace<T>> held;
    Workspace<T>& ws = *held;
    // Each batch piece at the times ts (a chunk), into its slot (a container of ts.size()).
    const auto evaluate = [&](const Piece& x, std::size_t slot, std::span<const double> ts, auto& into) {
        using B = std::decay_t<decltype(into)>;
        if (x.kind == Piece::trajectory_edge) {
            const Trajectory<T>& tr = *trajectories_[x.source].traj;
            if constexpr (std::is_same_v<B, MovingFrameBatch<T>>)
                tr.eval(ts, into);
            else
                tr.eval_poses(ts, into);
        } else {
            const RobotEdge& re = robots_[x.source];
            JointStates<T>& s = ws.states_for(slot, *re.robot, ts.size());
            re.joints->eval_at_checked_times(ts, s, re.binding, Moving);  // (checked above, once)
            if constexpr (std::is_same_v<B, MovingFrameBatch<T>>)
                re.robot->forward(s, x.from_link, x.to_link, into);
            else
                re.robot->forward_poses(s, x.from_link, x.to_link, into);
        }
    };
    if (p.pieces.size() == 1 && !p.pieces[0].inverted) {
        evaluate(p.pieces[0], Workspace<T>::kWhole, times, out);  // one piece: straight into the result
        return;
    }
    // Chunks of kChunk times: every piece of a chunk evaluated into the workspace (which
    // then stays in the cache), then the chunk's pieces as operands of one chain (the
    // batch engine's >>, << and !), into the chunk's part of the result.
    constexpr std::size_t kChunk = 512;
    for (std::size_t c0 = 0; c0 < n; c0 += kChunk) {
        const std::size_t m = std::min(kChunk, n - c0);
        const std::span<const double> ts = times.subspan(c0, m);
        const std::size_t tail = m == kChunk ? 0 : 1;  // (a last short chunk has slots of its own)
        std::array<T*, K> oc;
        for (std::size_t k = 0; k < K; ++k) oc[k] = out.component(k) + c0;
        SoaView<T, K> out_chunk(oc, m);
        const auto batch_slot = [&](std::size_t k) -> Soa<T, K>& {
            if constexpr (Moving) return Workspace<T>::slot(ws.moving, 2 * k + tail, m);
            else return Workspace<T>::slot(ws.poses, 2 * k + tail, m);
        };
        std::optional<BatchExpr<T, K>> e;
        e.emplace();
        std::size_t ops = 0, partial = 0;
        for (std::size_t k = 0; k < p.pieces.size(); ++k) {
            const Piece& x = p.pieces[k];
            if (ops + 1 >= BatchExpr<T, K>::kMaxSteps && k + 1 < p.pieces.size()) {  // (a long path: part of it first)
                Soa<T, K>& part = [&]() -> Soa<T, K>& {
                    if constexpr (Moving) return Workspace<T>::slot(ws.partial_moving, 2 * partial + tail, m);
                    else return Workspace<T>::slot(ws.partial_poses, 2 * partial + tail, m);
                }();
                e->eval_into(part);
                e.emplace();
                e->append(part, false, ">>");
                partial ^= 1;
                ops = 1;
            }
            if (x.kind == Piece::fixed_run) {
                e->append(x.frame, false, ">>");
            } else {
                Soa<T, K>& b = batch_slot(k);
                evaluate(x, 2 * k + tail, ts, b);
                e->append(b, x.inverted, x.inverted ? "<<" : ">>");
            }
            ++ops;
        }
        e->eval_into(out_chunk);
    }
}

template <class T>
void FrameGraph<T>::lookup(FrameId frame, FrameId base, std::span<const double> times,
                           MovingFrameBatch<T>& out) const {
    run<true>(*plan(frame, base), times, out);
}
template <class T>
void FrameGraph<T>::lookup(std::string_view frame, std::string_view base, std::span<const double> times,
                           MovingFrameBatch<T>& out) const {
    const FrameId f = id(frame);
    lookup(f, id(base), times, out);
}
template <class T>
MovingFrameBatch<T> FrameGraph<T>::lookup(std::string_view frame, std::string_view base,
                                          std::span<const double> times) const {
    MovingFrameBatch<T> out(times.size());
    lookup(frame, base, times, out);
    return out;
}
template <class T>
void FrameGraph<T>::lookup_poses(FrameId frame, FrameId base, std::span<const double> times,
                                 FrameBatch<T>& out) const {
    run<false>(*plan(frame, base), times, out);
}
template <class T>
void FrameGraph<T>::lookup_poses(std::string_view frame, std::string_view base, std::span<const double> times,
                                 FrameBatch<T>& out) const {
    const FrameId f = id(frame);
    lookup_poses(f, id(base), times, out);
}
template <class T>
FrameBatch<T> FrameGraph<T>::lookup_poses(std::string_view frame, std::string_view base,
                                          std::span<const double> times) const {
    FrameBatch<T> out(times.size());
    lookup_poses(frame, base, times, out);
    return out;
}
template <class T>
MovingFrame<T> FrameGraph<T>::lookup(std::string_view frame, std::string_view base, double t) const {
    MovingFrameBatch<T> out(1);
    lookup(frame, base, std::span<const double>(&t, 1), out);
    return out.get(0);
}

// ---- from a graph file ----

namespace {

std::string resolved(const std::string& graph_path, const std::string& entry) {
    const std::filesystem::path p(entry);
    if (p.is_absolute()) return entry;
    const std::filesystem::path dir = std::filesystem::path(graph_path).parent_path();
    return dir.empty() ? entry : (dir / p).string();
}

/// A named file's text, with the checks of every text input (a regular file; at most 1 GiB).
std::string read_text(const std::string& path, const std::string& where, const char* what) {
    if (const std::string why = detail::not_a_regular_file(path); !why.empty())
        throw FrameGraphError(where + ": " + path + " " + why + ", not " + what);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FrameGraphError(where + ": cannot open " + what + " " + path);
    std::string text;
    char buffer[1 << 16];
    constexpr std::size_t kMax = std::size_t(1) << 30;
    while (in) {
        in.read(buffer, sizeof buffer);
        text.append(buffer, std::size_t(in.gcount()));
        if (text.size() > kMax) throw FrameGraphError(where + ": " + path + " is larger than 1 GiB");
    }
    if (in.bad()) throw FrameGraphError(where + ": cannot read " + path);
    return text;
}

}  // namespace

template <class T>
FrameGraph<T> FrameGraph<T>::load(const std::string& path) {
    GraphSources src;
    src.name = path;
    src.text = read_graph_text(path);
    const GraphFile file = parse_graph_file(src.text, path);
    for (const GraphRobotEntry& r : file.robots) {
        for (const std::string* f : {&r.urdf, &r.joints})
            if (!src.files.count(*f))
                src.files[*f] = read_text(resolved(path, *f), r.where, f == &r.urdf ? "a URDF file" : "a joint table");
    }
    for (const GraphTrajectoryEntry& t : file.trajectories)
        if (!src.files.count(t.tum)) src.files[t.tum] = read_text(resolved(path, t.tum), t.where, "a TUM trajectory");
    return from_sources(src);
}

template <class T>
FrameGraph<T> FrameGraph<T>::from_sources(const GraphSources& src) {
    const GraphFile file = parse_graph_file(src.text, src.name);
    FrameGraph g(src.name);
    const FrameTree<double>& ct = file.chain.tree;
    for (FrameId n = 0; n < FrameId(ct.size()); ++n) {
        if (const auto p = ct.parent(n))
            g.add_static(ct.name(n), ct.name(*p), ct.edge(n).template cast<T>());
        else
            g.tree_.add_root(ct.name(n));
    }
    g.edges_.resize(g.tree_.size());
    const auto text_of = [&](const std::string& f, const std::string& where) -> const std::string& {
        const auto it = src.files.find(f);
        if (it == src.files.end()) throw FrameGraphError(where + ": the sources hold no file '" + f + "'");
        return it->second;
    };
    for (const GraphRobotEntry& r : file.robots) {
        const std::string urdf_path = resolved(src.name, r.urdf), joints_path = resolved(src.name, r.joints);
        try {
            auto robot = std::make_shared<const Robot<T>>(parse_urdf_description(text_of(r.urdf, r.where), urdf_path));
            std::istringstream in(text_of(r.joints, r.where));
            auto joints = std::make_shared<const JointTrajectory<T>>(
                JointTrajectory<T>::parse_csv(in, joints_path, r.interp, r.extrapolation));
            // (add_robot's messages without the graph's name: the entry says where)
            g.tree_.set_source({});
            try {
                g.add_robot(std::move(robot), r.parent, std::move(joints), r.mount.template cast<T>(), r.prefix);
            } catch (...) {
                g.tree_.set_source(src.name);
                throw;
            }
            g.tree_.set_source(src.name);
        } catch (const FrameGraphError& e) {
            throw FrameGraphError(r.where + ": " + e.message());
        } catch (const std::exception& e) {
            throw FrameGraphError(r.where + ": " + detail::message_of(e));
        }
    }
    for (const GraphTrajectoryEntry& t : file.trajectories) {
        const std::string tum_path = resolved(src.name, t.tum);
        try {
            std::istringstream in(text_of(t.tum, t.where));
            auto traj = std::make_shared<const Trajectory<T>>(
                Trajectory<T>::parse_tum(in, tum_path, t.interp, t.extrapolation));
            g.tree_.set_source({});
            try {
                g.add_trajectory(t.frame, t.parent, std::move(traj));
            } catch (...) {
                g.tree_.set_source(src.name);
                throw;
            }
            g.tree_.set_source(src.name);
        } catch (const std::exception& e) {
            throw FrameGraphError(t.where + " (" + tum_path + "): " + detail::message_of(e));
        }
    }
    g.from_ = file.chain.from;
    g.to_ = file.chain.to;
    g.sources_ = src;
    return g;
}

template class FrameGraph<float>;
template class FrameGraph<double>;

}  // namespace tframe
