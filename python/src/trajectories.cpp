// python/src/trajectories.cpp - trajectories and deskew (tframe/trajectory.hpp):
// tframe.Trajectory(times, poses, interp="cubic", extrapolation="none"),
// tframe.Trajectory.read_tum(path, ...), traj.eval(times) -> MovingFrameBatch,
// tframe.deskew(points, point_times, traj, sensor_in_body, t_ref).
//
// The names and meanings are the C++ ones: times are float64 seconds always; a float32
// trajectory (Trajectory32) gives float32 frames and deskews float32 points. A
// trajectory pickles as what built it (the TUM file's text, or its times and poses), so
// a worker rebuilds the same spline and evaluates it bit for bit as the caller would.
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common.hpp"
#include "tframe/trajectory.hpp"

namespace tframe_py {
namespace {

using tframe::Extrapolation;
using tframe::Interp;
using tframe::Trajectory;

Extrapolation parse_extrapolation(const std::string& s) {
    if (s == "none") return Extrapolation::none;
    if (s == "clamp") return Extrapolation::clamp;
    if (s == "extend") return Extrapolation::extend;
    throw py::value_error("tframe.Trajectory: extrapolation must be none, clamp or extend, got '" + s + "'");
}
const char* extrapolation_name(Extrapolation e) {
    return e == Extrapolation::none ? "none" : e == Extrapolation::clamp ? "clamp" : "extend";
}
Interp interp_of(const std::string& s) { return tframe::parse_interp(s); }

/// Runs fn, turning a std::out_of_range or std::runtime_error from outside tframe's
/// error family into ValueError with its message (tframe::Error keeps its own class).
template <class Fn>
auto value_errors(Fn fn) {
    try {
        return fn();
    } catch (const tframe::Error&) {
        throw;
    } catch (const std::out_of_range& e) {
        throw py::value_error(e.what());
    } catch (const std::invalid_argument&) {
        throw;
    } catch (const std::runtime_error& e) {
        throw py::value_error(e.what());
    }
}

/// A trajectory and what built it (for pickling).
template <class T>
struct PyTrajectory {
    Trajectory<T> traj;
    std::string tum_text, tum_name;   // read from TUM text, or
    std::vector<double> times;        // built from times and poses
    std::vector<Frame<T>> poses;
};

template <class T>
PyTrajectory<T> from_tum_text(std::string text, std::string name, Interp interp, Extrapolation ex) {
    std::istringstream in(text);
    Trajectory<T> t = value_errors([&] { return Trajectory<T>::parse_tum(in, name, interp, ex); });
    return PyTrajectory<T>{std::move(t), std::move(text), std::move(name), {}, {}};
}
template <class T>
PyTrajectory<T> from_poses(std::vector<double> times, std::vector<Frame<T>> poses, Interp interp, Extrapolation ex) {
    Trajectory<T> t(times, poses, interp, ex);
    return PyTrajectory<T>{std::move(t), {}, {}, std::move(times), std::move(poses)};
}

/// Times: a 1-D float64 array (read in place when contiguous) or a sequence of numbers.
struct Times {
    py::array array;
    std::vector<double> copy;  // when the array is strided
    std::span<const double> span;
};
Times times_of(py::handle h, const std::string& where, const char* name = "times") {
    Times t;
    if (py::isinstance<py::array>(h)) {
        t.array = py::reinterpret_borrow<py::array>(h);
        if (!py::isinstance<py::array_t<double>>(t.array))
            throw py::type_error(where + ": " + name + " must be float64 (seconds), got " +
                                 std::string(py::str(t.array.dtype())));
    } else {
        t.array = numpy().attr("asarray")(h, "float64");
    }
    if (t.array.ndim() != 1)
        throw py::value_error(where + ": " + name + " must have shape (N,), got shape " + shape_text(t.array));
    const auto n = std::size_t(t.array.shape(0));
    const auto* base = static_cast<const char*>(t.array.data());
    const bool aligned = reinterpret_cast<std::uintptr_t>(base) % alignof(double) == 0;
    if (n == 0 || (aligned && (n == 1 || t.array.strides(0) == py::ssize_t(sizeof(double))))) {
        t.span = {reinterpret_cast<const double*>(base), n};
    } else {
        t.copy.resize(n);
        for (std::size_t i = 0; i < n; ++i) std::memcpy(&t.copy[i], base + py::ssize_t(i) * t.array.strides(0), 8);
        t.span = t.copy;
    }
    return t;
}

template <class T>
std::vector<Frame<T>> poses_of(py::handle h) {
    if (py::isinstance<Soa<T, 7>>(h)) {
        const auto& b = h.cast<const Soa<T, 7>&>();
        std::vector<Frame<T>> v(b.size());
        for (std::size_t i = 0; i < b.size(); ++i) v[i] = b.get(i);
        return v;
    }
    const std::string frame = "tframe.Frame" + sfx<T>();
    if (!py::isinstance<py::iterable>(h))
        throw py::type_error("tframe.Trajectory" + sfx<T>() + ": poses must be a " + frame + "Batch or a list of " +
                             frame + ", got " + type_name(h));
    std::vector<Frame<T>> v;
    for (py::handle f : py::reinterpret_borrow<py::iterable>(h)) {
        if (!py::isinstance<Frame<T>>(f))  // (pybind11's cast error would say nothing of which or why)
            throw py::type_error("tframe.Trajectory" + sfx<T>() + ": poses[" + std::to_string(v.size()) + "] must be a " +
                                 frame + ", got " + type_name(f));
        v.push_back(f.cast<Frame<T>>());
    }
    return v;
}

/// Points (N, 3) of T into a SoA batch.
template <class T>
tframe::Points<T> points_of(const Rows<T>& r) {
    tframe::Points<T> p(std::size_t(r.n));
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t c = 0; c < 3; ++c) p.component(c)[i] = r.at(py::ssize_t(i), py::ssize_t(c));
    return p;
}

// ---- deskew: points, directions and moving points, (N, 3) arrays or (3, N) views ----

enum class Deskew { points, directions, moving };
const char* deskew_name(Deskew op) {
    return op == Deskew::points ? "tframe.deskew" : op == Deskew::directions ? "tframe.deskew_directions"
                                                                              : "tframe.deskew_moving";
}

/// The sensor chain of one deskew call: χ_{s,(b)}, t_ref or to world.
template <class T>
struct Chain {
    Frame<T> sensor;
    double t_ref = 0;
    bool to_world = false;
};
template <class T>
Chain<T> chain_of(py::handle sensor, py::handle t_ref, bool to_world, const std::string& where) {
    Chain<T> c;
    if (!sensor.is_none()) {
        const AnyFrame<T> f = any_frame<T>(sensor, where.c_str());
        if (!std::holds_alternative<Frame<T>>(f))
            throw py::type_error(where + ": sensor_in_body must be a Frame (the fixed extrinsic χ_{s,(b)})");
        c.sensor = std::get<Frame<T>>(f);
    }
    if (!to_world && t_ref.is_none()) throw py::type_error(where + ": t_ref is needed (or to_world=True)");
    if (to_world && !t_ref.is_none()) throw py::type_error(where + ": give t_ref or to_world=True, not both");
    c.to_world = to_world;
    if (!to_world) c.t_ref = number_arg(t_ref, where + ": t_ref");
    return c;
}

/// The input points: a Points view read where it is, or (N, 3) rows deinterleaved into
/// SoA (the kernels' layout) once.
template <class T>
struct DeskewInput {
    const PointsRef<T>* view = nullptr;
    std::optional<Rows<T>> rows;
    tframe::Points<T> soa;
    const tframe::SoaRef<T, 3>& points() const {
        if (view) return view->view;
        return soa;
    }
    std::size_t size() const { return points().size(); }
};
template <class T>
DeskewInput<T> deskew_input(py::handle h, const std::string& where, const char* name) {
    DeskewInput<T> in;
    if (py::isinstance<PointsRef<T>>(h)) {
        in.view = &h.cast<const PointsRef<T>&>();
        return in;
    }
    using Other = other_t<T>;
    if (py::isinstance<PointsRef<Other>>(h))
        throw py::type_error(where + ": " + name + " must be " + dtype_name<T>() + " (the trajectory's dtype), got a "
                             "Points" + sfx<Other>() + " view");
    in.rows = rows<T>(h, where, name, 3);
    in.soa = points_of(*in.rows);
    return in;
}

/// Where the result goes: out= or a new array, in the input's layout (a (3, N) array
/// for a view, (N, 3) otherwise). out may be the input itself (in place), not a shifted
/// overlap; it is never a silent copy.
template <class T>
struct DeskewOutput {
    py::object result;                          // what the call returns
    std::optional<PointsRef<T>> view;           // the (3, N) memory written directly
    py::array rows;                             // or (N, 3) rows filled from the SoA result
};
template <class T>
DeskewOutput<T> deskew_output(const DeskewInput<T>& in, py::handle out, const std::string& where) {
    DeskewOutput<T> o;
    const auto n = in.size();
    if (in.view) {
        if (out.is_none()) {
            py::array a = py::array_t<T>(std::vector<py::ssize_t>{3, py::ssize_t(n)});
            o.view = make_view<T>(a);
            o.result = a;
            return o;
        }
        if (py::isinstance<PointsRef<T>>(out)) o.view = out.cast<PointsRef<T>>();
        else if (py::isinstance<py::array_t<T>>(out) && py::isinstance<py::array>(out))
            o.view = make_view<T>(py::reinterpret_borrow<py::array>(out), where + ": out");
        else
            throw py::type_error(where + ": out must be a Points" + sfx<T>() + " view or a (3, N) " + dtype_name<T>() +
                                 " array, as the points are");
        if (o.view->view.size() != n)
            throw py::value_error(where + ": out holds " + std::to_string(o.view->view.size()) + " points, the input " +
                                  std::to_string(n));
        if (!o.view->writeable) throw py::value_error(where + ": out is read-only");
        const bool same = o.view->owner.data() == in.view->owner.data();
        if (!same && py::bool_(numpy().attr("may_share_memory")(o.view->owner, in.view->owner)))
            throw py::value_error(where + ": out overlaps the input points without being the same array");
        o.result = py::reinterpret_borrow<py::object>(out);
        return o;
    }
    const py::array& P = in.rows->array;
    if (out.is_none()) {
        o.rows = py::array_t<T>(std::vector<py::ssize_t>{py::ssize_t(n), 3});
    } else {
        if (!py::isinstance<py::array_t<T>>(out) || !py::isinstance<py::array>(out))
            throw py::type_error(where + ": out must be a " + std::string(dtype_name<T>()) + " array");
        o.rows = py::reinterpret_borrow<py::array>(out);
        if (o.rows.ndim() != 2 || o.rows.shape(0) != P.shape(0) || o.rows.shape(1) != 3)
            throw py::value_error(where + ": out must have shape " + shape_text(P) + ", got shape " +
                                  shape_text(o.rows));
        if (!o.rows.writeable()) throw py::value_error(where + ": out is read-only");
        // (the input was read into SoA already: out may overlap it in any way)
    }
    o.result = o.rows;
    return o;
}

/// SoA points into (N, 3) rows through their strides.
template <class T>
void put_rows(const tframe::SoaRef<T, 3>& p, py::array& out) {
    auto* base = static_cast<char*>(out.mutable_data());
    const py::ssize_t s0 = out.strides(0), s1 = out.strides(1);
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t c = 0; c < 3; ++c)
            std::memcpy(base + py::ssize_t(i) * s0 + py::ssize_t(c) * s1, &p.component(c)[i], sizeof(T));
}

template <class T>
py::object deskew_typed(Deskew op, const PyTrajectory<T>& t, py::handle points, py::handle point_times,
                        py::handle sensor, py::handle t_ref, bool to_world, py::handle out) {
    const std::string where = deskew_name(op);
    const char* name = op == Deskew::directions ? "dirs" : "points";
    DeskewInput<T> in = deskew_input<T>(points, where, name);
    const Times times = times_of(point_times, where, "point_times");
    if (times.span.size() != in.size())
        throw py::value_error(where + ": " + std::to_string(in.size()) + " " + name + " and " +
                              std::to_string(times.span.size()) + " point_times: one time per point");
    const Chain<T> c = chain_of<T>(sensor, t_ref, to_world, where);
    if (op == Deskew::moving) {
        if (!out.is_none()) throw py::type_error(where + ": out= is not taken (the result is three arrays)");
        tframe::MovingPoints<T> r;
        {
            py::gil_scoped_release release;
            value_errors([&] {
                r = c.to_world ? tframe::deskew_moving_to_world<T>(in.points(), times.span, t.traj, c.sensor)
                               : tframe::deskew_moving<T>(in.points(), times.span, t.traj, c.sensor, c.t_ref);
                return 0;
            });
        }
        const auto n = r.size();
        const auto part = [&](std::size_t j) {
            return new_array<T>(
                in.view ? std::vector<py::ssize_t>{3, py::ssize_t(n)} : std::vector<py::ssize_t>{py::ssize_t(n), 3},
                [&](T* o) {
                    for (std::size_t k = 0; k < 3; ++k)
                        for (std::size_t i = 0; i < n; ++i)
                            (in.view ? o[k * n + i] : o[3 * i + k]) = r.component(3 * j + k)[i];
                },
                true);
        };
        return py::make_tuple(part(0), part(1), part(2));
    }
    DeskewOutput<T> o = deskew_output<T>(in, out, where);
    {
        py::gil_scoped_release release;
        value_errors([&] {
            // A view is written where it is; (N, 3) rows go through the SoA copy in place.
            tframe::SoaRef<T, 3>& dst = o.view ? static_cast<tframe::SoaRef<T, 3>&>(o.view->view) : in.soa;
            if (op == Deskew::points) {
                if (c.to_world) tframe::deskew_to_world<T>(in.points(), times.span, t.traj, c.sensor, dst);
                else tframe::deskew<T>(in.points(), times.span, t.traj, c.sensor, c.t_ref, dst);
            } else {
                if (c.to_world) tframe::deskew_directions_to_world<T>(in.points(), times.span, t.traj, c.sensor, dst);
                else tframe::deskew_directions<T>(in.points(), times.span, t.traj, c.sensor, c.t_ref, dst);
            }
            return 0;
        });
    }
    if (!o.view) put_rows<T>(in.soa, o.rows);
    return o.result;
}

template <class T>
void bind_trajectory(py::module_& m) {
    using PT = PyTrajectory<T>;
    const std::string name = "Trajectory" + sfx<T>();
    const std::string where = "tframe." + name;
    public_class<PT>(m, name);
    auto c = declared<PT>(m, name,
                          "A body's motion χ_{body,(world)}(t) through time-stamped poses (" +
                              std::string(dtype_name<T>()) +
                              " frames, float64 times in seconds), interpolated linear or cubic.");
    c.def(py::init([where](ArrayArg times, py::object poses, const std::string& interp, const std::string& ex) {
              const Times t = times_of(times, where);
              return from_poses<T>(std::vector<double>(t.span.begin(), t.span.end()), poses_of<T>(poses),
                                   interp_of(interp), parse_extrapolation(ex));
          }),
          py::arg("times"), py::arg("poses"), py::arg("interp") = "cubic", py::arg("extrapolation") = "none",
          ("Poses (a FrameBatch" + sfx<T>() + " or a sequence of Frame" + sfx<T>() +
           ") at strictly increasing float64 times (at least 2).")
              .c_str())
        .def_static(
            "read_tum",
            [where](PathArg path_obj, const std::string& interp, const std::string& ex) {
                const std::string path = path_arg(path_obj, where + ".read_tum: path");
                std::ifstream in(path, std::ios::binary);
                if (!in) throw tframe::InputFileError(path + ": cannot open the trajectory file");
                std::ostringstream text;
                text << in.rdbuf();
                return from_tum_text<T>(text.str(), path, interp_of(interp), parse_extrapolation(ex));
            },
            py::arg("path"), py::arg("interp") = "cubic", py::arg("extrapolation") = "none",
            "A TUM file: `timestamp tx ty tz qx qy qz qw` per line (scalar-last), # comments.")
        .def_static(
            "parse_tum",
            [](const std::string& text, const std::string& source, const std::string& interp, const std::string& ex) {
                return from_tum_text<T>(text, source, interp_of(interp), parse_extrapolation(ex));
            },
            py::arg("text"), py::arg("name") = "<tum>", py::arg("interp") = "cubic", py::arg("extrapolation") = "none",
            "The same from the text of a TUM file; name is used in messages.")
        .def(
            "eval",
            [where](const PT& x, ArrayArg times) {
                const Times t = times_of(times, where + ".eval");
                py::gil_scoped_release release;
                return value_errors([&] { return x.traj.eval(t.span); });
            },
            py::arg("times"), "χ_{body,(world)}(t_i) for every time: a MovingFrameBatch (ω, α local).")
        .def(
            "eval_poses",
            [where](const PT& x, ArrayArg times) {
                const Times t = times_of(times, where + ".eval_poses");
                py::gil_scoped_release release;
                return value_errors([&] { return x.traj.eval_poses(t.span); });
            },
            py::arg("times"), "Poses only: a FrameBatch.")
        .def(
            "at", [](const PT& x, double t) { return value_errors([&] { return x.traj.at(t); }); }, py::arg("t"),
            "One sample, by the scalar code.")
        .def("__len__", [](const PT& x) { return x.traj.size(); })
        .def_property_readonly("times", [](const PT& x) {
            const auto& t = x.traj.times();
            return new_array<double>({py::ssize_t(t.size())}, [&](double* p) { std::copy(t.begin(), t.end(), p); });
        }, "The times of the given poses, (N,) float64 seconds, strictly increasing (a new read-only array).")
        .def_property_readonly("start_time", [](const PT& x) { return x.traj.start_time(); },
                               "The first pose's time (s).")
        .def_property_readonly("end_time", [](const PT& x) { return x.traj.end_time(); }, "The last pose's time (s).")
        .def_property_readonly("interp", [](const PT& x) { return std::string(tframe::interp_name(x.traj.interp())); },
                               "How poses are interpolated between the given ones: 'linear' or 'cubic'.")
        .def_property(
            "extrapolation", [](const PT& x) { return std::string(extrapolation_name(x.traj.extrapolation())); },
            [](PT& x, const std::string& e) { x.traj.set_extrapolation(parse_extrapolation(e)); },
            "What eval does outside [start_time, end_time]: 'none' (ValueError), 'clamp' or 'extend'.")
        .def(
            "pose", [](const PT& x, py::ssize_t i) { return value_errors([&] {
                if (i < 0) i += py::ssize_t(x.traj.size());
                if (i < 0) throw std::out_of_range("tframe::Trajectory::pose: index out of range");
                return x.traj.pose(std::size_t(i)); }); },
            py::arg("i"), "The given pose i.")
        .def("__repr__", [name](const PT& x) {
            return "<tframe." + name + " of " + std::to_string(x.traj.size()) + " poses, " +
                   tframe::interp_name(x.traj.interp()) + ", [" + std::to_string(x.traj.start_time()) + ", " +
                   std::to_string(x.traj.end_time()) + "] s>";
        })
        .def(py::pickle(
            [](const PT& x) {
                const std::string interp = tframe::interp_name(x.traj.interp());
                const std::string ex = extrapolation_name(x.traj.extrapolation());
                if (!x.tum_name.empty() || !x.tum_text.empty())
                    return py::make_tuple("tum", py::bytes(x.tum_text), x.tum_name, interp, ex);
                py::list poses;
                for (const auto& p : x.poses) poses.append(p);
                return py::make_tuple("poses", x.times, poses, interp, ex);
            },
            [where](const py::tuple& t) {
                if (t.size() != 5) throw py::value_error(where + ": unpickling: bad state");
                const Interp interp = interp_of(t[3].cast<std::string>());
                const Extrapolation ex = parse_extrapolation(t[4].cast<std::string>());
                if (t[0].cast<std::string>() == "tum")
                    return from_tum_text<T>(t[1].cast<std::string>(), t[2].cast<std::string>(), interp, ex);
                return from_poses<T>(t[1].cast<std::vector<double>>(), poses_of<T>(t[2]), interp, ex);
            }));
    add_dtype<T>(c, "its poses and of the frames eval gives (times are float64 seconds)");
}

py::object deskew_any(Deskew op, py::handle points, py::handle point_times, py::handle traj, py::handle sensor,
                      py::handle t_ref, bool to_world, py::handle out) {
    if (py::isinstance<PyTrajectory<double>>(traj))
        return deskew_typed<double>(op, traj.cast<const PyTrajectory<double>&>(), points, point_times, sensor, t_ref,
                                    to_world, out);
    if (py::isinstance<PyTrajectory<float>>(traj))
        return deskew_typed<float>(op, traj.cast<const PyTrajectory<float>&>(), points, point_times, sensor, t_ref,
                                   to_world, out);
    throw py::type_error(std::string(deskew_name(op)) + ": traj must be a tframe.Trajectory or Trajectory32, got " +
                         type_name(traj));
}

}  // namespace

void bind_trajectories(py::module_& m) {
    bind_trajectory<double>(m);
    bind_trajectory<float>(m);
    const auto def = [&m](const char* name, Deskew op, const char* doc) {
        if (op == Deskew::moving)
            m.def(
                name,
                [op](PointsArg points, ArrayArg point_times, TrajectoryArg traj, FrameArg sensor_in_body,
                     FloatArg t_ref, bool to_world) {
                    return deskew_any(op, points, point_times, traj, sensor_in_body, t_ref, to_world, py::none());
                },
                py::arg("points"), py::arg("point_times"), py::arg("traj"), py::kw_only(),
                py::arg("sensor_in_body") = py::none(), py::arg("t_ref") = py::none(), py::arg("to_world") = false,
                doc);
        else
            m.def(
                name,
                [op](PointsArg points, ArrayArg point_times, TrajectoryArg traj, FrameArg sensor_in_body,
                     FloatArg t_ref, bool to_world, PointsArg out) {
                    return deskew_any(op, points, point_times, traj, sensor_in_body, t_ref, to_world, out);
                },
                py::arg(op == Deskew::points ? "points" : "dirs"), py::arg("point_times"), py::arg("traj"),
                py::kw_only(), py::arg("sensor_in_body") = py::none(), py::arg("t_ref") = py::none(),
                py::arg("to_world") = false, py::arg("out") = py::none(), doc);
    };
    def("deskew", Deskew::points,
        "LiDAR motion compensation (C++ tframe::deskew): point i, measured in the sensor s at point_times[i] "
        "(float64), expressed in the sensor at t_ref, p_i >> χ_{s,(w)}(t_i) << χ_{s,(w)}(t_ref) with "
        "χ_{s,(w)}(t) = sensor_in_body >> traj(t); to_world=True gives p_i >> χ_{s,(w)}(t_i). Points in the "
        "trajectory's dtype: (N, 3) rows give (N, 3), a Points view gives a (3, N) array (read in place); out= "
        "(the same layout, may be the input) is written instead of a new array.");
    def("deskew_directions", Deskew::directions,
        "Directions (normals) turned as their points are, by the rotations of the deskew chain alone (C++ "
        "tframe::deskew_directions): R_ref(w)ᵀ R_s(w)(t_i) n_i, to world R_s(w)(t_i) n_i. Layouts and out= as "
        "deskew.");
    def("deskew_moving", Deskew::moving,
        "Each point as a point fixed in the sensor, through the deskew chain with every term (C++ "
        "tframe::deskew_moving): (pos, vel, acc), each (N, 3) (or (3, N) for a Points view); vel and acc are "
        "those of the sensor-fixed point at t_i, measured in the output frame.");
}

}  // namespace tframe_py
