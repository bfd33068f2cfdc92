// tframe/frame_tree.hpp - a tree of named frames: each frame knows its parent and its
// pose in it, χ_{child,(parent)}; the frame of any node relative to any other is the
// composition along the path between them, with the checked algebra of checked.hpp.
//
//   tframe::FrameTree<double> tree;
//   tree.add("scanner", "tripod", Frame<double>(Vec3<double>(0, 0, 0.15), q_st));
//   tree.add("tripod", "world", Frame<double>(Vec3<double>(2, -1, 1.2), q_tw));
//   tframe::Named<Frame<double>> f = tree.resolve("scanner", "world");  // χ_{scanner,(world)}
//
//   tframe::ChainFile c = tframe::load_chain("rig.json");   // a chain file, see below
//   c.tree.resolve(*c.from, *c.to);
//
// Nodes have integer ids (FrameId, dense from 0, in the order names are first seen);
// a name that is only ever a parent is a root. The tree is the topology plus one fixed
// edge frame per non-root node; path() separates the walk from the values, so a caller
// with other edges (robots: joints whose frame is a function of q, q̇, q̈, evaluated per
// sample) composes the same path with compose() and an edge function of its own.
//
// Costs: add() is O(name length) amortized (cycles are caught at once with a union-find
// of the trees); path(), resolve() and compose() are O(path length): the two ends walk up
// in turns until one reaches a frame the other has passed.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <functional>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tframe/checked.hpp"
#include "tframe/error.hpp"
#include "tframe/frame.hpp"

namespace tframe {

/// A frame tree that cannot be built or has no answer: unknown frame, a cycle, a frame
/// defined twice, frames in different trees, a malformed chain file, an overflowing
/// result. what() names the file (if any), the frame and what was expected.
class FrameTreeError : public Error {
public:
    using Error::Error;
};

/// A node of a FrameTree.
using FrameId = std::uint32_t;

/// The longest frame name, in bytes.
inline constexpr std::size_t kMaxFrameNameBytes = 256;

/// The path between two frames of one tree: χ_{from,(to)} = e(up[0]) >> e(up[1]) >> …
/// >> !e(down[0]) >> !e(down[1]) >> …, with e(n) = χ_{n,(parent of n)}.
struct FramePath {
    FrameId from = 0, to = 0;
    /// The lowest frame that is an ancestor of both (or one of them).
    FrameId common = 0;
    /// from, its parent, … up to (not including) common.
    std::vector<FrameId> up;
    /// The child of common towards to, … down to to.
    std::vector<FrameId> down;
    std::size_t length() const { return up.size() + down.size(); }
};

template <class T>
class FrameTree {
public:
    using Scalar = T;

    FrameTree() = default;
    /// `source` names where the tree came from in messages ("rig.json"): with it,
    /// "rig.json: no frame 'x' in the chain file"; without, "no frame 'x' in the frame tree".
    explicit FrameTree(std::string source) : source_(std::move(source)) {}

    /// Adds χ_{name,(parent)} = frame; parent is created as a root if it is new. Returns
    /// name's id. Throws FrameTreeError if a name is empty, longer than
    /// kMaxFrameNameBytes or holds a NUL byte, if name already has a parent ("defined
    /// twice"), or if the edge would close a cycle (parent is name or below it).
    FrameId add(std::string_view name, std::string_view parent, const Frame<T>& frame) {
        check_name(name, "frame name");
        check_name(parent, "parent name");
        if (name == parent) throw error("frame '" + std::string(name) + "' cannot be its own parent");
        const std::optional<FrameId> existing = find(name);
        if (existing && parent_[*existing] != kNone)
            throw error("frame '" + std::string(name) + "' is defined twice (its parent is already '" +
                        names_[parent_[*existing]] + "')");
        const FrameId c = existing ? *existing : create(name);
        const FrameId p = node(parent);
        if (set_of(c) == set_of(p)) {  // c is a root (no parent yet), and p lies below it
            std::string cycle = "'" + names_[c] + "'";  // each frame, then its parent
            for (FrameId n = p; n != c; n = parent_[n]) cycle += " -> '" + names_[n] + "'";
            throw error("frame '" + names_[c] + "' with parent '" + names_[p] + "' closes a cycle: " + cycle + " -> '" +
                        names_[c] + "'");
        }
        unite(c, p);
        parent_[c] = p;
        edges_[c] = frame;
        return c;
    }
    /// Adds a root frame (a frame without a parent) if the name is new; returns its id.
    FrameId add_root(std::string_view name) {
        check_name(name, "frame name");
        return node(name);
    }

    std::size_t size() const { return names_.size(); }
    const std::string& source() const { return source_; }
    void set_source(std::string source) { source_ = std::move(source); }

    std::optional<FrameId> find(std::string_view name) const {
        const auto it = ids_.find(name);  // (by the view: a lookup allocates nothing)
        if (it == ids_.end()) return std::nullopt;
        return it->second;
    }
    /// Throws FrameTreeError "no frame 'x' in the frame tree" if there is none.
    FrameId id(std::string_view name) const {
        if (const auto i = find(name)) return *i;
        throw error("no frame '" + std::string(name) + "' in " + (source_.empty() ? "the frame tree" : "the chain file"));
    }
    const std::string& name(FrameId n) const { return names_.at(n); }
    /// The parent of n, or nothing for a root.
    std::optional<FrameId> parent(FrameId n) const {
        const FrameId p = parent_.at(n);
        if (p == kNone) return std::nullopt;
        return p;
    }
    /// χ_{n,(parent of n)}; the identity for a root.
    const Frame<T>& edge(FrameId n) const { return edges_.at(n); }
    /// The same, carrying the two names (for the checked composition).
    Named<Frame<T>> named_edge(FrameId n) const {
        const FrameId p = parent_.at(n);
        if (p == kNone) throw error("frame '" + names_[n] + "' is a root: it has no edge");
        return Named<Frame<T>>(edges_[n], names_[n], names_[p]);
    }
    /// The root of n's tree. O(depth).
    FrameId root(FrameId n) const {
        while (parent_.at(n) != kNone) n = parent_[n];
        return n;
    }

    /// The path from `from` to `to`. O(length). Throws FrameTreeError if they are in
    /// different trees, naming the root each leads up to.
    FramePath path(FrameId from, FrameId to) const {
        FramePath p;
        p.from = from;
        p.to = to;
        (void)names_.at(from), (void)names_.at(to);
        // Walk up from both ends in turns; each side records where it has been. The first
        // frame a side reaches that the other has passed is the lowest common ancestor.
        std::vector<FrameId> a{from}, b{to};
        std::unordered_map<FrameId, std::size_t> seen_a{{from, 0}}, seen_b{{to, 0}};
        std::optional<std::pair<std::size_t, std::size_t>> meet;  // (index in a, index in b)
        if (from == to) meet = {0, 0};
        while (!meet) {
            const bool a_up = parent_[a.back()] != kNone, b_up = parent_[b.back()] != kNone;
            if (!a_up && !b_up)
                throw error("the frame tree does not connect '" + names_[from] + "' to '" + names_[to] + "': '" +
                            names_[from] + "' leads up to '" + names_[a.back()] + "', '" + names_[to] +
                            "' leads up to '" + names_[b.back()] + "'");
            if (a_up) {
                const FrameId n = parent_[a.back()];
                a.push_back(n);
                seen_a.emplace(n, a.size() - 1);
                if (const auto it = seen_b.find(n); it != seen_b.end()) meet = {a.size() - 1, it->second};
            }
            if (b_up && !meet) {
                const FrameId n = parent_[b.back()];
                b.push_back(n);
                seen_b.emplace(n, b.size() - 1);
                if (const auto it = seen_a.find(n); it != seen_a.end()) meet = {it->second, b.size() - 1};
            }
        }
        p.common = a[meet->first];
        p.up.assign(a.begin(), a.begin() + std::ptrdiff_t(meet->first));
        p.down.assign(b.rbegin() + std::ptrdiff_t(b.size() - meet->second), b.rend());
        return p;
    }

    /// Composes a path with edge(n) = χ_{n,(parent of n)}, a Named frame of any kind
    /// (Frame, MovingFrame, a batch), with the checked operators:
    /// χ_{from,(to)} = edge(up[0]) >> … >> !edge(down[0]) >> …; an empty path is
    /// Named(F(), from, from), so F() must be the identity.
    template <class EdgeFn>
    auto compose(const FramePath& p, EdgeFn&& edge) const -> std::decay_t<decltype(edge(FrameId{}))> {
        using R = std::decay_t<decltype(edge(FrameId{}))>;
        R result(typename R::Value(), names_.at(p.from), names_.at(p.from));
        bool first = true;
        for (const FrameId n : p.up) {
            if (first)
                result = edge(n);
            else
                result = result >> edge(n);
            first = false;
        }
        for (const FrameId n : p.down) {
            if (first)
                result = !edge(n);
            else
                result = result >> !edge(n);
            first = false;
        }
        return result;
    }

    /// χ_{from,(to)} of the fixed edges, composed with the checked algebra. Throws
    /// FrameTreeError for an unknown name, frames in different trees, or a result that is
    /// not finite (positions whose sum overflows).
    Named<Frame<T>> resolve(FrameId from, FrameId to) const {
        const FramePath p = path(from, to);
        Named<Frame<T>> f = compose(p, [this](FrameId n) { return named_edge(n); });
        if (!f.value().pos().allFinite() || !f.value().rot().coeffs().allFinite())
            throw error("χ_{" + names_[from] + ",(" + names_[to] + ")} is not finite: composing the " +
                        std::to_string(p.length()) + " frames between them overflows");
        return f;
    }
    Named<Frame<T>> resolve(std::string_view from, std::string_view to) const {
        const FrameId a = id(from);  // `from` first: an error names the first unknown frame on every compiler
        return resolve(a, id(to));
    }

private:
    static constexpr FrameId kNone = ~FrameId(0);

    FrameTreeError error(const std::string& message) const {
        return FrameTreeError(source_.empty() ? message : source_ + ": " + message);
    }
    void check_name(std::string_view name, const char* what) const {
        if (name.empty()) throw error(std::string("empty ") + what);
        if (name.size() > kMaxFrameNameBytes)
            throw error(std::string(what) + " of " + std::to_string(name.size()) + " bytes (at most " +
                        std::to_string(kMaxFrameNameBytes) + ")");
        if (name.find('\0') != std::string_view::npos)
            throw error(std::string(what) + " '" + std::string(name.substr(0, name.find('\0'))) +
                        "\\0…' holds a NUL byte");
    }
    FrameId create(std::string_view name) {
        if (names_.size() >= kNone - 1) throw error("too many frames");
        const auto n = FrameId(names_.size());
        names_.emplace_back(name);
        ids_.emplace(names_.back(), n);
        parent_.push_back(kNone);
        edges_.emplace_back();
        set_.push_back(n);
        rank_.push_back(0);
        return n;
    }
    FrameId node(std::string_view name) {
        if (const auto i = find(name)) return *i;
        return create(name);
    }
    // Union-find over the trees (path halving, union by rank): two frames are in one
    // tree iff their sets agree.
    FrameId set_of(FrameId n) {
        while (set_[n] != n) n = set_[n] = set_[set_[n]];
        return n;
    }
    void unite(FrameId a, FrameId b) {
        a = set_of(a), b = set_of(b);
        if (rank_[a] < rank_[b]) std::swap(a, b);
        set_[b] = a;
        if (rank_[a] == rank_[b]) ++rank_[a];
    }

    std::string source_;
    std::vector<std::string> names_;
    struct NameHash {
        using is_transparent = void;
        std::size_t operator()(std::string_view s) const noexcept { return std::hash<std::string_view>{}(s); }
    };
    std::unordered_map<std::string, FrameId, NameHash, std::equal_to<>> ids_;
    std::vector<FrameId> parent_;
    std::vector<Frame<T>> edges_;
    std::vector<FrameId> set_;
    std::vector<std::uint8_t> rank_;
};

// ---- chain files ----
//
//   {"frames": [{"name": "scanner", "parent": "tripod", "pos": [x, y, z], "quat_wxyz": [w, x, y, z]},
//               {"name": "tripod", "parent": "world", "rpy": [roll, pitch, yaw]},
//               {"name": "table", "parent": "world", "axis_angle_deg": [x, y, z, degrees]}],
//    "from": "scanner", "to": "world"}
//
// - "frames" is required; "from", "to" (strings) and "comment" (anything) are optional;
//   a frame needs "name" and "parent" (strings) and may have "pos" (3 numbers, default 0),
//   at most one rotation (default: the identity): "quat_wxyz" (w, x, y, z) or "quat_xyzw"
//   (x, y, z, w; normalized; not zero), "rpy" (radians, R = Rz(yaw) Ry(pitch) Rx(roll)),
//   "axis_angle_rad" or "axis_angle_deg" (x, y, z, the angle; the axis not zero); and
//   "comment". The old keys "rot", "quat" and "axis_angle" (which did not say the order or
//   the unit) are errors naming the new ones.
// - Errors, each naming the file, the frame (frames[i] and its name) and what was
//   expected: any other key (e.g. "rotation"), a key twice in one object, a value of the
//   wrong type or count, a non-finite or out-of-range number, names as in
//   FrameTree::add, a frame defined twice, a cycle.
// - Bounds: the file at most kMaxChainFileBytes (16 MiB), nesting at most kJsonMaxDepth,
//   names at most kMaxFrameNameBytes; numbers are screened (json_screen.hpp), so each is
//   the correctly rounded double of its text.

inline constexpr std::size_t kMaxChainFileBytes = std::size_t(16) << 20;

/// A loaded chain file: the tree (its source() is the file name) and the file's default
/// ends ("from" and "to"), if given.
struct ChainFile {
    FrameTree<double> tree;
    std::optional<std::string> from, to;
};

/// Reads a chain file. Throws FrameTreeError (the message starts with the path).
ChainFile load_chain(const std::string& path);
/// Parses the text of a chain file; `source` names it in messages.
ChainFile parse_chain(std::string_view text, const std::string& source = "<chain>");

}  // namespace tframe
