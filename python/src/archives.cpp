// python/src/archives.cpp - serialization of every type through the C++ archives
// (tframe/serialize.hpp): x.to_bytes() / T.from_bytes(b) (cereal's portable binary
// archive, either endianness), x.to_json() / T.from_json(s) (JSON, screened by
// json_screen.hpp on load), and the same for tframe.Named over the C++ Named<F>.
//
// Round trips are bit for bit (the archives' own contract); a truncated, corrupted or
// malformed archive is a tframe.ArchiveError (a ValueError) with the C++ message.
#include <cereal/details/helpers.hpp>

#include <sstream>
#include <string>

#include "common.hpp"
#include "tframe/checked.hpp"
#include "tframe/serialize.hpp"

namespace tframe_py {
namespace {

/// Runs a load or save; cereal's own errors (a truncated archive, a missing JSON key)
/// become tframe::ArchiveError, so Python sees one exception type for a bad archive.
template <class Fn>
auto archive_call(Fn fn) {
    try {
        return fn();
    } catch (const cereal::Exception& e) {
        throw tframe::ArchiveError(e.what());
    }
}

/// A value to load into (Named has no default constructor).
template <class X>
struct Blank {
    static X make() { return X{}; }
};
template <class F>
struct Blank<tframe::Named<F>> {
    static tframe::Named<F> make() {
        if constexpr (tframe::Named<F>::is_point)
            return tframe::Named<F>(F{}, "?");
        else
            return tframe::Named<F>(F{}, "?", "?");
    }
};

template <class X>
py::bytes to_bytes(const X& x, bool big_endian) {
    std::ostringstream os(std::ios::binary);
    {
        py::gil_scoped_release release;
        tframe::save_binary(os, x, big_endian);
    }
    return py::bytes(os.str());
}
template <class X>
X from_bytes(const py::bytes& b) {
    std::istringstream is(std::string(b), std::ios::binary);
    X x = Blank<X>::make();
    py::gil_scoped_release release;
    archive_call([&] { tframe::load_binary(is, x); });
    return x;
}
template <class X>
std::string to_json(const X& x) {
    std::ostringstream os;
    {
        py::gil_scoped_release release;
        tframe::save_json(os, x);
    }
    return os.str();
}
template <class X>
X from_json(const std::string& text) {
    std::istringstream is(text);
    X x = Blank<X>::make();
    py::gil_scoped_release release;
    archive_call([&] { tframe::load_json(is, x); });
    return x;
}

/// The four methods on the already-bound class `name`.
template <class X>
void add_archive_methods(py::module_& m, const char* name) {
    auto cls = py::reinterpret_borrow<py::class_<X>>(m.attr(name));
    cls.def("to_bytes", &to_bytes<X>, py::arg("big_endian") = false,
            "The portable binary archive (tframe/serialize.hpp): little-endian unless big_endian; "
            "from_bytes reads either.")
        .def_static("from_bytes", &from_bytes<X>, py::arg("data"),
                    "Reads to_bytes()'s archive (either endianness); a bad archive is an ArchiveError.")
        .def("to_json", &to_json<X>, "The JSON archive (tframe/serialize.hpp), exact for float32 and float64.")
        .def_static("from_json", &from_json<X>, py::arg("text"),
                    "Reads a JSON archive, screened first (json_screen.hpp): safe on untrusted text.");
}

// ---- Named: the names and the value through tframe::Named<F> ----

template <class F>
tframe::Named<F> named_of(py::handle value, const std::string& child, const std::string& parent) {
    if constexpr (tframe::Named<F>::is_point)
        return tframe::Named<F>(value.cast<F>(), child);
    else
        return tframe::Named<F>(value.cast<F>(), child, parent);
}

/// Calls fn.template operator()<F>() for the C++ type F bound as `type` (a Python class).
template <class Fn>
py::object with_named_type(py::handle type, const char* where, Fn fn) {
    using namespace tframe;
    const auto is = [&](auto tag) { return type.is(py::type::of<typename decltype(tag)::type>()); };
    const auto go = [&](auto tag) { return fn.template operator()<typename decltype(tag)::type>(); };
#define TFRAME_PY_NAMED_TYPE(...) \
    if (is(std::type_identity<__VA_ARGS__>{})) return go(std::type_identity<__VA_ARGS__>{});
    TFRAME_PY_NAMED_TYPE(Frame<double>)
    TFRAME_PY_NAMED_TYPE(Frame<float>)
    TFRAME_PY_NAMED_TYPE(MovingFrame<double>)
    TFRAME_PY_NAMED_TYPE(MovingFrame<float>)
    TFRAME_PY_NAMED_TYPE(MovingPoint<double>)
    TFRAME_PY_NAMED_TYPE(MovingPoint<float>)
    TFRAME_PY_NAMED_TYPE(Soa<double, 7>)
    TFRAME_PY_NAMED_TYPE(Soa<float, 7>)
    TFRAME_PY_NAMED_TYPE(Soa<double, 21>)
    TFRAME_PY_NAMED_TYPE(Soa<float, 21>)
#undef TFRAME_PY_NAMED_TYPE
    throw py::type_error(std::string(where) +
                         ": a Named value to archive must be a Frame, MovingFrame, MovingPoint, FrameBatch or "
                         "MovingFrameBatch (either precision), got " +
                         std::string(py::str(type.attr("__name__"))));
}

}  // namespace

void bind_archives(py::module_& m) {
    add_archive_methods<Frame<double>>(m, "Frame");
    add_archive_methods<Frame<float>>(m, "Frame32");
    add_archive_methods<MovingFrame<double>>(m, "MovingFrame");
    add_archive_methods<MovingFrame<float>>(m, "MovingFrame32");
    add_archive_methods<MovingPoint<double>>(m, "MovingPoint");
    add_archive_methods<MovingPoint<float>>(m, "MovingPoint32");
    add_archive_methods<Soa<double, 7>>(m, "FrameBatch");
    add_archive_methods<Soa<float, 7>>(m, "FrameBatch32");
    add_archive_methods<Soa<double, 21>>(m, "MovingFrameBatch");
    add_archive_methods<Soa<float, 21>>(m, "MovingFrameBatch32");

    // (value, child, parent, json, big_endian) -> bytes or str
    m.def("_named_save", [](py::object value, const std::string& child, const std::string& parent, bool json,
                            bool big_endian) {
        return with_named_type(py::type::handle_of(value), "tframe.Named.to_bytes", [&]<class F>() -> py::object {
            const tframe::Named<F> n = named_of<F>(value, child, parent);
            if (json) return py::str(to_json(n));
            return to_bytes(n, big_endian);
        });
    });
    // (data, type, json) -> (value, child, parent)
    m.def("_named_load", [](py::object data, py::object type, bool json) {
        return with_named_type(type, "tframe.Named.from_bytes", [&]<class F>() -> py::object {
            const tframe::Named<F> n = json ? from_json<tframe::Named<F>>(data.cast<std::string>())
                                            : from_bytes<tframe::Named<F>>(data.cast<py::bytes>());
            return py::make_tuple(py::cast(n.value()), std::string(n.child()), std::string(n.parent()));
        });
    });
}

}  // namespace tframe_py
