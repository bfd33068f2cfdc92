// tframe/trajectory.hpp - a body's motion given as time-stamped poses, evaluated in batch
// with velocity and acceleration, and LiDAR motion compensation (deskew).
//
//   auto traj = tframe::Trajectory<double>::read_tum("poses.tum", tframe::Interp::cubic);
//   tframe::MovingFrameBatch<double> m = traj.eval(times);   // χ_{body,(world)}(t_i)
//   traj.eval(times, m);                                      // into existing storage
//   tframe::Points<float> fixed = tframe::deskew(scan, point_times, traj_f, sensor_in_body, t_ref);
//
// Conventions (docs/trajectories.md, docs/notation.md):
//   - pose i is χ_{body,(world)}(t_i): position of the body's origin in world, and the
//     rotation taking body coordinates to world coordinates;
//   - times are double seconds everywhere, also for float frames (absolute Unix times
//     ~1.7e9 need it); every evaluation is relative to its segment's start, s = t − t_k,
//     computed in double, and runs in u = s/h_k (coefficients scaled to u, derivatives
//     times 1/h_k per order: float is float-accurate on any segment length);
//   - an evaluated sample is a MovingFrame: ṙ, r̈ in world, ω and α local (in the body),
//     accelerations classical (second derivatives).
//
// Interpolation:
//   linear  positions linear, rotations R_k Exp(s/h_k · Log(R_kᵀ R_k+1)) (slerp); ṙ and ω
//           constant on a segment, r̈ = α = 0.
//   cubic   C² in position and rotation: positions are the natural cubic spline
//           (scipy.interpolate.CubicSpline(t, p, bc_type='natural')); rotations are
//           SciPy's RotationSpline(t, R): R_k Exp(θ_k(s)), θ_k cubic, with the angular
//           rate and angular acceleration continuous at the poses and the first and last
//           rates the chord rates of the end segments (ω = SciPy's rate, α = SciPy's
//           angular acceleration: both are body-frame quantities). The rates are solved
//           (Newton) until α's jump at every pose is within 1e-12 of its equation's
//           terms, or the constructor throws naming the pose and its segments.
// Sign of the quaternion: on segment k, q(t) starts at the given q_k (no sign is
// flipped); where consecutive given quaternions lie in opposite hemispheres, q jumps from
// −q_k+1 to q_k+1 at t_k+1 (the same rotation).
#pragma once

#include <cstddef>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "tframe/batch.hpp"
#include "tframe/error.hpp"
#include "tframe/frame.hpp"
#include "tframe/moving_frame.hpp"

namespace tframe {

enum class Interp { linear, cubic };

namespace detail::traj {
struct Access;  // deskew's way in (src/trajectory/trajectory.cpp)
template <class T>
struct RecordMap;
template <class T>
struct PointJob;
/// One time bucket of the vectorized segment lookup (src/trajectory/kernel_impl.hpp,
/// lookup_block): the segment k holding the bucket's start and the times t_k, t_k+1,
/// t_k+2 (t_N where k + 2 > N), so that a lane reads everything it needs from one bucket
/// at once (one aligned 32-byte entry: one cache line) instead of a chain of reads.
struct alignas(32) LookupBucket {
    double t_k, t_k1, t_k2;
    double k;  ///< exact in a double (k < 2³¹)
};
}  // namespace detail::traj

/// What evaluation does at a time outside [first time, last time].
enum class Extrapolation {
    none,   ///< TrajectoryError naming the first such time and the range
    clamp,  ///< the end pose, at rest (every derivative zero)
    extend, ///< the end segment's polynomials continued (for linear: constant velocity)
};

/// "linear" / "cubic"; parse_interp throws TrajectoryError naming the text.
const char* interp_name(Interp i);
Interp parse_interp(const std::string& name);

template <class T>
class Trajectory {
public:
    static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>, "tframe trajectories hold float or double");

    /// Poses at strictly increasing, finite times (at least 2). Throws
    /// TrajectoryError naming the offending index and times, or the sizes; naming
    /// the segment whose rates T cannot hold (|ω|² included); for cubic, naming the pose
    /// where the rotation spline's rates reach no solution within the tolerance.
    Trajectory(std::vector<double> times, const std::vector<Frame<T>>& poses, Interp interp = Interp::cubic,
               Extrapolation extrapolation = Extrapolation::none);
    Trajectory(std::vector<double> times, const SoaRef<T, 7>& poses, Interp interp = Interp::cubic,
               Extrapolation extrapolation = Extrapolation::none);

    /// A TUM trajectory file: `timestamp tx ty tz qx qy qz qw` per line (scalar-last
    /// quaternion, normalized; values apart by blanks or by one comma; CRLF line ends; a
    /// UTF-8 byte-order mark before the first line),
    /// `#` comments and blank lines skipped. The spline is built in double
    /// from the file's values. Throws TrajectoryError naming the file and line for a
    /// short, long or non-numeric line, a non-finite value, a zero quaternion, a time
    /// not greater than the one before; or fewer than 2 poses; InputFileError for a path
    /// that cannot be opened or read.
    static Trajectory read_tum(const std::string& path, Interp interp = Interp::cubic,
                               Extrapolation extrapolation = Extrapolation::none);
    /// The same from a stream; `name` is the file name used in messages.
    static Trajectory parse_tum(std::istream& in, const std::string& name, Interp interp = Interp::cubic,
                                Extrapolation extrapolation = Extrapolation::none);

    /// χ_{body,(world)}(t_i) for every time, in any order. Throws TrajectoryError
    /// naming the first time outside the range (and the range) unless the extrapolation
    /// policy covers it, or the first NaN (always), before anything is written.
    MovingFrameBatch<T> eval(std::span<const double> times) const;
    /// Into existing storage of times.size() elements (a container is resized to it; a
    /// view must have that size: std::invalid_argument otherwise).
    void eval(std::span<const double> times, SoaRef<T, 21>& out) const;
    void eval(std::span<const double> times, MovingFrameBatch<T>& out) const;
    /// Poses only (r, q), cheaper: what positions need.
    FrameBatch<T> eval_poses(std::span<const double> times) const;
    void eval_poses(std::span<const double> times, SoaRef<T, 7>& out) const;
    void eval_poses(std::span<const double> times, FrameBatch<T>& out) const;

    /// The same in the world translated to origin(), χ_{body,(world')} with
    /// r' = r − origin(): for a float trajectory far from the world's origin (a float
    /// at 4e5 m has a 3 cm step) these keep the digits; deskew uses them.
    void eval_local(std::span<const double> times, SoaRef<T, 21>& out) const;
    void eval_poses_local(std::span<const double> times, SoaRef<T, 7>& out) const;
    MovingFrame<T> at_local(double t) const;
    /// The first pose's position rounded to T (exactly representable in T).
    const Vec3<double>& origin() const { return origin_; }

    /// Throws as eval would for these times (out of range, NaN); writes nothing.
    void check_times(std::span<const double> times) const { check_times(times, "tframe::Trajectory::eval"); }

    /// One sample, computed by the scalar code (the same formulas); the same checks.
    MovingFrame<T> at(double t) const;

    std::size_t size() const { return times_.size(); }  ///< number of poses
    const std::vector<double>& times() const { return times_; }
    double start_time() const { return times_.front(); }
    double end_time() const { return times_.back(); }
    Frame<T> pose(std::size_t i) const;  ///< the given pose i (std::out_of_range past size())
    Interp interp() const { return interp_; }
    Extrapolation extrapolation() const { return extrapolation_; }
    void set_extrapolation(Extrapolation e) { extrapolation_ = e; }

private:
    Trajectory(std::vector<double> times, const std::vector<Frame<double>>& poses, Interp interp,
               Extrapolation extrapolation, int);
    void build(const std::vector<Frame<double>>& poses);
    /// `what` names a single time in messages ("the reference time t_ref =") instead of
    /// "time x (index i)".
    void check_times(std::span<const double> times, const char* fn, const char* what = nullptr) const;
    /// Evaluates into out[0..20] (or [0..6]); `records`: other segment records than
    /// segments_ (deskew's folded ones), laid out as it says; `points`: instead of
    /// storing the poses, takes the job's points through them (deskew; out unused).
    void run(std::span<const double> times, T* const* out, bool motion, bool local,
             const detail::traj::RecordMap<T>* records = nullptr,
             const detail::traj::PointJob<T>* points = nullptr) const;
    friend struct detail::traj::Access;
    MovingFrame<T> at_impl(double t, bool local) const;
    MovingFrame<T> sample_at(double t, bool local) const;  ///< at_impl without the checks

    std::vector<double> times_;
    std::vector<Frame<T>> poses_;
    Vec3<double> origin_ = Vec3<double>::Zero();
    // Per segment (and two more: at rest at the first and at the last pose), the
    // detail::traj::Segment scalars, kSegmentScalars per record.
    std::vector<T> segments_;
    // Segment lookup: the segment containing the start of each of lookup_.size() − 1
    // equal time buckets (4 per segment), and that of the end.
    std::vector<std::size_t> lookup_;
    // The same buckets for the vectorized lookup (lookup_.size() − 1 of them).
    std::vector<detail::traj::LookupBucket> lookup_buckets_;
    double bucket_scale_ = 0;
    Interp interp_;
    Extrapolation extrapolation_;

};

extern template class Trajectory<float>;
extern template class Trajectory<double>;

// ---- deskew (LiDAR motion compensation) ----
//
// Point i, measured in the sensor frame s at time t_i, expressed in the sensor frame at
// t_ref:
//     p'_i = p_i >> χ_{s,(w)}(t_i) << χ_{s,(w)}(t_ref),   χ_{s,(w)}(t) = χ_{s,(b)} >> χ_{b,(w)}(t)
// where the trajectory gives χ_{b,(w)} (the body in the world) and sensor_in_body is
// χ_{s,(b)} (the extrinsic). To world: p'_i = p_i >> χ_{s,(w)}(t_i). Each point goes
// through its pose in registers (the poses are never stored), in chunks of 4096 points
// over TBB's threads; bit-identical for any thread count. point_times.size() must
// equal points.size() (std::invalid_argument); times outside the trajectory follow its extrapolation policy (Trajectory::eval). The
// output may be the input (in place).

template <class T>
void deskew(const SoaRef<T, 3>& points, std::span<const double> point_times, const Trajectory<T>& traj,
            const Frame<T>& sensor_in_body, double t_ref, SoaRef<T, 3>& out);
template <class T>
Points<T> deskew(const SoaRef<T, 3>& points, std::span<const double> point_times, const Trajectory<T>& traj,
                 const Frame<T>& sensor_in_body, double t_ref);

/// To world coordinates: p_i >> χ_{s,(w)}(t_i).
template <class T>
void deskew_to_world(const SoaRef<T, 3>& points, std::span<const double> point_times, const Trajectory<T>& traj,
                     const Frame<T>& sensor_in_body, SoaRef<T, 3>& out);
template <class T>
Points<T> deskew_to_world(const SoaRef<T, 3>& points, std::span<const double> point_times,
                          const Trajectory<T>& traj, const Frame<T>& sensor_in_body);

/// Directions (normals) measured in the sensor at t_i, turned as their points are: by
/// the rotations of the same chain alone (R_ref(w)ᵀ R_s(w)(t_i) n_i; to world R_s(w)(t_i) n_i).
template <class T>
void deskew_directions(const SoaRef<T, 3>& dirs, std::span<const double> point_times, const Trajectory<T>& traj,
                       const Frame<T>& sensor_in_body, double t_ref, SoaRef<T, 3>& out);
template <class T>
void deskew_directions_to_world(const SoaRef<T, 3>& dirs, std::span<const double> point_times,
                                const Trajectory<T>& traj, const Frame<T>& sensor_in_body, SoaRef<T, 3>& out);

/// With velocities: each point as a point fixed in the sensor at p_i (at rest there),
/// through the same chain with every term, MovingPoint(p_i) >> χ_{s,(w)}(t_i)
/// [<< χ_{s,(w)}(t_ref)]: its position, and the velocity and acceleration at t_i of the
/// sensor-fixed point there, measured in the output frame (world, or the sensor frame
/// at t_ref moving as it moves at t_ref), from the same evaluation's ṙ, ω, r̈, α.
template <class T>
MovingPoints<T> deskew_moving(const SoaRef<T, 3>& points, std::span<const double> point_times,
                              const Trajectory<T>& traj, const Frame<T>& sensor_in_body, double t_ref);
template <class T>
MovingPoints<T> deskew_moving_to_world(const SoaRef<T, 3>& points, std::span<const double> point_times,
                                       const Trajectory<T>& traj, const Frame<T>& sensor_in_body);

}  // namespace tframe
