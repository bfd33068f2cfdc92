// python/src/common.hpp - what every translation unit of the Python module shares:
// numpy arrays read in place (Rows), small values from any sequence, new read-only
// arrays, messages naming shapes and dtypes, frames of either precision (AnyFrame).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>  // in every translation unit: one set of type casters

#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "tframe/batch.hpp"
#include "tframe/detail/validate.hpp"
#include "tframe/tframe.hpp"

namespace tframe_py {

namespace py = pybind11;

using tframe::Frame;
using tframe::MovingFrame;
using tframe::MovingPoint;
using tframe::Quat;
using tframe::Soa;
using tframe::Vec3;

template <class T>
std::string sfx() {
    return std::is_same_v<T, float> ? "32" : "";
}
template <class T>
const char* dtype_name() {
    return std::is_same_v<T, float> ? "float32" : "float64";
}

// ---- arguments taken as they are and checked by the function, named in signatures ----
//
// A parameter of type py::handle or py::object shows as "handle" or "object" in help();
// these take any object just the same (the function checks it and names the argument
// in its error), and show what the argument should be.

inline bool any_object(PyObject*) { return true; }
#define TFRAME_PY_ARGUMENT(Name)                                  \
    class Name : public py::object {                              \
    public:                                                       \
        PYBIND11_OBJECT_DEFAULT(Name, py::object, any_object)     \
    }
/// A file name: a str, bytes or any os.PathLike (checked by path_arg).
TFRAME_PY_ARGUMENT(PathArg);
/// Anything numpy.asarray reads (an ndarray is read as it is, checked by the function).
TFRAME_PY_ARGUMENT(ArrayArg);
/// A numpy array (anything else is the function's TypeError).
TFRAME_PY_ARGUMENT(NdarrayArg);
/// A FrameBatch or MovingFrameBatch of either precision (checked by the function).
TFRAME_PY_ARGUMENT(BatchesArg);
/// A name given as a str (or the bytes of a non-UTF-8 header name).
TFRAME_PY_ARGUMENT(NameArg);
/// A scipy.spatial.transform.Rotation (checked by rotation_arg).
TFRAME_PY_ARGUMENT(RotationArg);
/// A numpy dtype or anything numpy.dtype reads (np.float32, "float64").
TFRAME_PY_ARGUMENT(DtypeArg);
/// Joint values: (M, n) arrays, or a JointStates.
TFRAME_PY_ARGUMENT(JointsArg);
/// A joint of a JointStates: its name or its column.
TFRAME_PY_ARGUMENT(JointArg);
/// A link name, or an iterable of them.
TFRAME_PY_ARGUMENT(LinksArg);
/// Points: an (N, 3) array or a Points view.
TFRAME_PY_ARGUMENT(PointsArg);
/// A Trajectory or Trajectory32.
TFRAME_PY_ARGUMENT(TrajectoryArg);
/// A Frame (either precision).
TFRAME_PY_ARGUMENT(FrameArg);
/// A number.
TFRAME_PY_ARGUMENT(FloatArg);
/// A whole number.
TFRAME_PY_ARGUMENT(IntArg);
#undef TFRAME_PY_ARGUMENT

/// The name of h's Python type, for a TypeError's message.
inline std::string type_name(py::handle h) { return py::str(py::type::handle_of(h).attr("__name__")); }

/// A Python number as a double, else a TypeError naming `what` (pybind11's own cast error
/// names neither the argument nor the type).
inline double number_arg(py::handle h, const std::string& what) {
    try {
        return h.cast<double>();
    } catch (const py::cast_error&) {
        throw py::type_error(what + " must be a number, got " +
                             type_name(h));
    }
}

/// A path argument: a str, bytes or any os.PathLike (pathlib.Path), as the bytes the
/// file system sees (os.fsencode), else a TypeError naming `what`.
inline std::string path_arg(py::handle h, const std::string& what) {
    static auto* os = new py::module_(py::module_::import("os"));  // never destroyed (see numpy())
    if (!py::isinstance<py::str>(h) && !py::isinstance<py::bytes>(h) && !py::hasattr(h, "__fspath__"))
        throw py::type_error(what + " must be a str, bytes or os.PathLike, got " + type_name(h));
    return os->attr("fsencode")(h).cast<std::string>();
}

inline std::string shape_text(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) {
        if (d > 0) s += ", ";
        s += std::to_string(a.shape(d));
    }
    if (a.ndim() == 1) s += ",";
    return s + ")";
}

inline py::module_& numpy() {
    // Never destroyed: a static py::object would be released after the interpreter ends.
    static auto* np = new py::module_(py::module_::import("numpy"));
    return *np;
}

/// A small value (a 3-vector, a quaternion) from any sequence of numbers.
template <std::size_t N>
std::array<double, N> small(py::handle h, const std::string& where, const char* name) {
    if (py::isinstance<py::str>(h) || py::isinstance<py::bytes>(h))
        throw py::type_error(where + ": " + name + " must be " + std::to_string(N) + " numbers, got a string");
    py::array a = numpy().attr("asarray")(h, "float64");
    if (a.ndim() != 1 || a.shape(0) != py::ssize_t(N))
        throw py::value_error(where + ": " + name + " must have shape (" + std::to_string(N) + ",), got shape " +
                              shape_text(a));
    std::array<double, N> v{};
    const auto* base = static_cast<const char*>(a.data());
    for (std::size_t i = 0; i < N; ++i) std::memcpy(&v[i], base + py::ssize_t(i) * a.strides(0), sizeof(double));
    return v;
}
template <class T>
Vec3<T> vec3(py::handle h, const std::string& where, const char* name) {
    if (h.is_none()) return Vec3<T>::Zero();
    const auto v = small<3>(h, where, name);
    return Vec3<T>(T(v[0]), T(v[1]), T(v[2]));
}
/// A SciPy Rotation (or anything with as_quat() and as_matrix() that is not an array):
/// accepted wherever a rotation is expected, whatever the quaternion order the argument names.
inline bool is_rotation_object(py::handle h) {
    return !py::isinstance<py::array>(h) && py::hasattr(h, "as_quat") && py::hasattr(h, "as_matrix");
}
template <class T>
Quat<T> quat(py::handle h, const std::string& where, const char* name) {
    if (h.is_none()) return Quat<T>::Identity();
    if (is_rotation_object(h)) {
        const auto v = small<4>(h.attr("as_quat")(), where, name);  // x, y, z, w
        return Quat<T>(T(v[3]), T(v[0]), T(v[1]), T(v[2]));
    }
    const auto v = small<4>(h, where, name);
    return Quat<T>(T(v[0]), T(v[1]), T(v[2]), T(v[3]));
}
/// The rotation of a constructor given by at most one of quat_wxyz=, quat_xyzw= and
/// rotation= (a SciPy Rotation); none is the identity.
template <class T>
Quat<T> rotation_arg(py::handle wxyz, py::handle xyzw, py::handle rotation, const std::string& where) {
    const int given = int(!wxyz.is_none()) + int(!xyzw.is_none()) + int(!rotation.is_none());
    if (given > 1)
        throw py::type_error(where + ": give the rotation once: quat_wxyz=, quat_xyzw= or rotation=, not " +
                             std::to_string(given) + " of them");
    if (!rotation.is_none()) {
        if (!is_rotation_object(rotation))
            throw py::type_error(where + ": rotation must be a scipy.spatial.transform.Rotation, got " +
                                 type_name(rotation) + " (for a quaternion give quat_wxyz= or quat_xyzw=)");
        return quat<T>(rotation, where, "rotation");
    }
    if (!xyzw.is_none()) {
        if (is_rotation_object(xyzw)) return quat<T>(xyzw, where, "quat_xyzw");
        const auto v = small<4>(xyzw, where, "quat_xyzw");
        return Quat<T>(T(v[3]), T(v[0]), T(v[1]), T(v[2]));
    }
    return quat<T>(wxyz, where, "quat_wxyz");
}
/// What a positional quaternion gets: a TypeError naming both orders.
inline void refuse_positional_rotation(const std::string& where) {
    throw py::type_error(where +
                         ": the rotation is keyword-only, so that its order cannot be misread: quat_wxyz=(w, x, y, z) "
                         "(w first), quat_xyzw=(x, y, z, w) (SciPy's as_quat(), ROS), or rotation=a SciPy Rotation");
}

/// A new read-only array of the given shape, filled by fill(pointer).
template <class T, class Fill>
py::array new_array(std::vector<py::ssize_t> shape, Fill fill, bool writeable = false) {
    py::array a = py::array_t<T>(shape);
    fill(static_cast<T*>(a.mutable_data()));
    if (!writeable) a.attr("flags").attr("writeable") = false;
    return a;
}
template <class T>
py::array arr3(const Vec3<T>& v) {
    return new_array<T>({3}, [&](T* p) { p[0] = v.x(), p[1] = v.y(), p[2] = v.z(); });
}
template <class T>
py::array arr4(const Quat<T>& q) {
    return new_array<T>({4}, [&](T* p) { p[0] = q.w(), p[1] = q.x(), p[2] = q.y(), p[3] = q.z(); });
}

template <class T>
py::array arr33(const tframe::Mat3<T>& R) {
    return new_array<T>({3, 3}, [&](T* p) {
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) p[3 * i + j] = R(i, j);
    });
}

inline std::string num(double v) { return py::repr(py::float_(v)).cast<std::string>(); }
template <class T>
std::string text(const Vec3<T>& v) {
    return "(" + num(double(v.x())) + ", " + num(double(v.y())) + ", " + num(double(v.z())) + ")";
}
template <class T>
std::string text(const Quat<T>& q) {
    return "(" + num(double(q.w())) + ", " + num(double(q.x())) + ", " + num(double(q.y())) + ", " +
           num(double(q.z())) + ")";
}

template <class T>
py::tuple tup(const Vec3<T>& v) {
    return py::make_tuple(double(v.x()), double(v.y()), double(v.z()));
}
template <class T>
py::tuple tup(const Quat<T>& q) {
    return py::make_tuple(double(q.w()), double(q.x()), double(q.y()), double(q.z()));
}

/// A new (n, cols) array, element (i, c) = at(i, c).
template <class T, class At>
py::array new_rows(std::size_t n, std::size_t cols, At at, bool writeable = false) {
    return new_array<T>(
        {py::ssize_t(n), py::ssize_t(cols)},
        [&](T* p) {
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t c = 0; c < cols; ++c) p[i * cols + c] = at(i, c);
        },
        writeable);
}

/// The other precision (float for double, double for float).
template <class T>
using other_t = std::conditional_t<std::is_same_v<T, float>, double, float>;

/// A new class of the module, named by its public path: its __module__ is "tframe" (the
/// package that exports it, as the exception classes), so that signatures show
/// tframe.FrameBatch and pickles name tframe.FrameBatch.
template <class C>
py::class_<C> public_class(py::module_& m, const std::string& name) {
    py::class_<C> c(m, name.c_str());
    c.attr("__module__") = "tframe";
    return c;
}

/// Every class is registered (public_class, no methods) before any function that names
/// it is bound, so that every signature names Python types (FrameBatch, not
/// tframe::Soa<double, 21ul>): a binder takes its class here and gives it its docstring.
template <class C>
py::class_<C> declared(py::module_& m, const std::string& name, const std::string& doc) {
    auto c = py::reinterpret_borrow<py::class_<C>>(m.attr(name.c_str()));
    c.attr("__doc__") = doc;
    return c;
}

// ---- the binder shapes every small-valued class shares ----
//
// A scalar class (Frame, MovingFrame, MovingPoint) is a few small values (3-vectors and
// quaternions): each is a property (a read-only numpy copy; assignment calls the C++
// setter), the repr lists them, and the pickle state is a tuple of them. These give the
// three shapes once; V is Vec3<T> or Quat<T>.

template <class T>
py::array array_of(const Vec3<T>& v) {
    return arr3(v);
}
template <class T>
py::array array_of(const Quat<T>& q) {
    return arr4(q);
}
template <class V>
V value_of(py::handle h, const std::string& where, const char* name) {
    using T = typename V::Scalar;
    if constexpr (std::is_same_v<V, Quat<T>>) return quat<T>(h, where, name);
    else return vec3<T>(h, where, name);
}

/// cls.name: get(x) as an array; assigning calls set(x, value) with the value converted
/// (its errors name where.name); doc is the property's docstring.
template <class Cls, class Get, class Set>
void add_value_property(Cls& cls, const char* name, const std::string& where, Get get, Set set, const char* doc) {
    using C = typename Cls::type;
    using V = std::decay_t<decltype(get(std::declval<const C&>()))>;
    cls.def_property(
        name, [get](const C& x) { return array_of(get(x)); },
        [where, name, set](C& x, py::object v) { set(x, value_of<V>(v, where + "." + name, name)); }, doc);
}

/// repr: "tframe.Name(n0=(...), n1=(...), ...)", values(x) a tuple of the named values.
template <class Cls, std::size_t N, class Values>
void add_value_repr(Cls& cls, const std::string& name, std::array<const char*, N> names, Values values) {
    using C = typename Cls::type;
    cls.def("__repr__", [name, names, values](const C& x) {
        std::string s = "tframe." + name + "(";
        std::size_t k = 0;
        std::apply([&](const auto&... v) { ((s += (k ? ", " : "") + std::string(names[k]) + "=" + text(v), ++k), ...); },
                   values(x));
        return s + ")";
    });
}

template <class T>
bool same_values(const Vec3<T>& a, const Vec3<T>& b) {
    return a == b;
}
template <class T>
bool same_values(const Quat<T>& a, const Quat<T>& b) {
    return a.coeffs() == b.coeffs();
}

/// == and != (exact: the same stored values, stored(x) a tuple of them; q and −q
/// differ), unhashable (the values are mutable), and approx_equal(other, tol) by the C++
/// rule (tframe/approx.hpp: relative tol, q and −q the same rotation).
template <class Cls, class Stored>
void add_value_equality(Cls& cls, Stored stored) {
    using C = typename Cls::type;
    using T = typename C::Scalar;
    const auto equal = [stored](const C& a, const C& b) {
        bool same = true;
        std::apply([&](const auto&... u) {
            std::apply([&](const auto&... v) { ((same = same && same_values(u, v)), ...); }, stored(b));
        }, stored(a));
        return same;
    };
    cls.def("__eq__", equal, py::arg("other"), "Exact equality of the stored values (q and −q differ: see approx_equal).")
        .def("__eq__", [](const C&, py::object) { return py::reinterpret_borrow<py::object>(Py_NotImplemented); })
        .def("__ne__", [equal](const C& a, const C& b) { return !equal(a, b); }, py::arg("other"))
        .def("__ne__", [](const C&, py::object) { return py::reinterpret_borrow<py::object>(Py_NotImplemented); })
        .def(
            "approx_equal",
            [](const C& a, const C& b, FloatArg tol) {
                return tframe::approx_equal(a, b, tol.is_none() ? tframe::default_tolerance<T>() : tol.cast<T>());
            },
            py::arg("other"), py::arg("tol") = py::none(),
            "Equal within tol relative to max(1, |value|), every component (default 1000 ulp of 1); q and −q are "
            "the same rotation.");
    cls.attr("__hash__") = py::none();
}

template <class Tuple, class Make, std::size_t... I>
auto from_state(const py::tuple& t, Make make, std::index_sequence<I...>) {
    const auto kind = [](auto tag) {
        using V = typename decltype(tag)::type;
        return std::is_same_v<V, Quat<typename V::Scalar>> ? "a quaternion" : "a vector";
    };
    return make(value_of<std::tuple_element_t<I, Tuple>>(
        t[I], "tframe: unpickling", kind(std::type_identity<std::tuple_element_t<I, Tuple>>{}))...);
}

/// Pickled as state(x), a tuple of small values (as tuples of numbers); loaded by
/// make(values...) after checking the state's length.
template <class Cls, class State, class Make>
void add_value_pickle(Cls& cls, const std::string& what, State state, Make make) {
    using C = typename Cls::type;
    using Tuple = std::decay_t<decltype(state(std::declval<const C&>()))>;
    constexpr std::size_t n = std::tuple_size_v<Tuple>;
    cls.def(py::pickle(
        [state](const C& x) { return std::apply([](const auto&... v) { return py::make_tuple(tup(v)...); }, state(x)); },
        [what, make](const py::tuple& t) {
            if (t.size() != n) throw py::value_error("tframe: unpickling a " + what + ": bad state");
            return from_state<Tuple>(t, make, std::make_index_sequence<n>{});
        }));
}

/// cls.dtype: numpy's dtype of T; what says what has it ("its frames and joint arrays").
template <class T, class Cls>
void add_dtype(Cls& cls, const std::string& what) {
    cls.def_property_readonly(
        "dtype", [](const typename Cls::type&) { return numpy().attr("dtype")(dtype_name<T>()); },
        ("numpy." + std::string(dtype_name<T>()) + ": the dtype of " + what + ".").c_str());
}

/// x >> y and x << y for each operand type Y (pybind11 tries the overloads in order).
template <class... Y, class Cls>
void add_compose(Cls& cls) {
    using C = typename Cls::type;
    (cls.def("__rshift__", [](const C& a, const Y& b) { return a >> b; }, py::is_operator())
         .def("__lshift__", [](const C& a, const Y& b) { return a << b; }, py::is_operator()),
     ...);
}

/// A 2-D array of T read in place through its strides (the array is kept alive).
template <class T>
struct Rows {
    py::array array;
    const char* base = nullptr;
    py::ssize_t n = 0, s0 = 0, s1 = 0;
    T at(py::ssize_t i, py::ssize_t j) const {
        T v;
        std::memcpy(&v, base + i * s0 + j * s1, sizeof(T));
        return v;
    }
};

/// obj as an (M, cols) array of T: an ndarray of another dtype is a TypeError (no silent
/// conversion); anything else (a list) is converted, as it has no memory of its own.
template <class T>
Rows<T> rows(py::handle obj, const std::string& where, const char* name, py::ssize_t cols) {
    py::array a;
    if (py::isinstance<py::array>(obj)) {
        a = py::reinterpret_borrow<py::array>(obj);
        if (!py::isinstance<py::array_t<T>>(a))
            throw py::type_error(where + ": " + name + " must be " + dtype_name<T>() + ", got " +
                                 std::string(py::str(a.dtype())));
    } else {
        a = numpy().attr("asarray")(obj, dtype_name<T>());
    }
    if (a.ndim() != 2 || a.shape(1) != cols)
        throw py::value_error(where + ": " + name + " must have shape (M, " + std::to_string(cols) + "), got shape " +
                              shape_text(a));
    return {a, static_cast<const char*>(a.data()), a.shape(0), a.strides(0), a.strides(1)};
}

// ---- frames of either precision, for the operations that take "any frame" ----

template <class T>
using AnyFrame = std::variant<Frame<T>, MovingFrame<T>, Soa<T, 7>, Soa<T, 21>>;

template <class U, class T, std::size_t K>
Soa<U, K> cast_batch(const Soa<T, K>& b) {
    if constexpr (std::is_same_v<U, T>) {
        return b;
    } else {
        Soa<U, K> out(b.size());
        for (std::size_t i = 0; i < b.size(); ++i) out.set(i, b.get(i).template cast<U>());
        return out;
    }
}

/// h as a frame or batch in precision U (a single frame is cast exactly as C++'s cast()
/// does; a batch of the other precision is cast element by element into a new batch).
/// Batches of the same precision are copied too: use batch_ptr for the zero-copy case.
template <class U, class T>
bool try_frame(py::handle h, std::optional<AnyFrame<U>>& out) {
    if (py::isinstance<Frame<T>>(h)) return out = h.cast<const Frame<T>&>().template cast<U>(), true;
    if (py::isinstance<MovingFrame<T>>(h)) return out = h.cast<const MovingFrame<T>&>().template cast<U>(), true;
    if (py::isinstance<Soa<T, 7>>(h)) return out = cast_batch<U>(h.cast<const Soa<T, 7>&>()), true;
    if (py::isinstance<Soa<T, 21>>(h)) return out = cast_batch<U>(h.cast<const Soa<T, 21>&>()), true;
    return false;
}
template <class U>
AnyFrame<U> any_frame(py::handle h, const char* where) {
    std::optional<AnyFrame<U>> f;
    if (!try_frame<U, double>(h, f) && !try_frame<U, float>(h, f))
        throw py::type_error(std::string(where) + ": expected a tframe Frame, MovingFrame, FrameBatch or "
                                                  "MovingFrameBatch, got " +
                             type_name(h));
    return std::move(*f);
}


// ---- frames from their stored values (pickles, to_array), bit for bit ----
//
// Values the library computes (chains of >>, robot forward kinematics) meet the
// invariants to a few ε per operation, not exactly: 64 compositions deep, |q|² is 1e-14
// (double) or 3e-6 (float) from 1, beyond the 8ε the archives accept. A pickle or a
// to_array() result is a transport of such values, so loading one keeps every stored
// value bit for bit after checking that they are finite and that q is a unit quaternion
// within kStoredUnitTolerance (the archive format 1 bound); a q further from unit is the
// error the archives give, naming it. q̇ and q̈ are kept as given (not re-projected).
inline constexpr double kStoredUnitTolerance = 1e-3;

template <class T>
Quat<T> stored_rotation(const Quat<T>& q, const char* where) {
    tframe::detail::stored_unit<T, std::invalid_argument>(q, T(kStoredUnitTolerance), where);
    return q;
}

template <class T>
Frame<T> frame_from_stored(const Vec3<T>& p, const Quat<T>& q, const char* where) {
    return Frame<T>::from_unit(tframe::detail::checked_finite(p, where, "position"), stored_rotation(q, where));
}

template <class T>
MovingFrame<T> moving_from_stored(const Vec3<T>& p, const Quat<T>& q, const Vec3<T>& v, const Quat<T>& qd,
                                  const Vec3<T>& a, const Quat<T>& qdd, const char* where) {
    return MovingFrame<T>::from_parts(tframe::detail::Unchecked{}, frame_from_stored(p, q, where),
                                      tframe::detail::checked_finite(v, where, "velocity"),
                                      tframe::detail::checked_finite(qd, where, "rot_dt"),
                                      tframe::detail::checked_finite(a, where, "acceleration"),
                                      tframe::detail::checked_finite(qdd, where, "rot_dtdt"));
}

// ---- zero-copy views of (3, N) arrays ----

/// A Points view (tframe.Points / Points32): a (3, N) C-contiguous array seen as x, y, z
/// rows, without a copy; the array is kept alive. Shared by every translation unit (it
/// is a bound class: one type for all of them).
template <class T>
struct PointsRef {
    py::array owner;  // keeps the memory alive
    tframe::PointsView<T> view;
    bool writeable;
};

/// `where` names the array in the messages (the call and the argument).
template <class T>
PointsRef<T> make_view(py::array a, const std::string& where = "tframe.Points.view: the array") {
    if (a.ndim() != 2 || a.shape(0) != 3)
        throw py::value_error(where + " must have shape (3, N), got shape " + shape_text(a));
    if (!(a.flags() & py::array::c_style))
        throw py::value_error(where + " must be C-contiguous (a view never copies; "
                              "np.ascontiguousarray(a) makes a copy you can view)");
    if (!py::bool_(a.attr("flags").attr("aligned")))
        throw py::value_error(where + " is not aligned to its dtype");
    const auto n = std::size_t(a.shape(1));
    T* data = static_cast<T*>(const_cast<void*>(a.data()));
    return PointsRef<T>{a, tframe::view_points_rows(data, n), a.writeable()};
}

// ---- the other translation units ----

void bind_errors(py::module_& m);
void bind_archives(py::module_& m);
void bind_robots(py::module_& m);
void bind_trajectories(py::module_& m);
void bind_graphs(py::module_& m);

}  // namespace tframe_py

namespace pybind11::detail {
template <>
struct handle_type_name<tframe_py::PathArg> {
    static constexpr auto name = const_name("str | bytes | os.PathLike");
};
template <>
struct handle_type_name<tframe_py::ArrayArg> {
    static constexpr auto name = const_name("numpy.typing.ArrayLike");
};
template <>
struct handle_type_name<tframe_py::NdarrayArg> {
    static constexpr auto name = const_name("numpy.ndarray");
};
template <>
struct handle_type_name<tframe_py::BatchesArg> {
    static constexpr auto name = const_name("FrameBatch | MovingFrameBatch");
};
template <>
struct handle_type_name<tframe_py::NameArg> {
    static constexpr auto name = const_name("str");
};
template <>
struct handle_type_name<tframe_py::RotationArg> {
    static constexpr auto name = const_name("scipy.spatial.transform.Rotation");
};
template <>
struct handle_type_name<tframe_py::DtypeArg> {
    static constexpr auto name = const_name("numpy.typing.DTypeLike");
};
template <>
struct handle_type_name<tframe_py::JointsArg> {
    static constexpr auto name = const_name("numpy.typing.ArrayLike | JointStates");
};
template <>
struct handle_type_name<tframe_py::JointArg> {
    static constexpr auto name = const_name("str | int");
};
template <>
struct handle_type_name<tframe_py::LinksArg> {
    static constexpr auto name = const_name("str | Iterable[str]");
};
template <>
struct handle_type_name<tframe_py::PointsArg> {
    static constexpr auto name = const_name("numpy.ndarray | Points");
};
template <>
struct handle_type_name<tframe_py::TrajectoryArg> {
    static constexpr auto name = const_name("Trajectory | Trajectory32");
};
template <>
struct handle_type_name<tframe_py::FrameArg> {
    static constexpr auto name = const_name("Frame");
};
template <>
struct handle_type_name<tframe_py::FloatArg> {
    static constexpr auto name = const_name("float");
};
template <>
struct handle_type_name<tframe_py::IntArg> {
    static constexpr auto name = const_name("int");
};
}  // namespace pybind11::detail
