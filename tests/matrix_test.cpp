// Frames as homogeneous matrices and Eigen isometries: the conventions of Eigen, KDL,
// SciPy, Open3D and PCL (v_b = R v_a + t), round trips, and every refusal of a matrix
// that is not a rigid transform.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/compare.hpp"
#include "support/random.hpp"
#include "tframe/batch.hpp"
#include "tframe/tframe.hpp"

namespace tframe::test {
namespace {

template <class T>
class Matrices : public ::testing::Test {
protected:
    static constexpr double tol = std::is_same_v<T, float> ? 2e-6 : 1e-14;
    RandomFrames<T> rnd;
};
TYPED_TEST_SUITE(Matrices, Scalars);

template <class F>
std::string message_of(F&& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "<no exception>";
}

TYPED_TEST(Matrices, TheMatrixMapsPointsAsTheFrameDoes) {
    using T = TypeParam;
    for (int k = 0; k < 200; ++k) {
        const Frame<T> f = this->rnd.frame();
        const Vec3<T> p = this->rnd.vec(3);
        const Eigen::Matrix<T, 4, 4> m = f.matrix();
        const Eigen::Matrix<T, 4, 1> ph(p.x(), p.y(), p.z(), T(1));
        EXPECT_TRUE(close_vec(Vec3<T>((m * ph).template head<3>()), Vec3<T>(p >> f), this->tol, "matrix * p"));
        EXPECT_TRUE(close_vec(Vec3<T>(f.isometry() * p), Vec3<T>(p >> f), this->tol, "isometry * p"));
        EXPECT_EQ(m.row(3), (Eigen::Matrix<T, 1, 4>(0, 0, 0, 1)));
    }
}

TYPED_TEST(Matrices, ComposingMatricesIsComposingFrames) {
    using T = TypeParam;
    for (int k = 0; k < 100; ++k) {
        const Frame<T> ab = this->rnd.frame(), bc = this->rnd.frame();
        // χ_{a,(c)} = χ_{a,(b)} >> χ_{b,(c)} is the matrix product M_bc · M_ab.
        const Eigen::Matrix<T, 4, 4> want = bc.matrix() * ab.matrix();
        const Eigen::Matrix<T, 4, 4> got = (ab >> bc).matrix();
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) EXPECT_NEAR(double(got(i, j)), double(want(i, j)), 4 * this->tol);
        const Eigen::Matrix<T, 4, 4> inv = (!ab).matrix(), want_inv = ab.matrix().inverse();
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) EXPECT_NEAR(double(inv(i, j)), double(want_inv(i, j)), 8 * this->tol);
    }
}

TYPED_TEST(Matrices, RoundTripsToTheSameRotation) {
    using T = TypeParam;
    for (int k = 0; k < 500; ++k) {
        const Frame<T> f = this->rnd.frame();
        const Frame<T> g = Frame<T>::from_matrix(f.matrix());
        EXPECT_TRUE(close_vec(g.pos(), f.pos(), this->tol, "from_matrix pos"));
        // q and −q are the same rotation: compare the rotations.
        EXPECT_TRUE(close_vec(Vec3<T>(g.rotmat().col(0)), Vec3<T>(f.rotmat().col(0)), 4 * this->tol, "from_matrix R"));
        EXPECT_TRUE(close_vec(Vec3<T>(g.rotmat().col(1)), Vec3<T>(f.rotmat().col(1)), 4 * this->tol, "from_matrix R"));
        EXPECT_NEAR(double(g.rot().norm()), 1.0, this->tol);
        const Frame<T> h = Frame<T>::from_isometry(f.isometry());
        EXPECT_TRUE(close_vec(h.pos(), f.pos(), this->tol, "from_isometry pos"));
    }
    // Near the half turns, where a trace-based conversion loses its digits.
    for (const Vec3<T>& axis : std::vector<Vec3<T>>{Vec3<T>::UnitX(), Vec3<T>::UnitY(), Vec3<T>::UnitZ(), Vec3<T>(1, 1, 0).normalized()}) {
        const Frame<T> f(Vec3<T>(1, 2, 3), Quat<T>(Eigen::AngleAxis<T>(std::numbers::pi_v<T>, axis)));
        const Frame<T> g = Frame<T>::from_matrix(f.matrix());
        EXPECT_NEAR(double(std::abs(g.rot().dot(f.rot()))), 1.0, this->tol);
    }
}

TYPED_TEST(Matrices, AnAffineFromPclReadsAsItsPose) {
    using T = TypeParam;
    Eigen::Transform<T, 3, Eigen::Affine> a = Eigen::Transform<T, 3, Eigen::Affine>::Identity();
    a.translate(Vec3<T>(1, 2, 3));
    a.rotate(Eigen::AngleAxis<T>(T(0.5), Vec3<T>::UnitZ()));
    const Frame<T> f = Frame<T>::from_isometry(a);
    EXPECT_TRUE(close_vec(Vec3<T>(Vec3<T>(1, 0, 0) >> f), Vec3<T>(a * Vec3<T>(1, 0, 0)), this->tol, "affine"));
}

TYPED_TEST(Matrices, ANonRigidMatrixIsRefusedWithItsError) {
    using T = TypeParam;
    using M = Eigen::Matrix<T, 4, 4>;
    M scaled = M::Identity();
    scaled(0, 0) = T(1.1);
    EXPECT_NE(message_of([&] { Frame<T>::from_matrix(scaled); }).find("not orthonormal, max |RᵀR − I| = 0.21"),
              std::string::npos)
        << message_of([&] { Frame<T>::from_matrix(scaled); });
    M sheared = M::Identity();
    sheared(0, 1) = T(0.01);
    EXPECT_NE(message_of([&] { Frame<T>::from_matrix(sheared); }).find("not orthonormal"), std::string::npos);
    M reflection = M::Identity();
    reflection(2, 2) = T(-1);
    EXPECT_NE(message_of([&] { Frame<T>::from_matrix(reflection); }).find("a reflection (det R = -1)"),
              std::string::npos);
    M projective = M::Identity();
    projective(3, 0) = T(0.5);
    EXPECT_NE(message_of([&] { Frame<T>::from_matrix(projective); }).find("the last row is (0.5, 0, 0, 1)"),
              std::string::npos);
    M nan = M::Identity();
    nan(1, 3) = std::numeric_limits<T>::quiet_NaN();
    EXPECT_NE(message_of([&] { Frame<T>::from_matrix(nan); }).find("not finite"), std::string::npos);
    M inf = M::Identity();
    inf(0, 0) = std::numeric_limits<T>::infinity();
    EXPECT_NE(message_of([&] { Frame<T>::from_matrix(inf); }).find("not finite"), std::string::npos);
    // Eigen does not check an Isometry3: from_isometry does.
    Eigen::Transform<T, 3, Eigen::Isometry> iso;
    iso.matrix() = scaled;
    EXPECT_THROW(Frame<T>::from_isometry(iso), std::invalid_argument);
}

TYPED_TEST(Matrices, TheToleranceAdmitsPrintedMatricesOnly) {
    using T = TypeParam;
    const Frame<T> f = this->rnd.frame();
    Eigen::Matrix<T, 4, 4> m = f.matrix();
    // Rounded to 6 decimals, as a text file would hold it: read, to within the rounding.
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) m(i, j) = T(std::round(double(m(i, j)) * 1e6) / 1e6);
    const Frame<T> g = Frame<T>::from_matrix(m);
    EXPECT_NEAR(double(std::abs(g.rot().dot(f.rot()))), 1.0, 1e-6);
    // A larger error is refused, a looser tolerance given by the caller admits it.
    m(0, 0) += T(1e-3);
    EXPECT_THROW(Frame<T>::from_matrix(m), std::invalid_argument);
    EXPECT_NO_THROW(Frame<T>::from_matrix(m, T(1e-2)));
}

TYPED_TEST(Matrices, BatchesFromAndToMatrices) {
    using T = TypeParam;
    std::vector<Frame<T>> frames;
    std::vector<Eigen::Matrix<T, 4, 4>> m;
    for (int k = 0; k < 37; ++k) frames.push_back(this->rnd.frame()), m.push_back(frames.back().matrix());
    const FrameBatch<T> b = frames_from_matrices(m);
    ASSERT_EQ(b.size(), m.size());
    for (std::size_t i = 0; i < m.size(); ++i) EXPECT_TRUE(close_vec(b.get(i).pos(), frames[i].pos(), this->tol, "batch pos"));
    const std::vector<Eigen::Matrix<T, 4, 4>> back = to_matrices(b);
    ASSERT_EQ(back.size(), m.size());
    for (std::size_t i = 0; i < m.size(); ++i) EXPECT_LE(double((back[i] - m[i]).cwiseAbs().maxCoeff()), 4 * this->tol);
    MovingFrameBatch<T> moving(3);
    for (std::size_t i = 0; i < 3; ++i) moving.set(i, this->rnd.moving_frame());
    EXPECT_EQ(to_matrices(moving)[2], moving.get(2).frame().matrix());
    m[5](0, 0) = T(2);
    EXPECT_NE(message_of([&] { frames_from_matrices(m); }).find("matrix 5: tframe::Frame::from_matrix: not a rigid"),
              std::string::npos);
}

}  // namespace
}  // namespace tframe::test
