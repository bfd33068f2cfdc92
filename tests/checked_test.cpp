// Kinematic consistency (paper §5): run-time checked Named frames and compile-time
// checked Typed frames, scalar and batch.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "support/compare.hpp"
#include "support/random.hpp"
#include "tframe/batch.hpp"
#include "tframe/checked.hpp"
#include "tframe/tframe.hpp"

namespace tframe::test {
namespace {

/// Restores the default policy after each test.
class Checked : public ::testing::Test {
protected:
    void TearDown() override { set_mismatch_policy(MismatchPolicy::throw_exception); }
    RandomFrames<double> rnd;
};

template <class F>
std::string mismatch_message(F&& f) {
    try {
        f();
    } catch (const FrameMismatch& e) {
        return e.message();  // what() without "tframe: " (FrameMismatchIsATframeError)
    }
    return "<no FrameMismatch>";
}

TEST_F(Checked, ComposeChecksAndPropagatesSubscripts) {
    const Named f21(rnd.moving_frame(), "tool", "flange");
    const Named f10(rnd.moving_frame(), "flange", "world");
    const auto f20 = f21 >> f10;
    EXPECT_EQ(f20.child(), "tool");
    EXPECT_EQ(f20.parent(), "world");
    EXPECT_TRUE(close_frame(f20.value(), f21.value() >> f10.value(), 0.0, "value"));
    EXPECT_EQ(mismatch_message([&] { (void)(f10 >> f21); }),
              "cannot compose χ_{flange,(world)} >> χ_{tool,(flange)}: 'world' is not 'tool'");
}

TEST_F(Checked, InverseSwapsAndShiftNeedsACommonParent) {
    const Named a(rnd.moving_frame(), "tool", "world");
    const Named b(rnd.moving_frame(), "belt", "world");
    const auto ia = !a;
    EXPECT_EQ(ia.child(), "world");
    EXPECT_EQ(ia.parent(), "tool");
    const auto ab = a << b;  // χ_{tool,(belt)}
    EXPECT_EQ(ab.child(), "tool");
    EXPECT_EQ(ab.parent(), "belt");
    EXPECT_TRUE(close_frame(ab.value(), a.value() << b.value(), 0.0, "value"));
    const Named c(rnd.moving_frame(), "belt", "conveyor");
    EXPECT_EQ(mismatch_message([&] { (void)(a << c); }),
              "cannot take χ_{tool,(world)} << χ_{belt,(conveyor)}: the parents 'world' and 'conveyor' differ");
    // !χ_{a,(b)} >> χ_{a,(b)} chains; χ >> χ does not.
    EXPECT_EQ((!a >> a).child(), "world");
    EXPECT_THROW((void)(a >> a), FrameMismatch);
}

TEST_F(Checked, PointsCarryTheirFrame) {
    const Named f21(rnd.frame(), "tool", "flange");
    const Named f10(rnd.frame(), "flange", "world");
    const Named p2(rnd.vec(1), "tool");
    const auto p0 = p2 >> f21 >> f10;
    EXPECT_EQ(p0.frame(), "world");
    EXPECT_TRUE(close_vec(p0.value(), Vec3<double>(p2.value() >> f21.value() >> f10.value()), 0.0, "p0"));
    const auto back = p0 << f10 << f21;
    EXPECT_EQ(back.frame(), "tool");
    EXPECT_EQ(mismatch_message([&] { (void)(p2 >> f10); }),
              "cannot apply χ_{flange,(world)} to p_{tool}: the point is in 'tool', the frame maps 'flange'");
    EXPECT_THROW((void)(p2 << f21), FrameMismatch);  // p2 is in tool, not in flange
    const Named mp(MovingPoint<double>(rnd.vec(1), rnd.vec(1)), "tool");
    EXPECT_EQ((mp >> f21).frame(), "flange");
}

TEST_F(Checked, BatchesAreCheckedOncePerOperation) {
    Points<double> cloud(100);
    const Named pts(cloud, "lidar");
    const Named f(rnd.frame(), "lidar", "base");
    Named<Points<double>> out(Points<double>(100), "base");
    out = pts >> f;  // evaluated into out's storage
    EXPECT_EQ(out.frame(), "base");
    EXPECT_TRUE(close_vec(out.value().get(7), Vec3<double>(cloud.get(7) >> f.value()), 0.0, "point 7"));
    const Named<Points<double>> made = pts >> f;
    EXPECT_EQ(made.frame(), "base");
    FrameBatch<double> poses(100);
    const Named traj(poses, "base", "world");
    const Named<Points<double>> in_world = out >> traj;
    EXPECT_EQ(in_world.frame(), "world");
    EXPECT_THROW((void)(pts >> traj), FrameMismatch);
    // Mixed scalar and batch frames.
    const Named<FrameBatch<double>> chained = f >> traj;
    EXPECT_EQ(chained.child(), "lidar");
    EXPECT_EQ(chained.parent(), "world");
    Named<Points<double>> inplace(cloud, "lidar");
    inplace >>= f;
    EXPECT_EQ(inplace.frame(), "base");
    EXPECT_THROW(inplace >>= f, FrameMismatch);
}

TEST_F(Checked, WarnPolicyContinues) {
    set_mismatch_policy(MismatchPolicy::warn);
    const Named a(rnd.frame(), "a", "b");
    const Named c(rnd.frame(), "c", "d");
    testing::internal::CaptureStderr();
    const auto r = a >> c;
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("tframe warning: cannot compose χ_{a,(b)} >> χ_{c,(d)}: 'b' is not 'c'"), std::string::npos)
        << err;
    EXPECT_EQ(r.child(), "a");
    EXPECT_EQ(r.parent(), "d");
    EXPECT_TRUE(approx_equal(r.value(), a.value() >> c.value(), 0.0));
}

TEST_F(Checked, AbortPolicyAborts) {
    const Named a(rnd.frame(), "a", "b");
    const Named c(rnd.frame(), "c", "d");
    EXPECT_DEATH(
        {
            set_mismatch_policy(MismatchPolicy::abort);
            (void)(a >> c);
        },
        "cannot compose");
}

TEST_F(Checked, FrameMismatchIsATframeError) {
    const Named a(rnd.frame(), "a", "b");
    EXPECT_THROW((void)(a >> a), Error);
    EXPECT_THROW((void)(a >> a), std::runtime_error);
    try {
        (void)(a >> a);
    } catch (const FrameMismatch& e) {
        EXPECT_EQ(std::string(e.what()), "tframe: cannot compose χ_{a,(b)} >> χ_{a,(b)}: 'b' is not 'a'");
    }
}

TFRAME_FRAME_TAG(World);
TFRAME_FRAME_TAG(Base);
TFRAME_FRAME_TAG(Tool);

TEST(Typed, ChainsAndSwapsAtCompileTimeWithNoOverhead) {
    RandomFrames<double> rnd;
    const Typed<MovingFrame<double>, Tool, Base> tb(rnd.moving_frame());
    const Typed<MovingFrame<double>, Base, World> bw(rnd.moving_frame());
    const auto tw = tb >> bw;
    static_assert(std::is_same_v<decltype(tw), const Typed<MovingFrame<double>, Tool, World>>);
    static_assert(std::is_same_v<decltype(!tw), Typed<MovingFrame<double>, World, Tool>>);
    static_assert(std::is_same_v<decltype(tw << bw), Typed<MovingFrame<double>, Tool, Base>>);
    static_assert(sizeof(Typed<MovingFrame<double>, Tool, Base>) == sizeof(MovingFrame<double>));
    static_assert(sizeof(Typed<Points<float>, Tool>) == sizeof(Points<float>));
    EXPECT_TRUE(close_frame(tw.value(), tb.value() >> bw.value(), 0.0, "value"));
    const Typed<Vec3<double>, Tool> p(rnd.vec(1));
    const auto pw = p >> tb >> bw;
    static_assert(std::is_same_v<decltype(pw), const Typed<Vec3<double>, World>>);
    const auto pt = pw << bw << tb;
    static_assert(std::is_same_v<decltype(pt), const Typed<Vec3<double>, Tool>>);
    EXPECT_TRUE(close_vec(pt.value(), p.value(), 1e-12, "round trip"));
    // Batches: the result converts to a typed container.
    const Typed<Points<double>, Tool> cloud(Points<double>(10));
    const Typed<Points<double>, World> in_world = cloud >> tb >> bw;
    EXPECT_EQ(in_world.value().size(), 10u);
    std::printf("%s -> %s\n", Tool::name, World::name);
}

}  // namespace
}  // namespace tframe::test

namespace tframe::test {
namespace {

TEST(FrameNames, ANameLivesAsLongAsANamedUsesIt) {
    auto& names = detail::FrameNames::instance();
    const std::size_t base = names.size();
    {
        const Named f(Frame<double>(), "names-test-child", "names-test-parent");
        EXPECT_EQ(names.size(), base + 2);
        Named g = f;                       // copies share the names
        const Named h(Frame<double>(), "names-test-child", "names-test-parent");
        EXPECT_EQ(names.size(), base + 2);  // and so does the same text
        EXPECT_NO_THROW((void)(h >> !g));
        g = Named(Frame<double>(), "names-test-other", "names-test-parent");
        EXPECT_EQ(names.size(), base + 3);
        const auto inv = !f;
        EXPECT_EQ(inv.child(), "names-test-parent");
        EXPECT_EQ(inv.parent(), "names-test-child");
    }
    EXPECT_EQ(names.size(), base);  // all gone with their last user
    // A name used again after it was freed comes back, equal to itself.
    const Named a(Frame<double>(), "names-test-child", "names-test-parent");
    const Named b(Frame<double>(), "names-test-parent", "names-test-world");
    const auto c = a >> b;
    EXPECT_EQ(c.child(), "names-test-child");
    EXPECT_EQ(c.parent(), "names-test-world");
    EXPECT_EQ(mismatch_message([&] { (void)(b >> a); }),
              "cannot compose χ_{names-test-parent,(names-test-world)} >> χ_{names-test-child,(names-test-parent)}: "
              "'names-test-world' is not 'names-test-child'");
}

TEST(FrameNames, AMillionDistinctNamesCreatedAndDestroyedLeaveTheTableSmall) {
    auto& names = detail::FrameNames::instance();
    const std::size_t base = names.size();
    const Named keep(Frame<double>(), "names-test-kept", "names-test-root");
    for (int i = 0; i < 1000000; ++i) {
        const Named f(Frame<double>(), "names-test-" + std::to_string(i), "names-test-root");
        if (i % 250000 == 0) {
            EXPECT_EQ(names.size(), base + 3);
        }
    }
    EXPECT_EQ(names.size(), base + 2);
    EXPECT_EQ(keep.child(), "names-test-kept");
}

TEST(FrameNames, ThreadsSharingNamesKeepTheCountsRight) {
    auto& names = detail::FrameNames::instance();
    const std::size_t base = names.size();
    const Named shared(Frame<double>(), "names-test-shared", "names-test-base");
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&shared, t] {
            for (int i = 0; i < 20000; ++i) {
                Named copy = shared;                                   // lock-free increments
                const Named own(Frame<double>(), "names-test-t" + std::to_string(t * 7 + i % 7), "names-test-shared");
                const auto composed = own >> copy;                     // the same names, many threads
                if (composed.parent() != "names-test-base") std::abort();
            }
        });
    for (auto& th : threads) th.join();
    EXPECT_EQ(names.size(), base + 2);
}

}  // namespace
}  // namespace tframe::test
