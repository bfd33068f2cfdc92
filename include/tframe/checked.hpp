// tframe/checked.hpp - kinematic consistency (paper §5): frames whose subscripts are
// checked to chain, at run time (Named) or at compile time (Typed).
//
// The rules, for χ_{child,(parent)}:
//   χ_{c,(a)} = χ_{c,(b)} >> χ_{b,(a)}     the inner subscripts must match
//   !χ_{a,(b)} = χ_{b,(a)}                 the subscripts swap
//   χ_{a,(b)} = χ_{a,(c)} << χ_{b,(c)}     both frames share the parent c
//   p_b = p_a >> χ_{a,(b)},  p_a = p_b << χ_{a,(b)}   points carry the frame they are in
//
//   Named f21(frame21, "tool", "flange"), f10(frame10, "flange", "world");
//   auto f20 = f21 >> f10;                 // χ_{tool,(world)}
//   f10 >> f21;                            // throws tframe::FrameMismatch:
//   // cannot compose χ_{flange,(world)} >> χ_{tool,(flange)}: 'world' is not 'tool'
//
//   TFRAME_FRAME_TAG(Tool); TFRAME_FRAME_TAG(Flange); TFRAME_FRAME_TAG(World);
//   Typed<Frame<double>, Tool, Flange> g21(frame21);
//   Typed<Frame<double>, Flange, World> g10(frame10);
//   auto g20 = g21 >> g10;                 // Typed<Frame<double>, Tool, World>
//   g10 >> g21;                            // does not compile (static_assert)
//
// Both wrap batches too (Named<Points<float>>, Typed<MovingFrameBatch<double>, …>): this
// header classifies them without the batch engine; include tframe/batch.hpp to use them.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include "tframe/detail/kinds.hpp"
#include "tframe/error.hpp"
#include "tframe/frame.hpp"
#include "tframe/moving_frame.hpp"
#include "tframe/moving_point.hpp"

namespace tframe {

// =================================================================================
// Run-time checking
// =================================================================================

// FrameMismatch (tframe/error.hpp) is thrown when subscripts do not chain (the default
// policy). The message names the frames, e.g. "tframe: cannot compose χ_{tool,(flange)} >>
// χ_{belt,(world)}: 'flange' is not 'belt'".

/// What a mismatch does: throw FrameMismatch (default); print the message and abort
/// (an assert that also fires in release builds); or print a warning to stderr and
/// continue as if the subscripts had matched.
enum class MismatchPolicy { throw_exception, abort, warn };

namespace detail {

/// One interned name: its text and the number of FrameName handles that hold it.
struct NameNode {
    std::string text;
    std::atomic<std::size_t> refs{0};
};

/// Frame names, interned and reference-counted: one node per distinct name in use, so
/// two names are equal exactly when their nodes are (a check is one pointer compare),
/// and a name is freed when the last Named using it is gone (memory is bounded by the
/// names alive, not by every name ever used). Thread-safe: the table is guarded by a
/// mutex, taken to intern a name and to drop its last handle; copying a handle is one
/// atomic increment.
class FrameNames {
public:
    /// Never destroyed, so Named objects with static storage may outlive main.
    static FrameNames& instance() {
        static FrameNames* names = new FrameNames;
        return *names;
    }
    /// The node of `name`, with one more reference.
    NameNode* acquire(std::string_view name) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (auto it = nodes_.find(name); it != nodes_.end()) {
            it->second->refs.fetch_add(1, std::memory_order_relaxed);
            return it->second.get();
        }
        auto node = std::make_unique<NameNode>();
        node->text.assign(name.data(), name.size());
        node->refs.store(1, std::memory_order_relaxed);
        NameNode* raw = node.get();
        nodes_.emplace(std::string_view(raw->text), std::move(node));
        return raw;
    }
    /// Drops one reference; the last one removes the name. Only a holder can copy a
    /// handle, so a count of 1 cannot grow behind our back except through acquire,
    /// which takes the lock: the last decrement happens under it.
    void release(NameNode* node) {
        std::size_t r = node->refs.load(std::memory_order_relaxed);
        while (r > 1)
            if (node->refs.compare_exchange_weak(r, r - 1, std::memory_order_acq_rel, std::memory_order_relaxed)) return;
        std::lock_guard<std::mutex> lock(mutex_);
        if (node->refs.fetch_sub(1, std::memory_order_acq_rel) == 1) nodes_.erase(nodes_.find(std::string_view(node->text)));
    }
    /// How many distinct names are in use (for tests and diagnostics).
    std::size_t size() {
        std::lock_guard<std::mutex> lock(mutex_);
        return nodes_.size();
    }

private:
    FrameNames() = default;
    std::mutex mutex_;
    std::unordered_map<std::string_view, std::unique_ptr<NameNode>> nodes_;  // keys view node->text
};

/// A handle on an interned name (a counted reference): equal handles are equal names.
class FrameName {
public:
    explicit FrameName(std::string_view name) : node_(FrameNames::instance().acquire(name)) {}
    FrameName(const FrameName& other) noexcept : node_(other.node_) { node_->refs.fetch_add(1, std::memory_order_relaxed); }
    FrameName& operator=(const FrameName& other) noexcept {
        if (node_ != other.node_) {
            other.node_->refs.fetch_add(1, std::memory_order_relaxed);
            FrameNames::instance().release(node_);
            node_ = other.node_;
        }
        return *this;
    }
    ~FrameName() { FrameNames::instance().release(node_); }
    std::string_view view() const { return node_->text; }
    bool operator==(const FrameName& other) const { return node_ == other.node_; }

private:
    NameNode* node_;  // never null: a moved-from handle is a copy, so it stays usable
};

inline std::atomic<MismatchPolicy>& mismatch_policy() {
    static std::atomic<MismatchPolicy> policy{MismatchPolicy::throw_exception};
    return policy;
}

/// Concatenation without operator+ on strings (g++ 12 raises a false -Wrestrict there).
inline std::string cat(std::initializer_list<std::string_view> parts) {
    std::string s;
    for (std::string_view p : parts) s.append(p.data(), p.size());
    return s;
}
inline std::string chi(const FrameName& child, const FrameName& parent) {
    return cat({"χ_{", child.view(), ",(", parent.view(), ")}"});
}
inline std::string point_in(const FrameName& frame) { return cat({"p_{", frame.view(), "}"}); }
inline std::string quoted(const FrameName& name) { return cat({"'", name.view(), "'"}); }

[[gnu::cold]] inline void mismatch(const std::string& message) {
    switch (mismatch_policy().load(std::memory_order_relaxed)) {
        case MismatchPolicy::throw_exception: throw FrameMismatch(message);
        case MismatchPolicy::abort:
            std::fprintf(stderr, "tframe: %s\n", message.c_str());
            std::abort();
        case MismatchPolicy::warn: std::fprintf(stderr, "tframe warning: %s\n", message.c_str()); return;
    }
}

/// Points, moving points and their batches (and batch expressions) carry one frame.
template <class F>
inline constexpr bool is_point_like =
    kind_of<F> == components(Kind::point) || kind_of<F> == components(Kind::moving_point);

}  // namespace detail

/// The policy for subscript mismatches (process-wide; default throw_exception).
inline void set_mismatch_policy(MismatchPolicy p) { detail::mismatch_policy().store(p); }
inline MismatchPolicy mismatch_policy() { return detail::mismatch_policy().load(); }

/// A value of the scalar or batch layer with the names of its frames: for a frame (or
/// a batch of frames) χ_{child,(parent)}, for a point (or batch of points) the frame it
/// is expressed in (child() == parent() == that frame).
template <class F>
class Named {
public:
    using Value = F;
    static constexpr bool is_point = detail::is_point_like<F>;

    /// A frame χ_{child,(parent)}.
    Named(F value, std::string_view child, std::string_view parent)
        requires(!is_point)
        : value_(std::move(value)), child_(child), parent_(parent) {}
    /// A point expressed in `frame`.
    Named(F value, std::string_view frame)
        requires is_point
        : value_(std::move(value)), child_(frame), parent_(child_) {}

    /// From another Named whose value converts (e.g. a batch expression into a batch).
    template <class U>
        requires(!std::is_same_v<U, F> && std::is_constructible_v<F, const U&>)
    Named(const Named<U>& other)  // NOLINT: implicit, as the values convert
        : value_(other.value()), child_(other.child_id()), parent_(other.parent_id()) {}

    /// Assigns value and names (writing into the existing storage of a batch).
    template <class U>
        requires(!std::is_same_v<U, F> && std::is_assignable_v<F&, const U&>)
    Named& operator=(const Named<U>& other) {
        value_ = other.value();
        child_ = other.child_id();
        parent_ = other.parent_id();
        return *this;
    }

    const F& value() const { return value_; }
    F& value() { return value_; }
    std::string_view child() const { return child_.view(); }
    std::string_view parent() const { return parent_.view(); }
    /// The frame a point is expressed in.
    std::string_view frame() const
        requires is_point
    {
        return child();
    }

    /// In place: x = x >> f, x = x << f (checked; a batch is written in its storage).
    template <class B>
    Named& operator>>=(const Named<B>& f) {
        return assign(*this >> f);
    }
    template <class B>
    Named& operator<<=(const Named<B>& f) {
        return assign(*this << f);
    }

    /// The interned names (compared by the operators: one pointer compare).
    const detail::FrameName& child_id() const { return child_; }
    const detail::FrameName& parent_id() const { return parent_; }

    /// Builds from interned names (for the operators).
    static Named from_ids(F value, const detail::FrameName& child, const detail::FrameName& parent) {
        return Named(std::move(value), child, parent, 0);
    }

private:
    template <class R>
    Named& assign(const Named<R>& r) {
        value_ = r.value();
        child_ = r.child_id();
        parent_ = r.parent_id();
        return *this;
    }
    Named(F value, const detail::FrameName& child, const detail::FrameName& parent, int)
        : value_(std::move(value)), child_(child), parent_(parent) {}

    F value_;
    detail::FrameName child_, parent_;
};

template <class F>
Named(F, std::string_view, std::string_view) -> Named<F>;
template <class F>
Named(F, std::string_view) -> Named<F>;

/// χ_{c,(a)} = χ_{c,(b)} >> χ_{b,(a)}; a point p_c >> χ_{c,(a)} is p_a.
template <class A, class B>
auto operator>>(const Named<A>& a, const Named<B>& b) -> Named<std::decay_t<decltype(a.value() >> b.value())>> {
    using R = std::decay_t<decltype(a.value() >> b.value())>;
    static_assert(!Named<B>::is_point, "tframe: the right operand of >> is a frame");
    if constexpr (Named<A>::is_point) {
        if (a.child_id() != b.child_id())
            detail::mismatch(detail::cat({"cannot apply ", detail::chi(b.child_id(), b.parent_id()), " to ",
                                          detail::point_in(a.child_id()), ": the point is in ",
                                          detail::quoted(a.child_id()), ", the frame maps ",
                                          detail::quoted(b.child_id())}));
        return Named<R>::from_ids(a.value() >> b.value(), b.parent_id(), b.parent_id());
    } else {
        if (a.parent_id() != b.child_id())
            detail::mismatch(detail::cat({"cannot compose ", detail::chi(a.child_id(), a.parent_id()), " >> ",
                                          detail::chi(b.child_id(), b.parent_id()), ": ",
                                          detail::quoted(a.parent_id()), " is not ", detail::quoted(b.child_id())}));
        return Named<R>::from_ids(a.value() >> b.value(), a.child_id(), b.parent_id());
    }
}

/// χ_{a,(b)} = χ_{a,(c)} << χ_{b,(c)}; a point p_b << χ_{a,(b)} is p_a.
template <class A, class B>
auto operator<<(const Named<A>& a, const Named<B>& b) -> Named<std::decay_t<decltype(a.value() << b.value())>> {
    using R = std::decay_t<decltype(a.value() << b.value())>;
    static_assert(!Named<B>::is_point, "tframe: the right operand of << is a frame");
    if constexpr (Named<A>::is_point) {
        if (a.child_id() != b.parent_id())
            detail::mismatch(detail::cat({"cannot apply the inverse of ", detail::chi(b.child_id(), b.parent_id()),
                                          " to ", detail::point_in(a.child_id()), ": the point is in ",
                                          detail::quoted(a.child_id()), ", not in ", detail::quoted(b.parent_id())}));
        return Named<R>::from_ids(a.value() << b.value(), b.child_id(), b.child_id());
    } else {
        if (a.parent_id() != b.parent_id())
            detail::mismatch(detail::cat({"cannot take ", detail::chi(a.child_id(), a.parent_id()), " << ",
                                          detail::chi(b.child_id(), b.parent_id()), ": the parents ",
                                          detail::quoted(a.parent_id()), " and ", detail::quoted(b.parent_id()),
                                          " differ"}));
        return Named<R>::from_ids(a.value() << b.value(), a.child_id(), b.child_id());
    }
}

/// !χ_{a,(b)} = χ_{b,(a)}
template <class A>
    requires(!Named<A>::is_point)
auto operator!(const Named<A>& a) -> Named<std::decay_t<decltype(!a.value())>> {
    return Named<std::decay_t<decltype(!a.value())>>::from_ids(!a.value(), a.parent_id(), a.child_id());
}

// =================================================================================
// Compile-time checking
// =================================================================================

/// Declares a frame tag type: TFRAME_FRAME_TAG(World) is `struct World { ... }` with its
/// name for messages.
#define TFRAME_FRAME_TAG(Name)                        \
    struct Name {                                     \
        [[maybe_unused]] static constexpr const char* name = #Name; \
    }

/// A value whose frames are types: Typed<F, Child, Parent> is χ_{Child,(Parent)}; a point
/// (or batch of points) is Typed<P, In>, expressed in frame In. Chains that do not
/// match fail to compile; sizeof(Typed<F, ...>) == sizeof(F) and the operators compile to
/// the unwrapped ones.
template <class F, class Child, class Parent = void>
class Typed {
    static_assert(std::is_void_v<Parent> == detail::is_point_like<F>,
                  "tframe: Typed<F, Child, Parent> is a frame (F a frame or batch of frames); a point or batch of "
                  "points is Typed<P, In>, with only the frame it is expressed in");

public:
    using Value = F;
    using child = Child;
    using parent = Parent;

    explicit Typed(F value) : value_(std::move(value)) {}
    /// From another Typed with the same frames whose value converts (e.g. a batch
    /// expression into a batch).
    template <class U>
        requires(!std::is_same_v<U, F> && std::is_constructible_v<F, const U&>)
    Typed(const Typed<U, Child, Parent>& other) : value_(other.value()) {}  // NOLINT
    /// Assigns the value (a batch expression is written into the existing storage).
    template <class U>
        requires(!std::is_same_v<U, F> && std::is_assignable_v<F&, const U&>)
    Typed& operator=(const Typed<U, Child, Parent>& other) {
        value_ = other.value();
        return *this;
    }

    const F& value() const { return value_; }
    F& value() { return value_; }

private:
    F value_;
};

namespace detail {
template <class X>
struct is_typed : std::false_type {};
template <class F, class C, class P>
struct is_typed<Typed<F, C, P>> : std::true_type {};
}  // namespace detail

/// Typed<F, C, B> >> Typed<G, B, A> is Typed<F >> G, C, A>; a point Typed<P, C> >>
/// Typed<G, C, A> is Typed<P >> G, A>.
template <class F, class C, class B, class G, class D, class A>
auto operator>>(const Typed<F, C, B>& x, const Typed<G, D, A>& y) {
    using R = std::decay_t<decltype(x.value() >> y.value())>;
    static_assert(!std::is_void_v<A>, "tframe: the right operand of >> must be a frame Typed<F, Child, Parent>");
    if constexpr (std::is_void_v<B>) {
        static_assert(std::is_same_v<C, D>,
                      "tframe: frames do not chain: in p_{In} >> χ_{Child,(Parent)} the point's frame In must be "
                      "the frame's Child");
        return Typed<R, A>(x.value() >> y.value());
    } else {
        static_assert(std::is_same_v<B, D>,
                      "tframe: frames do not chain: in χ_{C,(B)} >> χ_{D,(A)} the parent B of the left frame "
                      "must be the child D of the right frame");
        return Typed<R, C, A>(x.value() >> y.value());
    }
}

/// Typed<F, C, A> << Typed<G, B, A> is Typed<F << G, C, B>; a point Typed<P, A> <<
/// Typed<G, C, A> is Typed<P << G, C>.
template <class F, class C, class B, class G, class D, class A>
auto operator<<(const Typed<F, C, B>& x, const Typed<G, D, A>& y) {
    using R = std::decay_t<decltype(x.value() << y.value())>;
    static_assert(!std::is_void_v<A>, "tframe: the right operand of << must be a frame Typed<F, Child, Parent>");
    if constexpr (std::is_void_v<B>) {
        static_assert(std::is_same_v<C, A>,
                      "tframe: frames do not chain: in p_{In} << χ_{Child,(Parent)} the point's frame In must be "
                      "the frame's Parent");
        return Typed<R, D>(x.value() << y.value());
    } else {
        static_assert(std::is_same_v<B, A>,
                      "tframe: frames do not chain: in χ_{C,(B)} << χ_{D,(A)} both frames must have the same "
                      "parent (B and A differ)");
        return Typed<R, C, D>(x.value() << y.value());
    }
}

/// !Typed<F, C, P> is Typed<!F, P, C>.
template <class F, class C, class P>
    requires(!std::is_void_v<P>)
auto operator!(const Typed<F, C, P>& x) {
    return Typed<std::decay_t<decltype(!x.value())>, P, C>(!x.value());
}

}  // namespace tframe
