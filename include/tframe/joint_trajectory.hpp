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
//
// Joints of several coordinates (bind, eval into JointStates), named as `tframe fk`
// names them:
//   planar    J.x, J.y, J.theta (each with optional .vel, .acc): three coordinates,
//             each interpolated as above;
//   floating  J.px, J.py, J.pz, J.qw, J.qx, J.qy, J.qz: a pose trajectory, interpolated
//             as Trajectory interpolates poses (the same code: linear is lerp and slerp,
//             cubic the natural spline and SciPy's RotationSpline; the quaternion
//             normalized, its sign as given), its rates from that interpolation; optional
//             groups J.vx,J.vy,J.vz (ṙ), J.wx,J.wy,J.wz (ω), J.ax,… (r̈), J.alphax,… (α), all
//             in the joint frame's axes as fk writes them, each interpolated per column
//             and used instead (a given ṙ without r̈: r̈ = dṙ/dt; ω without α: α = dω/dt).
// The pose and rate columns of a floating joint take no .vel or .acc columns.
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

template <class T>
class FrameGraph;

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
    void set_extrapolation(Extrapolation e) {
        extrapolation_ = e;
        for (FrameGroup& g : groups_) g.traj.set_extrapolation(e);
    }
    /// Where it came from (the file name), for messages; may be empty.
    const std::string& source() const { return source_; }
    void set_source(std::string s) { source_ = std::move(s); }

    /// Throws as eval would for these times (outside the range under `none`, NaN).
    void check_times(std::span<const double> times) const;

    /// Coordinate c at every time: q, q̇, q̈ into the spans (each empty, or of
    /// times.size() values).
    void eval(std::span<const double> times, std::size_t c, std::span<T> q, std::span<T> qd = {},
              std::span<T> qdd = {}) const;
    /// Which coordinates drive which joint states of a robot (bind): made and checked
    /// once, then used by every eval into that robot's JointStates.
    struct Binding {
        struct Coordinate {
            std::size_t coordinate, joint, k;  ///< table coordinate -> JointStates (joint, coordinate k)
        };
        struct Floating {
            std::size_t group, joint;  ///< a pose group (frame_group) -> a floating joint's frame
        };
        std::vector<Coordinate> coordinates;
        std::vector<Floating> floating;
        std::vector<std::string> joint_names;  ///< of the robot bound to (checked by eval)
    };
    /// The binding of every column to the moving joints of `robot` (by name, see the
    /// header comment). Throws std::invalid_argument naming the table, the column or the
    /// joint: a column that is no coordinate of a moving joint, a joint without its
    /// columns, a partial rate group, rates of a floating joint's columns.
    Binding bind(const Robot<T>& robot) const;
    /// Every coordinate into the robot's joint states (s.samples() == times.size()), as
    /// bound by `b` (bind(robot) of s's robot). With rates = false only positions (a
    /// floating joint's pose) are written. Allocates nothing.
    void eval(std::span<const double> times, JointStates<T>& s, const Binding& b, bool rates = true) const;
    /// The same, bound to s's joints by name on each call.
    void eval(std::span<const double> times, JointStates<T>& s, bool rates = true) const;

    /// The pose groups: every name P with all seven columns P.px … P.qz (a floating
    /// joint's pose), and the trajectory they are interpolated by.
    std::size_t frame_groups() const { return groups_.size(); }
    const std::string& frame_group_name(std::size_t g) const { return groups_.at(g).name; }
    const Trajectory<T>& frame_group_trajectory(std::size_t g) const { return groups_.at(g).traj; }
    /// Group g's moving frame at every time (out of times.size() elements): the pose
    /// interpolated as its Trajectory, the given rate groups instead of its rates.
    void eval_frame(std::span<const double> times, std::size_t g, SoaRef<T, 21>& out, bool rates = true) const;

private:
    template <class U>
    friend class FrameGraph;
    /// eval into joint states without check_times: for a frame graph's lookup, which
    /// checks all its times once, before evaluating any chunk of them.
    void eval_at_checked_times(std::span<const double> times, JointStates<T>& s, const Binding& b, bool rates) const;

    static constexpr std::size_t kNone = ~std::size_t(0);
    // One interpolated channel: per segment k (s = t − t_k) the polynomial
    // c0 + c1 s + c2 s² + c3 s³, four doubles per segment.
    std::vector<double> build_channel(const std::vector<double>& y) const;
    template <bool Rates>
    void run(std::span<const double> times, std::size_t ncols, T* const* q, T* const* qd, T* const* qdd,
             const std::size_t* coords) const;

    // A floating joint's pose columns as one trajectory; the coordinates of its rate
    // groups (vel, ang_vel, acc, ang_acc; kNone when not given), each 3 coordinates.
    struct FrameGroup {
        std::string name;
        Trajectory<T> traj;
        std::size_t pose[7];
        std::size_t rates[4][3];
    };
    void build_groups(const std::vector<Column>& columns);
    template <class Names, class Types>
    Binding bind_to(const Names& names, const Types& type_of, const std::string& what) const;

    std::vector<double> times_;
    std::vector<FrameGroup> groups_;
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
