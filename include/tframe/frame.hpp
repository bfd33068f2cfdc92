// tframe/frame.hpp - Frame<T>: position and rotation of a frame a relative to its
// parent b, χ_{a,(b)} = {r, q} (paper §2.1 and §4).
#pragma once

#include <cmath>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "tframe/detail/eigen_bridge.hpp"
#include "tframe/detail/validate.hpp"
#include "tframe/types.hpp"

namespace tframe {

/// The pose of frame a relative to its parent b, χ_{a,(b)} = {r, q}.
///
/// - pos() = r: the origin of a, measured from b's origin, expressed in b.
/// - rot() = q: the unit quaternion that rotates a-coordinates into b-coordinates,
///   v_b = q ⊗ (0, v_a) ⊗ q* = rotmat() v_a.
/// - rotmat() = A(q): the rotation matrix, cached and kept in sync with rot() (paper §4).
///
/// Invariant: |q| = 1. q and −q are the same rotation; tframe never flips the sign of
/// a quaternion it is given (approx_equal treats both as equal).
template <class T>
class Frame {
public:
    using Scalar = T;

    /// The identity: r = 0, q = 1.
    Frame() : pos_(Vec3<T>::Zero()), rot_(Quat<T>::Identity()), rotmat_(Mat3<T>::Identity()) {}

    /// Throws std::invalid_argument if pos is not finite or rot is zero or not finite;
    /// a non-unit rot is normalized.
    Frame(const Vec3<T>& pos, const Quat<T>& rot)
        : pos_(detail::checked_finite(pos, "tframe::Frame", "position")),
          rot_(detail::checked_unit(rot, "tframe::Frame")),
          rotmat_(detail::eigen(detail::rotmat(detail::lanes(rot_)))) {}

    const Vec3<T>& pos() const { return pos_; }
    const Quat<T>& rot() const { return rot_; }
    const Mat3<T>& rotmat() const { return rotmat_; }

    void set_pos(const Vec3<T>& pos) { pos_ = detail::checked_finite(pos, "tframe::Frame::set_pos", "position"); }
    /// Normalizes rot; updates rotmat().
    void set_rot(const Quat<T>& rot) { assign_rot(detail::checked_unit(rot, "tframe::Frame::set_rot")); }

    /// The same frame in another floating-point type.
    template <class U>
    Frame<U> cast() const {
        return Frame<U>::from_unit(pos_.template cast<U>(), rot_.template cast<U>());
    }

    /// The homogeneous matrix of the pose, [A(q) r; 0 0 0 1]: v_b = A(q) v_a + r, the
    /// convention of Eigen's Isometry3, KDL's Frame, SciPy's as_matrix, Open3D and PCL.
    Eigen::Matrix<T, 4, 4> matrix() const {
        Eigen::Matrix<T, 4, 4> m = Eigen::Matrix<T, 4, 4>::Identity();
        m.template topLeftCorner<3, 3>() = rotmat_;
        m.template topRightCorner<3, 1>() = pos_;
        return m;
    }
    /// The pose as an Eigen isometry (linear() = A(q), translation() = r).
    Eigen::Transform<T, 3, Eigen::Isometry> isometry() const {
        Eigen::Transform<T, 3, Eigen::Isometry> x;
        x.matrix() = matrix();
        return x;
    }

    /// How far a matrix may be from rigid and still be read as a pose: max |RᵀR − I| and
    /// the last row's distance from (0, 0, 0, 1). Loose enough for matrices printed with
    /// 7 significant digits (float) or copied from a text file; a shear, a scale or a
    /// reflection is far beyond it.
    static constexpr T rigid_tolerance() { return std::is_same_v<T, float> ? T(1e-5) : T(1e-6); }

    /// The frame of a homogeneous matrix [R t; 0 0 0 1] (v_b = R v_a + t): r = t, q the
    /// unit quaternion of R. Throws std::invalid_argument, naming what is wrong, for a
    /// non-finite entry, a last row other than (0, 0, 0, 1), a block R that is not
    /// orthonormal within `tolerance` (its error max |RᵀR − I| is named), or det R < 0 (a
    /// reflection). A matrix within the tolerance gives the rotation nearest to it.
    static Frame from_matrix(const Eigen::Matrix<T, 4, 4>& m, T tolerance = rigid_tolerance()) {
        constexpr const char* where = "tframe::Frame::from_matrix";
        if (!m.allFinite()) throw std::invalid_argument(std::string(where) + ": the matrix is not finite");
        const Eigen::Matrix<T, 1, 4> last = m.template bottomRows<1>();
        const T row_error = (last - Eigen::Matrix<T, 1, 4>(0, 0, 0, 1)).cwiseAbs().maxCoeff();
        if (!(row_error <= tolerance))
            throw std::invalid_argument(std::string(where) + ": not a rigid transform: the last row is (" +
                                        short_text(last(0)) + ", " + short_text(last(1)) + ", " +
                                        short_text(last(2)) + ", " + short_text(last(3)) +
                                        "), not (0, 0, 0, 1)");
        const Mat3<T> R = m.template topLeftCorner<3, 3>();
        const T error = (R.transpose() * R - Mat3<T>::Identity()).cwiseAbs().maxCoeff();
        if (!(error <= tolerance))
            throw std::invalid_argument(std::string(where) +
                                        ": not a rigid transform: the rotation block is not orthonormal, "
                                        "max |RᵀR − I| = " +
                                        short_text(error) + " (tolerance " + short_text(tolerance) +
                                        ")");
        if (R.determinant() < 0)
            throw std::invalid_argument(std::string(where) +
                                        ": not a rigid transform: the rotation block is a reflection (det R = " +
                                        short_text(R.determinant()) + ")");
        return Frame(Vec3<T>(m.template topRightCorner<3, 1>()), Quat<T>(R));
    }
    /// The frame of an Eigen isometry (or affine transform: Affine3f from PCL, say), by the
    /// rules of from_matrix: Eigen does not check that an Isometry3 is rigid.
    template <int Mode, int Options>
        requires(Mode != int(Eigen::AffineCompact))
    static Frame from_isometry(const Eigen::Transform<T, 3, Mode, Options>& x, T tolerance = rigid_tolerance()) {
        return from_matrix(x.matrix(), tolerance);
    }

    /// Builds a frame from a rotation already known to be unit, without checks. This is
    /// what the operators use for their results.
    static Frame from_unit(const Vec3<T>& pos, const Quat<T>& unit_rot) {
        Frame f;
        f.pos_ = pos;
        f.assign_rot(unit_rot);
        return f;
    }

private:
    static std::string short_text(T v) {
        std::ostringstream os;
        os.precision(3);
        os << double(v);
        return os.str();
    }
    void assign_rot(const Quat<T>& unit_rot) {
        rot_ = unit_rot;
        rotmat_ = detail::eigen(detail::rotmat(detail::lanes(rot_)));
    }

    Vec3<T> pos_;
    Quat<T> rot_;
    Mat3<T> rotmat_;
};

namespace detail {
template <class T>
inline Pose<T> pose(const Frame<T>& f) {
    return {lanes(f.pos()), lanes(f.rot())};
}
template <class T>
inline Frame<T> to_frame(const Pose<T>& p) {
    return Frame<T>::from_unit(eigen(p.r), eigen(p.q));
}
}  // namespace detail

/// χ_{a,(c)} = χ_{a,(b)} >> χ_{b,(c)}: r_ac = r_bc + A(q_bc) r_ab (Eq. 5), q_ac = q_bc q_ab (Eq. 6).
template <class T>
Frame<T> operator>>(const Frame<T>& ab, const Frame<T>& bc) {
    using namespace detail;
    return to_frame(compose(pose(ab), pose(bc), lanes(bc.rotmat())));
}

/// !χ_{a,(b)} = χ_{b,(a)}: r' = −A(q)ᵀ r (Eq. 19), q' = q* (Eq. 20).
template <class T>
Frame<T> operator!(const Frame<T>& ab) {
    using namespace detail;
    return to_frame(invert(pose(ab), lanes(ab.rotmat())));
}

/// χ_{a,(b)} = χ_{a,(c)} << χ_{b,(c)}, equal to χ_{a,(c)} >> !χ_{b,(c)} but computed
/// directly: r_ab = A(q_bc)ᵀ (r_ac − r_bc), q_ab = q_bc* q_ac.
template <class T>
Frame<T> operator<<(const Frame<T>& ac, const Frame<T>& bc) {
    using namespace detail;
    return to_frame(relative(pose(ac), pose(bc), lanes(bc.rotmat())));
}

/// p_a >> χ_{a,(b)} = p_b: a point given in a (measured from a's origin, expressed in a),
/// the same point in b: r + A(q) p (Eq. 5).
template <class D>
    requires Vec3Expression<D>
Vec3<typename D::Scalar> operator>>(const Eigen::MatrixBase<D>& p_a, const Frame<typename D::Scalar>& ab) {
    using namespace detail;
    using T = typename D::Scalar;
    return eigen(point_to_parent(lanes(Vec3<T>(p_a)), lanes(ab.pos()), lanes(ab.rotmat())));
}

/// p_b << χ_{a,(b)}: a point given in b, expressed in a: A(q)ᵀ (p − r).
template <class D>
    requires Vec3Expression<D>
Vec3<typename D::Scalar> operator<<(const Eigen::MatrixBase<D>& p_b, const Frame<typename D::Scalar>& ab) {
    using namespace detail;
    using T = typename D::Scalar;
    return eigen(point_to_local(lanes(Vec3<T>(p_b)), lanes(ab.pos()), lanes(ab.rotmat())));
}

/// Compound assignment: f >>= g is f = f >> g; likewise <<=.
template <class T>
Frame<T>& operator>>=(Frame<T>& ab, const Frame<T>& bc) {
    return ab = ab >> bc;
}
template <class T>
Frame<T>& operator<<=(Frame<T>& ac, const Frame<T>& bc) {
    return ac = ac << bc;
}
template <class T>
Vec3<T>& operator>>=(Vec3<T>& p, const Frame<T>& f) {
    return p = p >> f;
}
template <class T>
Vec3<T>& operator<<=(Vec3<T>& p, const Frame<T>& f) {
    return p = p << f;
}

/// Prints "Frame{pos=(x, y, z), rot=(w, x, y, z)}" with the stream's precision.
template <class T>
std::ostream& operator<<(std::ostream& os, const Frame<T>& f) {
    return os << "Frame{pos=" << detail::VecText{double(f.pos().x()), double(f.pos().y()), double(f.pos().z())}
              << ", rot=" << detail::QuatText{double(f.rot().w()), double(f.rot().x()), double(f.rot().y()), double(f.rot().z())}
              << '}';
}

}  // namespace tframe
