// A frame graph's lookup into existing storage allocates nothing once warm, and its work
// is one pass over the times: the allocations of a first lookup (its workspace, a plan)
// do not grow with the number of times, so nothing is made per time or per chunk, and
// the plan is made once per pair of frames. Counted by replacing the global operator new
// and the C allocation functions in this test binary (not under sanitizers: they own
// the allocator there).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>
#include <vector>

#include "tframe/frame_graph.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TFRAME_COUNTS_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define TFRAME_COUNTS_ALLOCATIONS 0
#endif
#endif
#ifndef TFRAME_COUNTS_ALLOCATIONS
#define TFRAME_COUNTS_ALLOCATIONS 1
#endif

namespace {
/// Allocations made by this thread while counting is on.
thread_local bool counting = false;
thread_local std::size_t allocations = 0;
[[gnu::noinline, maybe_unused]] void note() {
    if (counting) ++allocations;
}
}  // namespace

#if TFRAME_COUNTS_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void __libc_free(void*);
// The C allocator's entry points (glibc's own behind them): the batches' arrays come
// from aligned_alloc, Eigen's from malloc.
void* malloc(std::size_t n) {
    note();
    return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
    note();
    return __libc_calloc(n, m);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
    note();
    return __libc_memalign(a, n);
}
int posix_memalign(void** p, std::size_t a, std::size_t n) {
    note();
    *p = __libc_memalign(a, n);
    return *p || n == 0 ? 0 : ENOMEM;
}
}
void* operator new(std::size_t n) {
    note();
    if (void* p = __libc_malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
    note();
    if (void* p = __libc_memalign(std::max(std::size_t(a), sizeof(void*)), n ? n : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
#endif

namespace tframe::test {
namespace {

/// The allocations f makes on this thread.
template <class F>
std::size_t allocations_of(F&& f) {
    allocations = 0;
    counting = true;
    f();
    counting = false;
    return allocations;
}

template <class T>
class GraphAllocationTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(GraphAllocationTest, Scalars);

std::vector<double> times_of(std::size_t n) {
    std::vector<double> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = 0.5 + 9.0 * double(i) / double(n);
    return t;
}

TEST(GraphAllocationCounter, CountsWhatItShould) {
    if (!TFRAME_COUNTS_ALLOCATIONS) GTEST_SKIP() << "a sanitizer owns the allocator";
    // (the counter can fail: each kind of allocation is seen)
    EXPECT_EQ(allocations_of([] {
                  int* volatile p = new int(1);  // (volatile: the pair is not elided)
                  delete p;
              }),
              1u);
    EXPECT_EQ(allocations_of([] { std::vector<double> v(100); }), 1u);
    EXPECT_EQ(allocations_of([] {
                  void* volatile p = std::aligned_alloc(64, 640);  // (volatile: clang elides the pair)
                  std::free(p);
              }),
              1u);
    EXPECT_EQ(allocations_of([] { MovingFrameBatch<double> b(10); }), 1u);
    EXPECT_EQ(allocations_of([] {}), 0u);
}

TYPED_TEST(GraphAllocationTest, ALookupIntoExistingStorageAllocatesNothingOnceWarm) {
    if (!TFRAME_COUNTS_ALLOCATIONS) GTEST_SKIP() << "a sanitizer owns the allocator";
    using T = TypeParam;
    auto g = FrameGraph<T>::load(TFRAME_DATA_DIR "/manipulator.json");
    // A second arm ("left/"), so that a path runs through two robots.
    g.add_robot(std::make_shared<const Robot<T>>(load_urdf<T>(TFRAME_DATA_DIR "/ur5.urdf")), "base",
                std::make_shared<const JointTrajectory<T>>(
                    JointTrajectory<T>::read_csv(TFRAME_DATA_DIR "/arm_joints.csv", Interp::linear)),
                Frame<T>(), "left/");
    // Every kind of plan: a robot run and a trajectory (up and down), statics, one piece,
    // two robots.
    const std::pair<const char*, const char*> pairs[] = {
        {"lidar", "world"}, {"world", "lidar"}, {"tool0", "base_link"}, {"base", "world"},
        {"lidar", "tool0"}, {"lidar", "left/tool0"}, {"left/wrist_1_link", "lidar"}};
    for (const std::size_t n : {std::size_t(1), std::size_t(700), std::size_t(5000)}) {
        const std::vector<double> ts = times_of(n);
        MovingFrameBatch<T> out(n);
        FrameBatch<T> poses(n);
        for (const auto& [a, b] : pairs) {  // warm-up: plans, the workspace
            g.lookup(a, b, ts, out);
            g.lookup_poses(a, b, ts, poses);
        }
        for (const auto& pair : pairs) {  // (not a structured binding: clang 14 cannot capture one)
            const char* a = pair.first;
            const char* b = pair.second;
            EXPECT_EQ(allocations_of([&] { g.lookup(a, b, ts, out); }), 0u) << a << " in " << b << ", " << n << " times";
            EXPECT_EQ(allocations_of([&] { g.lookup_poses(a, b, ts, poses); }), 0u)
                << a << " in " << b << ", " << n << " times (poses)";
        }
        // By ids: the same.
        const FrameId a = g.id("lidar"), b = g.id("world");
        EXPECT_EQ(allocations_of([&] { g.lookup(a, b, ts, out); }), 0u);
    }
}

TYPED_TEST(GraphAllocationTest, AFirstLookupsAllocationsDoNotGrowWithTheTimes) {
    if (!TFRAME_COUNTS_ALLOCATIONS) GTEST_SKIP() << "a sanitizer owns the allocator";
    using T = TypeParam;
    // On a fresh thread each (a fresh workspace), a fresh graph (no plan yet): what a
    // first lookup allocates for 600 times and for 60000 (100 chunks) is the same, so no
    // step is made per time or per chunk: the plan once, the workspace's batches once.
    // One thread: which TBB workers join a lookup of 100 chunks (each warming its own
    // scratch once) depends on the machine's load, and this counts the lookup's own steps.
    const tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    std::size_t counts[2] = {0, 0};
    const std::size_t sizes[2] = {600, 60000};
    {  // the process's one-time state first (the kernel backend chosen, static tables)
        const auto g = FrameGraph<T>::load(TFRAME_DATA_DIR "/manipulator.json");
        const std::vector<double> ts = times_of(600);
        MovingFrameBatch<T> out(ts.size());
        std::thread([&] { g.lookup("lidar", "world", ts, out); }).join();
    }
    for (std::size_t k = 0; k < 2; ++k) {
        const auto g = FrameGraph<T>::load(TFRAME_DATA_DIR "/manipulator.json");
        const std::vector<double> ts = times_of(sizes[k]);
        MovingFrameBatch<T> out(ts.size());
        std::thread([&] { counts[k] = allocations_of([&] { g.lookup("lidar", "world", ts, out); }); }).join();
    }
    EXPECT_GT(counts[0], 0u);  // (the counter sees the first lookup's workspace)
    EXPECT_EQ(counts[0], counts[1]);
    std::cout << "  a first lookup allocates " << counts[0] << " times for 600 and " << counts[1]
              << " for 60000 times\n";
}

}  // namespace
}  // namespace tframe::test
