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

/// The KO output arrays of one operation (n elements each), against which its inputs
/// are checked.
template <class T, std::size_t KO>
class OutputSpan {
public:
    OutputSpan(T* const* out, std::size_t n) : out_(out), bytes_(n * sizeof(T)) {
        // Addresses as integers (pointers into different arrays do not compare). The
        // span of all output arrays first: an input outside it, the usual case, costs
        // two compares, not one per output array.
        lo_ = hi_ = addr(out[0]);
        for (std::size_t k = 1; k < KO; ++k) {
            lo_ = std::min(lo_, addr(out[k]));
            hi_ = std::max(hi_, addr(out[k]));
        }
    }
    /// Whether input array `in` (n elements), read as output component `component`,
    /// breaks the rule.
    bool overlaps(const T* in, std::size_t component) const { return hits(in, bytes_, component); }
    /// Whether any of the arrays in[0..count), read as components 0..count, breaks it.
    bool overlaps(const T* const* in, std::size_t count) const {
        bool bad = false;
        for (std::size_t k = 0; k < count; ++k) bad = bad || overlaps(in[k], k);
        return bad;
    }
    /// Whether input array `in` of n_in elements, which is no output component's own
    /// input, overlaps any output array at all.
    bool overlaps_any(const T* in, std::size_t n_in) const { return hits(in, n_in * sizeof(T), KO); }

private:
    static std::uintptr_t addr(const T* p) { return reinterpret_cast<std::uintptr_t>(p); }
    bool hits(const T* in, std::uintptr_t in_bytes, std::size_t own) const {
        const std::uintptr_t a = addr(in);
        if (!(a < hi_ + bytes_ && lo_ < a + in_bytes)) return false;
        for (std::size_t k = 0; k < KO; ++k) {
            if (k == own && in == out_[k]) continue;  // exactly its own array
            const std::uintptr_t o = addr(out_[k]);
            if (a < o + bytes_ && o < a + in_bytes) return true;
        }
        return false;
    }

    T* const* out_;
    std::uintptr_t bytes_, lo_ = 0, hi_ = 0;
};

}  // namespace tframe::detail
