// bench/tf2_peer.hpp - ROS tf2 (Debian libtf2-dev 0.7.6) as the frame graph's peer: a
// BufferCore filled with the same edges, looked up one time per call. Its headers need
// C++17 (the ROS message headers use std::allocator<void>::rebind), so they are seen by
// bench/tf2_peer.cpp alone; this interface is plain types.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace tframe::bench {

/// One edge χ_{child,(parent)}: a static frame (one pose, no times) or poses at times;
/// a pose is x, y, z, qw, qx, qy, qz.
struct Tf2Edge {
    std::string child, parent;
    std::vector<double> times;
    std::vector<std::array<double, 7>> poses;
};

class Tf2Peer {
public:
    /// Whether the peer was built (the package was found).
    static bool available();
    explicit Tf2Peer(const std::vector<Tf2Edge>& edges);
    ~Tf2Peer();
    /// χ_{frame,(base)} at each time (lookupTransform(base, frame, t)) into out (7 per time).
    void lookup(const std::string& frame, const std::string& base, const std::vector<double>& times,
                double* out) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace tframe::bench
