// python/src/robots.cpp - robots (tframe/robot.hpp): tframe.load_urdf(path),
// tframe.parse_urdf(xml), tframe.Robot.from_dh(rows); robot.forward(q, qd, qdd,
// frame=..., base=...) -> MovingFrameBatch of the robot's dtype, robot.jacobian(...).
//
// Joint values are (M, n) arrays (n = len(robot.joint_names), columns in that order)
// of the robot's dtype, read in place through their strides into the C++ JointStates.
// Robots pickle as their description (links and joints), from which the C++ model is
// rebuilt exactly as load_urdf built it: results on a worker are bit for bit the same.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common.hpp"
#include "tframe/robot.hpp"

namespace tframe_py {
namespace {

using tframe::JointType;
using tframe::Robot;
using tframe::RobotDescription;

/// A joint kind by its name (tframe/joint_kind.hpp: the one list of kinds).
JointType joint_type(const std::string& name, const std::string& where) {
    if (const auto t = tframe::joint_type_named(name)) return *t;
    std::string kinds;
    for (std::size_t k = 0; k < std::size(tframe::kJointKinds); ++k)
        kinds += std::string(k == 0 ? "" : k + 1 == std::size(tframe::kJointKinds) ? " or " : ", ") +
                 std::string(tframe::kJointKinds[k].name);
    throw py::value_error(where + ": joint type must be " + kinds + ", got '" + name + "'");
}

// ---- pickling: the description as plain values ----

py::tuple frame_state(const Frame<double>& f) { return py::make_tuple(tup(f.pos()), tup(f.rot())); }
Frame<double> frame_from_state(py::handle h) {
    const auto t = h.cast<py::tuple>();
    return Frame<double>(vec3<double>(t[0], "tframe: unpickling a Robot", "a position"),
                         quat<double>(t[1], "tframe: unpickling a Robot", "a quaternion"));
}

py::tuple description_state(const RobotDescription& d) {
    py::list joints;
    for (const auto& j : d.joints)
        joints.append(py::make_tuple(j.name, std::string(tframe::joint_type_name(j.type)), j.parent, j.child,
                                     frame_state(j.origin), tup(j.axis), frame_state(j.tip), j.mimic, j.multiplier,
                                     j.offset));
    return py::make_tuple(d.name, d.source, d.links, joints);
}
RobotDescription description_from_state(const py::tuple& t) {
    if (t.size() != 4) throw py::value_error("tframe: unpickling a Robot: bad state");
    RobotDescription d;
    d.name = t[0].cast<std::string>();
    d.source = t[1].cast<std::string>();
    d.links = t[2].cast<std::vector<std::string>>();
    for (py::handle h : t[3].cast<py::list>()) {
        const auto j = h.cast<py::tuple>();
        if (j.size() != 10) throw py::value_error("tframe: unpickling a Robot: bad joint state");
        tframe::JointDescription jd;
        jd.name = j[0].cast<std::string>();
        jd.type = joint_type(j[1].cast<std::string>(), "tframe: unpickling a Robot");
        jd.parent = j[2].cast<std::string>();
        jd.child = j[3].cast<std::string>();
        jd.origin = frame_from_state(j[4]);
        jd.axis = vec3<double>(j[5], "tframe: unpickling a Robot", "an axis");
        jd.tip = frame_from_state(j[6]);
        jd.mimic = j[7].cast<std::string>();
        jd.multiplier = j[8].cast<double>();
        jd.offset = j[9].cast<double>();
        d.joints.push_back(std::move(jd));
    }
    return d;
}

// ---- joint states: tframe.JointStates (the C++ JointStates), or (M, n) arrays ----

/// A JointStates and the Robot object it was made for (kept for pickling).
template <class T>
struct PyJointStates {
    py::object robot;
    tframe::JointStates<T> s;
};

/// The q columns of joint j (its position coordinates) and its qd columns (velocity
/// coordinates; qdd: the same, a floating joint's ax … alphaz), by name: "elbow", "wall.x",
/// "wall.y", "wall.theta", "base.px" … "base.qz"; "elbow.vel", "wall.x.vel", "base.vx" …
/// "base.wz" (the columns of `tframe fk`).
constexpr std::array<const char*, 7> kFramePositions{"px", "py", "pz", "qw", "qx", "qy", "qz"};
constexpr std::array<const char*, 6> kFrameVelocities{"vx", "vy", "vz", "wx", "wy", "wz"};
constexpr std::array<const char*, 6> kFrameAccelerations{"ax", "ay", "az", "alphax", "alphay", "alphaz"};
template <class T>
std::vector<std::string> coordinate_names(const Robot<T>& r, std::size_t j, int derivative) {
    const std::string& n = r.joint_names()[j];
    const tframe::JointKind& kind = tframe::joint_kind(r.joint_type(j));
    std::vector<std::string> out;
    if (kind.type == JointType::floating) {
        if (derivative == 0) for (const char* c : kFramePositions) out.push_back(n + "." + c);
        else for (const char* c : derivative == 1 ? kFrameVelocities : kFrameAccelerations) out.push_back(n + "." + c);
        return out;
    }
    const char* suffix = derivative == 0 ? "" : derivative == 1 ? ".vel" : ".acc";
    for (std::size_t k = 0; k < kind.positions; ++k)
        out.push_back(kind.positions == 1 ? n + suffix : n + "." + std::string(kind.coordinates[k]) + suffix);
    return out;
}
template <class T>
std::vector<std::string> column_names(const Robot<T>& r, int derivative) {
    std::vector<std::string> out;
    for (std::size_t j = 0; j < r.joint_count(); ++j)
        for (std::string& c : coordinate_names(r, j, derivative)) out.push_back(std::move(c));
    return out;
}
/// The position coordinates: q's columns (a floating joint's 7).
template <class T>
std::size_t positions(const Robot<T>& r) {
    std::size_t n = 0;
    for (std::size_t j = 0; j < r.joint_count(); ++j) n += tframe::joint_kind(r.joint_type(j)).positions;
    return n;
}

/// Joint states from arrays, read in place through their strides into a new C++
/// JointStates: q (M, positions) in the columns of q_names, qd and qdd (M, dof) in those
/// of qd_names and qdd_names. A floating joint's columns are its frame F: px … qz (the
/// quaternion normalized), ṙ and ω, r̈ and α, every vector in the joint frame's axes.
template <class T>
tframe::JointStates<T> joint_states(const Robot<T>& r, py::handle q, py::handle qd, py::handle qdd,
                                    const std::string& where) {
    const auto nq = py::ssize_t(positions(r)), nv = py::ssize_t(r.dof());
    if (q.is_none())
        throw py::type_error(where + ": q is required, an (M, " + std::to_string(nq) + ") array or a JointStates" +
                             sfx<T>());
    const std::array<py::handle, 3> in{q, qd, qdd};
    const std::array<const char*, 3> names{"q", "qd", "qdd"};
    std::array<std::optional<Rows<T>>, 3> a;
    for (std::size_t k = 0; k < 3; ++k) {
        if (in[k].is_none()) continue;
        a[k] = rows<T>(in[k], where, names[k], k == 0 ? nq : nv);
        if (a[k]->n != a[0]->n)
            throw py::value_error(where + ": q has " + std::to_string(a[0]->n) + " rows and " + names[k] + " " +
                                  std::to_string(a[k]->n) + ": every array needs M rows");
    }
    const auto m = std::size_t(a[0]->n);
    tframe::JointStates<T> s(r, m);
    py::ssize_t cq = 0, cv = 0;  // the joint's first columns in q and in qd, qdd
    for (std::size_t j = 0; j < r.joint_count(); ++j) {
        const tframe::JointKind& kind = tframe::joint_kind(r.joint_type(j));
        if (kind.type == JointType::floating) {
            const auto at = [&](std::size_t k, py::ssize_t i, py::ssize_t c) {
                return a[k] ? a[k]->at(i, (k == 0 ? cq : cv) + c) : T(0);
            };
            const auto vec = [&](std::size_t k, py::ssize_t i, py::ssize_t c) {
                return Vec3<T>(at(k, i, c), at(k, i, c + 1), at(k, i, c + 2));
            };
            auto view = s.frame(j);
            for (std::size_t i = 0; i < m; ++i) {
                const auto ii = py::ssize_t(i);
                const Quat<T> rq(at(0, ii, 3), at(0, ii, 4), at(0, ii, 5), at(0, ii, 6));
                if (!(rq.norm() > 0))
                    throw py::value_error(where + ": row " + std::to_string(i) + ": the quaternion of floating joint '" +
                                          r.joint_names()[j] + "' (" + names[0] + " columns " + std::to_string(cq + 3) +
                                          "–" + std::to_string(cq + 6) + ") is zero or not finite");
                const Quat<T> u = rq.normalized();
                view.set(i, tframe::MovingFrame<T>(vec(0, ii, 0), u, vec(1, ii, 0), u.conjugate() * vec(1, ii, 3),
                                                   vec(2, ii, 0), u.conjugate() * vec(2, ii, 3)));
            }
        } else {
            for (std::size_t c = 0; c < kind.positions; ++c)
                for (std::size_t k = 0; k < 3; ++k) {
                    if (!a[k]) continue;
                    const py::ssize_t col = (k == 0 ? cq : cv) + py::ssize_t(c);
                    T* dst = s.array(j, 3 * c + k);
                    for (std::size_t i = 0; i < m; ++i) dst[i] = a[k]->at(py::ssize_t(i), col);
                }
        }
        cq += py::ssize_t(kind.positions), cv += py::ssize_t(kind.velocities);
    }
    return s;
}

/// The states a call reads: a JointStates as it is (no copy), or new ones from arrays.
template <class T>
struct StatesArg {
    std::optional<tframe::JointStates<T>> owned;
    const tframe::JointStates<T>* states = nullptr;
    const tframe::JointStates<T>& operator*() const { return *states; }
};
template <class T>
StatesArg<T> states_arg(const Robot<T>& r, py::handle q, py::handle qd, py::handle qdd, const std::string& where) {
    StatesArg<T> out;
    if (py::isinstance<PyJointStates<T>>(q)) {
        if (!qd.is_none() || !qdd.is_none())
            throw py::type_error(where + ": q is a JointStates" + sfx<T>() + ", which holds qd and qdd: give none");
        out.states = &q.cast<const PyJointStates<T>&>().s;
        return out;
    }
    using Other = other_t<T>;
    if (py::isinstance<PyJointStates<Other>>(q))
        throw py::type_error(where + ": q is a JointStates" + sfx<Other>() + " (" + dtype_name<Other>() +
                             "); this robot needs JointStates" + sfx<T>() + " (" + dtype_name<T>() + ")");
    out.owned.emplace(joint_states(r, q, qd, qdd, where));
    out.states = &*out.owned;
    return out;
}

/// A joint's column: an int (negative from the end) or a name, by the C++ index rules.
template <class T>
std::size_t joint_column(const tframe::JointStates<T>& s, py::handle joint) {
    if (py::isinstance<py::str>(joint)) return s.index(joint.cast<std::string>());
    if (!py::isinstance<py::int_>(joint))
        throw py::type_error("tframe.JointStates: a joint is a name (str) or a column (int), got " +
                             type_name(joint));
    const auto given = joint.cast<py::ssize_t>();
    const py::ssize_t j = given < 0 ? given + py::ssize_t(s.joint_count()) : given;
    if (j < 0)  // (the C++ check's message, for an index it cannot be given)
        throw std::out_of_range("tframe::JointStates: joint index " + std::to_string(given) + " out of range for " +
                                std::to_string(s.joint_count()) + " joints");
    return std::size_t(j);
}

/// Quantity k (0: q, 1: qd, 2: qdd) as a writeable numpy view of the storage, owned by
/// self: one joint's (M,) column (a planar joint's (M, 3): x, y, θ), or every joint as
/// (M, n) (columns in the order of q_names / qd_names; not for a robot with a floating
/// joint, whose state is a frame: s.frame(joint)).
template <class T>
py::array states_view(py::object self, std::size_t k, py::handle joint) {
    auto& st = self.cast<PyJointStates<T>&>().s;
    const auto m = py::ssize_t(st.samples());
    const auto sz = py::ssize_t(sizeof(T));
    if (!joint.is_none()) {
        const std::size_t j = joint_column(st, joint);
        if (j < st.joint_count() && st.type(j) == JointType::planar)
            return py::array_t<T>({m, py::ssize_t(3)}, {sz, m * sz}, st.array(j, k), self);
        const std::span<T> c = k == 0 ? st.q(j) : k == 1 ? st.qd(j) : st.qdd(j);
        return py::array_t<T>({m}, {sz}, c.data(), self);
    }
    py::ssize_t n = 0;
    for (std::size_t j = 0; j < st.joint_count(); ++j) {
        if (st.type(j) == JointType::floating)
            throw tframe::RobotError("tframe.JointStates: joint '" + st.joint_names()[j] +
                                     "' is floating: its state is a frame, s.frame(\"" + st.joint_names()[j] +
                                     "\"); the other joints are s.q(joint)");
        n += py::ssize_t(tframe::joint_kind(st.type(j)).positions);
    }
    if (n == 0) return py::array_t<T>(std::vector<py::ssize_t>{m, 0});
    return py::array_t<T>({m, n}, {sz, m * sz}, st.array(0, k), self);
}

/// A floating joint's state F = χ_{moved joint frame,(joint frame)} as a writeable (M, 21)
/// view of its storage, in the columns of MovingFrameBatch.to_array().
template <class T>
py::array frame_view(py::object self, py::handle joint) {
    auto& st = self.cast<PyJointStates<T>&>().s;
    const std::size_t j = joint_column(st, joint);
    const auto view = st.frame(j);  // (throws for a joint that is not floating)
    const auto m = py::ssize_t(st.samples()), sz = py::ssize_t(sizeof(T));
    return py::array_t<T>({m, py::ssize_t(21)}, {sz, m * sz}, view.component(0), self);
}

/// JointStates(robot, samples): zero, for a robot of T.
template <class T>
PyJointStates<T> new_states(py::object r, py::ssize_t samples) {
    const std::string where = "tframe.JointStates" + sfx<T>();
    if (!py::isinstance<Robot<T>>(r))
        throw py::type_error(where + ": robot must be a tframe.Robot" + sfx<T>() + " (" + dtype_name<T>() + "), got " +
                             type_name(r));
    if (samples < 0) throw py::value_error(where + ": samples must be at least 0, got " + std::to_string(samples));
    return PyJointStates<T>{r, tframe::JointStates<T>(r.cast<const Robot<T>&>(), std::size_t(samples))};
}

template <class T>
void bind_joint_states(py::module_& m) {
    using S = PyJointStates<T>;
    const std::string name = "JointStates" + sfx<T>();
    const std::string robot = "Robot" + sfx<T>();
    auto c = declared<S>(m, name,
                    ("Joint positions, velocities and accelerations of one " + robot + " for M samples (" +
                     dtype_name<T>() + ", zero on construction): s.q(joint), s.qd(joint), s.qdd(joint) are "
                     "writeable views of the storage, a joint by name or column (a planar joint's (M, 3): x, y, theta); s.q() "
                     "is every joint, (M, n); a floating joint's state is a frame: s.frame(joint), s.frame_array(joint), "
                     "s.set_frame(joint, batch). Joint values in metres (prismatic) and radians (revolute).")
                        );
    c.def(py::init(&new_states<T>), py::arg("robot"), py::arg("samples"),
          ("JointStates" + sfx<T>() + "(robot, samples): zero joint states of a " + robot + " for M = samples.")
              .c_str())
        .def_property_readonly("samples", [](const S& x) { return x.s.samples(); }, "M, the number of samples.")
        .def_property_readonly("joint_names", [](const S& x) { return x.s.joint_names(); },
                               "The moving joints, in column order (the robot's joint_names).")
        .def_property_readonly("robot", [](const S& x) { return x.robot; },
                               ("The " + robot + " these states were made for.").c_str())
        .def("__len__", [](const S& x) { return x.s.samples(); })
        .def("joint_count", [](const S& x) { return x.s.joint_count(); }, "The number of moving joints.")
        .def("index", [](const S& x, const std::string& j) { return x.s.index(j); }, py::arg("joint"),
             "The column of a joint (RobotError naming it when there is none).")
        .def("belongs_to", [](const S& x, const Robot<T>& r) { return x.s.belongs_to(r); }, py::arg("robot"),
             "Whether these states fit robot: the same joints, in the same order, of the same types.");
    add_dtype<T>(c, "its joint values (its robot's)");
    const std::array<const char*, 3> names{"q", "qd", "qdd"};
    for (std::size_t k = 0; k < 3; ++k)
        c.def(
            names[k], [k](py::object self, JointArg joint) { return states_view<T>(self, k, joint); },
            py::arg("joint") = py::none(),
            "A writeable view of the storage: joint's (M,) values, or (M, n) for every joint when None.");
    c.def("frame_array", [](py::object self, JointArg joint) { return frame_view<T>(self, joint); },
          py::arg("joint"),
          "A floating joint's state F = χ_{moved joint frame,(joint frame)}: a writeable (M, 21) view of its "
          "storage, in the columns of MovingFrameBatch.to_array() (pos, quat_wxyz, vel, rot_dt, acc, rot_dtdt).");
    c.def(
        "frame",
        [](py::object self, JointArg joint) {
            auto& st = self.cast<S&>().s;
            return tframe::MovingFrameBatch<T>(st.frame(joint_column(st, joint)));
        },
        py::arg("joint"), "A floating joint's state F as a new MovingFrameBatch (a copy; frame_array is the view).");
    c.def(
        "set_frame",
        [name](py::object self, JointArg joint, const tframe::MovingFrameBatch<T>& f) {
            auto& st = self.cast<S&>().s;
            const std::size_t j = joint_column(st, joint);
            if (st.type(j) == JointType::floating && f.size() != st.samples())
                throw py::value_error("tframe." + name + ".set_frame: the batch has " + std::to_string(f.size()) +
                                      " frames, the states " + std::to_string(st.samples()) + " samples");
            st.frame(j) = f;  // (a joint that is not floating: RobotError)
        },
        py::arg("joint"), py::arg("frames"),
        "Writes a MovingFrameBatch of M frames (a trajectory's eval, another robot's forward) as a floating "
        "joint's state F.");
    c.def("__repr__", [name](const S& x) {
        return "<tframe." + name + ": " + std::to_string(x.s.samples()) + " samples of " +
               std::to_string(x.s.joint_count()) + " joints>";
    });
    // Pickled as the robot and a copy of each joint's stored arrays ((K, M), K its
    // joint_state_arrays): the same bits back.
    c.def(py::pickle(
        [](py::object self) {
            const auto& st = self.cast<const S&>().s;
            const std::size_t ms = st.samples();
            py::list arrays;
            for (std::size_t j = 0; j < st.joint_count(); ++j) {
                const std::size_t k = tframe::joint_state_arrays(st.type(j));
                arrays.append(new_array<T>({py::ssize_t(k), py::ssize_t(ms)}, [&](T* p) {
                    for (std::size_t a = 0; a < k; ++a) std::copy_n(st.array(j, a), ms, p + a * ms);
                }));
            }
            return py::make_tuple(self.cast<const S&>().robot, py::ssize_t(ms), arrays);
        },
        [name](const py::tuple& t) {
            const std::string where = "tframe." + name + ": unpickling";
            if (t.size() != 3 || !py::isinstance<Robot<T>>(t[0])) throw py::value_error(where + ": bad state");
            const auto& r = t[0].cast<const Robot<T>&>();
            const auto ms = t[1].cast<std::size_t>();
            const auto arrays = t[2].cast<py::list>();
            S out{t[0], tframe::JointStates<T>(r, ms)};
            if (arrays.size() != r.joint_count()) throw py::value_error(where + ": bad state");
            for (std::size_t j = 0; j < r.joint_count(); ++j) {
                const auto a = arrays[j].cast<py::array>();
                const std::size_t k = tframe::joint_state_arrays(r.joint_type(j));
                if (!py::isinstance<py::array_t<T>>(a) || a.ndim() != 2 || std::size_t(a.shape(0)) != k ||
                    std::size_t(a.shape(1)) != ms || !(a.flags() & py::array::c_style))
                    throw py::value_error(where + ": bad state");
                const T* p = static_cast<const T*>(a.data());
                for (std::size_t q = 0; q < k; ++q) std::copy_n(p + q * ms, ms, out.s.array(j, q));
            }
            return out;
        }));
}

/// A link name: a str, else a TypeError naming the argument (not pybind11's cast error).
std::string link_name(const py::handle& o, const std::string& what) {
    if (!py::isinstance<py::str>(o))
        throw py::type_error(what + " must be a link name (str), got " +
                             type_name(o));
    return o.cast<std::string>();
}

/// tframe.Named(batch, frame, base) for the checked algebra (python/tframe/__init__.py).
template <class T>
py::object named(tframe::Named<tframe::MovingFrameBatch<T>>&& n) {
    return py::module_::import("tframe").attr("Named")(py::cast(std::move(n.value())), std::string(n.child()),
                                                        std::string(n.parent()));
}

template <class T>
void bind_robot(py::module_& m) {
    using R = Robot<T>;
    const std::string name = "Robot" + sfx<T>();
    const std::string where = "tframe." + name;
    auto r = declared<R>(m, name,
                         "A kinematic tree of links (" + std::string(dtype_name<T>()) +
                             "), evaluated for M joint samples at once (tframe/robot.hpp, docs/robots.md); "
                             "χ_{link,(root)} is each link's frame relative to the root link.");
    r.def_property_readonly("name", &R::name, "The robot's name (URDF <robot name=...>, or from_dh's name).")
        .def_property_readonly(
            "source", [](const R& x) { return x.description().source; },
            "Where the model came from, for messages: the URDF file's path, parse_urdf's source; may be empty.")
        .def_property_readonly("joint_names", &R::joint_names,
                               "The moving joints (not mimics), in the order of the columns of q, qd, qdd.")
        .def_property_readonly("frame_names", &R::frame_names, "Every link.")
        .def_property_readonly("dof", &R::dof,
                               "Degrees of freedom: the velocity coordinates (a floating joint 6, a planar one 3), "
                               "the columns of qd, qdd and of a Jacobian.")
        .def_property_readonly(
            "joints",
            [](const R& x) {
                py::list out;
                for (std::size_t j = 0; j < x.joint_count(); ++j) {
                    const tframe::JointKind& kind = tframe::joint_kind(x.joint_type(j));
                    const auto cols = coordinate_names(x, j, 0);
                    out.append(py::make_tuple(x.joint_names()[j], std::string(kind.name),
                                              py::tuple(py::cast(cols)), x.velocity_index(j)));
                }
                return out;
            },
            "The moving joints (not mimics) in column order: (name, type, its q column names, its first qd / "
            "Jacobian column), e.g. ('wall', 'planar', ('wall.x', 'wall.y', 'wall.theta'), 4).")
        .def_property_readonly("q_names", [](const R& x) { return column_names(x, 0); },
                               "The columns of q: a joint's name, a planar joint's J.x, J.y, J.theta, a floating "
                               "joint's J.px … J.qz (the columns of tframe fk).")
        .def_property_readonly("qd_names", [](const R& x) { return column_names(x, 1); },
                               "The columns of qd and of a Jacobian: J.vel, J.x.vel …, a floating joint's J.vx … J.wz.")
        .def_property_readonly("qdd_names", [](const R& x) { return column_names(x, 2); },
                               "The columns of qdd: J.acc, J.x.acc …, a floating joint's J.ax … J.alphaz.")
        .def_property_readonly("root_name", &R::root_name, "The root link, the base of forward when base is None.")
        .def("__repr__", [name](const R& x) {
            return "<tframe." + name + " '" + x.name() + "': " + std::to_string(x.joint_count()) + " joints, " +
                   std::to_string(x.frame_count()) + " links>";
        })
        .def(
            "forward",
            [where](const R& x, JointsArg q, ArrayArg qd, ArrayArg qdd, LinksArg frame, NameArg base,
                    bool as_named) -> py::object {
                const auto s = states_arg(x, q, qd, qdd, where + ".forward");
                const std::string b = base.is_none() ? std::string() : link_name(base, where + ".forward: base");
                if (py::isinstance<py::str>(frame)) {
                    const auto f = frame.cast<std::string>();
                    if (as_named) {
                        std::optional<tframe::Named<tframe::MovingFrameBatch<T>>> out;
                        {
                            py::gil_scoped_release release;
                            out.emplace(x.forward_named(*s, f, b));
                        }
                        return named<T>(std::move(*out));
                    }
                    tframe::MovingFrameBatch<T> out;
                    {
                        py::gil_scoped_release release;
                        if (b.empty()) x.forward(*s, f, out);
                        else x.forward(*s, f, b, out);
                    }
                    return py::cast(std::move(out));
                }
                // Any iterable of names: a list, a tuple, a numpy array of str, dict keys, a generator.
                if (frame.is_none() || !py::isinstance<py::iterable>(frame) || py::isinstance<py::bytes>(frame))
                    throw py::type_error(where + ".forward: frame must be a link name or an iterable of link names, got " +
                                         type_name(frame));
                std::vector<std::string> frames;
                for (const py::handle f : frame)
                    frames.push_back(link_name(f, where + ".forward: frame[" + std::to_string(frames.size()) + "]"));
                std::vector<tframe::MovingFrameBatch<T>> out;
                {
                    py::gil_scoped_release release;
                    out = x.forward(*s, frames, b);
                }
                if (!as_named) return py::cast(std::move(out));
                py::list list;
                const std::string parent = b.empty() ? x.root_name() : b;
                for (std::size_t k = 0; k < out.size(); ++k)
                    list.append(named<T>(tframe::Named<tframe::MovingFrameBatch<T>>(std::move(out[k]), frames[k],
                                                                                     parent)));
                return list;
            },
            py::arg("q"), py::arg("qd") = py::none(), py::arg("qdd") = py::none(), py::kw_only(), py::arg("frame"),
            py::arg("base") = py::none(), py::arg("named") = false,
            "χ_{frame,(base)} (base: the root when None) for every row of q (M, len(q_names)), with qd, qdd "
            "(M, dof) (zero when None), "
            "or for a JointStates: a MovingFrameBatch of M; a list (any iterable) of frame names gives a list of batches, in one "
            "sweep. named=True: tframe.Named results carrying (frame, base), as forward_named.")
        .def(
            "forward_named",
            [where](const R& x, JointsArg q, ArrayArg qd, ArrayArg qdd, const std::string& frame,
                    NameArg base) {
                const auto s = states_arg(x, q, qd, qdd, where + ".forward_named");
                const std::string b = base.is_none() ? std::string() : link_name(base, where + ".forward_named: base");
                std::optional<tframe::Named<tframe::MovingFrameBatch<T>>> out;
                {
                    py::gil_scoped_release release;
                    out.emplace(x.forward_named(*s, frame, b));
                }
                return named<T>(std::move(*out));
            },
            py::arg("q"), py::arg("qd") = py::none(), py::arg("qdd") = py::none(), py::kw_only(), py::arg("frame"),
            py::arg("base") = py::none(),
            "χ_{frame,(base)} as tframe.Named(batch, frame, base): the checked algebra refuses a mismatch "
            "(tframe.FrameMismatch).")
        .def(
            "forward_all",
            [where](const R& x, JointsArg q, ArrayArg qd, ArrayArg qdd) {
                const auto s = states_arg(x, q, qd, qdd, where + ".forward_all");
                std::vector<tframe::MovingFrameBatch<T>> out;
                {
                    py::gil_scoped_release release;
                    x.forward_all(*s, out);
                }
                const std::vector<std::string> names = x.frame_names();
                py::dict d;
                for (std::size_t k = 0; k < out.size(); ++k) d[py::str(names[k])] = py::cast(std::move(out[k]));
                return d;
            },
            py::arg("q"), py::arg("qd") = py::none(), py::arg("qdd") = py::none(),
            "χ_{link,(root)} for every link in one sweep that shares every parent's result: a dict name -> "
            "MovingFrameBatch, in frame_names order (the root's is the identity).")
        .def(
            "jacobian",
            [where](const R& x, JointsArg q, NameArg frame, NameArg base) {
                const auto s = states_arg(x, q, py::none(), py::none(), where + ".jacobian");
                const std::string f = link_name(frame, where + ".jacobian: frame");
                const std::string b = base.is_none() ? std::string() : link_name(base, where + ".jacobian: base");
                tframe::JacobianBatch<T> J;
                {
                    py::gil_scoped_release release;
                    x.jacobian(*s, f, b, J);
                }
                const std::size_t ms = J.samples(), nj = J.joints();
                return new_array<T>(
                    {py::ssize_t(ms), 6, py::ssize_t(nj)},
                    [&](T* p) {
                        for (std::size_t row = 0; row < 6; ++row)
                            for (std::size_t c = 0; c < nj; ++c) {
                                const auto e = J.entry(row, c);
                                for (std::size_t i = 0; i < ms; ++i) p[(i * 6 + row) * nj + c] = e[i];
                            }
                    },
                    true);
            },
            py::arg("q"), py::kw_only(), py::arg("frame"), py::arg("base") = py::none(),
            "The geometric Jacobian of frame's origin relative to base, in base coordinates: (M, 6, n), rows "
            "0-2 linear, 3-5 angular; columns qd_names (dof). q: (M, len(q_names)) or a JointStates.")
        .def(
            "joint_states", [](py::object self, py::ssize_t samples) {
                return new_states<T>(self, samples);
            },
            py::arg("samples"), ("JointStates" + sfx<T>() + "(self, samples): zero for M samples.").c_str())
        .def("joint_index", [](const R& x, const std::string& j) { return x.joint_index(j); }, py::arg("joint"),
             "The column of a moving joint in joint_names (RobotError naming it when there is none).")
        .def(py::pickle([](const R& x) { return description_state(x.description()); },
                        [](const py::tuple& t) { return R(description_from_state(t)); }));
    add_dtype<T>(r, "the joint arrays it takes (q, qd, qdd) and of the frames it gives");
}

template <class T>
py::object robot_of(const RobotDescription& d) {
    return py::cast(Robot<T>(d));
}
py::object robot_in(const std::string& dtype, const RobotDescription& d, const char* where) {
    if (dtype == "float64") return robot_of<double>(d);
    if (dtype == "float32") return robot_of<float>(d);
    throw py::type_error(std::string(where) + ": dtype must be float32 or float64, got " + dtype);
}
std::string dtype_text(py::handle dtype) { return py::str(numpy().attr("dtype")(dtype)); }

}  // namespace

void bind_robots(py::module_& m) {
    // (declared first: Robot's methods name JointStates and JointStates' name Robot)
    public_class<Robot<double>>(m, "Robot");
    public_class<Robot<float>>(m, "Robot32");
    public_class<PyJointStates<double>>(m, "JointStates");
    public_class<PyJointStates<float>>(m, "JointStates32");
    bind_robot<double>(m);
    bind_robot<float>(m);
    bind_joint_states<double>(m);
    bind_joint_states<float>(m);

    m.def(
        "load_urdf",
        [](PathArg path_obj, DtypeArg dtype) {
            const std::string path = path_arg(path_obj, "tframe.load_urdf: path");
            const std::string d = dtype_text(dtype);
            RobotDescription desc;
            {
                py::gil_scoped_release release;
                desc = tframe::load_urdf_description(path);
            }
            return robot_in(d, desc, "tframe.load_urdf");
        },
        py::arg("path"), py::arg("dtype") = "float64",
        "A Robot (float64) or Robot32 (dtype=np.float32) from a URDF file; errors are RobotError.");
    m.def(
        "parse_urdf",
        [](const std::string& xml, const std::string& source, DtypeArg dtype) {
            return robot_in(dtype_text(dtype), tframe::parse_urdf_description(xml, source), "tframe.parse_urdf");
        },
        py::arg("xml"), py::arg("source") = "<urdf>", py::arg("dtype") = "float64", "A Robot from URDF text.");
    m.def(
        "robot_from_dh",
        [](py::iterable rows, const std::string& convention, const std::string& name, DtypeArg dtype) {
            constexpr const char* where = "tframe.robot_from_dh";
            tframe::DhConvention c;
            if (convention == "standard") c = tframe::DhConvention::standard;
            else if (convention == "modified") c = tframe::DhConvention::modified;
            else throw py::value_error(std::string(where) + ": convention must be standard or modified, got " + convention);
            std::vector<tframe::DhRow> dh;
            for (py::handle h : rows) {
                const auto t = py::reinterpret_borrow<py::sequence>(h);
                if (t.size() != 4 && t.size() != 5)
                    throw py::value_error(std::string(where) + ": row " + std::to_string(dh.size()) +
                                          " must be (a, alpha, d, theta) or (a, alpha, d, theta, type), got " +
                                          std::to_string(t.size()) + " values");
                const auto value = [&](std::size_t k) {
                    return number_arg(t[k], std::string(where) + ": row " + std::to_string(dh.size()) + " value " +
                                                std::to_string(k));
                };
                tframe::DhRow row{value(0), value(1), value(2), value(3)};
                if (t.size() == 5) row.type = joint_type(t[4].cast<std::string>(), where);
                dh.push_back(row);
            }
            const std::string d = dtype_text(dtype);
            // From the description of the double model: Robot<T>(description) is what
            // from_dh builds, for either precision.
            return robot_in(d, Robot<double>::from_dh(dh, c, name).description(), where);
        },
        py::arg("rows"), py::arg("convention") = "standard", py::arg("name") = "dh", py::arg("dtype") = "float64",
        "A serial chain from DH rows (a, alpha, d, theta[, 'revolute'|'prismatic'|'fixed']): frames link0 "
        "(the base) ... linkN, joints joint1 ... jointN.");
}

}  // namespace tframe_py
