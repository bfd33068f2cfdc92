// tframe/joint_trajectory.hpp - a table of joint positions over time (a joint log, a
// planned motion), evaluated at any times with velocities and accelerations: what drives
// a robot's joints in a frame graph (frame_graph.hpp).
//
//   auto j = tframe::JointTrajectory<double>::read_csv("arm.csv", tframe::Interp::cubic);
//   tframe::JointStates<double> s(robot, times.size());
//   j.eval(times, s);                          // q, q̇, q̈ of every joint the table names
//   j.eval(times, 0, q, qd, qdd);               // coordinate 0 alone, into spans
//
// The table: times t_0 < t_1 < … (double seconds, as Trajectory's) and per coordinate
// (a joint) its positions, and optionally its velocities and accelerations.
//   linear  positions linear between the rows; q̇ the segment's slope, q̈ = 0;
//   cubic   per coordinate the natural cubic spline of the rows
//           (scipy.interpolate.CubicSpline(t, y, bc_type="natural")), built in double.
// A given velocity or acceleration column is interpolated the same way; a missing one is
// the derivative of the interpolant of the column below it (q̇ = dq/dt, q̈ = dq̇/dt).
// Times outside [t_0, t_last] follow the Extrapolation policy as in Trajectory: none
// throws TrajectoryError naming the first such time; clamp holds the end row at rest
// (every rate zero); extend continues the end segments' polynomials (SciPy's
// extrapolate=True).
//
// CSV (read_csv): a header `t,<name>,…` with optional `<name>.vel` and `<name>.acc`
// columns (each after or before its position column, in any order), then one row per
// time, values apart by one comma (blanks around them allowed, CRLF line ends), blank
// lines and `#` comment lines skipped. Errors name the file, the line and the column.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tframe/robot.hpp"
#include "tframe/trajectory.hpp"

namespace tframe {

/// The most coordinates (columns of positions) and rows a table may hold.
inline constexpr std::size_t kMaxJointTableColumns = 4096;
inline constexpr std::size_t kMaxJointTableRows = std::size_t(1) << 28;

template <class T>
class JointTrajectory {
public:
    static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>, "tframe joint trajectories hold float or double");

    /// A coordinate's column of values (one per time); `vel`, `acc` empty when not given.
    struct Column {
        std::string name;
        std::vector<double> pos, vel, acc;
    };

    /// Strictly increasing finite times (at least 2), columns of finite values of the
    /// times' size, names unique and not empty. Throws std::invalid_argument naming the
    /// column, the index and the values.
    JointTrajectory(std::vector<double> times, std::vector<Column> columns, Interp interp = Interp::cubic,
                    Extrapolation extrapolation = Extrapolation::none);

    /// A CSV table (see the header comment). Throws std::runtime_error naming the file,
    /// line and column.
    static JointTrajectory read_csv(const std::string& path, Interp interp = Interp::cubic,
                                    Extrapolation extrapolation = Extrapolation::none);
    static JointTrajectory parse_csv(std::istream& in, const std::string& name, Interp interp = Interp::cubic,
                                     Extrapolation extrapolation = Extrapolation::none);

    std::size_t size() const { return times_.size(); }             ///< rows
    std::size_t coordinates() const { return names_.size(); }      ///< columns of positions
    const std::vector<std::string>& names() const { return names_; }
    /// The coordinate of a name; throws std::invalid_argument naming it.
    std::size_t index(std::string_view name) const;
    bool has_velocity(std::size_t c) const { return vel_.at(c) != kNone; }
    bool has_acceleration(std::size_t c) const { return acc_.at(c) != kNone; }
    const std::vector<double>& times() const { return times_; }
    double start_time() const { return times_.front(); }
    double end_time() const { return times_.back(); }
    Interp interp() const { return interp_; }
    Extrapolation extrapolation() const { return extrapolation_; }
    void set_extrapolation(Extrapolation e) { extrapolation_ = e; }
    /// Where it came from (the file name), for messages; may be empty.
    const std::string& source() const { return source_; }
    void set_source(std::string s) { source_ = std::move(s); }

    /// Throws as eval would for these times (outside the range under `none`, NaN).
    void check_times(std::span<const double> times) const;

    /// Coordinate c at every time: q, q̇, q̈ into the spans (each empty, or of
    /// times.size() values).
    void eval(std::span<const double> times, std::size_t c, std::span<T> q, std::span<T> qd = {},
              std::span<T> qdd = {}) const;
    /// Every coordinate into the robot's joint states (s.samples() == times.size()):
    /// coordinate c into column column_of[c] (of the robot's joints), or, when column_of is
    /// empty, into the joint of c's name. With rates = false only positions are written.
    void eval(std::span<const double> times, JointStates<T>& s, std::span<const std::size_t> column_of = {},
              bool rates = true) const;

private:
    static constexpr std::size_t kNone = ~std::size_t(0);
    // One interpolated channel: per segment k (s = t − t_k) the polynomial
    // c0 + c1 s + c2 s² + c3 s³, four doubles per segment.
    std::vector<double> build_channel(const std::vector<double>& y) const;
    template <bool Rates>
    void run(std::span<const double> times, std::size_t ncols, T* const* q, T* const* qd, T* const* qdd,
             const std::size_t* coords) const;

    std::vector<double> times_;
    std::vector<std::string> names_;
    std::vector<std::vector<double>> channels_;  // positions of c at channels_[c]; vel/acc after
    std::vector<std::size_t> vel_, acc_;         // the channel of c's given velocity / acceleration, or kNone
    Interp interp_;
    Extrapolation extrapolation_;
    std::string source_;
};

extern template class JointTrajectory<float>;
extern template class JointTrajectory<double>;

}  // namespace tframe
