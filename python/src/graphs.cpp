// python/src/graphs.cpp - tframe.FrameGraph (float64) and FrameGraph32: a frame graph file
// (frame_graph.hpp: static frames, robots driven by joint tables, pose trajectories)
// looked up at numpy times:
//   g = tframe.FrameGraph.load("rig.json")
//   m = g.lookup("lidar", "world", times)        # MovingFrameBatch: χ_{lidar,(world)}(t_i)
//   p = g.lookup_poses("lidar", "world", times)  # FrameBatch
// A graph pickles as the texts it was loaded from (the graph file and every file it
// names), so a Dask worker rebuilds it without the files. Errors: FrameGraphError (a
// FrameTreeError) for the graph and its files, ValueError for a time outside an edge.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "common.hpp"
#include "tframe/frame_graph.hpp"

namespace tframe_py {

using namespace tframe;

namespace {

/// Times as float64 values: a 1-D array (any layout, copied) or a sequence of numbers.
std::vector<double> graph_times(py::handle h, const std::string& where) {
    py::array a = py::isinstance<py::array>(h) ? py::reinterpret_borrow<py::array>(h)
                                               : py::array(numpy().attr("asarray")(h, "float64"));
    if (!py::isinstance<py::array_t<double>>(a))
        throw py::type_error(where + ": times must be float64 (seconds), got " + std::string(py::str(a.dtype())));
    if (a.ndim() != 1) throw py::value_error(where + ": times must have shape (N,), got shape " + shape_text(a));
    const auto v = a.cast<py::array_t<double, py::array::forcecast>>().unchecked<1>();
    std::vector<double> t(std::size_t(v.shape(0)));
    for (py::ssize_t i = 0; i < v.shape(0); ++i) t[std::size_t(i)] = v(i);
    return t;
}

template <class Fn>
auto time_errors(Fn fn) {
    try {
        return fn();
    } catch (const std::out_of_range& e) {
        throw py::value_error(e.what());
    }
}

template <class T>
void bind_graph(py::module_& m) {
    using G = FrameGraph<T>;
    const std::string name = "FrameGraph" + sfx<T>();
    const std::string where = "tframe." + name;
    public_class<G>(m, name);
    auto c = declared<G>(m, name,
                         "Named frames in one tree whose edges are static frames, robot joints (driven by joint "
                         "tables) or pose trajectories, looked up in batch over times (" +
                             std::string(dtype_name<T>()) + " frames, float64 times in seconds).");
    c.def_static(
         "load",
         [where](PathArg path_obj) {
             const std::string path = path_arg(path_obj, where + ".load: path");
             py::gil_scoped_release release;
             return G::load(path);
         },
         py::arg("path"), "A graph file (a chain file with optional \"robots\" and \"trajectories\").")
        .def(
            "lookup",
            [where](const G& g, const std::string& frame, const std::string& base, ArrayArg times) {
                const std::vector<double> t = graph_times(times, where + ".lookup");
                py::gil_scoped_release release;
                return time_errors([&] { return g.lookup(frame, base, t); });
            },
            py::arg("frame"), py::arg("base"), py::arg("times"),
            "χ_{frame,(base)}(t_i) for every time: a MovingFrameBatch (ṙ, r̈ in base coordinates; ω, α local).")
        .def(
            "lookup_poses",
            [where](const G& g, const std::string& frame, const std::string& base, ArrayArg times) {
                const std::vector<double> t = graph_times(times, where + ".lookup_poses");
                py::gil_scoped_release release;
                return time_errors([&] { return g.lookup_poses(frame, base, t); });
            },
            py::arg("frame"), py::arg("base"), py::arg("times"), "Poses only (cheaper): a FrameBatch.")
        .def(
            "at",
            [](const G& g, const std::string& frame, const std::string& base, double t) {
                return time_errors([&] { return g.lookup(frame, base, t); });
            },
            py::arg("frame"), py::arg("base"), py::arg("t"), "One time: a MovingFrame.")
        .def("frames", &G::frames, "Every frame's name, in the order they were first named.")
        .def("parent", &G::parent, py::arg("frame"), "The frame's parent, or None for a root.")
        .def(
            "edge_kind", [](const G& g, const std::string& f) { return std::string(edge_kind_name(g.edge_kind(f))); },
            py::arg("frame"), "'root', 'static', 'robot' or 'trajectory'.")
        .def("describe", &G::describe, py::arg("frame"), py::arg("base"), "How a lookup is composed.")
        .def("time_range", &G::time_range, py::arg("frame"), py::arg("base"),
             "The times a lookup answers: (start, end), ±inf where no edge bounds it.")
        .def_property_readonly("source", &G::source, "The file the graph was loaded from, as its messages name it.")
        .def_property_readonly("default_from", [](const G& g) { return g.default_from(); },
                               "The file's default frame to look up (its \"from\"), or None.")
        .def_property_readonly("default_to", [](const G& g) { return g.default_to(); },
                               "The file's default base frame (its \"to\"), or None.")
        .def("__len__", &G::size)
        .def("__contains__", [](const G& g, const std::string& f) { return g.has_frame(f); })
        .def("__repr__",
             [name](const G& g) {
                 return "<tframe." + name + " of " + std::to_string(g.size()) + " frames, " +
                        std::to_string(g.robot_count()) + " robots, " + std::to_string(g.trajectory_count()) +
                        " trajectories" + (g.source().empty() ? std::string() : ", from " + g.source()) + ">";
             })
        .def(py::pickle(
            [where](const G& g) {
                const GraphSources& s = g.sources();
                if (s.text.empty()) throw py::type_error(where + ": only a loaded graph pickles");
                py::dict files;
                for (const auto& [k, v] : s.files) files[py::str(k)] = py::bytes(v);
                return py::make_tuple(s.name, py::bytes(s.text), files);
            },
            [where](const py::tuple& t) {
                if (t.size() != 3) throw py::value_error(where + ": unpickling: bad state");
                GraphSources s;
                s.name = t[0].cast<std::string>();
                s.text = t[1].cast<std::string>();
                const py::dict files = t[2].cast<py::dict>();
                for (const auto& kv : files) s.files[py::cast<std::string>(kv.first)] = py::cast<std::string>(kv.second);
                return G::from_sources(s);
            }));
    add_dtype<T>(c, "its frames (lookups give batches of it; times are float64 seconds)");
}

}  // namespace

void bind_graphs(py::module_& m) {
    bind_graph<double>(m);
    bind_graph<float>(m);
}

}  // namespace tframe_py
