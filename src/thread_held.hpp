// src/thread_held.hpp - a per-call object from the calling thread's free list: the
// default workspace of a robot's calls (src/robot/robot.cpp) and of a frame graph's
// lookups (src/graph/frame_graph.cpp).
#pragma once

#include <memory>
#include <vector>

namespace tframe::detail {

/// A W held for one call: the last of the calling thread's free ones (a new one when there
/// is none), given back at the end. A call nested on the thread while TBB waits takes
/// another; a repeated call takes the same (and allocates nothing once warm).
template <class W>
class ThreadHeld {
public:
    ThreadHeld() {
        std::vector<std::unique_ptr<W>>& p = pool();
        if (p.empty()) {
            held_ = std::make_unique<W>();
        } else {
            held_ = std::move(p.back());
            p.pop_back();
        }
    }
    ~ThreadHeld() {
        try {
            pool().push_back(std::move(held_));
        } catch (...) {  // out of memory: the object is freed instead
        }
    }
    ThreadHeld(const ThreadHeld&) = delete;
    ThreadHeld& operator=(const ThreadHeld&) = delete;
    W& operator*() const { return *held_; }

private:
    static std::vector<std::unique_ptr<W>>& pool() {
        thread_local std::vector<std::unique_ptr<W>> free;
        return free;
    }
    std::unique_ptr<W> held_;
};

}  // namespace tframe::detail
