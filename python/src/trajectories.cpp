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
Interp interp_of(const std::string& s) {
    try {
        return tframe::parse_interp(s);
    } catch (const std::invalid_argument& e) {
        throw py::value_error(e.what());
    }
}

/// Runs fn, turning the C++ library's std::out_of_range (a time outside the
/// trajectory) and std::runtime_error (a TUM file) into ValueError with their message.
template <class Fn>
auto value_errors(Fn fn) {
    try {
        return fn();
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
    std::vector<Frame<T>> v;
    for (py::handle f : py::reinterpret_borrow<py::iterable>(h)) v.push_back(f.cast<Frame<T>>());
    return v;
}

/// Points (N, 3) of T into a SoA batch, and back.
template <class T>
tframe::Points<T> points_of(const Rows<T>& r) {
    tframe::Points<T> p(std::size_t(r.n));
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t c = 0; c < 3; ++c) p.component(c)[i] = r.at(py::ssize_t(i), py::ssize_t(c));
    return p;
}
template <class T>
py::array rows_of(const tframe::SoaRef<T, 3>& p) {
    return new_array<T>(
        {py::ssize_t(p.size()), 3},
        [&](T* o) {
            for (std::size_t i = 0; i < p.size(); ++i)
                for (std::size_t c = 0; c < 3; ++c) o[3 * i + c] = p.component(c)[i];
        },
        true);
}

template <class T>
py::array deskew_typed(const PyTrajectory<T>& t, py::handle points, py::handle point_times, py::handle sensor,
                       py::handle t_ref, bool to_world) {
    const std::string where = "tframe.deskew";
    const Rows<T> r = rows<T>(points, where, "points", 3);
    const Times times = times_of(point_times, where, "point_times");
    if (times.span.size() != std::size_t(r.n))
        throw py::value_error(where + ": " + std::to_string(r.n) + " points and " +
                              std::to_string(times.span.size()) + " point_times: one time per point");
    Frame<T> s;
    if (!sensor.is_none()) {
        const AnyFrame<T> f = any_frame<T>(sensor, where.c_str());
        if (!std::holds_alternative<Frame<T>>(f))
            throw py::type_error(where + ": sensor_in_body must be a Frame (the fixed extrinsic χ_{s,(b)})");
        s = std::get<Frame<T>>(f);
    }
    if (!to_world && t_ref.is_none()) throw py::type_error(where + ": t_ref is needed (or to_world=True)");
    const double tr = to_world ? 0.0 : t_ref.cast<double>();
    tframe::Points<T> p = points_of(r);
    {
        py::gil_scoped_release release;
        value_errors([&] {
            if (to_world) tframe::deskew_to_world<T>(p, times.span, t.traj, s, p);
            else tframe::deskew<T>(p, times.span, t.traj, s, tr, p);
            return 0;
        });
    }
    return rows_of<T>(p);
}

template <class T>
void bind_trajectory(py::module_& m) {
    using PT = PyTrajectory<T>;
    const std::string name = "Trajectory" + sfx<T>();
    const std::string where = "tframe." + name;
    py::class_<PT> c(m, name.c_str(),
                     ("A body's motion χ_{body,(world)}(t) through time-stamped poses (" +
                      std::string(dtype_name<T>()) + " frames, float64 times), interpolated linear or cubic.")
                         .c_str());
    c.def(py::init([where](py::object times, py::object poses, const std::string& interp, const std::string& ex) {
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
            [](const std::string& path, const std::string& interp, const std::string& ex) {
                std::ifstream in(path, std::ios::binary);
                if (!in) throw py::value_error(path + ": cannot open the trajectory file");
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
            [where](const PT& x, py::object times) {
                const Times t = times_of(times, where + ".eval");
                py::gil_scoped_release release;
                return value_errors([&] { return x.traj.eval(t.span); });
            },
            py::arg("times"), "χ_{body,(world)}(t_i) for every time: a MovingFrameBatch (ω, α local).")
        .def(
            "eval_poses",
            [where](const PT& x, py::object times) {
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
        })
        .def_property_readonly("start_time", [](const PT& x) { return x.traj.start_time(); })
        .def_property_readonly("end_time", [](const PT& x) { return x.traj.end_time(); })
        .def_property_readonly("interp", [](const PT& x) { return std::string(tframe::interp_name(x.traj.interp())); })
        .def_property(
            "extrapolation", [](const PT& x) { return std::string(extrapolation_name(x.traj.extrapolation())); },
            [](PT& x, const std::string& e) { x.traj.set_extrapolation(parse_extrapolation(e)); },
            "What eval does outside [start_time, end_time]: 'none' (ValueError), 'clamp' or 'extend'.")
        .def_property_readonly("dtype", [](const PT&) { return numpy().attr("dtype")(dtype_name<T>()); })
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
}

py::array deskew_any(py::handle points, py::handle point_times, py::handle traj, py::handle sensor,
                     py::handle t_ref, bool to_world) {
    if (py::isinstance<PyTrajectory<double>>(traj))
        return deskew_typed<double>(traj.cast<const PyTrajectory<double>&>(), points, point_times, sensor, t_ref,
                                    to_world);
    if (py::isinstance<PyTrajectory<float>>(traj))
        return deskew_typed<float>(traj.cast<const PyTrajectory<float>&>(), points, point_times, sensor, t_ref,
                                   to_world);
    throw py::type_error("tframe.deskew: traj must be a tframe.Trajectory or Trajectory32, got " +
                         std::string(py::str(py::type::handle_of(traj).attr("__name__"))));
}

}  // namespace

void bind_trajectories(py::module_& m) {
    bind_trajectory<double>(m);
    bind_trajectory<float>(m);
    m.def(
        "deskew",
        [](py::object points, py::object point_times, py::object traj, py::object sensor_in_body, py::object t_ref,
           bool to_world) { return deskew_any(points, point_times, traj, sensor_in_body, t_ref, to_world); },
        py::arg("points"), py::arg("point_times"), py::arg("traj"), py::kw_only(),
        py::arg("sensor_in_body") = py::none(), py::arg("t_ref") = py::none(), py::arg("to_world") = false,
        "LiDAR motion compensation (C++ tframe::deskew): point i (N, 3), measured in the sensor s at "
        "point_times[i] (float64), expressed in the sensor at t_ref, p_i >> χ_{s,(w)}(t_i) << χ_{s,(w)}(t_ref) "
        "with χ_{s,(w)}(t) = sensor_in_body >> traj(t); to_world=True gives p_i >> χ_{s,(w)}(t_i). Points in the "
        "trajectory's dtype; a new (N, 3) array.");
}

}  // namespace tframe_py
