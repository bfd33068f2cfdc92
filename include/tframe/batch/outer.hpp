// tframe/batch/outer.hpp - every frame of a batch applied to every point of a cloud.
#pragma once

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "tframe/batch/containers.hpp"
#include "tframe/batch/operand.hpp"
#include "tframe/batch/output_span.hpp"

namespace tframe {

namespace detail {
inline void check_outer_size(std::size_t m, std::size_t n) {
    if (n != 0 && m > std::size_t(-1) / n) throw std::length_error("tframe::outer: M·N overflows");
}
}  // namespace detail

/// Every frame applied to every point, frame-major: out[m·N + i] = points[i] >> frames[m]
/// (e.g. a trajectory of M poses × a cloud of N points). out must have M·N elements and
/// not overlap the points (the frames are read before it is written). frames and points may be read-only views.
template <class UF, std::size_t KF, class UP, class T>
    requires(is_frame_kind(detail::kind_with<KF>) && detail::ReadableAs<UF, T> && detail::ReadableAs<UP, T>)
void outer(const SoaRef<UF, KF>& frames, const SoaRef<UP, components(Kind::point)>& points,
           SoaRef<T, components(Kind::point)>& out) {
    const std::size_t m = frames.size(), n = points.size();
    detail::check_outer_size(m, n);
    if (out.size() != m * n) detail::throw_size_mismatch("tframe::outer output (M·N)", out.size(), m * n);
    if (n > 0 && m > 0) {
        const detail::OutputSpan<T, components(Kind::point)> span(out.components(), m * n);
        for (std::size_t c = 0; c < components(Kind::point); ++c)
            if (span.overlaps_any(points.component(c), n)) detail::throw_bad_aliasing("tframe::outer: the output");
    }
    std::vector<T> rt(12 * m);
    for (std::size_t f = 0; f < m; ++f) {
        const auto one = detail::rigid_transform(detail::get<T, components(Kind::frame)>(frames.components(), f));
        std::copy(one.begin(), one.end(), rt.begin() + std::ptrdiff_t(12 * f));
    }
    detail::run_outer_points(rt.data(), m, points.components(), n, out.components());
}

template <class UF, std::size_t KF, class UP, class T = std::remove_const_t<UF>>
    requires(is_frame_kind(detail::kind_with<KF>) && detail::ReadableAs<UP, T>)
Points<T> outer(const SoaRef<UF, KF>& frames, const SoaRef<UP, components(Kind::point)>& points) {
    detail::check_outer_size(frames.size(), points.size());
    Points<T> out(frames.size() * points.size());
    outer(frames, points, out);
    return out;
}

}  // namespace tframe
