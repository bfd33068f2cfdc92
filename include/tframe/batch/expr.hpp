// tframe/batch/expr.hpp - a chain value: what `a >> b << c ...` holds until it is
// evaluated (batch/evaluate.hpp). Its operands (batches by pointer, single frames by
// value: batch/operand.hpp), folded by the rule of batch/fold.hpp as they are appended.
#pragma once

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "tframe/batch/containers.hpp"
#include "tframe/batch/fold.hpp"
#include "tframe/batch/operand.hpp"

namespace tframe {

/// A lazy expression whose result is a K-component batch: points or moving points
/// taken through a chain of frames (K = 3, 9), or a chain of frames (K = 7, 21). It
/// holds pointers to its operands' storage: assign it to a container or view (or call
/// eval()) within the statement, as with Eigen expressions; `auto e = pts >> f;` keeps
/// the expression.
///
/// The chain is X_0 >> X_1 >> ... with X_k = inverted_k ? !s_k : s_k; for points, the
/// source goes first. Single frames fold as they are appended (batch/fold.hpp), so
/// `pts >> f1 >> ... >> f8` makes one pass with one frame.
template <class T, std::size_t K>
class BatchExpr {
public:
    static constexpr std::size_t kMaxSteps = detail::kMaxOperands;
    static constexpr Kind kind = detail::kind_with<K>;
    static constexpr bool is_points = !is_frame_kind(kind);
    static constexpr bool moving = is_moving_kind(kind);

    BatchExpr() = default;
    BatchExpr(const BatchExpr& o) { copy(o); }
    BatchExpr& operator=(const BatchExpr&) = delete;

    /// A rigid frame expression seen as a moving one (rigid operands are frames at rest).
    template <std::size_t KO>
        requires(detail::kind_with<KO> == Kind::frame && kind == Kind::moving_frame)
    explicit BatchExpr(const BatchExpr<T, KO>& o) {
        copy(o);
    }

    /// Points source: a batch of points or moving points (writable or read-only).
    template <class U>
        requires detail::ReadableAs<U, T>
    static BatchExpr from_points(const SoaRef<U, K>& p)
        requires is_points
    {
        BatchExpr e;
        std::copy(p.components(), p.components() + K, e.src_ptr_);
        std::fill(e.src_ptr_ + K, e.src_ptr_ + kSourceComponents, nullptr);
        e.src_extent_ = p.extent();
        e.n_ = p.size();
        e.sized_ = true;
        return e;
    }
    /// Points source (n points, arrays x, y, z) already taken through one rigid pose.
    static BatchExpr from_points_through(const T* const* xyz, std::size_t n, const detail::Pose<T>& pose)
        requires(kind == Kind::point)
    {
        BatchExpr e;
        std::copy(xyz, xyz + 3, e.src_ptr_);
        std::fill(e.src_ptr_ + 3, e.src_ptr_ + kSourceComponents, nullptr);
        e.src_extent_ = detail::extent_of(xyz, 3, n);
        e.n_ = n;
        e.sized_ = true;
        e.has_tail_ = true;
        e.tail_ = pose;
        return e;
    }
    /// Points source: one point, broadcast against the batches of the chain.
    static BatchExpr from_point(const Vec3<T>& p) {
        BatchExpr e;
        e.src_single_ = true;
        std::fill_n(e.src_value_, kSourceComponents, T(0));
        std::copy(p.data(), p.data() + 3, e.src_value_);
        return e;
    }
    static BatchExpr from_point(const MovingPoint<T>& p) {
        BatchExpr e;
        e.src_single_ = true;
        std::copy(p.pos().data(), p.pos().data() + 3, e.src_value_);
        std::copy(p.vel().data(), p.vel().data() + 3, e.src_value_ + 3);
        std::copy(p.acc().data(), p.acc().data() + 3, e.src_value_ + 6);
        return e;
    }

    std::size_t size() const { return n_; }

    /// The result in a new container.
    Soa<T, K> eval() const { return Soa<T, K>(*this); }

    /// Writes the result into out, which must have size() elements (batch/evaluate.hpp).
    template <std::size_t KO>
    void eval_into(SoaRef<T, KO>& out) const;

    /// Appends x (a frame, a batch or a frame expression) as `>> x`, or as `>> !x`
    /// (that is, `<< x`) when inverted. `op` names the operator in error messages.
    template <class X>
    TFRAME_DETAIL_FORCE_INLINE void append(const X& x, bool inverted, const char* op) {  // (inlined: see tail_)
        append_operand(x, inverted, op);
        assert(invariants_hold());
    }

private:
    template <class, std::size_t>
    friend class BatchExpr;

    static constexpr std::size_t kSourceComponents = components(Kind::moving_point);

    /// What every append keeps (asserted after each one):
    /// 1. no two single operands are adjacent in steps_ followed by the tail (they fold);
    /// 2. a stored single operand is not inverted (its inverse is taken when it is
    ///    appended), and the tail is a rigid pose;
    /// 3. steps_ and the tail hold at most kMaxSteps operands together;
    /// 4. every batch operand has size() elements.
    bool invariants_hold() const {
        for (std::size_t s = 0; s < count_; ++s) {
            const detail::Step<T>& x = steps_[s];
            if (x.single && (x.inverted || (s > 0 && steps_[s - 1].single))) return false;
            if (!x.single && (!sized_ || x.n != n_)) return false;
        }
        if (has_tail_ && count_ > 0 && steps_[count_ - 1].single) return false;
        return count_ + (has_tail_ ? 1 : 0) <= kMaxSteps;
    }

    template <class X>
    TFRAME_DETAIL_FORCE_INLINE void append_operand(const X& x, bool inverted, const char* op) {
        if constexpr (std::is_same_v<X, Frame<T>>) {
            push_rigid(detail::pose(x), detail::lanes(x.rotmat()), inverted);  // the common `pts >> f1 >> f2 ...`
        } else if constexpr (std::is_same_v<X, MovingFrame<T>>) {
            push(detail::step_of(x), inverted, op);
        } else if constexpr (!detail::BatchKind<X>::expr) {  // a batch of frames
            if (!inverted && !has_tail_) {  // the common case: the step written in place
                sized_as(x.size(), op);
                if (count_ == kMaxSteps) throw_too_many();
                return detail::set_step(steps_[count_++], x);
            }
            push(detail::step_of(x), inverted, op);
        } else {  // a frame expression; >> !(X0 >> X1) is >> !X1 >> !X0
            static_assert(!X::is_points, "a points expression cannot be applied to points");
            if constexpr (std::is_same_v<X, BatchExpr>)
                if (&x == this) {  // std::move(e) >> e: read a copy, not the steps being written
                    const BatchExpr self(x);
                    return append_operand(self, inverted, op);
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

    template <std::size_t KO>
    void copy(const BatchExpr<T, KO>& o) {
        if constexpr (is_points) {
            if (o.src_single_) {
                std::copy(o.src_value_, o.src_value_ + kSourceComponents, src_value_);
            } else {
                std::copy(o.src_ptr_, o.src_ptr_ + kSourceComponents, src_ptr_);
                src_extent_ = o.src_extent_;
            }
        }
        src_single_ = o.src_single_;
        std::copy(o.steps_, o.steps_ + o.count_, steps_);
        count_ = o.count_;
        has_tail_ = o.has_tail_;
        tail_ = o.tail_;
        n_ = o.n_;
        sized_ = o.sized_;
    }

    /// The tail as a step of its own.
    detail::Step<T> tail_step() const { return detail::step_of(tail_); }

    [[noreturn]] static void throw_too_many() {
        throw std::length_error("tframe: a batch expression holds at most " + std::to_string(kMaxSteps) +
                                " operands; evaluate part of the chain into a batch first");
    }

    /// Appends one rigid frame f (R its rotation matrix) as >> f, or >> !f when inverted.
    /// Every rigid single frame comes here: it folds into the tail, or, when the last
    /// step is a single (moving) frame and there is no tail, into that frame.
    TFRAME_DETAIL_FORCE_INLINE void push_rigid(const detail::Pose<T>& f, const detail::M3<T>& R, bool inverted) {
        if (has_tail_) {
            tail_ = detail::fold(tail_, f, R, inverted);
        } else {
            start_tail(f, R, inverted);
        }
    }
    /// push_rigid without a tail (kept out of the inlined path).
    void start_tail(const detail::Pose<T>& f, const detail::M3<T>& R, bool inverted) {
        if (count_ > 0 && steps_[count_ - 1].single) return fold_into_last(detail::step_of(f, inverted));
        if (count_ == kMaxSteps) throw_too_many();
        tail_ = detail::fold_first(f, R, inverted);
        has_tail_ = true;
    }

    /// The last step (a single frame) becomes last >> s, s a single frame.
    void fold_into_last(const detail::Step<T>& s) {
        const MovingFrame<T> f = detail::fold(detail::value_of(steps_[--count_]), detail::value_of(s));
        store(detail::step_of(f));
    }

    void push(const detail::Step<T>& step, bool invert, const char* op) {
        if (step.single && !step.moving()) {  // from a frame expression: the same path as `>> f`
            const detail::Pose<T> f = detail::pose_of(step);
            return push_rigid(f, detail::rotmat(f.q), invert != step.inverted);
        }
        if (has_tail_) {  // the rigid tail becomes a step; a single frame folds into it below
            has_tail_ = false;
            store(tail_step());
        }
        if (!invert && !step.single) {  // the common cases first: no copy beyond the one into steps_
            sized_as(step.n, op);
            return store(step);
        }
        if (!invert && step.single && (count_ == 0 || !steps_[count_ - 1].single)) return store(step);
        detail::Step<T> s = step;
        if (invert) s.inverted = !s.inverted;
        if (s.single) {  // a moving frame: combined once with the previous single frame, not per element
            if (count_ > 0 && steps_[count_ - 1].single) return fold_into_last(s);
            if (s.inverted) s = detail::step_of(detail::value_of(s));
        } else {
            sized_as(s.n, op);
        }
        store(s);
    }

    /// The expression's size becomes n, that of a batch operand, unless it has another.
    void sized_as(std::size_t n, const char* op) {
        if (sized_ && n != n_) detail::throw_size_mismatch(op, n_, n);
        n_ = n;
        sized_ = true;
    }

    void store(const detail::Step<T>& s) {
        if (count_ == kMaxSteps) throw_too_many();
        steps_[count_++] = s;
    }

    /// Throws unless out may be written while this expression reads its operands;
    /// returns whether out is apart from every input batch (shares no address with any).
    template <std::size_t KO>
    bool check_aliasing(SoaRef<T, KO>& out) const;

    const T* src_ptr_[kSourceComponents];  // set by from_points (read only then)
    detail::Extent src_extent_;            // (their addresses)
    T src_value_[kSourceComponents];       // set by from_point (read only then)
    bool src_single_ = false;
    detail::Step<T> steps_[kMaxSteps];
    std::size_t count_ = 0;
    // A trailing run of rigid single frames, folded into one as they are appended. It
    // is kept apart from steps_ so that the next `>> f` reads back a few registers' worth
    // of values, not the last of the steps just copied (a memmove's stores do not
    // forward to such loads: a stall of tens of cycles per operator).
    bool has_tail_ = false;
    detail::Pose<T> tail_{};
    std::size_t n_ = 0;
    bool sized_ = false;
};

}  // namespace tframe
