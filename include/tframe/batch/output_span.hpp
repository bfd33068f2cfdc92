// tframe/batch/output_span.hpp - the one aliasing rule of every batch operation that
// writes (copies, expressions, outer), and the errors of the batch layer.
//
// The rule: an output array may be exactly the input array of the same component (each
// element of it is read before it is written: `pts >>= f`, `a = a >> b`); any other
// overlap between an input and an output would read values already overwritten, and is
// refused before anything is written.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace tframe::detail {

[[noreturn]] inline void throw_size_mismatch(const char* what, std::size_t a, std::size_t b) {
    throw std::invalid_argument(std::string("tframe: ") + what + ": batch sizes differ (" + std::to_string(a) +
                                " and " + std::to_string(b) + ")");
}

[[noreturn]] inline void throw_bad_aliasing(const char* what = "the output batch") {
    throw std::invalid_argument(std::string("tframe: ") + what +
                                " overlaps an input other than exactly, component for component (as in pts >>= f); "
                                "nothing was written");
}

/// The addresses a batch's arrays occupy, as the aliasing check reads them first: the
/// smallest byte range [lo, hi) holding all of them, and whether they are known not to
/// overlap one another (`separate`: each starts at or after the end of the one before,
/// as in every container and in a (K, n) array). Two batches whose ranges do not meet
/// cannot overlap at all: one comparison instead of one per pair of arrays. An empty
/// batch spans nothing. (No member initializers: the expressions hold arrays of steps,
/// each with an Extent, that are not all used.)
struct Extent {
    std::uintptr_t lo, hi;
    bool separate;

    bool meets(const Extent& o) const { return lo < o.hi && o.lo < hi; }
};

template <class T>
inline std::uintptr_t address(const T* p) {
    return reinterpret_cast<std::uintptr_t>(p);  // (pointers into different arrays do not compare)
}

/// The extent of `count` arrays of n elements each.
template <class T>
inline Extent extent_of(const T* const* arrays, std::size_t count, std::size_t n) {
    if (n == 0 || count == 0) return {0, 0, true};
    const std::uintptr_t bytes = n * sizeof(T);
    Extent e{address(arrays[0]), address(arrays[0]), true};
    for (std::size_t k = 1; k < count; ++k) {
        const std::uintptr_t a = address(arrays[k]);
        e.separate = e.separate && a >= address(arrays[k - 1]) + bytes;
        e.lo = std::min(e.lo, a);
        e.hi = std::max(e.hi, a);
    }
    e.hi += bytes;
    return e;
}

/// The KO output arrays of one operation (n elements each), against which its inputs
/// are checked.
template <class T, std::size_t KO>
class OutputSpan {
public:
    /// The output arrays, whose extent (extent_of(out, KO, n)) is `extent`.
    OutputSpan(T* const* out, std::size_t n, const Extent& extent) : out_(out), bytes_(n * sizeof(T)), ext_(extent) {}
    OutputSpan(T* const* out, std::size_t n) : OutputSpan(out, n, extent_of(out, KO, n)) {}

    /// Whether input array `in` (n elements), read as output component `component`,
    /// breaks the rule.
    bool overlaps(const T* in, std::size_t component) const { return hits(in, bytes_, component); }
    /// Whether any of the arrays in[0..count), read as components 0..count, breaks it.
    bool overlaps(const T* const* in, std::size_t count) const {
        bool bad = false;
        for (std::size_t k = 0; k < count; ++k) bad = bad || overlaps(in[k], k);
        return bad;
    }
    /// The same, for arrays whose extent is `in_extent`: the answer of the array-by-array
    /// check above, which runs only when the two extents meet and the input is not
    /// exactly the output's own arrays (one array per component, the outputs separate).
    bool overlaps(const T* const* in, std::size_t count, const Extent& in_extent) const {
        if (!in_extent.meets(ext_)) return false;
        if (ext_.separate && count <= KO && same_arrays(in, count)) return false;
        return overlaps(in, count);
    }
    /// Whether input array `in` of n_in elements, which is no output component's own
    /// input, overlaps any output array at all.
    bool overlaps_any(const T* in, std::size_t n_in) const { return hits(in, n_in * sizeof(T), KO); }

private:
    bool same_arrays(const T* const* in, std::size_t count) const {
        bool same = true;
        for (std::size_t k = 0; k < count; ++k) same = same && in[k] == out_[k];
        return same;
    }
    bool hits(const T* in, std::uintptr_t in_bytes, std::size_t own) const {
        const std::uintptr_t a = address(in);
        if (!(a < ext_.hi && ext_.lo < a + in_bytes)) return false;  // outside every output array
        for (std::size_t k = 0; k < KO; ++k) {
            if (k == own && in == out_[k]) continue;  // exactly its own array
            const std::uintptr_t o = address(out_[k]);
            if (a < o + bytes_ && o < a + in_bytes) return true;
        }
        return false;
    }

    T* const* out_;
    std::uintptr_t bytes_;
    Extent ext_;
};

}  // namespace tframe::detail
