// tframe/batch/compare.hpp - batches compared element by element with the scalar
// approx_equal (tframe/approx.hpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>
#include <type_traits>

#include "tframe/approx.hpp"
#include "tframe/batch/containers.hpp"

namespace tframe {

/// The index of the first element where a and b are not approx_equal (tframe/approx.hpp:
/// each component within tol · max(1, |a|, |b|), q and −q the same rotation); the
/// smaller size when the sizes differ; nullopt when every element matches.
template <class A, class B, std::size_t K, class T = std::remove_const_t<A>>
    requires detail::ReadableAs<B, T>
std::optional<std::size_t> first_mismatch(const SoaRef<A, K>& a, const SoaRef<B, K>& b,
                                          std::type_identity_t<T> tol = default_tolerance<T>()) {
    const std::size_t n = std::min(a.size(), b.size());
    for (std::size_t i = 0; i < n; ++i)
        if (!approx_equal(a.get(i), b.get(i), tol)) return i;
    if (a.size() != b.size()) return n;
    return std::nullopt;
}

/// Element-wise approx_equal of two batches of one kind: false when the sizes differ.
template <class A, class B, std::size_t K, class T = std::remove_const_t<A>>
    requires detail::ReadableAs<B, T>
bool approx_equal(const SoaRef<A, K>& a, const SoaRef<B, K>& b, std::type_identity_t<T> tol = default_tolerance<T>()) {
    return !first_mismatch(a, b, tol).has_value();
}

}  // namespace tframe
