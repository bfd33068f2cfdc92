// tframe/batch/containers.hpp - the structure-of-arrays batches: SoaRef (what every
// operator takes), Soa (a container owning its arrays) and SoaView (a view over memory
// the user owns, writable or read-only), with the names Points, MovingPoints,
// FrameBatch, MovingFrameBatch and their views.
//
// Const-correctness: a const batch, and a read-only view SoaView<const T, K> (e.g.
// PointsView<const float>), hand out only const pointers, cannot be written, and serve
// as operands wherever a batch is read.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tframe/batch/elements.hpp"
#include "tframe/batch/output_span.hpp"
#include "tframe/detail/kinds.hpp"

namespace tframe {

namespace detail {
/// E is an expression whose result is a batch of K components of scalar T.
template <class E, class T, std::size_t K>
concept ExpressionOf = BatchExpression<E> && BatchKind<E>::k == K && std::is_same_v<typename BatchKind<E>::scalar, T>;
/// U is T or const T: a batch of either is read as a batch of T.
template <class U, class T>
concept ReadableAs = std::is_same_v<std::remove_const_t<U>, T>;
}  // namespace detail

/// The common part of a batch container and a view: K component arrays of size() each.
/// The operators take this type, so a container and a view over user memory are
/// interchangeable wherever a batch is expected. T is float or double, or const float /
/// const double for a read-only view.
template <class T, std::size_t K>
class SoaRef {
public:
    using Scalar = std::remove_const_t<T>;
    static_assert(std::is_same_v<Scalar, float> || std::is_same_v<Scalar, double>,
                  "tframe batches hold float or double");
    using Element = typename detail::ElementOf<Scalar, K>::type;
    static constexpr std::size_t component_count = K;
    static constexpr Kind kind = detail::kind_with<K>;
    /// Whether this is a read-only view (no writes compile through it).
    static constexpr bool read_only = std::is_const_v<T>;

    std::size_t size() const { return n_; }
    bool empty() const { return n_ == 0; }

    /// Element i as its scalar type. Throws std::out_of_range when i >= size().
    Element get(std::size_t i) const {
        check_index(i);
        return detail::get<Scalar, K>(components(), i);
    }
    /// Writes element i. Throws std::out_of_range when i >= size().
    void set(std::size_t i, const Element& value)
        requires(!read_only)
    {
        check_index(i);
        detail::put(c_, i, value);
    }
    /// Component array k (for K = 3: x, y, z; see detail/batch_kernels.hpp for the
    /// rest): writable through a writable batch, const through a const one.
    T* component(std::size_t k) { return c_[k]; }
    const Scalar* component(std::size_t k) const { return c_[k]; }
    T* const* components() { return c_; }
    const Scalar* const* components() const { return c_; }
    /// The addresses its arrays occupy (batch/output_span.hpp): what the aliasing rule
    /// compares first. Kept with the arrays: set wherever they are.
    const detail::Extent& extent() const { return extent_; }

    /// Every element, as scalar values.
    std::vector<Element> to_vector() const {
        std::vector<Element> out;
        out.reserve(n_);
        for (std::size_t i = 0; i < n_; ++i) out.push_back(detail::get<Scalar, K>(components(), i));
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
    /// Element-wise copy of src (same size) into this batch's arrays, under the aliasing
    /// rule of batch/output_span.hpp.
    template <class U>
        requires(!read_only && detail::ReadableAs<U, Scalar>)
    void copy_from(const SoaRef<U, K>& src) {
        if (n_ == 0) return;
        if (detail::OutputSpan<Scalar, K>(c_, n_, extent_).overlaps(src.components(), K, src.extent()))
            detail::throw_bad_aliasing("a copy's destination");
        for (std::size_t k = 0; k < K; ++k)
            if (c_[k] != src.component(k)) std::memcpy(c_[k], src.component(k), n_ * sizeof(T));
    }

    /// Points the batch at K arrays of n elements each.
    void set_arrays(T* const* arrays, std::size_t n) {
        std::copy(arrays, arrays + K, c_);
        n_ = n;
        extent_ = detail::extent_of(c_, K, n_);
    }

    T* c_[K] = {};
    std::size_t n_ = 0;
    detail::Extent extent_{0, 0, true};
};

/// A batch that owns its storage: one 64-byte-aligned array per component, each padded
/// to an odd number of 64-byte lines (so that no two arrays are a multiple of 4 KiB
/// apart). A new batch holds zero points / identity frames at rest.
template <class T, std::size_t K>
class Soa : public SoaRef<T, K> {
    using Base = SoaRef<T, K>;
    static_assert(!std::is_const_v<T>, "a container owns writable storage: Soa<T, K> with T float or double");

public:
    using typename Base::Element;

    Soa() = default;
    explicit Soa(std::size_t n) { allocate(n); }
    explicit Soa(const std::vector<Element>& values) : Soa(values.size()) {
        for (std::size_t i = 0; i < values.size(); ++i) detail::put(this->c_, i, values[i]);
    }
    /// A copy of any batch or view (writable or read-only) of the same kind.
    template <class U>
        requires detail::ReadableAs<U, T>
    explicit Soa(const SoaRef<U, K>& other) : Soa(other.size()) {
        this->copy_from(other);
    }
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
    template <class E>
        requires detail::ExpressionOf<E, T, K>
    Soa(const E& e) : Soa(e.size()) {  // NOLINT: implicit, like a value
        e.eval_into(*this);
    }
    template <class E>
        requires detail::ExpressionOf<E, T, K>
    Soa& operator=(const E& e) {
        if (e.size() == this->n_) {
            e.eval_into(*this);
        } else {  // new storage; the expression may read the old one, so swap only after
            Soa fresh(e.size());
            e.eval_into(fresh);
            swap(fresh);
        }
        return *this;
    }
    /// Copies any batch or view of the same kind.
    template <class U>
        requires detail::ReadableAs<U, T>
    Soa& operator=(const SoaRef<U, K>& other) {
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
        std::swap(this->extent_, other.extent_);
        for (std::size_t k = 0; k < K; ++k) std::swap(this->c_[k], other.c_[k]);
    }

private:
    struct Free {
        void operator()(T* p) const { std::free(p); }
    };

    void allocate(std::size_t n) {
        constexpr std::size_t per_line = 64 / sizeof(T);
        if (n > std::size_t(-1) - per_line) throw std::bad_alloc();
        // An odd number of cache lines per array: with a multiple of 4 KiB (n = 1024, a
        // power of two, ...) every array would start at the same offset within a page,
        // the kernels' streams would share L1 sets and evict each other
        // (docs/performance.md, "What moved the numbers").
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
        T* arrays[K];
        for (std::size_t k = 0; k < K; ++k) {
            arrays[k] = stride == 0 ? nullptr : storage_.get() + k * stride;
            std::fill_n(arrays[k], stride, detail::initial_component<T, K>(k));
        }
        this->set_arrays(arrays, n);
    }

    std::unique_ptr<T[], Free> storage_;
    std::size_t stride_ = 0;
};

/// A batch over memory the user owns (zero copy). Assigning to a writable view writes
/// into that memory: `view = pts >> f` and `view = other` copy values, and the size must
/// match (std::invalid_argument otherwise). A read-only view (T = const float or const
/// double) is read like any batch and cannot be written: it is what a const container
/// or read-only memory (a read-only numpy array) gives.
template <class T, std::size_t K>
class SoaView : public SoaRef<T, K> {
    using Scalar = std::remove_const_t<T>;

public:
    using SoaRef<T, K>::read_only;

    /// K component arrays of n elements each.
    SoaView(const std::array<T*, K>& arrays, std::size_t n) { this->set_arrays(arrays.data(), n); }
    /// The storage of a writable container or view.
    explicit SoaView(SoaRef<Scalar, K>& batch) : SoaView(to_array(batch.components()), batch.size()) {}
    /// The storage of any batch, read only.
    template <class U>
        requires(read_only && detail::ReadableAs<U, Scalar>)
    explicit SoaView(const SoaRef<U, K>& batch) : SoaView(to_array(batch.components()), batch.size()) {}
    /// A writable view seen as a read-only one.
    SoaView(const SoaView<Scalar, K>& v)  // NOLINT: implicit, like T* to const T*
        requires read_only
        : SoaView(to_array(v.components()), v.size()) {}

    SoaView(const SoaView&) = default;
    SoaView& operator=(const SoaView& other)
        requires(!read_only)
    {
        return assign(other);
    }
    SoaView& operator=(const SoaView&)
        requires read_only
    = delete;
    template <class U>
        requires(!read_only && detail::ReadableAs<U, Scalar>)
    SoaView& operator=(const SoaRef<U, K>& other) {
        return assign(other);
    }
    template <class E>
        requires(!read_only && BatchExpression<E>)
    SoaView& operator=(const E& e) {
        static_assert(detail::BatchKind<E>::k == K, "the result kind differs from the batch assigned to");
        if (e.size() != this->n_) detail::throw_size_mismatch("assignment to a view", this->n_, e.size());
        e.eval_into(*this);
        return *this;
    }
    /// A read-only view is not written: every assignment to it is deleted.
    template <class X>
        requires read_only
    SoaView& operator=(const X&) = delete;

private:
    template <class P>
    static std::array<T*, K> to_array(P const* c) {
        std::array<T*, K> a;
        std::copy(c, c + K, a.begin());
        return a;
    }
    template <class U>
    SoaView& assign(const SoaRef<U, K>& other) {
        if (other.size() != this->n_) detail::throw_size_mismatch("assignment to a view", this->n_, other.size());
        this->copy_from(other);
        return *this;
    }
};

/// Points p_i, one array per coordinate.
template <class T>
using Points = Soa<T, components(Kind::point)>;
/// Moving points {pos, vel, acc}_i.
template <class T>
using MovingPoints = Soa<T, components(Kind::moving_point)>;
/// Frames {r, q}_i.
template <class T>
using FrameBatch = Soa<T, components(Kind::frame)>;
/// Moving frames {r, q, ṙ, q̇, r̈, q̈}_i.
template <class T>
using MovingFrameBatch = Soa<T, components(Kind::moving_frame)>;

/// Views over user memory; `PointsView<const T>` (and the others with const T) are
/// read-only.
template <class T>
using PointsView = SoaView<T, components(Kind::point)>;
template <class T>
using MovingPointsView = SoaView<T, components(Kind::moving_point)>;
template <class T>
using FrameBatchView = SoaView<T, components(Kind::frame)>;
template <class T>
using MovingFrameBatchView = SoaView<T, components(Kind::moving_frame)>;

}  // namespace tframe
