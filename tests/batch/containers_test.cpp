// Batch containers and views (batch/containers.hpp, batch/interop.hpp): elements,
// storage layout, copies, read-only views, and import / export of every kind.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "support/batch.hpp"
#include "tframe/batch.hpp"

namespace tframe::test {
namespace {

template <class T>
class BatchContainers : public BatchTest<T> {};
TYPED_TEST_SUITE(BatchContainers, Scalars);

// ---- containers, views, import/export ----

TYPED_TEST(BatchContainers, ContainersHoldScalarValues) {
    using T = TypeParam;
    const std::vector<MovingFrame<T>> frames = {this->rnd.moving_frame(), this->rnd.moving_frame()};
    MovingFrameBatch<T> mfb(frames);
    ASSERT_EQ(mfb.size(), 2u);
    EXPECT_TRUE(close_frame(mfb.get(1), frames[1], 0.0, "get"));
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(mfb.component(5)) % 64, 0u);
    EXPECT_EQ(mfb.stride() * sizeof(T) % 64, 0u);
    // No two arrays a multiple of 4 KiB apart (they would share L1 sets), even when the
    // size is a power of two.
    for (std::size_t n : {std::size_t(1024), std::size_t(1) << 20, std::size_t(3000)}) {
        const Points<T> p(n);
        EXPECT_EQ(p.stride() * sizeof(T) % 64, 0u);
        EXPECT_EQ(p.stride() * sizeof(T) / 64 % 2, 1u) << n;
        EXPECT_GE(p.stride(), n);
    }
    FrameBatch<T> fresh(3);
    EXPECT_TRUE(approx_equal(fresh.get(2), Frame<T>(), T(0)));  // identity
    MovingFrameBatch<T> fresh_m(1);
    EXPECT_TRUE(close_frame(fresh_m.get(0), MovingFrame<T>(), 0.0, "identity at rest"));
    EXPECT_THROW((void)mfb.get(2), std::out_of_range);
    EXPECT_THROW(mfb.set(7, frames[0]), std::out_of_range);
    auto copy = mfb;
    copy.set(0, frames[1]);
    EXPECT_TRUE(close_frame(mfb.get(0), frames[0], 0.0, "copies are deep"));
    copy.resize(5);
    EXPECT_TRUE(close_frame(copy.get(1), frames[1], 0.0, "resize keeps"));
    EXPECT_TRUE(close_frame(copy.get(4), MovingFrame<T>(), 0.0, "resize adds identities"));
    EXPECT_EQ(MovingPoints<T>(std::vector<MovingPoint<T>>(4)).size(), 4u);
    EXPECT_EQ(Points<T>(0).size(), 0u);
    EXPECT_EQ(mfb.to_vector().size(), 2u);
}

TYPED_TEST(BatchContainers, ViewsAndArrayOfStructs) {
    using T = TypeParam;
    const std::size_t n = 37;
    std::vector<Vec3<T>> aos;
    for (std::size_t i = 0; i < n; ++i) aos.push_back(this->rnd.vec(2));
    const Points<T> pts(aos);
    const Frame<T> f = this->rnd.frame();
    // An N×3 column-major Eigen matrix, transformed in place through a view.
    Eigen::Matrix<T, Eigen::Dynamic, 3> m(n, 3);
    for (std::size_t i = 0; i < n; ++i) m.row(Eigen::Index(i)) = aos[i].transpose();
    auto mv = view_points(m);
    mv >>= f;
    for (std::size_t i = 0; i < n; ++i)
        EXPECT_TRUE(close_vec(Vec3<T>(m.row(Eigen::Index(i)).transpose()), Vec3<T>(aos[i] >> f), 1e-6, "eigen view"));
    // A (3, N) row-major array.
    std::vector<T> rows(3 * n);
    auto rv = view_points_rows(rows.data(), n);
    rv = pts >> f;
    EXPECT_TRUE(close_vec(Vec3<T>(rows[5], rows[n + 5], rows[2 * n + 5]), Vec3<T>(aos[5] >> f), 1e-6, "rows"));
    // PCL-like padded records (x, y, z, pad), and a 3×N matrix.
    struct Rec {
        T x, y, z, pad;
    };
    std::vector<Rec> recs(n, Rec{0, 0, 0, T(42)});
    export_strided(pts, &recs[0].x, sizeof(Rec));
    EXPECT_EQ(recs[3].y, aos[3].y());
    EXPECT_EQ(recs[3].pad, T(42));
    const Points<T> back = import_strided(&recs[0].x, n, sizeof(Rec));
    EXPECT_EQ(back.get(10), aos[10]);
    const Eigen::Matrix<T, 3, Eigen::Dynamic> m3 = export_matrix(pts);
    EXPECT_EQ(Vec3<T>(m3.col(7)), aos[7]);
    EXPECT_EQ(import_matrix(m3).get(7), aos[7]);
    EXPECT_EQ(pts.to_vector()[9], aos[9]);
}

TEST(BatchAllocation, HugeSizesAreRefusedNotWrapped) {
    EXPECT_THROW(FrameBatch<float>(std::size_t(658812288346769697)), std::bad_alloc);
    EXPECT_THROW(Points<double>(std::size_t(-1) / 2), std::bad_alloc);
}

TEST(BatchAssignment, ContainersAreAssignedFromViews) {
    RandomFrames<double> rnd;
    Points<double> src = random_batch<double, 3>(rnd, 20);
    const PointsView<double> v(src);
    Points<double> a(3);
    a = v;
    EXPECT_TRUE(matches(a, src, 0, "copy"));
    const Points<double> b(v);
    EXPECT_TRUE(matches(b, src, 0, "copy"));
}


// ---- read-only views ----

TYPED_TEST(BatchContainers, AConstBatchAndAReadOnlyViewHandOutOnlyConstPointers) {
    using T = TypeParam;
    static_assert(std::is_same_v<decltype(std::declval<const Points<T>&>().component(0)), const T*>);
    static_assert(std::is_same_v<decltype(std::declval<const MovingFrameBatch<T>&>().components()), const T* const*>);
    static_assert(std::is_same_v<decltype(std::declval<Points<T>&>().component(0)), T*>);
    static_assert(std::is_same_v<decltype(std::declval<PointsView<const T>&>().component(0)), const T*>);
    static_assert(PointsView<const T>::read_only && !PointsView<T>::read_only);
    // Nothing writes through a read-only view (tests/compile/fail_const_view.cpp shows the
    // compiler's refusal of an assignment).
    static_assert(!std::is_assignable_v<PointsView<const T>&, const Points<T>&>);
    static_assert(!std::is_assignable_v<PointsView<const T>&, decltype(Points<T>() >> Frame<T>())>);
    static_assert(!std::is_assignable_v<FrameBatchView<const T>&, const FrameBatchView<const T>&>);
    static_assert(!requires(MovingPointsView<const T> v) { v.set(0, MovingPoint<T>()); });
    static_assert(!requires(PointsView<const T> v, Frame<T> f) { v >>= f; });
    static_assert(!requires(MovingFrameBatchView<const T> v, MovingFrame<T> f) { v <<= f; });
    // A read-only view is made of a const container, of const memory, or of a writable view.
    Points<T> pts = random_batch<T, 3>(this->rnd, 37);
    const Points<T>& const_pts = pts;
    const PointsView<const T> of_container(const_pts);
    static_assert(std::is_same_v<decltype(subview(const_pts, 0, 37)), PointsView<const T>>);
    PointsView<T> writable = subview(pts, 0, 37);
    const PointsView<const T> of_view = writable;
    EXPECT_EQ(of_container.component(1), pts.component(1));
    EXPECT_EQ(of_view.component(2), pts.component(2));
}

TYPED_TEST(BatchContainers, ReadOnlyViewsAreOperandsOfEveryOperation) {
    using T = TypeParam;
    const std::size_t n = 37;
    const auto pts = random_batch<T, 3>(this->rnd, n);
    const auto mpts = random_batch<T, 9>(this->rnd, n);
    const auto fb = random_batch<T, 7>(this->rnd, n);
    const auto mfb = random_batch<T, 21>(this->rnd, n);
    const Frame<T> f = this->rnd.frame();
    const MovingFrame<T> mf = this->rnd.moving_frame();
    // Read-only memory: the arrays of const copies.
    const PointsView<const T> cp(pts);
    const MovingPointsView<const T> cmp(mpts);
    const FrameBatchView<const T> cfb(fb);
    const MovingFrameBatchView<const T> cmfb(mfb);
    EXPECT_TRUE(approx_equal(Points<T>(cp >> f), Points<T>(pts >> f), T(0)));
    EXPECT_TRUE(approx_equal(Points<T>(cp << f >> cfb), Points<T>(pts << f >> fb), T(0)));
    EXPECT_TRUE(approx_equal(MovingPoints<T>(cmp >> mf << cmfb), MovingPoints<T>(mpts >> mf << mfb), T(0)));
    EXPECT_TRUE(approx_equal(FrameBatch<T>(cfb >> f << cfb), FrameBatch<T>(fb >> f << fb), T(0)));
    EXPECT_TRUE(approx_equal(MovingFrameBatch<T>(!cmfb >> cfb), MovingFrameBatch<T>(!mfb >> fb), T(0)));
    EXPECT_TRUE(approx_equal(outer(cfb, cp), outer(fb, pts), T(0)));
    // Copies and comparisons take them too.
    Points<T> copy(cp);
    EXPECT_TRUE(approx_equal(copy, cp, T(0)));
    Points<T> assigned(3);
    assigned = cp;
    EXPECT_EQ(first_mismatch(assigned, pts), std::nullopt);
    PointsView<T> into(copy);
    into = cp;  // a read-only view copied into a writable one
    EXPECT_TRUE(approx_equal(into, pts, T(0)));
}

// ---- import, export and views for every kind ----

template <class T, std::size_t K>
void expect_every_interop_round_trips(RandomFrames<T>& rnd) {
    constexpr Kind kind = detail::kind_with<K>;
    const std::size_t n = 23;
    const Soa<T, K> batch = random_batch<T, K>(rnd, n);
    const std::string what = "kind with " + std::to_string(K) + " components";
    // Records with two values of padding after the element, which are left alone.
    constexpr std::size_t stride = (K + 2) * sizeof(T);
    std::vector<T> records(n * (K + 2), T(42));
    export_strided(batch, records.data(), stride);
    EXPECT_EQ(records[K], T(42)) << what;
    EXPECT_EQ(records[(K + 2) + 1], batch.component(1)[1]) << what;
    EXPECT_TRUE(approx_equal(import_strided<kind>(records.data(), n, stride), batch, T(0))) << what;
    // A stride shorter than one record (say, given in elements instead of bytes) would
    // read overlapping records and write over the previous ones: refused.
    EXPECT_THROW((void)import_strided<kind>(records.data(), n, K + 2), std::invalid_argument) << what;
    EXPECT_THROW(export_strided(batch, records.data(), K * sizeof(T) - 1), std::invalid_argument) << what;
    EXPECT_THROW((void)import_strided<kind>(records.data(), 3, std::numeric_limits<std::size_t>::max() / 2),
                 std::invalid_argument)
        << what;
    EXPECT_NO_THROW((void)import_strided<kind>(records.data(), 1, 0)) << what;  // one record: any stride
    // A K×N matrix (one element per column) and back.
    const Eigen::Matrix<T, int(K), Eigen::Dynamic> m = export_matrix(batch);
    EXPECT_EQ(m(Eigen::Index(K - 1), 5), batch.component(K - 1)[5]) << what;
    EXPECT_TRUE(approx_equal(import_matrix(m), batch, T(0))) << what;
    // Views: a K×N row-major array, an N×K column-major matrix, read-only or writable.
    std::vector<T> rows(K * n);
    for (std::size_t k = 0; k < K; ++k) std::copy_n(batch.component(k), n, rows.begin() + std::ptrdiff_t(k * n));
    const std::vector<T>& const_rows = rows;
    const auto ro = view_rows<kind>(const_rows.data(), n);
    static_assert(decltype(ro)::read_only);
    EXPECT_TRUE(approx_equal(ro, batch, T(0))) << what;
    Eigen::Matrix<T, Eigen::Dynamic, int(K)> cols = m.transpose();
    auto cv = view_columns(cols);
    EXPECT_TRUE(approx_equal(cv, batch, T(0))) << what;
    const Soa<T, K> zero(n);
    cv = zero;  // writes the matrix
    EXPECT_EQ(cols(3, 0), zero.component(0)[3]) << what;
    // Part of a batch, bounds checked.
    const auto part = subview(batch, 20, 3);
    static_assert(decltype(part)::read_only);
    EXPECT_TRUE(approx_equal(part.get(0), batch.get(20), T(0))) << what;
    EXPECT_THROW((void)subview(batch, 21, 3), std::out_of_range) << what;
    EXPECT_THROW((void)subview(batch, std::size_t(-1), 2), std::out_of_range) << what;
}

TYPED_TEST(BatchContainers, EveryKindIsImportedExportedAndViewed) {
    expect_every_interop_round_trips<TypeParam, 3>(this->rnd);
    expect_every_interop_round_trips<TypeParam, 9>(this->rnd);
    expect_every_interop_round_trips<TypeParam, 7>(this->rnd);
    expect_every_interop_round_trips<TypeParam, 21>(this->rnd);
}

TEST(BatchAliasing, CopiesFollowTheOneAliasingRule) {
    RandomFrames<float> rnd;
    Points<float> p = random_batch<float, 3>(rnd, 40);
    const Points<float> before(p);
    // Exactly the same arrays: allowed (nothing to do).
    PointsView<float> same(p);
    same = p;
    EXPECT_TRUE(matches(p, before, 0, "untouched"));
    // An input shifted against the output, within one component: refused, nothing written.
    auto shifted = view_points(p.component(0) + 1, p.component(1) + 1, p.component(2) + 1, 39);
    EXPECT_THROW(shifted = subview(p, 0, 39), std::invalid_argument);
    EXPECT_TRUE(matches(p, before, 0, "untouched"));
    // outer: the output may not overlap the points at all.
    const FrameBatch<float> one(1);
    EXPECT_THROW(outer(one, PointsView<const float>(p), p), std::invalid_argument);
}

}  // namespace
}  // namespace tframe::test
