// tframe/batch.hpp - structure-of-arrays batches of points, moving points, frames and
// moving frames, and the algebra's operators on them with broadcasting.
//
//   Points<float> cloud(n);                   // n points, one array per coordinate
//   Points<float> out = cloud >> f21 >> f10;  // frames folded first, one pass over the points
//   out = cloud << f;                         // writes into out's storage (no allocation)
//   cloud >>= f;                              // in place
//   MovingFrameBatch<double> l60 = l65 >> l54 >> l43;  // element-wise, one fused pass
//
// A single frame or point broadcasts against a batch; two batches combine element by
// element and must have the same size (std::invalid_argument naming both sizes, before
// anything is written). The frame notation is the scalar algebra's (docs/notation.md):
// element i of `a >> b` is a.get(i) >> b.get(i).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tframe/approx.hpp"
#include "tframe/detail/batch_kernels.hpp"
#include "tframe/detail/kinds.hpp"
#include "tframe/frame.hpp"
#include "tframe/isa.hpp"
#include "tframe/moving_frame.hpp"
#include "tframe/moving_point.hpp"
#include "tframe/types.hpp"

namespace tframe {

namespace detail {

/// The scalar type one element of a K-component batch is.
template <class T, std::size_t K>
struct ElementOf;
template <class T>
struct ElementOf<T, 3> {
    using type = Vec3<T>;
};
template <class T>
struct ElementOf<T, 9> {
    using type = MovingPoint<T>;
};
template <class T>
struct ElementOf<T, 7> {
    using type = Frame<T>;
};
template <class T>
struct ElementOf<T, 21> {
    using type = MovingFrame<T>;
};

template <class T>
inline void put3(T* const* c, std::size_t i, const Vec3<T>& v) {
    c[0][i] = v.x(), c[1][i] = v.y(), c[2][i] = v.z();
}
template <class T>
inline void put4(T* const* c, std::size_t i, const Quat<T>& q) {
    c[0][i] = q.w(), c[1][i] = q.x(), c[2][i] = q.y(), c[3][i] = q.z();
}
template <class T>
inline Vec3<T> get3(const T* const* c, std::size_t i) {
    return {c[0][i], c[1][i], c[2][i]};
}
template <class T>
inline Quat<T> get4(const T* const* c, std::size_t i) {
    return {c[0][i], c[1][i], c[2][i], c[3][i]};
}

template <class T>
inline void put(T* const* c, std::size_t i, const Vec3<T>& v) {
    put3(c, i, v);
}
template <class T>
inline void put(T* const* c, std::size_t i, const MovingPoint<T>& p) {
    put3(c, i, p.pos()), put3(c + 3, i, p.vel()), put3(c + 6, i, p.acc());
}
template <class T>
inline void put(T* const* c, std::size_t i, const Frame<T>& f) {
    put3(c + layout::pos, i, f.pos()), put4(c + layout::rot, i, f.rot());
}
template <class T>
inline void put(T* const* c, std::size_t i, const MovingFrame<T>& f) {
    put(c, i, f.frame());
    put3(c + layout::vel, i, f.vel()), put4(c + layout::rot_dt, i, f.rot_dt());
    put3(c + layout::acc, i, f.acc()), put4(c + layout::rot_dtdt, i, f.rot_dtdt());
}

template <class T, std::size_t K>
inline typename ElementOf<T, K>::type get(const T* const* c, std::size_t i) {
    if constexpr (K == 3) {
        return get3(c, i);
    } else if constexpr (K == 9) {
        return MovingPoint<T>::from_parts(Unchecked{}, get3(c, i), get3(c + 3, i), get3(c + 6, i));
    } else if constexpr (K == 7) {
        return Frame<T>::from_unit(get3(c + layout::pos, i), get4(c + layout::rot, i));
    } else {
        return MovingFrame<T>::from_parts(Unchecked{}, get<T, 7>(c, i), get3(c + layout::vel, i),
                                          get4(c + layout::rot_dt, i), get3(c + layout::acc, i),
                                          get4(c + layout::rot_dtdt, i));
    }
}

/// The value a fresh container holds: zero points, identity frames at rest.
template <class T, std::size_t K>
inline T initial_component(std::size_t k) {
    return (K == 7 || K == 21) && k == layout::rot ? T(1) : T(0);
}

[[noreturn]] inline void throw_size_mismatch(const char* what, std::size_t a, std::size_t b) {
    throw std::invalid_argument(std::string("tframe: ") + what + ": batch sizes differ (" + std::to_string(a) +
                                " and " + std::to_string(b) + ")");
}

template <class T, std::size_t K>
class Expr;
template <class T>
class RigidPointsExpr;

}  // namespace detail

/// The common part of a batch container and a view: K component arrays of size() each.
/// The operators take this type, so a container and a view over user memory are
/// interchangeable wherever a batch is expected.
template <class T, std::size_t K>
class SoaRef {
public:
    static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>, "tframe batches hold float or double");
    using Scalar = T;
    using Element = typename detail::ElementOf<T, K>::type;
    static constexpr std::size_t component_count = K;

    std::size_t size() const { return n_; }
    bool empty() const { return n_ == 0; }

    /// Element i as its scalar type. Throws std::out_of_range when i >= size().
    Element get(std::size_t i) const {
        check_index(i);
        return detail::get<T, K>(c_, i);
    }
    /// Writes element i. Throws std::out_of_range when i >= size().
    void set(std::size_t i, const Element& value) {
        check_index(i);
        detail::put(c_, i, value);
    }
    /// Component array k (for K = 3: x, y, z; see detail/batch_kernels.hpp for the rest).
    T* component(std::size_t k) const { return c_[k]; }
    T* const* components() const { return c_; }

    /// Every element, as scalar values.
    std::vector<Element> to_vector() const {
        std::vector<Element> out;
        out.reserve(n_);
        for (std::size_t i = 0; i < n_; ++i) out.push_back(detail::get<T, K>(c_, i));
        return out;
    }

protected:
    SoaRef() = default;
    SoaRef(const SoaRef&) = default;
    SoaRef& operator=(const SoaRef&) = default;
    ~SoaRef() = default;

    void check_index(std::size_t i) const {
        if (i >= n_)
            throw std::out_of_range("tframe: index " + std::to_string(i) + " out of range for a batch of size " +
                                    std::to_string(n_));
    }
    /// Element-wise copy of src (same size) into this batch's arrays.
    void copy_from(const SoaRef& src) {
        // Each array is copied with memmove; an array of src overlapping a different
        // array of this batch would be overwritten before it is read.
        const std::uintptr_t bytes = n_ * sizeof(T);
        for (std::size_t k = 0; k < K; ++k)
            for (std::size_t j = 0; j < K; ++j) {
                const auto a = reinterpret_cast<std::uintptr_t>(src.c_[k]);
                const auto b = reinterpret_cast<std::uintptr_t>(c_[j]);
                if (j != k && n_ > 0 && a < b + bytes && b < a + bytes)
                    throw std::invalid_argument(
                        "tframe: copy between batches whose arrays overlap across components; nothing was written");
            }
        for (std::size_t k = 0; k < K; ++k)
            if (n_ > 0 && c_[k] != src.c_[k]) std::memmove(c_[k], src.c_[k], n_ * sizeof(T));
    }

    T* c_[K] = {};
    std::size_t n_ = 0;

    template <class, std::size_t>
    friend class detail::Expr;
};

/// A batch that owns its storage: one 64-byte-aligned array per component, each padded
/// to an odd number of 64-byte lines (so that no two arrays are a multiple of 4 KiB
/// apart). A new batch holds zero points / identity frames at rest.
template <class T, std::size_t K>
class Soa : public SoaRef<T, K> {
    using Base = SoaRef<T, K>;

public:
    using typename Base::Element;

    Soa() = default;
    explicit Soa(std::size_t n) { allocate(n); }
    explicit Soa(const std::vector<Element>& values) : Soa(values.size()) {
        for (std::size_t i = 0; i < values.size(); ++i) detail::put(this->c_, i, values[i]);
    }
    /// A copy of any batch or view of the same kind.
    explicit Soa(const SoaRef<T, K>& other) : Soa(other.size()) { this->copy_from(other); }
    Soa(const Soa& other) : Soa(static_cast<const SoaRef<T, K>&>(other)) {}
    Soa(Soa&& other) noexcept { swap(other); }
    Soa& operator=(const Soa& other) { return *this = static_cast<const SoaRef<T, K>&>(other); }
    Soa& operator=(Soa&& other) noexcept {
        swap(other);
        return *this;
    }
    /// Evaluates an expression (`out = pts >> f`): into the existing storage when the
    /// size matches (the expression may read this batch: in-place is fine), else into
    /// new storage.
    Soa(const detail::Expr<T, K>& e) : Soa(e.size()) {  // NOLINT: implicit, like a value
        e.eval_into(*this);
    }
    Soa(const detail::RigidPointsExpr<T>& e)  // NOLINT: implicit, like a value
        requires(K == 3)
        : Soa(e.size()) {
        e.eval_into(*this);
    }
    Soa& operator=(const detail::Expr<T, K>& e) { return assign_expr(e); }
    Soa& operator=(const detail::RigidPointsExpr<T>& e)
        requires(K == 3)
    {
        return assign_expr(e);
    }
    /// Copies any batch or view of the same kind.
    Soa& operator=(const SoaRef<T, K>& other) {
        if (other.size() == this->n_) {
            this->copy_from(other);
        } else {
            Soa fresh(other);
            swap(fresh);
        }
        return *this;
    }

    /// Changes the size; the first min(size, n) elements are kept, new ones are zero
    /// points / identity frames.
    void resize(std::size_t n) {
        Soa bigger(n);
        const std::size_t keep = std::min(n, this->n_);
        for (std::size_t k = 0; k < K; ++k)
            if (keep > 0) std::memcpy(bigger.c_[k], this->c_[k], keep * sizeof(T));
        swap(bigger);
    }

    /// Elements per component array, including padding (an odd number of 64-byte lines).
    std::size_t stride() const { return stride_; }

    void swap(Soa& other) noexcept {
        std::swap(storage_, other.storage_);
        std::swap(stride_, other.stride_);
        std::swap(this->n_, other.n_);
        for (std::size_t k = 0; k < K; ++k) std::swap(this->c_[k], other.c_[k]);
    }

private:
    struct Free {
        void operator()(T* p) const { std::free(p); }
    };

    template <class E>
    Soa& assign_expr(const E& e) {
        if (e.size() == this->n_) {
            e.eval_into(*this);
        } else {  // new storage; the expression may read the old one, so swap only after
            Soa fresh(e.size());
            e.eval_into(fresh);
            swap(fresh);
        }
        return *this;
    }

    void allocate(std::size_t n) {
        constexpr std::size_t per_line = 64 / sizeof(T);
        if (n > std::size_t(-1) - per_line) throw std::bad_alloc();
        // An odd number of cache lines per array: with a multiple of 4 KiB (n = 1024, a
        // power of two, ...) every array would start at the same offset within a page,
        // the kernels' streams would share L1 sets and evict each other (2.2x slower
        // moving-frame composition in cache at n = 1024 floats).
        std::size_t lines = (n + per_line - 1) / per_line;
        if (lines % 2 == 0 && lines > 0) ++lines;
        const std::size_t stride = lines * per_line;
        if (stride > std::size_t(-1) / (K * sizeof(T))) throw std::bad_alloc();
        std::unique_ptr<T[], Free> mem;
        if (stride > 0) {
            mem.reset(static_cast<T*>(std::aligned_alloc(64, K * stride * sizeof(T))));
            if (!mem) throw std::bad_alloc();
        }
        storage_ = std::move(mem);
        stride_ = stride;
        this->n_ = n;
        for (std::size_t k = 0; k < K; ++k) {
            this->c_[k] = storage_.get() + k * stride;
            std::fill_n(this->c_[k], stride, detail::initial_component<T, K>(k));
        }
        if (stride == 0)
            for (std::size_t k = 0; k < K; ++k) this->c_[k] = nullptr;
    }

    std::unique_ptr<T[], Free> storage_;
    std::size_t stride_ = 0;
};

/// A batch over memory the user owns (zero copy). Assigning to a view writes into
/// that memory: `view = pts >> f` and `view = other` copy values, and the size must
/// match (std::invalid_argument otherwise).
template <class T, std::size_t K>
class SoaView : public SoaRef<T, K> {
public:
    /// K component arrays of n elements each.
    SoaView(const std::array<T*, K>& arrays, std::size_t n) {
        for (std::size_t k = 0; k < K; ++k) this->c_[k] = arrays[k];
        this->n_ = n;
    }
    /// The storage of a container (or another view).
    explicit SoaView(const SoaRef<T, K>& batch) : SoaView(to_array(batch.components()), batch.size()) {}

    SoaView(const SoaView&) = default;
    SoaView& operator=(const SoaView& other) { return assign(other); }
    SoaView& operator=(const SoaRef<T, K>& other) { return assign(other); }
    template <std::size_t KE>
    SoaView& operator=(const detail::Expr<T, KE>& e) {
        return assign_expr(e);
    }
    SoaView& operator=(const detail::RigidPointsExpr<T>& e) {
        static_assert(K == 3, "the result kind differs from the batch assigned to");
        return assign_expr(e);
    }

private:
    static std::array<T*, K> to_array(T* const* c) {
        std::array<T*, K> a;
        std::copy(c, c + K, a.begin());
        return a;
    }
    template <class E>
    SoaView& assign_expr(const E& e) {
        if (e.size() != this->n_) detail::throw_size_mismatch("assignment to a view", this->n_, e.size());
        e.eval_into(*this);
        return *this;
    }
    SoaView& assign(const SoaRef<T, K>& other) {
        if (other.size() != this->n_) detail::throw_size_mismatch("assignment to a view", this->n_, other.size());
        this->copy_from(other);
        return *this;
    }
};

/// Points p_i, one array per coordinate.
template <class T>
using Points = Soa<T, 3>;
/// Moving points {pos, vel, acc}_i.
template <class T>
using MovingPoints = Soa<T, 9>;
/// Frames {r, q}_i.
template <class T>
using FrameBatch = Soa<T, 7>;
/// Moving frames {r, q, ṙ, q̇, r̈, q̈}_i.
template <class T>
using MovingFrameBatch = Soa<T, 21>;

template <class T>
using PointsView = SoaView<T, 3>;
template <class T>
using MovingPointsView = SoaView<T, 9>;
template <class T>
using FrameBatchView = SoaView<T, 7>;
template <class T>
using MovingFrameBatchView = SoaView<T, 21>;

// ---- zero-copy views and array-of-structs import / export for points ----

/// x, y, z arrays of n points each.
template <class T>
PointsView<T> view_points(T* x, T* y, T* z, std::size_t n) {
    return PointsView<T>({x, y, z}, n);
}
/// An N×3 column-major Eigen matrix (each column one coordinate).
template <class T>
PointsView<T> view_points(Eigen::Matrix<T, Eigen::Dynamic, 3>& m) {
    const auto n = std::size_t(m.rows());
    return PointsView<T>({m.data(), m.data() + n, m.data() + 2 * n}, n);
}
/// A 3×N row-major array: data[0..n) = x, data[n..2n) = y, data[2n..3n) = z.
template <class T>
PointsView<T> view_points_rows(T* data, std::size_t n) {
    return PointsView<T>({data, data + n, data + 2 * n}, n);
}

/// Imports points from records `stride_bytes` apart whose first three T are x, y, z
/// (e.g. PCL's 16-byte PointXYZ: stride 16).
template <class T>
Points<T> import_strided(const T* first, std::size_t n, std::size_t stride_bytes) {
    Points<T> out(n);
    const auto* base = reinterpret_cast<const unsigned char*>(first);
    for (std::size_t i = 0; i < n; ++i) {
        T xyz[3];
        std::memcpy(xyz, base + i * stride_bytes, sizeof xyz);
        out.component(0)[i] = xyz[0], out.component(1)[i] = xyz[1], out.component(2)[i] = xyz[2];
    }
    return out;
}
/// Writes x, y, z into records `stride_bytes` apart, leaving their other bytes alone.
template <class T>
void export_strided(const SoaRef<T, 3>& pts, T* first, std::size_t stride_bytes) {
    auto* base = reinterpret_cast<unsigned char*>(first);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const T xyz[3] = {pts.component(0)[i], pts.component(1)[i], pts.component(2)[i]};
        std::memcpy(base + i * stride_bytes, xyz, sizeof xyz);
    }
}
/// From / to a 3×N Eigen matrix (one point per column, array-of-structs).
template <class T>
Points<T> import_matrix(const Eigen::Matrix<T, 3, Eigen::Dynamic>& m) {
    return import_strided(m.data(), std::size_t(m.cols()), 3 * sizeof(T));
}
template <class T>
Eigen::Matrix<T, 3, Eigen::Dynamic> export_matrix(const SoaRef<T, 3>& pts) {
    Eigen::Matrix<T, 3, Eigen::Dynamic> m(3, Eigen::Index(pts.size()));
    export_strided(pts, m.data(), 3 * sizeof(T));
    return m;
}

// ---- expressions ----

namespace detail {

/// The output arrays of an evaluation, for the aliasing rule: an output array may be
/// exactly the input array of the same component (each element of it is read before
/// it is written); any other overlap would read values already overwritten.
template <class T, std::size_t KO>
class OutputSpan {
public:
    OutputSpan(const SoaRef<T, KO>& out, std::size_t n) : out_(out), bytes_(n * sizeof(T)) {
        // Addresses as integers (pointers into different arrays do not compare). The
        // span of all output arrays first: an input outside it, the usual case, costs
        // two compares, not one per output array.
        lo_ = hi_ = addr(out.component(0));
        for (std::size_t k = 1; k < KO; ++k) {
            lo_ = std::min(lo_, addr(out.component(k)));
            hi_ = std::max(hi_, addr(out.component(k)));
        }
    }
    /// Whether input array `in`, read as component `component`, breaks the rule.
    bool overlaps(const T* in, std::size_t component) const {
        const std::uintptr_t a = addr(in);
        if (!(a < hi_ + bytes_ && lo_ < a + bytes_)) return false;
        for (std::size_t k = 0; k < KO; ++k) {
            if (k == component && in == out_.component(k)) continue;  // exactly its own array
            const std::uintptr_t o = addr(out_.component(k));
            if (a < o + bytes_ && o < a + bytes_) return true;
        }
        return false;
    }

private:
    static std::uintptr_t addr(const T* p) { return reinterpret_cast<std::uintptr_t>(p); }
    const SoaRef<T, KO>& out_;
    std::uintptr_t bytes_, lo_ = 0, hi_ = 0;
};

[[noreturn]] inline void throw_bad_aliasing() {
    throw std::invalid_argument(
        "tframe: the output batch overlaps an input other than exactly, component for component (as in pts >>= f); "
        "nothing was written");
}

/// {R row-major, t} of a pose: the argument of the point-transform kernel.
template <class T>
inline std::array<T, 12> rigid_transform(const Pose<T>& p) {
    const M3<T> R = rotmat(p.q);
    std::array<T, 12> rt;
    for (std::size_t a = 0; a < 3; ++a)
        for (std::size_t b = 0; b < 3; ++b) rt[3 * a + b] = R.m[a][b];
    rt[9] = p.r.x, rt[10] = p.r.y, rt[11] = p.r.z;
    return rt;
}
/// The same of a frame (its cached rotmat() is this very matrix).
template <class T>
inline std::array<T, 12> rigid_transform(const Frame<T>& f) {
    return rigid_transform(pose(f));
}

/// One operand of a chain: a batch (pointers to its arrays), or one frame broadcast
/// (its components stored here). Applied as >> (inverted: >> its inverse).
template <class T>
struct Step {
    union {
        const T* comp[21];  ///< a batch's arrays
        T value[21];        ///< a single frame's components (only the first 7 when !moving)
    };
    std::size_t n;  ///< batch size; 0 for a single frame
    bool single;
    bool moving;
    bool inverted;
};

template <class T>
inline Step<T> single_step(const Frame<T>& f) {
    Step<T> s;
    std::copy(f.pos().data(), f.pos().data() + 3, s.value + layout::pos);
    s.value[layout::rot] = f.rot().w(), s.value[layout::rot + 1] = f.rot().x();
    s.value[layout::rot + 2] = f.rot().y(), s.value[layout::rot + 3] = f.rot().z();
    s.n = 0;
    s.single = true;
    s.moving = false;
    s.inverted = false;
    return s;
}
template <class T>
inline Step<T> single_step(const MovingFrame<T>& f) {
    Step<T> s;
    T* v[21];
    for (std::size_t k = 0; k < 21; ++k) v[k] = &s.value[k];
    put(v, 0, f);
    s.n = 0;
    s.single = true;
    s.moving = true;
    s.inverted = false;
    return s;
}
template <class T, std::size_t K>
inline Step<T> batch_step(const SoaRef<T, K>& b) {
    static_assert(K == 7 || K == 21);
    Step<T> s;
    for (std::size_t k = 0; k < 21; ++k) s.comp[k] = k < K ? b.component(k) : nullptr;
    s.n = b.size();
    s.single = false;
    s.moving = K == 21;
    s.inverted = false;
    return s;
}

/// A lazy expression whose result is a K-component batch: K = 3 or 9 for points taken
/// through a chain of frames, 7 or 21 for a chain of frames. It holds pointers to its
/// operands' storage: assign it to a container or view (or call eval()) within the
/// statement, as with Eigen expressions; `auto e = pts >> f;` keeps the expression.
///
/// The chain is X_0 >> X_1 >> ... with X_k = inverted_k ? !s_k : s_k; for points, the
/// source goes first. Consecutive single frames are folded into one when appended, so
/// `pts >> f1 >> ... >> f8` makes one pass with one frame.
template <class T, std::size_t K>
class Expr {
public:
    static constexpr std::size_t kMaxSteps = kMaxOperands;
    static constexpr bool is_points = K == 3 || K == 9;
    static constexpr bool moving = K == 9 || K == 21;

    Expr() = default;
    Expr(const Expr& o) { copy(o); }
    Expr& operator=(const Expr&) = delete;

    /// A rigid frame expression seen as a moving one (rigid operands are frames at rest).
    template <std::size_t KO>
        requires(KO == 7 && K == 21)
    explicit Expr(const Expr<T, KO>& o) {
        copy(o);
    }

    /// Points source: a batch of points or moving points.
    template <std::size_t KS>
    static Expr from_points(const SoaRef<T, KS>& p) {
        static_assert(KS == K);
        Expr e;
        std::copy(p.components(), p.components() + KS, e.src_ptr_);
        std::fill(e.src_ptr_ + KS, e.src_ptr_ + 9, nullptr);
        e.n_ = p.size();
        e.sized_ = true;
        return e;
    }
    /// Points source (n points, arrays x, y, z) already taken through one rigid pose.
    static Expr from_points_through(const T* const* xyz, std::size_t n, const Pose<T>& pose)
        requires(K == 3)
    {
        Expr e;
        std::copy(xyz, xyz + 3, e.src_ptr_);
        std::fill(e.src_ptr_ + 3, e.src_ptr_ + 9, nullptr);
        e.n_ = n;
        e.sized_ = true;
        e.has_tail_ = true;
        e.tail_ = pose;
        return e;
    }
    /// Points source: one point, broadcast against the batches of the chain.
    static Expr from_point(const Vec3<T>& p) {
        Expr e;
        e.src_single_ = true;
        std::fill_n(e.src_value_, 9, T(0));
        std::copy(p.data(), p.data() + 3, e.src_value_);
        return e;
    }
    static Expr from_point(const MovingPoint<T>& p) {
        Expr e;
        e.src_single_ = true;
        std::copy(p.pos().data(), p.pos().data() + 3, e.src_value_);
        std::copy(p.vel().data(), p.vel().data() + 3, e.src_value_ + 3);
        std::copy(p.acc().data(), p.acc().data() + 3, e.src_value_ + 6);
        return e;
    }

    std::size_t size() const { return n_; }

    /// The result in a new container.
    Soa<T, K> eval() const { return Soa<T, K>(*this); }

    /// Appends x (a frame, a batch or a frame expression) as `>> x`, or as `>> !x`
    /// (that is, `<< x`) when inverted. `op` names the operator in error messages.
    template <class X>
    TFRAME_DETAIL_FORCE_INLINE void append(const X& x, bool inverted, const char* op) {  // (inlined: see tail_)
        if constexpr (std::is_same_v<X, Frame<T>>) {
            push_rigid(pose(x), lanes(x.rotmat()), inverted);  // the common `pts >> f1 >> f2 ...`
        } else if constexpr (std::is_same_v<X, MovingFrame<T>>) {
            push_moving(x, inverted, op);
        } else if constexpr (std::is_base_of_v<SoaRef<T, 7>, X>) {
            push(batch_step(static_cast<const SoaRef<T, 7>&>(x)), inverted, op);
        } else if constexpr (std::is_base_of_v<SoaRef<T, 21>, X>) {
            push(batch_step(static_cast<const SoaRef<T, 21>&>(x)), inverted, op);
        } else {  // a frame expression; >> !(X0 >> X1) is >> !X1 >> !X0
            static_assert(!X::is_points, "a points expression cannot be applied to points");
            if constexpr (std::is_same_v<X, Expr>)
                if (&x == this) {  // std::move(e) >> e: read a copy, not the steps being written
                    const Expr self(x);
                    return append(self, inverted, op);
                }
            if (!inverted) {
                for (std::size_t k = 0; k < x.count_; ++k) push(x.steps_[k], false, op);
                if (x.has_tail_) push(x.tail_step(), false, op);
            } else {
                if (x.has_tail_) push(x.tail_step(), true, op);
                for (std::size_t k = x.count_; k-- > 0;) push(x.steps_[k], true, op);
            }
        }
    }

    /// Writes the result into out, which must have size() elements.
    template <std::size_t KO>
    void eval_into(SoaRef<T, KO>& out) const {
        static_assert(KO == K, "the result kind differs from the batch assigned to");
        if (out.size() != n_) throw_size_mismatch("evaluation into a batch", out.size(), n_);
        check_aliasing(out);
        if (n_ == 0) return;
        T* const* o = out.components();
        Operand<T> ops[kMaxSteps];
        for (std::size_t k = 0; k < count_; ++k) ops[k] = operand(steps_[k]);
        const Step<T> tail = tail_step();  // (ops[count_] points into it)
        if (has_tail_) ops[count_] = operand(tail);
        const std::size_t count = count_ + (has_tail_ ? 1 : 0);
        if constexpr (is_points) {
            Operand<T> src{};
            for (std::size_t k = 0; k < 9; ++k) src.comp[k] = src_single_ ? &src_value_[k] : src_ptr_[k];
            src.broadcast = src_single_;
            if constexpr (K == 3)
                run_chain_points(src, ops, count, o, n_);
            else
                run_chain_moving_points(src, ops, count, o, n_);
        } else if constexpr (K == 7) {
            run_chain_frames(ops, count, o, n_);
        } else {
            run_chain_moving_frames(ops, count, o, n_);
        }
    }

private:
    template <class, std::size_t>
    friend class Expr;

    template <std::size_t KO>
    void copy(const Expr<T, KO>& o) {
        if constexpr (is_points) {
            if (o.src_single_)
                std::copy(o.src_value_, o.src_value_ + 9, src_value_);
            else
                std::copy(o.src_ptr_, o.src_ptr_ + 9, src_ptr_);
        }
        src_single_ = o.src_single_;
        std::copy(o.steps_, o.steps_ + o.count_, steps_);
        count_ = o.count_;
        has_tail_ = o.has_tail_;
        tail_ = o.tail_;
        n_ = o.n_;
        sized_ = o.sized_;
    }

    static std::array<const T*, 21> value_ptrs(const Step<T>& s) {
        std::array<const T*, 21> v;
        for (std::size_t k = 0; k < 21; ++k) v[k] = &s.value[k];
        return v;
    }

    /// A single rigid frame as a step.
    static Step<T> rigid_step(const Pose<T>& p, bool inverted) {
        Step<T> s;
        set_pose(s, p);
        s.n = 0;
        s.single = true;
        s.moving = false;
        s.inverted = inverted;
        return s;
    }
    /// The tail as a step of its own.
    Step<T> tail_step() const { return rigid_step(tail_, false); }

    [[noreturn]] static void throw_too_many() {
        throw std::length_error("tframe: a batch expression holds at most " + std::to_string(kMaxSteps) +
                                " operands; evaluate part of the chain into a batch first");
    }

    static Operand<T> operand(const Step<T>& s) {
        Operand<T> op;
        const std::size_t valid = s.moving ? 21 : 7;  // a rigid step holds no motion
        for (std::size_t k = 0; k < 21; ++k) op.comp[k] = k >= valid ? nullptr : s.single ? &s.value[k] : s.comp[k];
        op.broadcast = s.single;
        op.moving = s.moving;
        op.inverted = s.inverted;
        return op;
    }

    /// The pose a single step holds (its inversion not applied).
    static Pose<T> pose_of(const Step<T>& s) {
        const T* v = s.value;
        return {{v[0], v[1], v[2]}, {v[3], v[4], v[5], v[6]}};
    }
    static void set_pose(Step<T>& s, const Pose<T>& p) {
        T* v = s.value;
        v[0] = p.r.x, v[1] = p.r.y, v[2] = p.r.z;
        v[3] = p.q.w, v[4] = p.q.x, v[5] = p.q.y, v[6] = p.q.z;
    }
    /// The frame a single step stands for, its inversion applied.
    static MovingFrame<T> single_value(const Step<T>& s) {
        const auto v = value_ptrs(s);
        const MovingFrame<T> f = s.moving ? get<T, 21>(v.data(), 0) : MovingFrame<T>(get<T, 7>(v.data(), 0));
        return s.inverted ? !f : f;
    }

    /// Appends one rigid frame f (R its rotation matrix) as >> f, or >> !f when inverted.
    /// Every rigid single frame comes here: it folds into the tail, or, when the last
    /// step is a single (moving) frame and there is no tail, into that frame.
    TFRAME_DETAIL_FORCE_INLINE void push_rigid(const Pose<T>& f, const M3<T>& R, bool inverted) {
        if (has_tail_) {
            tail_ = inverted ? relative(tail_, f, R) : compose(tail_, f, R);
        } else {
            start_tail(f, R, inverted);
        }
    }
    /// push_rigid without a tail (kept out of the inlined path).
    void start_tail(const Pose<T>& f, const M3<T>& R, bool inverted) {
        if (count_ > 0 && steps_[count_ - 1].single) return fold_into_last(rigid_step(f, inverted));
        if (count_ == kMaxSteps) throw_too_many();
        tail_ = inverted ? detail::invert(f, R) : f;
        has_tail_ = true;
    }

    /// The last step (a single frame) becomes last >> s, s a single frame; a single
    /// frame's inverse is taken here, so stored singles are never inverted.
    void fold_into_last(const Step<T>& s) {
        const MovingFrame<T> f = single_value(steps_[--count_]) >> single_value(s);
        store(single_step(f));
    }

    void push_moving(const MovingFrame<T>& f, bool invert, const char* op) { push(single_step(f), invert, op); }

    void push(const Step<T>& step, bool invert, const char* op) {
        if (step.single && !step.moving) {  // from a frame expression: the same path as `>> f`
            const Pose<T> f = pose_of(step);
            return push_rigid(f, rotmat(f.q), invert != step.inverted);
        }
        if (has_tail_) {  // the rigid tail becomes a step; a single frame folds into it below
            has_tail_ = false;
            store(tail_step());
        }
        if (!invert && !step.single) {  // the common cases first: no copy beyond the one into steps_
            if (sized_ && step.n != n_) throw_size_mismatch(op, n_, step.n);
            n_ = step.n;
            sized_ = true;
            return store(step);
        }
        if (!invert && step.single && (count_ == 0 || !steps_[count_ - 1].single)) return store(step);
        Step<T> s = step;
        if (invert) s.inverted = !s.inverted;
        if (s.single) {  // a moving frame: combined once with the previous single frame, not per element
            if (count_ > 0 && steps_[count_ - 1].single) return fold_into_last(s);
            if (s.inverted) s = single_step(single_value(s));
        } else {
            if (sized_ && s.n != n_) throw_size_mismatch(op, n_, s.n);
            n_ = s.n;
            sized_ = true;
        }
        store(s);
    }

    void store(const Step<T>& s) {
        if (count_ == kMaxSteps) throw_too_many();
        steps_[count_++] = s;
    }

    template <std::size_t KO>
    void check_aliasing(const SoaRef<T, KO>& out) const {
        const OutputSpan<T, KO> span(out, n_);
        bool bad = false;
        if constexpr (is_points)
            if (!src_single_)
                for (std::size_t k = 0; k < K; ++k) bad = bad || span.overlaps(src_ptr_[k], k);
        for (std::size_t s = 0; s < count_; ++s)
            if (!steps_[s].single)
                for (std::size_t k = 0; k < (steps_[s].moving ? 21u : 7u); ++k)
                    bad = bad || span.overlaps(steps_[s].comp[k], k);
        if (bad) throw_bad_aliasing();
    }

    const T* src_ptr_[9];  // set by from_points (read only then)
    T src_value_[9];       // set by from_point (read only then)
    bool src_single_ = false;
    Step<T> steps_[kMaxSteps];
    std::size_t count_ = 0;
    // A trailing run of rigid single frames, folded into one as they are appended. It
    // is kept apart from steps_ so that the next `>> f` reads back a few registers' worth
    // of values, not the last of the steps just copied (a memmove's stores do not
    // forward to such loads: a stall of tens of cycles per operator).
    bool has_tail_ = false;
    Pose<T> tail_{};
    std::size_t n_ = 0;
    bool sized_ = false;
};

/// `pts >> f`, `pts << f` for a batch of points and one frame (rigid, or moving: points
/// carry positions only), and the chains of single frames that continue it
/// (`pts >> f1 >> ... >> f8`): the points' arrays and the one pose the frames fold into
/// as they are appended. It is kept apart from Expr because it is small (three
/// pointers, a size, a pose): returned by value from each (inlined) operator, it stays
/// in registers, where an Expr is copied through memory.
/// The fold of 7 frames cost 0.7-0.9 of a pass over 1000 float points as an Expr,
/// 0.22-0.36 as this (bench/: pair/chain8_of_one). Anything else appended (a batch, an
/// expression) continues the chain as an Expr.
template <class T>
class RigidPointsExpr {
public:
    static constexpr bool is_points = true;

    /// pts >> f, or pts << f when inverted.
    TFRAME_DETAIL_FORCE_INLINE static RigidPointsExpr start(const SoaRef<T, 3>& pts, const Frame<T>& f, bool inverted) {
        const T* xyz[3] = {pts.component(0), pts.component(1), pts.component(2)};
        return {xyz, pts.size(), inverted ? invert(pose(f), lanes(f.rotmat())) : pose(f)};
    }
    /// This chain continued by >> f, or by << f when inverted.
    TFRAME_DETAIL_FORCE_INLINE RigidPointsExpr then(const Frame<T>& f, bool inverted) const {
        const M3<T> R = lanes(f.rotmat());
        return {src_, n_, inverted ? relative(pose_, pose(f), R) : compose(pose_, pose(f), R)};
    }

    std::size_t size() const { return n_; }
    /// The result in a new container.
    Soa<T, 3> eval() const { return Soa<T, 3>(*this); }
    /// Writes the result into out, which must have size() elements (the checks of
    /// Expr::eval_into, without building one).
    template <std::size_t KO>
    void eval_into(SoaRef<T, KO>& out) const {
        static_assert(KO == 3, "the result kind differs from the batch assigned to");
        if (out.size() != n_) throw_size_mismatch("evaluation into a batch", out.size(), n_);
        const OutputSpan<T, 3> span(out, n_);
        for (std::size_t k = 0; k < 3; ++k)
            if (span.overlaps(src_[k], k)) throw_bad_aliasing();
        if (n_ > 0) run_transform_points(rigid_transform(pose_).data(), src_, out.components(), n_);
    }
    /// The same chain as a general expression (to append batches or moving frames to).
    Expr<T, 3> expr() const { return Expr<T, 3>::from_points_through(src_, n_, pose_); }

private:
    TFRAME_DETAIL_FORCE_INLINE RigidPointsExpr(const T* const* xyz, std::size_t n, const Pose<T>& p)
        : src_{xyz[0], xyz[1], xyz[2]}, n_(n), pose_(p) {}

    const T* src_[3];
    std::size_t n_;
    Pose<T> pose_;
};

// ---- operand classification for the operators ----

template <class X>
struct ScalarOf {
    using type = typename SingleKind<X>::scalar;
};
template <class X>
    requires(BatchKind<X>::k != 0)
struct ScalarOf<X> {
    using type = typename BatchKind<X>::scalar;
};

template <class X>
concept FrameSide = kind_of<X> == 7 || kind_of<X> == 21;
template <class X>
concept PointSide = kind_of<X> == 3 || kind_of<X> == 9;

/// Operands of a batch operator: at least one batch, the same scalar type.
template <class A, class B>
concept BatchPair = (is_batch<A> || is_batch<B>) && std::is_same_v<typename ScalarOf<A>::type, typename ScalarOf<B>::type>;

template <class P, class T>
inline Expr<T, kind_of<P>> points_source(const P& p) {
    constexpr std::size_t K = kind_of<P>;
    if constexpr (std::is_same_v<P, RigidPointsExpr<T>>) return p.expr();
    else if constexpr (BatchKind<P>::expr) return p;
    else if constexpr (is_batch<P>) return Expr<T, K>::from_points(static_cast<const SoaRef<T, K>&>(p));
    else return Expr<T, K>::from_point(p);
}

/// Points (positions only) and one frame: a RigidPointsExpr (started, or continued). A
/// moving frame moves positions as its pose does (p >> χ = p >> χ.frame(), as for one
/// point), so it folds in too.
template <class P, class F>
concept RigidPointsStep = (std::is_same_v<F, Frame<typename ScalarOf<P>::type>> ||
                           std::is_same_v<F, MovingFrame<typename ScalarOf<P>::type>>) &&
                          (std::is_same_v<P, RigidPointsExpr<typename ScalarOf<P>::type>> ||
                           (kind_of<P> == 3 && is_batch<P> && !BatchKind<P>::expr));

template <class P, class F>
TFRAME_DETAIL_FORCE_INLINE RigidPointsExpr<typename ScalarOf<P>::type> rigid_points(const P& p, const F& f, bool inverted) {
    using T = typename ScalarOf<P>::type;
    const Frame<T>& pose_of_f = [&]() -> const Frame<T>& {
        if constexpr (std::is_same_v<F, MovingFrame<T>>) return f.frame();
        else return f;
    }();
    if constexpr (std::is_same_v<P, RigidPointsExpr<T>>) return p.then(pose_of_f, inverted);
    else return RigidPointsExpr<T>::start(p, pose_of_f, inverted);
}

/// p >> f, or p << f when inverted (`op` names the operator in error messages).
template <class P, class F>
TFRAME_DETAIL_FORCE_INLINE auto points_through(const P& p, const F& f, bool inverted, const char* op) {
    if constexpr (RigidPointsStep<P, F>) {
        return rigid_points(p, f, inverted);
    } else {
        auto e = points_source<P, typename ScalarOf<P>::type>(p);
        e.append(f, inverted, op);
        return e;
    }
}

template <class A, class B, class T = typename ScalarOf<A>::type>
inline auto frames_chain(const A& a, bool invert_a, const B* b, bool invert_b, const char* op) {
    constexpr bool moving = kind_of<A> == 21 || kind_of<B> == 21;  // B = A for !a
    Expr<T, moving ? 21 : 7> e;
    e.append(a, invert_a, op);
    if (b != nullptr) e.append(*b, invert_b, op);
    return e;
}

}  // namespace detail

// ---- the operators ----
//
// Points:  pts >> f, pts << f for f a Frame, MovingFrame, FrameBatch, MovingFrameBatch or
//          frame expression (position only for Points; full kinematics for MovingPoints);
//          a single Vec3 / MovingPoint against a batch of frames broadcasts.
// Frames:  a >> b, a << b, !a with at least one batch; the result is moving when either
//          side is.

template <class P, class F>
    requires detail::PointSide<P> && detail::FrameSide<F> && detail::BatchPair<P, F>
TFRAME_DETAIL_FORCE_INLINE auto operator>>(const P& p, const F& f) {  // (inlined: see RigidPointsExpr)
    return detail::points_through(p, f, false, ">>");
}

template <class P, class F>
    requires detail::PointSide<P> && detail::FrameSide<F> && detail::BatchPair<P, F>
TFRAME_DETAIL_FORCE_INLINE auto operator<<(const P& p, const F& f) {  // (inlined: see RigidPointsExpr)
    return detail::points_through(p, f, true, "<<");
}

// A temporary expression is extended in place (`pts >> f1 >> f2`, `a >> b >> f`) rather
// than re-pushed step by step into a new one, whenever the result is of the same kind:
// always for points, and for frames unless a rigid chain meets a moving operand. (The
// result is then returned by value, a copy of its used steps.)
namespace detail {
template <class T, std::size_t K, class F>
concept ExtendsInPlace = FrameSide<F> && BatchPair<Expr<T, K>, F> && (K != 7 || kind_of<F> == 7);
}  // namespace detail

template <class T, std::size_t K, class F>
    requires detail::ExtendsInPlace<T, K, F>
detail::Expr<T, K> operator>>(detail::Expr<T, K>&& e, const F& f) {
    e.append(f, false, ">>");
    return std::move(e);
}
template <class T, std::size_t K, class F>
    requires detail::ExtendsInPlace<T, K, F>
detail::Expr<T, K> operator<<(detail::Expr<T, K>&& e, const F& f) {
    e.append(f, true, "<<");
    return std::move(e);
}

template <class A, class B>
    requires detail::FrameSide<A> && detail::FrameSide<B> && detail::BatchPair<A, B>
auto operator>>(const A& a, const B& b) {
    return detail::frames_chain(a, false, &b, false, ">>");
}

template <class A, class B>
    requires detail::FrameSide<A> && detail::FrameSide<B> && detail::BatchPair<A, B>
auto operator<<(const A& a, const B& b) {
    return detail::frames_chain(a, false, &b, true, "<<");
}

template <class A>
    requires detail::FrameSide<A> && detail::is_batch<A>
auto operator!(const A& a) {
    return detail::frames_chain<A, A>(a, true, nullptr, false, "!");
}

/// In place: x = x >> f, writing into x's storage (x and f may share storage exactly).
template <class T, std::size_t K, class F>
    requires(detail::kind_of<F> != 0)
SoaRef<T, K>& operator>>=(SoaRef<T, K>& x, const F& f) {
    (x >> f).eval_into(x);
    return x;
}
template <class T, std::size_t K, class F>
    requires(detail::kind_of<F> != 0)
SoaRef<T, K>& operator<<=(SoaRef<T, K>& x, const F& f) {
    (x << f).eval_into(x);
    return x;
}

// ---- outer products ----

/// Every frame applied to every point, frame-major: out[m·N + i] = points[i] >> frames[m]
/// (e.g. a trajectory of M poses × a cloud of N points). out must have M·N elements.
template <class T, std::size_t KF>
    requires(KF == 7 || KF == 21)
void outer(const SoaRef<T, KF>& frames, const SoaRef<T, 3>& points, SoaRef<T, 3>& out) {
    const std::size_t m = frames.size(), n = points.size();
    if (n != 0 && m > std::size_t(-1) / n) throw std::length_error("tframe::outer: M·N overflows");
    if (out.size() != m * n) detail::throw_size_mismatch("tframe::outer output (M·N)", out.size(), m * n);
    for (std::size_t k = 0; k < 3; ++k) {
        const T* o = out.component(k);
        for (std::size_t c = 0; c < 3; ++c) {
            const T* in = points.component(c);
            if (n > 0 && m > 0 && in < o + m * n && o < in + n)
                throw std::invalid_argument("tframe::outer: the output overlaps the input points");
        }
    }
    std::vector<T> rt(12 * m);
    for (std::size_t f = 0; f < m; ++f) {
        const auto one = detail::rigid_transform(detail::get<T, 7>(frames.components(), f));
        std::copy(one.begin(), one.end(), rt.begin() + std::ptrdiff_t(12 * f));
    }
    detail::run_outer_points(rt.data(), m, points.components(), n, out.components());
}

template <class T, std::size_t KF>
    requires(KF == 7 || KF == 21)
Points<T> outer(const SoaRef<T, KF>& frames, const SoaRef<T, 3>& points) {
    const std::size_t m = frames.size(), n = points.size();
    if (n != 0 && m > std::size_t(-1) / n) throw std::length_error("tframe::outer: M·N overflows");
    Points<T> out(m * n);
    outer(frames, points, out);
    return out;
}

// ---- comparing batches ----

/// The index of the first element where a and b are not approx_equal (tframe/approx.hpp:
/// each component within tol · max(1, |a|, |b|), q and −q the same rotation); the
/// smaller size when the sizes differ; nullopt when every element matches.
template <class T, std::size_t K>
std::optional<std::size_t> first_mismatch(const SoaRef<T, K>& a, const SoaRef<T, K>& b,
                                          std::type_identity_t<T> tol = default_tolerance<T>()) {
    const std::size_t n = std::min(a.size(), b.size());
    for (std::size_t i = 0; i < n; ++i)
        if (!approx_equal(a.get(i), b.get(i), tol)) return i;
    if (a.size() != b.size()) return n;
    return std::nullopt;
}

/// Element-wise approx_equal of two batches of one kind: false when the sizes differ.
template <class T, std::size_t K>
bool approx_equal(const SoaRef<T, K>& a, const SoaRef<T, K>& b, std::type_identity_t<T> tol = default_tolerance<T>()) {
    return !first_mismatch(a, b, tol).has_value();
}

}  // namespace tframe
