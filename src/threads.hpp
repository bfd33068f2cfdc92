// src/threads.hpp - how many threads a parallel loop of the library may use here: the
// one rule of the batch dispatcher (src/dispatch.cpp) and the trajectory driver
// (src/trajectory/trajectory.cpp), which skip TBB altogether when it is one.
#pragma once

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstddef>

namespace tframe::detail {

/// The current arena's concurrency, capped by tbb::global_control.
inline int threads_available() {
    const auto cap = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
    return std::min(tbb::this_task_arena::max_concurrency(), static_cast<int>(std::min<std::size_t>(cap, 1024)));
}

}  // namespace tframe::detail
