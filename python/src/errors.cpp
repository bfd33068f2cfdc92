// python/src/errors.cpp - tframe's error family in Python (docs/errors.md): one class per
// C++ class of tframe/error.hpp, each also derived from the built-in exception a Python
// user would catch (ValueError, OSError), and one translator for all of them.
#include <Python.h>

#include <string>
#include <type_traits>
#include <vector>

#include "common.hpp"
#include "tframe/error.hpp"
#include "tframe/frame_graph.hpp"
#include "tframe/frame_tree.hpp"
#include "tframe/pcd.hpp"
#include "tframe/ply.hpp"
#include "tframe/robot.hpp"
#include "tframe/serialize.hpp"

namespace tframe_py {
namespace {

/// A Python class and the C++ class it stands for (matched by a dynamic_cast).
struct ErrorClass {
    PyObject* type;  // owned by the module, which never goes away
    bool (*matches)(const tframe::Error&);
};
/// Most derived first: the translator takes the first that matches.
std::vector<ErrorClass>& error_classes() {
    static std::vector<ErrorClass> classes;
    return classes;
}

template <class E>
bool is(const tframe::Error& e) {
    if constexpr (std::is_same_v<E, tframe::Error>) {
        return true;  // (a dynamic_cast to its own class: gcc's -Wnonnull-compare)
    } else {
        return dynamic_cast<const E*>(&e) != nullptr;
    }
}

/// Makes tframe.<name>(bases...) with its docstring and adds it to the module.
py::object make_class(py::module_& m, const char* name, const char* doc, py::tuple bases) {
    const std::string full = std::string("tframe.") + name;
    PyObject* type = PyErr_NewExceptionWithDoc(full.c_str(), doc, bases.ptr(), nullptr);
    if (!type) throw py::error_already_set();
    py::object cls = py::reinterpret_steal<py::object>(type);
    m.attr(name) = cls;
    return cls;
}

template <class E>
void add(py::module_& m, const char* name, const char* doc, py::tuple bases) {
    py::object cls = make_class(m, name, doc, std::move(bases));
    error_classes().insert(error_classes().begin(), ErrorClass{cls.ptr(), &is<E>});
}

}  // namespace

void bind_errors(py::module_& m) {
    const py::handle value_error(PyExc_ValueError), os_error(PyExc_OSError);
    // Bases before the classes derived from them (each add() goes to the front of the
    // list the translator walks, so the most derived class is tried first).
    add<tframe::Error>(m, "Error",
                       "The root of every error tframe raises about its inputs; str() is 'tframe: <what>: <why>', "
                       "naming the file, line, frame or pose.",
                       py::make_tuple(py::handle(PyExc_Exception)));
    const py::object base = m.attr("Error");
    add<tframe::InputFileError>(m, "InputFileError",
                                "A file that cannot be opened or read (missing, a directory, a FIFO, a read error); "
                                "also an OSError.",
                                py::make_tuple(base, os_error));
    add<tframe::FormatError>(m, "FormatError",
                             "Input that does not parse (a malformed file, record or value), naming where; also a "
                             "ValueError.",
                             py::make_tuple(base, value_error));
    add<tframe::ply::Error>(m, "PlyError", "A malformed or unreadable PLY file, naming the file and where; a FormatError.",
                            py::make_tuple(m.attr("FormatError")));
    add<tframe::pcd::Error>(m, "PcdError", "A malformed or unreadable PCD file, naming the file and where; a PlyError "
                            "(both are the point-cloud model's errors).",
                            py::make_tuple(m.attr("PlyError")));
    add<tframe::ArchiveError>(m, "ArchiveError",
                              "An archive (binary or JSON) that does not hold the value asked for: truncated, "
                              "trailing bytes, another class, a bad version, corrupted (checksum); a FormatError.",
                              py::make_tuple(m.attr("FormatError")));
    add<tframe::FrameMismatch>(m, "FrameMismatch",
                               "Frame names that do not chain (tframe.Named), naming both frames; also a ValueError.",
                               py::make_tuple(base, value_error));
    add<tframe::FrameTreeError>(m, "FrameTreeError",
                                "A frame tree or chain file that cannot be built or has no answer (unknown frame, "
                                "cycle, frame defined twice); also a ValueError.",
                                py::make_tuple(base, value_error));
    add<tframe::RobotError>(m, "RobotError",
                            "A robot model that cannot be built or a request it cannot answer; a FrameTreeError.",
                            py::make_tuple(m.attr("FrameTreeError")));
    add<tframe::FrameGraphError>(m, "FrameGraphError",
                                 "A frame graph that cannot be built or a lookup it cannot answer; a FrameTreeError.",
                                 py::make_tuple(m.attr("FrameTreeError")));
    add<tframe::TrajectoryError>(m, "TrajectoryError",
                                 "A trajectory that cannot be built or evaluated (too few poses, times not increasing, "
                                 "a time outside its range, a malformed TUM file); also a ValueError.",
                                 py::make_tuple(base, value_error));
    // The message may quote input bytes that are not UTF-8: shown as \xNN
    // ('backslashreplace'), never an empty error.
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const tframe::Error& e) {
            for (const ErrorClass& c : error_classes())
                if (c.matches(e)) {
                    const std::string what = e.what();
                    const auto message = py::reinterpret_steal<py::object>(
                        PyUnicode_DecodeUTF8(what.data(), py::ssize_t(what.size()), "backslashreplace"));
                    if (message) PyErr_SetObject(c.type, message.ptr());
                    return;
                }
            throw;  // (Error itself matches every tframe::Error)
        }
    });
}

}  // namespace tframe_py
