// python/src/module.cpp - the tframe Python module (tframe._tframe): frames, moving
// frames, moving points, their batches and zero-copy point views, over numpy arrays.
//
// Rules (docs/python.md): bulk inputs are read where they are, through their strides
// (a wrong dtype is a TypeError, never a silent conversion); in-place operations and
// views never copy (memory they cannot use as it is is a ValueError); float32 stays
// float32; outputs are new arrays unless out= is given; the GIL is released around
// every kernel; every type pickles.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "tframe/batch.hpp"
#include "tframe/checked.hpp"
#include "tframe/detail/messages.hpp"
#include "tframe/detail/validate.hpp"
#include "tframe/ply.hpp"
#include "tframe/tframe.hpp"

#include "cloud_values.hpp"
#include "common.hpp"

namespace {

using namespace tframe_py;

// ---- points (N, 3) or (3,) through frames ----

/// Points per block of the (N, 3) path (3 × 4 KiB of float scratch, 3 × 8 KiB double).
inline constexpr std::size_t kAosBlock = 1024;

/// Points (N, 3) through one frame, in blocks of kAosBlock points: deinterleaved into SoA
/// scratch that stays in L1, run through the library's SIMD batch kernel (view >>= f on
/// the dispatched ISA), and interleaved into the output. The (N, 3) layout costs two
/// in-cache copies instead of a scalar loop over strided points (that loop measured
/// 4.8 ns/point, 1 thread, float32). Every layout takes this path, so a point's result
/// does not depend on the strides, its position in the array or the thread count.
template <class U>
void transform_rows(const Rows<U>& in, U* out, py::ssize_t o0, py::ssize_t o1, const Frame<U>& f, bool inverse) {
    const auto n = std::size_t(in.n);
    const bool packed = in.s1 == py::ssize_t(sizeof(U)) && (in.n <= 1 || in.s0 == py::ssize_t(3 * sizeof(U))) &&
                        o1 == py::ssize_t(sizeof(U)) && (in.n <= 1 || o0 == py::ssize_t(3 * sizeof(U)));
    const U* src = reinterpret_cast<const U*>(in.base);
    char* dst = reinterpret_cast<char*>(out);
    const auto run = [&](std::size_t b, std::size_t e) {
        alignas(64) U x[kAosBlock], y[kAosBlock], z[kAosBlock];
        for (std::size_t i = b; i < e; i += kAosBlock) {
            const std::size_t m = std::min(kAosBlock, e - i);
            if (packed) {
                const U* s3 = src + 3 * i;
                for (std::size_t j = 0; j < m; ++j) x[j] = s3[3 * j], y[j] = s3[3 * j + 1], z[j] = s3[3 * j + 2];
            } else {
                for (std::size_t j = 0; j < m; ++j) {
                    const auto k = py::ssize_t(i + j);
                    x[j] = in.at(k, 0), y[j] = in.at(k, 1), z[j] = in.at(k, 2);
                }
            }
            tframe::PointsView<U> v = tframe::view_points(x, y, z, m);
            if (inverse) v <<= f;
            else v >>= f;
            if (packed) {
                U* o3 = out + 3 * i;
                for (std::size_t j = 0; j < m; ++j) o3[3 * j] = x[j], o3[3 * j + 1] = y[j], o3[3 * j + 2] = z[j];
            } else {
                for (std::size_t j = 0; j < m; ++j) {
                    char* o = dst + py::ssize_t(i + j) * o0;
                    std::memcpy(o, &x[j], sizeof(U)), std::memcpy(o + o1, &y[j], sizeof(U)),
                        std::memcpy(o + 2 * o1, &z[j], sizeof(U));
                }
            }
        }
    };
    py::gil_scoped_release release;
    if (n < (std::size_t(1) << 15)) run(0, n);
    else
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4 * kAosBlock),
                          [&](const auto& rg) { run(rg.begin(), rg.end()); });
}

/// The output array: new, or out= (same shape and dtype, writeable; it may be the
/// input itself, element for element).
template <class U>
py::array output_for(const py::array& in, py::object out, const char* where) {
    std::vector<py::ssize_t> shape(in.shape(), in.shape() + in.ndim());
    if (out.is_none()) return py::array_t<U>(shape);
    if (!py::isinstance<py::array_t<U>>(out))
        throw py::type_error(std::string(where) + ": out must be a " + dtype_name<U>() + " array");
    auto o = py::reinterpret_borrow<py::array>(out);
    if (o.ndim() != in.ndim() || !std::equal(shape.begin(), shape.end(), o.shape()))
        throw py::value_error(std::string(where) + ": out must have shape " + shape_text(in) + ", got shape " +
                              shape_text(o));
    if (!o.writeable()) throw py::value_error(std::string(where) + ": out is read-only");
    const bool same = o.data() == in.data() && std::equal(o.strides(), o.strides() + o.ndim(), in.strides());
    if (!same && py::bool_(numpy().attr("may_share_memory")(o, in)))
        throw py::value_error(std::string(where) + ": out overlaps the input points without being the same array");
    return o;
}

template <class U>
py::array apply_typed(const AnyFrame<U>& frame, py::array P, py::object out, bool inverse, const char* where) {
    if (P.ndim() != 1 && P.ndim() != 2)
        throw py::value_error(std::string(where) + ": points must have shape (N, 3) or (3,), got shape " +
                              shape_text(P));
    if ((P.ndim() == 1 && P.shape(0) != 3) || (P.ndim() == 2 && P.shape(1) != 3))
        throw py::value_error(std::string(where) + ": points must have shape (N, 3) or (3,), got shape " +
                              shape_text(P));
    const bool single = P.ndim() == 1;
    Rows<U> in{P, static_cast<const char*>(P.data()), single ? 1 : P.shape(0), single ? 0 : P.strides(0),
               P.strides(P.ndim() - 1)};
    return std::visit(
        [&](const auto& f) -> py::array {
            using F = std::decay_t<decltype(f)>;
            if constexpr (std::is_same_v<F, Frame<U>> || std::is_same_v<F, MovingFrame<U>>) {
                const Frame<U>* pose;
                if constexpr (std::is_same_v<F, Frame<U>>) pose = &f;
                else pose = &f.frame();
                py::array o = output_for<U>(P, out, where);
                auto* data = static_cast<U*>(o.mutable_data());
                transform_rows(in, data, single ? 0 : o.strides(0), o.strides(o.ndim() - 1), *pose, inverse);
                return o;
            } else {
                // A batch: element i of the points through element i of the batch (one
                // point broadcasts to every frame), by the batch engine.
                const std::size_t m = f.size();
                if (!single && std::size_t(in.n) != m)
                    throw py::value_error(std::string("tframe: ") + (inverse ? "<<" : ">>") +
                                          ": batch sizes differ (" + std::to_string(in.n) + " and " +
                                          std::to_string(m) + ")");
                py::array o;
                if (single) {
                    if (!out.is_none())
                        throw py::value_error(std::string(where) + ": out= needs points of shape (M, 3)");
                    o = py::array_t<U>(std::vector<py::ssize_t>{py::ssize_t(m), 3});
                } else {
                    o = output_for<U>(P, out, where);
                }
                auto* data = static_cast<char*>(o.mutable_data());
                const py::ssize_t o0 = o.strides(0), o1 = o.strides(1);
                py::gil_scoped_release release;
                tframe::Points<U> pts(m);
                if (single) {
                    const Vec3<U> p(in.at(0, 0), in.at(0, 1), in.at(0, 2));
                    pts = inverse ? tframe::Points<U>(p << f) : tframe::Points<U>(p >> f);
                } else {
                    for (std::size_t i = 0; i < m; ++i)
                        for (std::size_t c = 0; c < 3; ++c)
                            pts.component(c)[i] = in.at(py::ssize_t(i), py::ssize_t(c));
                    if (inverse) pts <<= f;
                    else pts >>= f;
                }
                for (std::size_t i = 0; i < m; ++i)
                    for (std::size_t c = 0; c < 3; ++c)
                        std::memcpy(data + py::ssize_t(i) * o0 + py::ssize_t(c) * o1, &pts.component(c)[i], sizeof(U));
                return o;
            }
        },
        frame);
}

/// For the reflected operators (P >> f calls f.__rrshift__(P)): only arrays, lists and
/// tuples are points; anything else (a frame of the other precision) is NotImplemented,
/// so Python raises its usual "unsupported operand type(s)" TypeError.
bool is_point_data(py::handle h) {
    return py::isinstance<py::array>(h) || py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h);
}
py::object not_implemented() { return py::reinterpret_borrow<py::object>(Py_NotImplemented); }

/// points through any frame or batch, in the points' own precision.
py::array apply_any(py::handle frame, py::handle points, py::object out, bool inverse) {
    const char* where = inverse ? "tframe apply_inverse" : "tframe apply";
    py::array P;
    if (py::isinstance<py::array>(points)) {
        P = py::reinterpret_borrow<py::array>(points);
    } else {
        P = numpy().attr("asarray")(points, "float64");
    }
    if (py::isinstance<py::array_t<double>>(P)) return apply_typed<double>(any_frame<double>(frame, where), P, out, inverse, where);
    if (py::isinstance<py::array_t<float>>(P)) return apply_typed<float>(any_frame<float>(frame, where), P, out, inverse, where);
    throw py::type_error(std::string(where) + ": points must be float32 or float64, got " + std::string(py::str(P.dtype())));
}

/// Moving points (pos, vel, acc: (M, 3) each, in the dtype of pos) through any frame or
/// batch with every term (MovingPoints >> f): the three (M, 3) arrays of the result.
template <class U>
py::tuple moving_typed(const AnyFrame<U>& frame, py::handle pos, py::handle vel, py::handle acc, bool inverse,
                       const std::string& where) {
    const Rows<U> p = rows<U>(pos, where, "pos", 3);
    std::optional<Rows<U>> v, a;
    if (!vel.is_none()) v = rows<U>(vel, where, "vel", 3);
    if (!acc.is_none()) a = rows<U>(acc, where, "acc", 3);
    for (const auto* r : {&v, &a})
        if (*r && (*r)->n != p.n)
            throw py::value_error(where + ": pos has " + std::to_string(p.n) + " rows and " +
                                  (r == &v ? "vel " : "acc ") + std::to_string((*r)->n) + ": every array needs M rows");
    const auto m = std::size_t(p.n);
    tframe::MovingPoints<U> pts(m);
    const std::array<const Rows<U>*, 3> in{&p, v ? &*v : nullptr, a ? &*a : nullptr};
    for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t c = 0; c < 3; ++c) {
            U* dst = pts.component(3 * j + c);
            for (std::size_t i = 0; i < m; ++i) {
                dst[i] = in[j] ? in[j]->at(py::ssize_t(i), py::ssize_t(c)) : U(0);
                if (!std::isfinite(dst[i]))
                    throw py::value_error(where + ": row " + std::to_string(i) + ": " +
                                          (j == 0 ? "pos" : j == 1 ? "vel" : "acc") + " is not finite");
            }
        }
    std::visit(
        [&](const auto& f) {
            using F = std::decay_t<decltype(f)>;
            if constexpr (!std::is_same_v<F, Frame<U>> && !std::is_same_v<F, MovingFrame<U>>)
                if (f.size() != m)
                    throw py::value_error(std::string("tframe: ") + (inverse ? "<<" : ">>") + ": batch sizes differ (" +
                                          std::to_string(m) + " and " + std::to_string(f.size()) + ")");
            py::gil_scoped_release release;
            if (inverse) pts <<= f;
            else pts >>= f;
        },
        frame);
    const auto out = [&](std::size_t j) {
        return new_rows<U>(m, 3, [&](std::size_t i, std::size_t c) { return pts.component(3 * j + c)[i]; }, true);
    };
    return py::make_tuple(out(0), out(1), out(2));
}

py::tuple moving_any(py::handle frame, py::handle pos, py::handle vel, py::handle acc, bool inverse) {
    const std::string where = inverse ? "tframe apply_moving_inverse" : "tframe apply_moving";
    if (py::isinstance<py::array_t<float>>(pos) && py::isinstance<py::array>(pos))
        return moving_typed<float>(any_frame<float>(frame, where.c_str()), pos, vel, acc, inverse, where);
    return moving_typed<double>(any_frame<double>(frame, where.c_str()), pos, vel, acc, inverse, where);
}

/// apply_moving / apply_moving_inverse on a frame or batch class.
template <class Cls>
void add_apply_moving(Cls& cls) {
    for (const bool inverse : {false, true})
        cls.def(
            inverse ? "apply_moving_inverse" : "apply_moving",
            [inverse](py::object self, ArrayArg pos, ArrayArg vel, ArrayArg acc) {
                return moving_any(self, pos, vel, acc, inverse);
            },
            py::arg("pos"), py::kw_only(), py::arg("vel") = py::none(), py::arg("acc") = py::none(),
            inverse ? "Moving points given in the parent, expressed in this frame: as apply_moving."
                    : "Moving points given in this frame (pos, vel, acc: (M, 3), measured in it), expressed in its "
                      "parent with every term: (pos, vel, acc), (M, 3) each, in the dtype of pos. For a batch, point i "
                      "goes through frame i.");
}

/// outer(frames, points): every frame applied to every point, (M, N, 3) (C++ tframe::outer).
template <class U>
py::array outer_typed(const AnyFrame<U>& frame, const py::array& P) {
    const char* where = "tframe.outer";
    const Rows<U> in = rows<U>(P, where, "points", 3);
    const auto n = std::size_t(in.n);
    return std::visit(
        [&](const auto& f) -> py::array {
            using F = std::decay_t<decltype(f)>;
            if constexpr (std::is_same_v<F, Frame<U>> || std::is_same_v<F, MovingFrame<U>>) {
                throw py::type_error(std::string(where) + ": frames must be a FrameBatch or MovingFrameBatch "
                                                          "(for one frame, f.apply(points))");
            } else {
                const std::size_t m = f.size();
                py::array out = py::array_t<U>(std::vector<py::ssize_t>{py::ssize_t(m), py::ssize_t(n), 3});
                U* o = static_cast<U*>(out.mutable_data());
                tframe::Points<U> pts(n);
                for (std::size_t i = 0; i < n; ++i)
                    for (std::size_t c = 0; c < 3; ++c) pts.component(c)[i] = in.at(py::ssize_t(i), py::ssize_t(c));
                py::gil_scoped_release release;
                const tframe::Points<U> r = tframe::outer(f, pts);
                for (std::size_t i = 0; i < m * n; ++i)
                    for (std::size_t c = 0; c < 3; ++c) o[3 * i + c] = r.component(c)[i];
                return out;
            }
        },
        frame);
}

py::array outer_any(BatchesArg frames, ArrayArg points) {
    const py::array P = py::isinstance<py::array>(points) ? py::reinterpret_borrow<py::array>(points)
                                                           : py::array(numpy().attr("asarray")(points, "float64"));
    if (py::isinstance<py::array_t<double>>(P)) return outer_typed<double>(any_frame<double>(frames, "tframe.outer"), P);
    if (py::isinstance<py::array_t<float>>(P)) return outer_typed<float>(any_frame<float>(frames, "tframe.outer"), P);
    throw py::type_error("tframe.outer: points must be float32 or float64, got " + std::string(py::str(P.dtype())));
}

// ---- zero-copy views of (3, N) arrays ----

py::object view_any(NdarrayArg h) {
    if (!py::isinstance<py::array>(h))
        throw py::type_error("tframe.Points.view: expected a numpy array of shape (3, N), got " +
                             type_name(h));
    auto a = py::reinterpret_borrow<py::array>(h);
    if (py::isinstance<py::array_t<double>>(a)) return py::cast(make_view<double>(a));
    if (py::isinstance<py::array_t<float>>(a)) return py::cast(make_view<float>(a));
    throw py::type_error("tframe.Points.view: the array must be float32 or float64, got " +
                         std::string(py::str(a.dtype())));
}

template <class T>
void inplace(PointsRef<T>& v, py::handle frame, bool inverse) {
    const char* where = inverse ? "tframe.Points <<=" : "tframe.Points >>=";
    AnyFrame<T> f = any_frame<T>(frame, where);
    if (!v.writeable) throw py::value_error(std::string(where) + ": the viewed array is read-only");
    std::visit(
        [&](const auto& x) {
            if constexpr (std::is_same_v<std::decay_t<decltype(x)>, Frame<T>> ||
                          std::is_same_v<std::decay_t<decltype(x)>, MovingFrame<T>>) {
                py::gil_scoped_release release;
                if (inverse) v.view <<= x;
                else v.view >>= x;
            } else {
                if (x.size() != v.view.size())
                    throw py::value_error(std::string("tframe: ") + (inverse ? "<<" : ">>") +
                                          ": batch sizes differ (" + std::to_string(v.view.size()) + " and " +
                                          std::to_string(x.size()) + ")");
                py::gil_scoped_release release;
                if (inverse) v.view <<= x;
                else v.view >>= x;
            }
        },
        f);
}

template <class T>
py::array view_out(const PointsRef<T>& v, py::handle frame, bool inverse) {
    py::array out = py::array_t<T>(std::vector<py::ssize_t>{3, py::ssize_t(v.view.size())});
    PointsRef<T> o{out, tframe::view_points_rows(static_cast<T*>(out.mutable_data()), v.view.size()), true};
    {
        py::gil_scoped_release release;
        o.view = v.view;
    }
    inplace(o, frame, inverse);
    return out;
}

// ---- what every frame and batch class has ----

/// Points through the frame or batch: apply / apply_inverse (arrays, out=), P >> x and
/// P << x (numpy defers: __array_ufunc__ = None), and apply_moving.
template <class Cls>
void add_point_ops(Cls& cls, const char* apply_doc, const char* inverse_doc) {
    for (const bool inverse : {false, true})
        cls.def(
               inverse ? "apply_inverse" : "apply",
               [inverse](py::object self, ArrayArg P, NdarrayArg out) { return apply_any(self, P, out, inverse); },
               py::arg("points"), py::arg("out") = py::none(), inverse ? inverse_doc : apply_doc)
            .def(
                inverse ? "__rlshift__" : "__rrshift__",
                [inverse](py::object self, py::object P) -> py::object {
                    return is_point_data(P) ? py::object(apply_any(self, P, py::none(), inverse)) : not_implemented();
                },
                py::is_operator());
    cls.attr("__array_ufunc__") = py::none();
    add_apply_moving(cls);
}

/// x.cast(np.float32 / np.float64): the C++ cast<U>().
template <class Cls>
void add_cast(Cls& cls) {
    using C = typename Cls::type;
    cls.def(
        "cast",
        [](const C& x, DtypeArg dtype) -> py::object {
            const std::string d = py::str(numpy().attr("dtype")(dtype));
            if (d == "float32") return py::cast(x.template cast<float>());
            if (d == "float64") return py::cast(x.template cast<double>());
            throw py::type_error("tframe: cast: dtype must be float32 or float64, got " + d);
        },
        py::arg("dtype"),
        "The same value in another precision (C++ cast<U>()): numpy.float32 gives the class ending in 32, "
        "numpy.float64 the one without.");
}

// ---- scalar classes ----

// The docstrings of the values every frame class shares, in docs/notation.md's terms:
// χ_{a,(b)} is frame a (the child) relative to its parent b.
constexpr const char* kDocPos =
    "r: the position of a's origin, measured from b's origin and expressed in b (m), (3,).";
constexpr const char* kDocQuat =
    "q: the rotation taking a-coordinates to b-coordinates (v_b = A(q) v_a), unit, w first (w, x, y, z), (4,); "
    "an assigned q is normalized.";
constexpr const char* kDocQuatMoving =
    "q: the rotation taking a-coordinates to b-coordinates (v_b = A(q) v_a), unit, w first (w, x, y, z), (4,); "
    "an assigned q is normalized, ω and α (local) are kept.";
constexpr const char* kDocRotmat = "A(q), (3, 3): v_b = rotmat @ v_a; its columns are a's axes expressed in b.";
constexpr const char* kDocRotDt = "q̇ = dq/dt as stored, w first, (4,) (1/s); ω_loc = vec(2 q* ⊗ q̇).";
constexpr const char* kDocRotDtDt = "q̈ = d²q/dt² as stored, w first, (4,) (1/s²); α_loc = vec(2 q* ⊗ q̈).";
constexpr const char* kDocVel = "ṙ: the velocity of a's origin relative to b, expressed in b (m/s), (3,).";
constexpr const char* kDocAngVelLocal =
    "ω_loc: the angular velocity of a relative to b, expressed in a (rad/s), (3,); assigning it keeps α.";
constexpr const char* kDocAngVelParent =
    "ω_par = A(q) ω_loc: the angular velocity of a relative to b, expressed in b (rad/s), (3,); assigning it "
    "keeps α.";
constexpr const char* kDocAcc =
    "r̈: the acceleration of a's origin relative to b, expressed in b (m/s², classical: d²r/dt²), (3,).";
constexpr const char* kDocAngAccLocal =
    "α_loc = dω_loc/dt: the angular acceleration of a relative to b, expressed in a (rad/s²), (3,); assigning "
    "it keeps ω.";
constexpr const char* kDocAngAccParent =
    "α_par = A(q) α_loc = dω_par/dt: the angular acceleration of a relative to b, expressed in b (rad/s²), (3,); "
    "assigning it keeps ω.";
// The same for a batch, row i of frame i = χ_{a_i,(b_i)}: new read-only arrays.
constexpr const char* kDocRowsPos = "(M, 3): row i is r_i, a_i's origin measured from b_i's origin, in b_i (m).";
constexpr const char* kDocRowsQuat =
    "(M, 4): row i is q_i, the unit rotation taking a_i- to b_i-coordinates, w first (w, x, y, z).";
constexpr const char* kDocRowsRotDt = "(M, 4): row i is q̇_i = dq_i/dt as stored, w first (1/s).";
constexpr const char* kDocRowsRotDtDt = "(M, 4): row i is q̈_i = d²q_i/dt² as stored, w first (1/s²).";
constexpr const char* kDocRowsVel =
    "(M, 3): row i is ṙ_i, the velocity of a_i's origin relative to b_i, in b_i (m/s).";
constexpr const char* kDocRowsAcc =
    "(M, 3): row i is r̈_i, the acceleration of a_i's origin relative to b_i, in b_i (m/s², classical).";
constexpr const char* kDocRowsAngVelLocal =
    "(M, 3): row i is ω_loc,i, the angular velocity of a_i relative to b_i, expressed in a_i (rad/s).";
constexpr const char* kDocRowsAngVelParent =
    "(M, 3): row i is ω_par,i = A(q_i) ω_loc,i, the angular velocity of a_i relative to b_i, expressed in b_i (rad/s).";
constexpr const char* kDocRowsAngAccLocal =
    "(M, 3): row i is α_loc,i = dω_loc,i/dt, the angular acceleration of a_i relative to b_i, in a_i (rad/s²).";
constexpr const char* kDocRowsAngAccParent =
    "(M, 3): row i is α_par,i = A(q_i) α_loc,i, the angular acceleration of a_i relative to b_i, in b_i (rad/s²).";

template <class T>
void bind_scalars(py::module_& m) {
    using F = Frame<T>;
    using MF = MovingFrame<T>;
    using MP = MovingPoint<T>;
    const std::string s = sfx<T>();
    const std::string fname = "Frame" + s, mname = "MovingFrame" + s, pname = "MovingPoint" + s;

    auto f = declared<F>(m, fname,
                         "χ_{a,(b)}: the pose {r, q} of a frame a relative to its parent b (" +
                             std::string(dtype_name<T>()) +
                             "; docs/notation.md). f_ab >> f_bc is χ_{a,(c)}, f_ac << f_bc is χ_{a,(b)}, ~f_ab is "
                             "χ_{b,(a)}; P >> f_ab takes points given in a to b, P << f_ab back; == compares the "
                             "stored values exactly.");
    f.def(py::init([fname](ArrayArg pos, ArrayArg wxyz, ArrayArg xyzw, RotationArg rotation) {
              const std::string w0 = "tframe." + fname;
              return F(vec3<T>(pos, w0, "pos"), rotation_arg<T>(wxyz, xyzw, rotation, w0));
          }),
          py::arg("pos") = py::none(), py::kw_only(), py::arg("quat_wxyz") = py::none(),
          py::arg("quat_xyzw") = py::none(), py::arg("rotation") = py::none(),
          "Frame(pos=(x, y, z), *, quat_wxyz=(w, x, y, z) | quat_xyzw=(x, y, z, w) | rotation=scipy Rotation): "
          "χ_{a,(b)}, pos the origin of a measured from b's origin and expressed in b, the rotation taking "
          "a-coordinates to b-coordinates. No rotation is the identity.")
        .def(py::init([fname](py::object, py::object, py::args, py::kwargs) -> F {
                 refuse_positional_rotation("tframe." + fname);
                 return F();
             }),
             "(a positional rotation: a TypeError naming both quaternion orders)")
        .def_property_readonly("rotmat", [](const F& x) { return arr33(x.rotmat()); }, kDocRotmat)
        .def_static(
            "from_matrix",
            [fname](ArrayArg matrix) {
                const std::string w0 = "tframe." + fname + ".from_matrix";
                py::array a = numpy().attr("asarray")(matrix, "float64");
                if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
                    throw py::value_error(w0 + ": the matrix must have shape (4, 4), got shape " + shape_text(a));
                Eigen::Matrix<T, 4, 4> M;
                const auto* base = static_cast<const char*>(a.data());
                for (py::ssize_t i = 0; i < 4; ++i)
                    for (py::ssize_t j = 0; j < 4; ++j) {
                        double v;
                        std::memcpy(&v, base + i * a.strides(0) + j * a.strides(1), sizeof v);
                        M(i, j) = T(v);
                    }
                try {
                    return F::from_matrix(M);
                } catch (const std::invalid_argument& e) {
                    throw py::value_error(std::string(e.what()));
                }
            },
            py::arg("matrix"),
            "The frame of a 4x4 homogeneous matrix [R t; 0 0 0 1] (v_b = R v_a + t), the convention of SciPy's "
            "as_matrix, Open3D and PCL. A matrix that is not rigid is a ValueError naming its error.")
        .def(
            "as_matrix", [](const F& x) { return new_array<T>({4, 4}, [&](T* p) {
                const Eigen::Matrix<T, 4, 4> M = x.matrix();
                for (int i = 0; i < 4; ++i)
                    for (int j = 0; j < 4; ++j) p[4 * i + j] = M(i, j);
            }, true); },
            "The 4x4 homogeneous matrix [A(q) pos; 0 0 0 1] (a new array): v_b = M @ (v_a, 1).");
    const std::string fw = "tframe." + fname, mw = "tframe." + mname, pw = "tframe." + pname;
    add_value_property(f, "pos", fw, [](const F& x) { return x.pos(); }, [](F& x, const Vec3<T>& v) { x.set_pos(v); },
                       kDocPos);
    add_value_property(f, "quat_wxyz", fw, [](const F& x) { return x.rot(); },
                       [](F& x, const Quat<T>& q) { x.set_rot(q); }, kDocQuat);
    const auto pose = [](const F& x) { return std::tuple(x.pos(), x.rot()); };
    add_value_repr(f, fname, std::array{"pos", "quat_wxyz"}, pose);
    add_value_equality(f, pose);
    add_value_pickle(f, "Frame", pose, [](const Vec3<T>& p, const Quat<T>& q) {
        return frame_from_stored<T>(p, q, "tframe: unpickling a Frame");
    });
    add_compose<F, MF>(f);
    f.def("__invert__", [](const F& a) { return !a; })
        .def("inverse", [](const F& a) { return !a; }, "~f_ab: χ_{b,(a)}, the parent seen from this frame.");

    auto mf = declared<MF>(m, mname,
                           "χ_{a,(b)} = {r, q, ṙ, ω, r̈, α}: a frame a moving relative to its parent b (" +
                               std::string(dtype_name<T>()) +
                               "; docs/notation.md). >>, <<, ~ and == as for " + fname +
                               ", with every velocity and acceleration term; a result is moving when either "
                               "operand is.");
    mf.def(py::init([mname](ArrayArg pos, ArrayArg wxyz, ArrayArg xyzw, RotationArg rotation, ArrayArg vel,
                            ArrayArg w, ArrayArg acc, ArrayArg a) {
               const std::string w0 = "tframe." + mname;
               return MF(vec3<T>(pos, w0, "pos"), rotation_arg<T>(wxyz, xyzw, rotation, w0), vec3<T>(vel, w0, "vel"),
                         vec3<T>(w, w0, "ang_vel_local"), vec3<T>(acc, w0, "acc"), vec3<T>(a, w0, "ang_acc_local"));
           }),
           py::arg("pos") = py::none(), py::kw_only(), py::arg("quat_wxyz") = py::none(),
           py::arg("quat_xyzw") = py::none(), py::arg("rotation") = py::none(), py::arg("vel") = py::none(),
           py::arg("ang_vel_local") = py::none(), py::arg("acc") = py::none(), py::arg("ang_acc_local") = py::none(),
           "MovingFrame(pos, *, quat_wxyz= | quat_xyzw= | rotation=, vel, ang_vel_local, acc, ang_acc_local): "
           "χ_{a,(b)} = {r, q, ṙ, ω, r̈, α}; pos, vel, acc of a's origin measured from b and expressed in b, "
           "ang_vel_local and ang_acc_local expressed in a (docs/notation.md). Absent values are zero.")
        .def(py::init([](const F& x) { return MF(x); }), py::arg("frame"), "The frame at rest.")
        .def(py::init([mname](py::object, py::object, py::args, py::kwargs) -> MF {
                 refuse_positional_rotation("tframe." + mname);
                 return MF();
             }),
             "(a positional rotation: a TypeError naming both quaternion orders)")
        .def("as_matrix", [](const MF& x) { return new_array<T>({4, 4}, [&](T* p) {
                const Eigen::Matrix<T, 4, 4> M = x.frame().matrix();
                for (int i = 0; i < 4; ++i)
                    for (int j = 0; j < 4; ++j) p[4 * i + j] = M(i, j);
            }, true); },
             "The 4x4 homogeneous matrix of the pose (a new array); the motion is not in it.")
        .def_property_readonly("frame", [](const MF& x) { return x.frame(); },
                               ("The pose {r, q} as a " + fname + " (the motion left out).").c_str())
        .def_property_readonly("rotmat", [](const MF& x) { return arr33(x.rotmat()); }, kDocRotmat)
        .def_property_readonly("rot_dt", [](const MF& x) { return arr4(x.rot_dt()); }, kDocRotDt)
        .def_property_readonly("rot_dtdt", [](const MF& x) { return arr4(x.rot_dtdt()); }, kDocRotDtDt);
#define TFRAME_PY_PROP(name, getter, setter, doc)                                                        \
    add_value_property(                                                                                  \
        mf, name, mw, [](const MF& x) { return x.getter(); }, [](MF& x, const auto& v) { x.setter(v); }, doc)
    TFRAME_PY_PROP("pos", pos, set_pos, kDocPos);
    TFRAME_PY_PROP("quat_wxyz", rot, set_rot, kDocQuatMoving);
    TFRAME_PY_PROP("vel", vel, set_vel, kDocVel);
    TFRAME_PY_PROP("ang_vel_local", ang_vel_local, set_ang_vel_local, kDocAngVelLocal);
    TFRAME_PY_PROP("ang_vel_parent", ang_vel_parent, set_ang_vel_parent, kDocAngVelParent);
    TFRAME_PY_PROP("acc", acc, set_acc, kDocAcc);
    TFRAME_PY_PROP("ang_acc_local", ang_acc_local, set_ang_acc_local, kDocAngAccLocal);
    TFRAME_PY_PROP("ang_acc_parent", ang_acc_parent, set_ang_acc_parent, kDocAngAccParent);
#undef TFRAME_PY_PROP
    add_compose<MF, F>(mf);
    mf.def("__invert__", [](const MF& a) { return !a; })
        .def("inverse", [](const MF& a) { return !a; }, "~f_ab: χ_{b,(a)}, the parent seen from this frame, with its motion.");
    add_value_repr(mf, mname, std::array{"pos", "quat_wxyz", "vel", "ang_vel_local", "acc", "ang_acc_local"},
                   [](const MF& x) {
                       return std::tuple(x.pos(), x.rot(), x.vel(), x.ang_vel_local(), x.acc(), x.ang_acc_local());
                   });
    // (the stored values: q̇, q̈ rather than ω, α, so that a round trip is bit for bit)
    add_value_equality(mf, [](const MF& x) {
        return std::tuple(x.pos(), x.rot(), x.vel(), x.rot_dt(), x.acc(), x.rot_dtdt());
    });
    add_value_pickle(
        mf, "MovingFrame",
        [](const MF& x) { return std::tuple(x.pos(), x.rot(), x.vel(), x.rot_dt(), x.acc(), x.rot_dtdt()); },
        [](const Vec3<T>& p, const Quat<T>& q, const Vec3<T>& v, const Quat<T>& qd, const Vec3<T>& a,
           const Quat<T>& qdd) { return moving_from_stored<T>(p, q, v, qd, a, qdd, "tframe: unpickling a MovingFrame"); });

    auto mp = declared<MP>(m, pname,
                           "A point moving in some frame a: pos, vel, acc measured from a's origin and expressed in "
                           "a (" + std::string(dtype_name<T>()) + "). P >> f_ab is the same point moving relative "
                           "to b, expressed in b (with the Coriolis, centripetal and Euler terms); P << f_ab back.");
    mp.def(py::init([pname](ArrayArg p, ArrayArg v, ArrayArg a) {
               const std::string w0 = "tframe." + pname;
               return MP(vec3<T>(p, w0, "pos"), vec3<T>(v, w0, "vel"), vec3<T>(a, w0, "acc"));
           }),
           py::arg("pos") = py::none(), py::arg("vel") = py::none(), py::arg("acc") = py::none(),
           "MovingPoint(pos, vel, acc): a point moving in a frame a, each (3,) measured from a's origin and "
           "expressed in a (m, m/s, m/s²). Absent values are zero; non-finite ones a ValueError.");
    add_value_property(
        mp, "pos", pw, [](const MP& x) { return x.pos(); }, [](MP& x, const Vec3<T>& v) { x.set_pos(v); },
        "p: the point measured from the origin of its frame a, expressed in a (m), (3,).");
    add_value_property(
        mp, "vel", pw, [](const MP& x) { return x.vel(); }, [](MP& x, const Vec3<T>& v) { x.set_vel(v); },
        "ṗ: its velocity relative to a, expressed in a (m/s), (3,).");
    add_value_property(
        mp, "acc", pw, [](const MP& x) { return x.acc(); }, [](MP& x, const Vec3<T>& v) { x.set_acc(v); },
        "p̈: its acceleration relative to a, expressed in a (m/s², classical: d²p/dt²), (3,).");
    add_compose<MF, F>(mp);
    const auto point = [](const MP& x) { return std::tuple(x.pos(), x.vel(), x.acc()); };
    add_value_repr(mp, pname, std::array{"pos", "vel", "acc"}, point);
    add_value_equality(mp, point);
    add_value_pickle(mp, "MovingPoint", point,
                     [](const Vec3<T>& p, const Vec3<T>& v, const Vec3<T>& a) { return MP(p, v, a); });

    // Points through a single frame; a MovingPoint goes through with its velocity and
    // acceleration.
    const auto add_frame_ops = [](auto& cls) {
        using C = typename std::decay_t<decltype(cls)>::type;
        cls.def("apply", [](const C& x, const MP& p) { return p >> x; }, py::arg("point"),
                "A MovingPoint moving in this frame a, as it moves relative to the parent b, expressed in b "
                "(P >> χ_{a,(b)}: with the Coriolis, centripetal and Euler terms of a's motion).")
            .def("apply_inverse", [](const C& x, const MP& p) { return p << x; }, py::arg("point"),
                 "A MovingPoint moving in the parent b, as it moves relative to this frame a, expressed in a "
                 "(P << χ_{a,(b)}).");
        add_point_ops(cls, "Points (N, 3) or (3,) given in this frame, expressed in its parent: same shape and dtype.",
                      "Points (N, 3) or (3,) given in the parent, expressed in this frame.");
        add_cast(cls);
    };
    add_frame_ops(f);
    add_frame_ops(mf);
}

// ---- batches ----

/// Index i of a batch of n (negative from the end), or IndexError.
inline std::size_t batch_index(py::ssize_t i, std::size_t n) {
    const auto m = py::ssize_t(n);
    if (i < 0) i += m;
    if (i < 0 || i >= m)
        throw py::index_error("tframe: index " + std::to_string(i < 0 ? i - m : i) + " out of range for a batch of size " +
                              std::to_string(n));
    return std::size_t(i);
}

/// A batch from its stored components, c(i, k) = component k of element i, loaded
/// element by element by the rules of the constructors (frames) and of the archives
/// (moving frames); an error names the element.
template <class T, std::size_t K, class C>
Soa<T, K> batch_from_stored(C c, std::size_t n, const std::string& where) {
    namespace L = tframe::detail::layout;
    Soa<T, K> out(n);
    const auto v = [&](std::size_t i, std::size_t k) { return Vec3<T>(c(i, k), c(i, k + 1), c(i, k + 2)); };
    const auto q = [&](std::size_t i, std::size_t k) {
        return Quat<T>(c(i, k), c(i, k + 1), c(i, k + 2), c(i, k + 3));
    };
    for (std::size_t i = 0; i < n; ++i) {
        try {
            if constexpr (K == 7)
                out.set(i, frame_from_stored<T>(v(i, L::pos), q(i, L::rot), "tframe::Frame"));
            else
                out.set(i, moving_from_stored<T>(v(i, L::pos), q(i, L::rot), v(i, L::vel), q(i, L::rot_dt),
                                                 v(i, L::acc), q(i, L::rot_dtdt), "tframe::MovingFrame"));
        } catch (const std::invalid_argument& e) {
            throw py::value_error(where + ": row " + std::to_string(i) + ": " + e.what());
        }
    }
    return out;
}


/// The rotations of a batch constructor: at most one of quat_wxyz= (M, 4), quat_xyzw=
/// (M, 4) and rotation= (a SciPy Rotation holding M rotations); rows is empty when none.
template <class T>
struct BatchRotation {
    std::optional<Rows<T>> rows;
    bool xyzw = false;
    std::string name = "quat_wxyz";
    BatchRotation(py::handle wxyz, py::handle q_xyzw, py::handle rotation, const std::string& where) {
        const int given = int(!wxyz.is_none()) + int(!q_xyzw.is_none()) + int(!rotation.is_none());
        if (given > 1)
            throw py::type_error(where + ": give the rotations once: quat_wxyz=, quat_xyzw= or rotation=, not " +
                                 std::to_string(given) + " of them");
        py::handle given_as = !rotation.is_none() ? rotation : !q_xyzw.is_none() ? q_xyzw : wxyz;
        if (given_as.is_none()) return;
        if (!rotation.is_none()) name = "rotation";
        else if (!q_xyzw.is_none()) name = "quat_xyzw";
        py::object from = py::reinterpret_borrow<py::object>(given_as);
        if (is_rotation_object(given_as)) {
            // A Rotation's as_quat() is float64 (x, y, z, w): converted to T here, as a
            // rotation object has no dtype of its own.
            from = numpy().attr("asarray")(given_as.attr("as_quat")(), dtype_name<T>());
            xyzw = true;
            if (py::reinterpret_borrow<py::array>(from).ndim() == 1)
                throw py::value_error(where + ": " + name + " is a single Rotation: a batch needs a Rotation of M "
                                      "rotations, or (M, 4) quaternions");
        } else if (!rotation.is_none()) {
            throw py::type_error(where + ": rotation must be a scipy.spatial.transform.Rotation, got " +
                                 type_name(rotation) + " (for quaternions give quat_wxyz= or quat_xyzw=)");
        } else {
            xyzw = name == "quat_xyzw";
        }
        rows = tframe_py::rows<T>(from, where, name.c_str(), 4);
    }
    Quat<T> at(py::ssize_t k) const {
        if (!rows) return Quat<T>::Identity();
        if (xyzw) return Quat<T>(rows->at(k, 3), rows->at(k, 0), rows->at(k, 1), rows->at(k, 2));
        return Quat<T>(rows->at(k, 0), rows->at(k, 1), rows->at(k, 2), rows->at(k, 3));
    }
};

template <class T, std::size_t K>
void bind_batch(py::module_& m) {
    using B = Soa<T, K>;
    using F = Frame<T>;
    using MF = MovingFrame<T>;
    using E = std::conditional_t<K == 7, F, MF>;
    using FB = Soa<T, 7>;
    using MFB = Soa<T, 21>;
    const std::string name = std::string(K == 7 ? "FrameBatch" : "MovingFrameBatch") + sfx<T>();
    const std::string where = "tframe." + name;

    auto b = declared<B>(m, name,
                         "M " + std::string(K == 7 ? "frames" : "moving frames") + " χ_{a_i,(b_i)} (" +
                             dtype_name<T>() +
                             "), one array per component. >>, <<, ~ act element by element (a single frame "
                             "broadcasts; the result is moving when either operand is); P >> B takes point i "
                             "through frame i; len(B), B[i], B[i:j], B[i] = f.");
    b.def(py::init([](std::size_t n) { return B(n); }), py::arg("n"), "n identity frames at rest.");
    if constexpr (K == 7) {
        b.def(py::init([where](ArrayArg pos, ArrayArg wxyz, ArrayArg xyzw, RotationArg rotation) {
                  const BatchRotation<T> r(wxyz, xyzw, rotation, where);
                  if (pos.is_none() && !r.rows)
                      throw py::value_error(where + ": give pos (M, 3) and/or a rotation (quat_wxyz=, quat_xyzw= or "
                                                    "rotation=, M rows), or a size");
                  std::optional<Rows<T>> p;
                  if (!pos.is_none()) p = rows<T>(pos, where, "pos", 3);
                  if (p && r.rows && p->n != r.rows->n)
                      throw py::value_error(where + ": pos has " + std::to_string(p->n) + " rows and " + r.name + " " +
                                            std::to_string(r.rows->n) + ": both need M rows");
                  const auto n = std::size_t(p ? p->n : r.rows->n);
                  B out(n);
                  for (std::size_t i = 0; i < n; ++i) {
                      const auto k = py::ssize_t(i);
                      try {
                          out.set(i, F(p ? Vec3<T>(p->at(k, 0), p->at(k, 1), p->at(k, 2)) : Vec3<T>::Zero(), r.at(k)));
                      } catch (const std::invalid_argument& e) {
                          throw py::value_error(where + ": row " + std::to_string(i) + ": " + e.what());
                      }
                  }
                  return out;
              }),
              py::kw_only(), py::arg("pos") = py::none(), py::arg("quat_wxyz") = py::none(),
              py::arg("quat_xyzw") = py::none(), py::arg("rotation") = py::none(),
              "FrameBatch(*, pos=(M, 3), quat_wxyz=(M, 4) | quat_xyzw=(M, 4) | rotation=a SciPy Rotation of M): "
              "M frames χ_{a_i,(b_i)}, as Frame's arguments row by row.");
        b.def_static(
             "from_matrices",
             [where](ArrayArg matrices) {
                 const std::string w0 = where + ".from_matrices";
                 py::array a = py::isinstance<py::array>(matrices) ? py::reinterpret_borrow<py::array>(matrices)
                                                            : py::array(numpy().attr("asarray")(matrices, dtype_name<T>()));
                 if (a.ndim() != 3 || a.shape(1) != 4 || a.shape(2) != 4)
                     throw py::value_error(w0 + ": the matrices must have shape (M, 4, 4), got shape " + shape_text(a));
                 const Rows<T> r = rows<T>(a.attr("reshape")(a.shape(0), 16), w0, "the matrices", 16);
                 B out(std::size_t(r.n));
                 for (py::ssize_t i = 0; i < r.n; ++i) {
                     Eigen::Matrix<T, 4, 4> M;
                     for (int e = 0; e < 16; ++e) M(e / 4, e % 4) = r.at(i, e);
                     try {
                         out.set(std::size_t(i), F::from_matrix(M));
                     } catch (const std::invalid_argument& e) {
                         throw py::value_error(w0 + ": matrix " + std::to_string(i) + ": " + e.what());
                     }
                 }
                 return out;
             },
             py::arg("matrices"),
             "The batch of an (M, 4, 4) array of homogeneous matrices (SciPy's as_matrix layout), each read as "
             "Frame.from_matrix reads one.");
    } else {
        b.def(py::init([where](ArrayArg pos, ArrayArg q, ArrayArg xyzw, RotationArg rotation, ArrayArg vel,
                               ArrayArg w, ArrayArg acc, ArrayArg a) {
                  const BatchRotation<T> rot(q, xyzw, rotation, where);
                  q = py::none();
                  const std::array<py::object, 6> in{pos, q, vel, w, acc, a};
                  const std::array<const char*, 6> names{"pos", "quat_wxyz", "vel", "ang_vel_local", "acc",
                                                         "ang_acc_local"};
                  std::array<std::optional<Rows<T>>, 6> r;
                  py::ssize_t n = -1;
                  const char* first = nullptr;
                  for (std::size_t j = 0; j < 6; ++j) {
                      if (in[j].is_none()) continue;
                      r[j] = rows<T>(in[j], where, names[j], j == 1 ? 4 : 3);
                      if (n >= 0 && r[j]->n != n)
                          throw py::value_error(where + ": " + first + " has " + std::to_string(n) + " rows and " +
                                                names[j] + " " + std::to_string(r[j]->n) + ": every array needs M rows");
                      if (n < 0) n = r[j]->n, first = names[j];
                  }
                  if (rot.rows && n >= 0 && rot.rows->n != n)
                      throw py::value_error(where + ": " + first + " has " + std::to_string(n) + " rows and " +
                                            rot.name + " " + std::to_string(rot.rows->n) + ": every array needs M rows");
                  if (rot.rows && n < 0) n = rot.rows->n;
                  if (n < 0)
                      throw py::value_error(where + ": give at least one of pos, quat_wxyz, ... (M rows), or a size");
                  const auto v3 = [&](std::size_t j, py::ssize_t k) {
                      return r[j] ? Vec3<T>(r[j]->at(k, 0), r[j]->at(k, 1), r[j]->at(k, 2)) : Vec3<T>::Zero();
                  };
                  B out{std::size_t(n)};
                  for (py::ssize_t k = 0; k < n; ++k) {
                      try {
                          const Quat<T> qk = rot.rows ? rot.at(k) : Quat<T>::Identity();
                          out.set(std::size_t(k), MF(v3(0, k), qk, v3(2, k), v3(3, k), v3(4, k), v3(5, k)));
                      } catch (const std::invalid_argument& e) {
                          throw py::value_error(where + ": row " + std::to_string(k) + ": " + e.what());
                      }
                  }
                  return out;
              }),
              py::kw_only(), py::arg("pos") = py::none(), py::arg("quat_wxyz") = py::none(),
              py::arg("quat_xyzw") = py::none(), py::arg("rotation") = py::none(), py::arg("vel") = py::none(),
              py::arg("ang_vel_local") = py::none(), py::arg("acc") = py::none(), py::arg("ang_acc_local") = py::none(),
              "MovingFrameBatch(*, pos, quat_wxyz= | quat_xyzw= | rotation=, vel, ang_vel_local, acc, ang_acc_local): "
              "M moving frames, as MovingFrame's arguments row by row ((M, 3) arrays; quaternions (M, 4)).");
    }
    b.def("as_matrices", [](const B& x) {
        return new_array<T>({py::ssize_t(x.size()), 4, 4}, [&](T* p) {
            for (std::size_t i = 0; i < x.size(); ++i) {
                Eigen::Matrix<T, 4, 4> M;
                if constexpr (K == 7) M = x.get(i).matrix();
                else M = x.get(i).frame().matrix();
                for (int e = 0; e < 16; ++e) p[16 * i + std::size_t(e)] = M(e / 4, e % 4);
            }
        }, true);
    }, "The (M, 4, 4) homogeneous matrices of the poses (a new array; SciPy's as_matrix layout).");
    b.def_static(
        "from_frames",
        [](py::iterable frames) {
            std::vector<E> v;
            for (py::handle h : frames) v.push_back(h.cast<E>());
            return B(v);
        },
        py::arg("frames"), "A batch holding these frames.");
    b.def("__len__", [](const B& x) { return x.size(); })
        .def("__getitem__", [](const B& x, py::ssize_t i) { return x.get(batch_index(i, x.size())); })
        .def(
            "__getitem__",
            [](const B& x, const py::slice& sl) {
                std::size_t start = 0, stop = 0, step = 0, count = 0;
                if (!sl.compute(x.size(), &start, &stop, &step, &count)) throw py::error_already_set();
                B out(count);
                for (std::size_t k = 0; k < K; ++k) {
                    const T* src = x.component(k);
                    T* dst = out.component(k);
                    for (std::size_t i = 0; i < count; ++i) dst[i] = src[start + i * step];
                }
                return out;
            },
            "A new batch of the elements of a slice (b[a:b], b[::2], b[::-1]).")
        .def("__setitem__", [](B& x, py::ssize_t i, const E& e) { x.set(batch_index(i, x.size()), e); });

    // The stored components as one (M, K) array (K = 7: r, q; K = 21: r, q, ṙ, q̇, r̈, q̈),
    // and back by the unpickling rules: a round trip is bit for bit.
    b.def(
         "to_array",
         [](const B& x) {
             return new_rows<T>(x.size(), K, [&](std::size_t i, std::size_t k) { return x.component(k)[i]; }, true);
         },
         ("The stored components, (M, " + std::to_string(K) + "), columns " +
          (K == 7 ? "pos, quat_wxyz" : "pos, quat_wxyz, vel, rot_dt, acc, rot_dtdt") + ".")
             .c_str())
        .def_static(
            "from_array",
            [where](ArrayArg a) {
                const Rows<T> r = rows<T>(a, where + ".from_array", "the array", py::ssize_t(K));
                return batch_from_stored<T, K>([&](std::size_t i, std::size_t k) { return r.at(py::ssize_t(i), py::ssize_t(k)); },
                                               std::size_t(r.n), where + ".from_array");
            },
            py::arg("array"), "The batch of to_array()'s (M, K) array.");

    // Component arrays (M, 3) / (M, 4): new read-only arrays.
    const auto comp = [&b](const char* prop, std::size_t first, std::size_t cols, const char* doc) {
        b.def_property_readonly(
            prop,
            [first, cols](const B& x) {
                return new_rows<T>(x.size(), cols,
                                   [&](std::size_t i, std::size_t c) { return x.component(first + c)[i]; });
            },
            doc);
    };
    namespace L = tframe::detail::layout;
    comp("pos", L::pos, 3, kDocRowsPos);
    comp("quat_wxyz", L::rot, 4, kDocRowsQuat);
    if constexpr (K == 21) {
        comp("vel", L::vel, 3, kDocRowsVel);
        comp("rot_dt", L::rot_dt, 4, kDocRowsRotDt);
        comp("acc", L::acc, 3, kDocRowsAcc);
        comp("rot_dtdt", L::rot_dtdt, 4, kDocRowsRotDtDt);
        const auto derived = [&b](const char* prop, auto get_fn, const char* doc) {
            b.def_property_readonly(
                prop,
                [get_fn](const B& x) {
                    std::vector<Vec3<T>> v(x.size());
                    for (std::size_t i = 0; i < v.size(); ++i) v[i] = get_fn(x.get(i));
                    return new_rows<T>(v.size(), 3,
                                       [&](std::size_t i, std::size_t c) { return v[i][Eigen::Index(c)]; });
                },
                doc);
        };
        derived("ang_vel_local", [](const MF& e) { return e.ang_vel_local(); }, kDocRowsAngVelLocal);
        derived("ang_vel_parent", [](const MF& e) { return e.ang_vel_parent(); }, kDocRowsAngVelParent);
        derived("ang_acc_local", [](const MF& e) { return e.ang_acc_local(); }, kDocRowsAngAccLocal);
        derived("ang_acc_parent", [](const MF& e) { return e.ang_acc_parent(); }, kDocRowsAngAccParent);
    }

    // The algebra: the result moves when either side does.
    const auto run = [](auto&& expr_fn) {
        py::gil_scoped_release release;
        return expr_fn();
    };
    // b >> y, b << y for y any frame or batch of the same precision, and f >> b, f << b
    // for a single frame f; the result is moving when either side is.
    const auto ops = [&b, run](auto tag) {
        using Y = typename decltype(tag)::type;
        constexpr bool moving = K == 21 || std::is_same_v<Y, MF> || std::is_same_v<Y, MFB>;
        using R = std::conditional_t<moving, MFB, FB>;
        b.def("__rshift__", [run](const B& x, const Y& y) { return run([&] { return R(x >> y); }); }, py::is_operator())
            .def("__lshift__", [run](const B& x, const Y& y) { return run([&] { return R(x << y); }); },
                 py::is_operator());
        if constexpr (std::is_same_v<Y, F> || std::is_same_v<Y, MF>)
            b.def("__rrshift__", [run](const B& x, const Y& y) { return run([&] { return R(y >> x); }); },
                  py::is_operator())
                .def("__rlshift__", [run](const B& x, const Y& y) { return run([&] { return R(y << x); }); },
                     py::is_operator());
    };
    // (the same kind first: pybind11 tries overloads in order)
    if constexpr (K == 7) ops(std::type_identity<FB>{}), ops(std::type_identity<MFB>{});
    else ops(std::type_identity<MFB>{}), ops(std::type_identity<FB>{});
    ops(std::type_identity<F>{});
    ops(std::type_identity<MF>{});
    b.def("__invert__", [run](const B& x) { return run([&] { return B(!x); }); })
        .def("inverse", [run](const B& x) { return run([&] { return B(!x); }); },
             "~B: element i is χ_{b_i,(a_i)}, the parent of frame i seen from it.")
        .def("__repr__", [name](const B& x) { return "<tframe." + name + " of " + std::to_string(x.size()) + ">"; });
    add_point_ops(b, "Point i (N = M rows, or one (3,) point broadcast) through frame i: (M, 3), the points' dtype.",
                  "Point i given in the parent of frame i, expressed in frame i.");

    // Pickled as its stored component arrays, loaded element by element by the rules of
    // the constructors (frames) and of the archives (moving frames).
    b.def(py::pickle(
        [](const B& x) {
            const auto n = x.size();
            return new_array<T>({py::ssize_t(K), py::ssize_t(n)}, [&](T* p) {
                for (std::size_t k = 0; k < K; ++k) std::memcpy(p + k * n, x.component(k), n * sizeof(T));
            });
        },
        [where](py::array a) {
            if (!py::isinstance<py::array_t<T>>(a) || a.ndim() != 2 || a.shape(0) != py::ssize_t(K) ||
                !(a.flags() & py::array::c_style))
                throw py::value_error(where + ": unpickling: bad state");
            const auto n = std::size_t(a.shape(1));
            const T* p = static_cast<const T*>(a.data());
            return batch_from_stored<T, K>([&](std::size_t i, std::size_t k) { return p[k * n + i]; }, n,
                                           where + ": unpickling");
        }));
}

/// Row k of a (3, N) array: numpy's own view a[k], as an ndarray.
inline py::array row_of(const py::array& a, int k) {
    py::object row = a[py::int_(k)];
    return py::reinterpret_steal<py::array>(row.release());
}

template <class T>
void bind_points(py::module_& m) {
    using V = PointsRef<T>;
    const std::string name = "Points" + sfx<T>();
    auto v = declared<V>(m, name,
                    ("A zero-copy view of a (3, N) C-contiguous " + std::string(dtype_name<T>()) +
                     " array: rows x, y, z of N points. Made by tframe.Points.view(a); v >>= f_ab re-expresses points "
                     "given in a in b, in place (v <<= f_ab back); v >> f and v << f give a new (3, N) array.")
                        );
    v.def_static("view", &view_any, py::arg("array"),
                 "A view of a (3, N) C-contiguous float32 or float64 array, without copying it.")
        .def("__len__", [](const V& x) { return x.view.size(); })
        .def_property_readonly("array", [](const V& x) { return x.owner; }, "The viewed array itself.")
        .def_property_readonly("x", [](const V& x) { return row_of(x.owner, 0); },
                               "Row 0 of the viewed array, (N,): the points' x coordinates, a view of the array.")
        .def_property_readonly("y", [](const V& x) { return row_of(x.owner, 1); },
                               "Row 1 of the viewed array, (N,): the points' y coordinates, a view of the array.")
        .def_property_readonly("z", [](const V& x) { return row_of(x.owner, 2); },
                               "Row 2 of the viewed array, (N,): the points' z coordinates, a view of the array.")
        .def_property_readonly("dtype", [](const V& x) { return x.owner.dtype(); },
                               ("The viewed array's dtype (numpy." + std::string(dtype_name<T>()) + ").").c_str())
        .def(
            "__array__",
            [](const V& x, DtypeArg dtype) -> py::object {
                return dtype.is_none() ? py::object(x.owner) : py::object(x.owner.attr("astype")(dtype));
            },
            py::arg("dtype") = py::none())
        .def("__repr__", [name](const V& x) {
            return "<tframe." + name + " view of " + std::to_string(x.view.size()) + " points>";
        })
        .def(py::pickle([](const V& x) { return py::array(numpy().attr("array")(x.owner)); },
                        [](py::array a) { return make_view<T>(a); }));
    // v >>= f, v <<= f in place; v >> f, v << f into a new (3, N) array
    for (const bool inverse : {false, true})
        v.def(inverse ? "__ilshift__" : "__irshift__",
              [inverse](py::object self, py::object f) {
                  inplace(self.cast<V&>(), f, inverse);
                  return self;
              })
            .def(
                inverse ? "__lshift__" : "__rshift__",
                [inverse](const V& x, py::object f) { return view_out(x, f, inverse); }, py::is_operator());
}


}  // namespace

// (in tframe_py, not in this file's anonymous namespace: python/src/clouds.cpp uses
// the typed-column helpers too; cloud_values.hpp declares them)
namespace tframe_py {

// ---- PLY files: every element and property as numpy arrays ----

namespace ply = tframe::ply;

/// The numpy dtype name of a cloud type (the enum is in numpy's order of names).
const char* numpy_name(ply::Type t) {
    static constexpr std::array<const char*, 10> names{"int8",  "uint8",  "int16",   "uint16", "int32",
                                                       "uint32", "float32", "float64", "int64",  "uint64"};
    return names[std::size_t(t)];
}

/// Header text (a name, a comment) as a str. Bytes that are not UTF-8 (Latin-1 comments
/// of old scanners) come through as lone surrogates, Python's 'surrogateescape' (as for
/// file names): s.encode("utf-8", "surrogateescape") is the bytes, and header_bytes
/// (write_ply) writes them back as they were.
py::str header_str(const std::string& s) {
    PyObject* o = PyUnicode_DecodeUTF8(s.data(), py::ssize_t(s.size()), "surrogateescape");
    if (!o) throw py::error_already_set();
    return py::reinterpret_steal<py::str>(o);
}

/// str(h) as the bytes of header text: UTF-8, lone surrogates back to the bytes they stand
/// for (bytes as they are).
std::string header_bytes(py::handle h) {
    if (py::isinstance<py::bytes>(h)) return h.cast<std::string>();
    const py::str s(h);
    const auto b = py::reinterpret_steal<py::object>(PyUnicode_AsEncodedString(s.ptr(), "utf-8", "surrogateescape"));
    if (!b) throw py::error_already_set();
    return std::string(PyBytes_AS_STRING(b.ptr()), std::size_t(PyBytes_GET_SIZE(b.ptr())));
}

/// A column's values as an array that owns them (moved, not copied).
py::array values_array(ply::Values&& values) {
    return std::visit(
        [](auto& v) -> py::array {
            using V = typename std::decay_t<decltype(v)>::value_type;
            auto* held = new std::vector<V>(std::move(v));
            py::capsule owner(held, [](void* p) { delete static_cast<std::vector<V>*>(p); });
            return py::array_t<V>({py::ssize_t(held->size())}, {py::ssize_t(sizeof(V))}, held->data(), owner);
        },
        values);
}

/// One element's records as {property: array} (a list property: (items, offsets,
/// count_dtype)); the arrays take the chunk's values over (no copy).
py::dict records_dict(const ply::Element& el, ply::Chunk& chunk) {
    py::dict props;
    for (std::size_t k = 0; k < el.properties.size(); ++k) {
        ply::Column& c = chunk.columns[k];
        const ply::Property& pr = el.properties[k];
        if (pr.is_list) {
            auto* offs = new std::vector<std::uint64_t>(std::move(c.offsets));
            py::capsule owner(offs, [](void* p) { delete static_cast<std::vector<std::uint64_t>*>(p); });
            py::array offsets = py::array_t<std::uint64_t>({py::ssize_t(offs->size())},
                                                            {py::ssize_t(sizeof(std::uint64_t))}, offs->data(), owner);
            props[header_str(pr.name)] =
                py::make_tuple(values_array(std::move(c.values)), offsets, py::dtype(numpy_name(pr.count_type)));
        } else {
            props[header_str(pr.name)] = values_array(std::move(c.values));
        }
    }
    return props;
}

py::dict read_ply_py(PathArg path_obj) {
    const std::string path = path_arg(path_obj, "tframe.read_ply: path");
    ply::Cloud cloud;
    {
        py::gil_scoped_release release;
        cloud = ply::read_ply(path);
    }
    py::dict out;
    for (std::size_t e = 0; e < cloud.header.elements.size(); ++e)
        out[header_str(cloud.header.elements[e].name)] = records_dict(cloud.header.elements[e], cloud.elements[e]);
    return out;
}

/// The header as plain values: {"format", "comments", "elements": [{"name", "count",
/// "properties": [(name, dtype, is_list)]}]} (a list's dtype is its items').
py::dict header_dict(const ply::Header& h) {
    py::list elements;
    for (const auto& e : h.elements) {
        py::list props;
        for (const auto& p : e.properties) props.append(py::make_tuple(header_str(p.name), numpy_name(p.type), p.is_list));
        py::dict d;
        d["name"] = header_str(e.name), d["count"] = e.count, d["properties"] = props;
        elements.append(d);
    }
    py::list comments;
    for (const auto& c : h.comments) comments.append(header_str(c));
    py::dict out;
    out["format"] = ply::format_name(h.format), out["comments"] = comments, out["elements"] = elements;
    return out;
}

py::dict read_ply_header_py(PathArg path_obj) {
    const std::string path = path_arg(path_obj, "tframe.read_ply_header: path");
    std::optional<ply::PlyReader> r;
    {
        py::gil_scoped_release release;
        r.emplace(path);
    }
    return header_dict(r->header());
}

/// Records [start, stop) of one element of a binary file, read by seeking to them (the
/// C++ PlyReader::seek): the element and those before it must have no list properties.
py::dict read_ply_records_py(PathArg path_obj, NameArg element_name, std::uint64_t start,
                             std::optional<std::uint64_t> stop) {
    const std::string path = path_arg(path_obj, "tframe.read_ply_records: path");
    const std::string element = header_bytes(element_name);
    ply::Chunk chunk;
    std::optional<ply::PlyReader> r;
    std::size_t e = 0;
    {
        py::gil_scoped_release release;
        r.emplace(path);
        const auto found = r->header().find(element);
        if (!found) throw ply::Error(path + ": no element '" + element + "' in the header");
        e = *found;
        const ply::Element& el = r->header().elements[e];
        const std::uint64_t end = stop.value_or(el.count);
        if (start > end || end > el.count)
            throw ply::Error(path + ": records [" + std::to_string(start) + ", " + std::to_string(end) +
                             ") of element '" + element + "', which has " + std::to_string(el.count));
        r->seek(e, start);
        for (const auto& p : el.properties) chunk.columns.push_back(ply::Column::of(p.type, p.is_list));
        if (end > start) r->read(chunk, std::size_t(end - start));
    }
    return records_dict(r->header().elements[e], chunk);
}

/// The PLY type of a numpy dtype in either byte order: a '>f4' array (from a big-endian
/// file, np.fromfile, another reader) holds float32 values, which are written as such, in
/// the byte order of the file's format (the dtype's byte order is how numpy stores them).
ply::Type ply_type(const py::dtype& d, const std::string& what, bool wide) {
    const std::string n = py::str(d.attr("name"));
    for (std::size_t t = 0; t < (wide ? 10 : 8); ++t)  // (int64, uint64: PCD's, not PLY's)
        if (n == numpy_name(ply::Type(t))) return ply::Type(t);
    throw py::type_error("tframe.write_ply: " + what + " has dtype " + n + ", which PLY has no type for");
}

/// The values of a 1-D array (any stride) in this machine's byte order.
template <class V>
std::vector<V> copy_values(const py::array& a) {
    std::vector<V> v(std::size_t(a.shape(0)));
    const auto* base = static_cast<const char*>(a.data());
    const bool swap = sizeof(V) > 1 && !a.dtype().attr("isnative").cast<bool>();
    for (std::size_t i = 0; i < v.size(); ++i) {
        char bytes[sizeof(V)];
        std::memcpy(bytes, base + py::ssize_t(i) * a.strides(0), sizeof(V));
        if (swap) std::reverse(bytes, bytes + sizeof(V));
        std::memcpy(&v[i], bytes, sizeof(V));
    }
    return v;
}

ply::Values to_values(const py::array& a, ply::Type t) {
    switch (t) {
        case ply::Type::int8: return copy_values<std::int8_t>(a);
        case ply::Type::uint8: return copy_values<std::uint8_t>(a);
        case ply::Type::int16: return copy_values<std::int16_t>(a);
        case ply::Type::uint16: return copy_values<std::uint16_t>(a);
        case ply::Type::int32: return copy_values<std::int32_t>(a);
        case ply::Type::uint32: return copy_values<std::uint32_t>(a);
        case ply::Type::float32: return copy_values<float>(a);
        case ply::Type::float64: return copy_values<double>(a);
        case ply::Type::int64: return copy_values<std::int64_t>(a);
        case ply::Type::uint64: return copy_values<std::uint64_t>(a);
    }
    throw std::logic_error("tframe: unknown PLY type");
}

}  // namespace tframe_py

namespace {

/// Comment `index` of a comments= argument as a header line: "comment " put before it
/// unless it starts with "comment " or "obj_info "; refused by the header's rules
/// (ply::comment_problem: no NUL, CR or LF, within 1 MiB) with a PlyError naming
/// `where`'s comments[index], before anything is written.
std::string comment_line(py::handle c, std::size_t index, const std::string& where) {
    const std::string given = header_bytes(c);
    std::string line = given;
    if (line.rfind("comment ", 0) != 0 && line.rfind("obj_info ", 0) != 0) line = "comment " + line;
    if (const auto why = ply::comment_problem(line))
        throw ply::Error(where + ": comments[" + std::to_string(index) + "] '" + tframe::detail::excerpt(given) + "' " +
                         *why);
    return line;
}

py::array one_d(py::handle h, const std::string& what) {
    if (!py::isinstance<py::array>(h))
        throw py::type_error("tframe.write_ply: " + what + " must be a numpy array");
    auto a = py::reinterpret_borrow<py::array>(h);
    if (a.ndim() != 1)
        throw py::value_error("tframe.write_ply: " + what + " must have shape (N,), got shape " + shape_text(a));
    return a;
}

void write_ply_py(PathArg path_obj, py::dict elements, const std::string& format, py::object comments) {
    const std::string path = path_arg(path_obj, "tframe.write_ply: path");
    ply::Cloud cloud;
    if (format == "ascii") cloud.header.format = ply::Format::ascii;
    else if (format == "binary_little_endian") cloud.header.format = ply::Format::binary_little_endian;
    else if (format == "binary_big_endian") cloud.header.format = ply::Format::binary_big_endian;
    else
        throw py::value_error("tframe.write_ply: format must be ascii, binary_little_endian or binary_big_endian, got " +
                              format);
    if (!comments.is_none())
        for (py::handle c : comments)
            cloud.header.comments.push_back(comment_line(c, cloud.header.comments.size(), "tframe.write_ply"));
    for (auto [ename, props] : elements) {
        ply::Element el;
        el.name = header_bytes(ename);
        ply::Chunk chunk;
        std::optional<std::size_t> count;
        for (auto [pname, value] : props.cast<py::dict>()) {
            ply::Property pr;
            pr.name = header_bytes(pname);
            const std::string what = el.name + "." + pr.name;
            ply::Column col;
            std::size_t n;
            if (py::isinstance<py::tuple>(value)) {
                auto t = value.cast<py::tuple>();
                if (t.size() != 2 && t.size() != 3)
                    throw py::value_error("tframe.write_ply: list property " + what +
                                          " must be (items, offsets) or (items, offsets, count_dtype)");
                py::array items = one_d(t[0], what + " items");
                py::array given = one_d(t[1], what + " offsets");
                const char kind = given.dtype().kind();
                if (kind != 'i' && kind != 'u')  // a float offset would be truncated
                    throw py::type_error("tframe.write_ply: " + what + " offsets must be integers, got " +
                                         std::string(py::str(given.dtype())));
                py::array offsets = numpy().attr("asarray")(given, "uint64");
                pr.is_list = true;
                pr.type = ply_type(items.dtype(), what + " items");
                pr.count_type = t.size() == 3 ? ply_type(py::dtype::from_args(t[2]), what + " count_dtype")
                                              : ply::Type::uint8;
                if (pr.count_type == ply::Type::float32 || pr.count_type == ply::Type::float64)  // unreadable
                    throw py::type_error("tframe.write_ply: " + what +
                                         " count_dtype must be an integer type (int8 to uint32), got " +
                                         numpy_name(pr.count_type));
                col.values = to_values(items, pr.type);
                col.offsets = copy_values<std::uint64_t>(offsets);
                if (col.offsets.empty() || col.offsets.front() != 0 || col.offsets.back() != std::size_t(items.shape(0)))
                    throw py::value_error("tframe.write_ply: " + what +
                                          " offsets must start at 0 and end at the number of items");
                for (std::size_t i = 1; i < col.offsets.size(); ++i)
                    if (col.offsets[i] < col.offsets[i - 1])
                        throw py::value_error("tframe.write_ply: " + what + " offsets must not decrease");
                n = col.offsets.size() - 1;
            } else {
                py::array a = one_d(value, what);
                pr.type = ply_type(a.dtype(), what);
                col.values = to_values(a, pr.type);
                n = std::size_t(a.shape(0));
            }
            if (count && *count != n)
                throw py::value_error("tframe.write_ply: " + what + " has " + std::to_string(n) + " records, " +
                                      el.name + "'s other properties " + std::to_string(*count));
            count = n;
            el.properties.push_back(pr);
            chunk.columns.push_back(std::move(col));
        }
        el.count = count.value_or(0);
        chunk.size = std::size_t(el.count);
        cloud.header.elements.push_back(std::move(el));
        cloud.elements.push_back(std::move(chunk));
    }
    // The rules of a valid header (names, comments, its size as written), with errors
    // naming the arguments, before the file is created.
    ply::check_header(cloud.header, "tframe.write_ply");
    py::gil_scoped_release release;
    ply::write_ply(path, cloud);
}

// ---- checked names: the C++ rules and messages of tframe::Named, for tframe.Named ----
//
// The Python class (python/tframe/__init__.py) holds any value; these apply the C++
// operators to Named identities carrying the names, so the rule, the message and the
// mismatch policy are the library's own. Each returns the result's (child, parent).

using NamedFrame = tframe::Named<Frame<double>>;
using NamedPoint = tframe::Named<Vec3<double>>;

py::tuple names_of(const NamedFrame& n) { return py::make_tuple(std::string(n.child()), std::string(n.parent())); }

std::unique_ptr<tbb::global_control> g_threads;

}  // namespace

/// Registers the value classes of both precisions (no methods yet: see declared()).
template <class T>
void declare_classes(py::module_& m) {
    const std::string s = sfx<T>();
    public_class<Frame<T>>(m, "Frame" + s);
    public_class<MovingFrame<T>>(m, "MovingFrame" + s);
    public_class<MovingPoint<T>>(m, "MovingPoint" + s);
    public_class<Soa<T, 7>>(m, "FrameBatch" + s);
    public_class<Soa<T, 21>>(m, "MovingFrameBatch" + s);
    public_class<PointsRef<T>>(m, "Points" + s);
}

PYBIND11_MODULE(_tframe, m) {
    m.doc() = "tframe: the kinematics of moving frames (the T algebra), scalar and batch, over numpy.";
    bind_errors(m);
    declare_classes<double>(m);
    declare_classes<float>(m);
    // float64 first, so that Python numbers and lists pick the double overloads.
    bind_scalars<double>(m);
    bind_scalars<float>(m);
    bind_batch<double, 7>(m);
    bind_batch<double, 21>(m);
    bind_batch<float, 7>(m);
    bind_batch<float, 21>(m);
    bind_points<double>(m);
    bind_points<float>(m);
    m.attr("Points32").attr("view") = m.attr("Points").attr("view");

    m.def(
        "_bench_inplace",
        [](py::array a, py::object frame, int reps) {
            // For bench/python_bench.py: `reps` calls of the C++ view >>= f on the memory of a
            // (3, N) float32 array, timed in C++; seconds per call.
            if (!py::isinstance<py::array_t<float>>(a) || a.ndim() != 2 || a.shape(0) != 3 ||
                !(a.flags() & py::array::c_style) || !a.writeable())
                throw py::value_error("tframe._bench_inplace: a writeable C-contiguous (3, N) float32 array");
            const Frame<float> f = frame.cast<Frame<float>>();
            auto view = tframe::view_points_rows(static_cast<float*>(a.mutable_data()), std::size_t(a.shape(1)));
            py::gil_scoped_release release;
            const auto t0 = std::chrono::steady_clock::now();
            for (int k = 0; k < reps; ++k) view >>= f;
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / std::max(reps, 1);
        },
        py::arg("array"), py::arg("frame"), py::arg("reps"));
    m.def("outer", &outer_any, py::arg("frames"), py::arg("points"),
          "Every frame of a batch (M) applied to every point (N, 3): (M, N, 3), out[m, i] = points[i] >> "
          "frames[m], in the points' dtype.");
    bind_archives(m);
    bind_robots(m);
    bind_trajectories(m);
    bind_graphs(m);
    bind_clouds(m);
    m.def(
        "set_num_threads",
        [](IntArg n) {
            if (n.is_none()) {
                g_threads.reset();
                return;
            }
            // A whole number from 1 to 1024, as the command line's --threads.
            if (!py::isinstance<py::int_>(n) || py::isinstance<py::bool_>(n))
                throw py::type_error("tframe.set_num_threads: n must be an int or None, got " + type_name(n));
            const std::string text = py::str(n);
            if (n < py::int_(1) || n > py::int_(1024))
                throw py::value_error("tframe.set_num_threads: n must be from 1 to 1024, got " + text);
            const auto k = n.cast<long>();
            g_threads.reset();
            g_threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                              std::size_t(k));
        },
        py::arg("n"), "Caps tframe's TBB threads at n (1 to 1024) for the whole process (None: TBB's default).");
    m.def("read_ply", &read_ply_py, py::arg("path"),
          "Every element of a PLY file: {element: {property: array}}, a list property as (items, offsets, "
          "count_dtype); the arrays own the values read (no copy).");
    m.def("read_ply_header", &read_ply_header_py, py::arg("path"),
          "The header of a PLY file: {'format', 'comments', 'elements': [{'name', 'count', 'properties': "
          "[(name, dtype, is_list)]}]}; the data is not read (only checked to be long enough).");
    m.def("read_ply_records", &read_ply_records_py, py::arg("path"), py::arg("element"), py::arg("start") = 0,
          py::arg("stop") = py::none(),
          "Records [start, stop) of one element of a binary PLY file, as read_ply gives an element ({property: "
          "array}), read by seeking to them: memory and time follow the range, not the file. The element and "
          "those before it must have no list properties (PlyError otherwise, and for an ascii file).");
    m.def(
        "_ply_header_text",
        [](py::dict h, py::handle name_obj) {
            const std::string name = path_arg(name_obj, "tframe._ply_header_text: name");
            ply::Header header;
            const std::string format = py::str(h["format"]);
            if (format == "ascii") header.format = ply::Format::ascii;
            else if (format == "binary_big_endian") header.format = ply::Format::binary_big_endian;
            else if (format == "binary_little_endian") header.format = ply::Format::binary_little_endian;
            else throw py::value_error(name + ": unknown PLY format '" + format + "'");
            // (the header of tframe.dask.to_ply, its only caller: errors name its arguments)
            const std::string where = "tframe.dask.to_ply";
            for (py::handle c : h["comments"]) header.comments.push_back(comment_line(c, header.comments.size(), where));
            for (py::handle eh : h["elements"]) {
                const auto ed = eh.cast<py::dict>();
                ply::Element el;
                el.name = header_bytes(ed["name"]);
                el.count = ed["count"].cast<std::uint64_t>();
                for (py::handle ph : ed["properties"]) {
                    const auto t = ph.cast<py::tuple>();
                    ply::Property pr;
                    pr.name = header_bytes(t[0]);
                    pr.type = ply_type(py::dtype::from_args(t[1]), el.name + "." + pr.name);
                    el.properties.push_back(pr);
                }
                header.elements.push_back(el);
            }
            ply::check_header(header, where);
            return py::bytes(ply::header_text(header, name));
        },
        py::arg("header"), py::arg("name"));
    m.def("write_ply", &write_ply_py, py::arg("path"), py::arg("elements"), py::arg("format") = "binary_little_endian",
          py::arg("comments") = py::none(),
          "Writes {element: {property: 1-D array or (items, offsets[, count_dtype])}} in the arrays' own types; the "
          "file appears complete or not at all.");
    m.def("_named_compose", [](const std::string& ac, const std::string& ap, const std::string& bc, const std::string& bp) {
        return names_of(NamedFrame(Frame<double>(), ac, ap) >> NamedFrame(Frame<double>(), bc, bp));
    });
    m.def("_named_lshift", [](const std::string& ac, const std::string& ap, const std::string& bc, const std::string& bp) {
        return names_of(NamedFrame(Frame<double>(), ac, ap) << NamedFrame(Frame<double>(), bc, bp));
    });
    m.def("_named_invert", [](const std::string& c, const std::string& p) {
        return names_of(!NamedFrame(Frame<double>(), c, p));
    });
    m.def("_named_point", [](const std::string& in, const std::string& bc, const std::string& bp, bool inverse) {
        const NamedPoint p(Vec3<double>::Zero(), in);
        const NamedFrame f(Frame<double>(), bc, bp);
        return std::string(inverse ? (p << f).frame() : (p >> f).frame());
    });
    m.def(
        "set_mismatch_policy",
        [](const std::string& policy) {
            if (policy == "throw") tframe::set_mismatch_policy(tframe::MismatchPolicy::throw_exception);
            else if (policy == "warn") tframe::set_mismatch_policy(tframe::MismatchPolicy::warn);
            else if (policy == "abort") tframe::set_mismatch_policy(tframe::MismatchPolicy::abort);
            else throw py::value_error("tframe.set_mismatch_policy: policy must be throw, warn or abort, got " + policy);
        },
        py::arg("policy"), "What a Named mismatch does: 'throw' (FrameMismatch, the default), 'warn' or 'abort'.");
    m.def(
        "get_num_threads",
        [] { return tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism); },
        "The most threads tframe's kernels run on now: set_num_threads's cap, or TBB's default (the cores).");
    m.def("active_isa", [] { return std::string(tframe::isa_name(tframe::active_isa())); },
          "The instruction set the batch kernels run on.");
}
