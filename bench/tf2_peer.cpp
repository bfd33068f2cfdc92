// bench/tf2_peer.cpp - the tf2 peer (C++17: the one translation unit that sees tf2's and
// ROS's headers; built only when Debian's libtf2-dev is found, TFRAME_BENCH_TF2).
#include "bench/tf2_peer.hpp"

#include <stdexcept>

#if TFRAME_BENCH_TF2
#include <geometry_msgs/TransformStamped.h>
#include <tf2/buffer_core.h>
#endif

namespace tframe::bench {

#if TFRAME_BENCH_TF2
struct Tf2Peer::Impl {
    tf2::BufferCore buffer{ros::Duration(1e6)};  // (the default 10 s cache would drop the start)
};

bool Tf2Peer::available() { return true; }

Tf2Peer::Tf2Peer(const std::vector<Tf2Edge>& edges) : impl_(std::make_unique<Impl>()) {
    for (const Tf2Edge& e : edges) {
        const bool fixed = e.times.empty();
        for (std::size_t i = 0; i < e.poses.size(); ++i) {
            geometry_msgs::TransformStamped m;
            m.header.frame_id = e.parent;
            m.child_frame_id = e.child;
            m.header.stamp = fixed ? ros::Time() : ros::Time(e.times[i]);
            const auto& p = e.poses[i];
            m.transform.translation.x = p[0], m.transform.translation.y = p[1], m.transform.translation.z = p[2];
            m.transform.rotation.w = p[3], m.transform.rotation.x = p[4], m.transform.rotation.y = p[5];
            m.transform.rotation.z = p[6];
            if (!impl_->buffer.setTransform(m, "tframe_bench", fixed))
                throw std::runtime_error("tf2 refused the edge " + e.child + " -> " + e.parent);
        }
    }
}

Tf2Peer::~Tf2Peer() = default;

void Tf2Peer::lookup(const std::string& frame, const std::string& base, const std::vector<double>& times,
                     double* out) const {
    for (std::size_t i = 0; i < times.size(); ++i) {
        const geometry_msgs::TransformStamped m = impl_->buffer.lookupTransform(base, frame, ros::Time(times[i]));
        double* o = out + 7 * i;
        o[0] = m.transform.translation.x, o[1] = m.transform.translation.y, o[2] = m.transform.translation.z;
        o[3] = m.transform.rotation.w, o[4] = m.transform.rotation.x, o[5] = m.transform.rotation.y;
        o[6] = m.transform.rotation.z;
    }
}
#else
struct Tf2Peer::Impl {};
bool Tf2Peer::available() { return false; }
Tf2Peer::Tf2Peer(const std::vector<Tf2Edge>&) { throw std::runtime_error("tf2 was not found (Debian libtf2-dev)"); }
Tf2Peer::~Tf2Peer() = default;
void Tf2Peer::lookup(const std::string&, const std::string&, const std::vector<double>&, double*) const {}
#endif

}  // namespace tframe::bench
