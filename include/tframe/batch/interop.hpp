// tframe/batch/interop.hpp - batches over memory laid out by others: zero-copy views on
// structure-of-arrays memory, and import / export of array-of-structs records, for
// every batch kind. A kind's record is its components in the batch layout
// (detail/batch_kernels.hpp, `layout`): x y z for a point; pos vel acc for a moving
// point; pos, rot w x y z for a frame; the 21 of a moving frame.
//
// Values come in as they are (docs/batch.md, "Validation"): a view or an import does
// not check them. Passing const memory (const T*) gives a read-only view.
#pragma once

#include <array>
#include <cstddef>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <span>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "tframe/batch/containers.hpp"

namespace tframe {

// ---- views on structure-of-arrays memory ----

/// x, y, z arrays of n points each.
template <class T>
PointsView<T> view_points(T* x, T* y, T* z, std::size_t n) {
    return PointsView<T>({x, y, z}, n);
}
/// A K×N row-major array of a kind's n elements: component k is data[k·n .. (k+1)·n).
template <Kind kind, class T>
SoaView<T, components(kind)> view_rows(T* data, std::size_t n) {
    constexpr std::size_t K = components(kind);
    std::array<T*, K> arrays;
    for (std::size_t k = 0; k < K; ++k) arrays[k] = data + k * n;
    return SoaView<T, K>(arrays, n);
}
/// A 3×N row-major array: data[0..n) = x, data[n..2n) = y, data[2n..3n) = z.
template <class T>
PointsView<T> view_points_rows(T* data, std::size_t n) {
    return view_rows<Kind::point>(data, n);
}
/// An N×K column-major Eigen matrix (each column one component) of a kind's elements.
template <class T, int K>
    requires detail::counts_a_kind<std::size_t(K)>
SoaView<T, std::size_t(K)> view_columns(Eigen::Matrix<T, Eigen::Dynamic, K>& m) {
    return view_rows<detail::kind_with<std::size_t(K)>>(m.data(), std::size_t(m.rows()));
}
template <class T, int K>
    requires detail::counts_a_kind<std::size_t(K)>
SoaView<const T, std::size_t(K)> view_columns(const Eigen::Matrix<T, Eigen::Dynamic, K>& m) {
    return view_rows<detail::kind_with<std::size_t(K)>>(m.data(), std::size_t(m.rows()));
}
/// An N×3 column-major Eigen matrix of points.
template <class T>
PointsView<T> view_points(Eigen::Matrix<T, Eigen::Dynamic, 3>& m) {
    return view_columns(m);
}

// ---- part of a batch ----

namespace detail {
template <class V, class B>
V elements_of(B& batch, std::size_t first, std::size_t n) {
    if (first > batch.size() || n > batch.size() - first)
        throw std::out_of_range("tframe: elements [" + std::to_string(first) + ", " + std::to_string(first) + " + " +
                                std::to_string(n) + ") of a batch of size " + std::to_string(batch.size()));
    constexpr std::size_t K = V::component_count;
    std::array<decltype(batch.component(0)), K> arrays;
    for (std::size_t k = 0; k < K; ++k) arrays[k] = batch.component(k) + first;
    return V(arrays, n);
}
}  // namespace detail

/// Elements [first, first + n) of a batch as a view: writable of a writable batch,
/// read-only of a const one. Throws std::out_of_range when they are not all in it.
template <class T, std::size_t K>
SoaView<T, K> subview(SoaRef<T, K>& batch, std::size_t first, std::size_t n) {
    return detail::elements_of<SoaView<T, K>>(batch, first, n);
}
template <class T, std::size_t K>
SoaView<const std::remove_const_t<T>, K> subview(const SoaRef<T, K>& batch, std::size_t first, std::size_t n) {
    return detail::elements_of<SoaView<const std::remove_const_t<T>, K>>(batch, first, n);
}

// ---- array-of-structs records ----

namespace detail {
/// Records `stride` bytes apart must not overlap (a stride in elements instead of bytes
/// would read or write garbage), and n of them must fit the address space.
inline void check_stride(const char* fn, std::size_t n, std::size_t stride, std::size_t record) {
    if (n > 1 && stride < record)
        throw std::invalid_argument(std::string(fn) + ": stride_bytes " + std::to_string(stride) +
                                    " is shorter than one record (" + std::to_string(record) + " bytes)");
    if (n > 1 && stride > (std::numeric_limits<std::size_t>::max() - record) / (n - 1))
        throw std::invalid_argument(std::string(fn) + ": " + std::to_string(n) + " records " + std::to_string(stride) +
                                    " bytes apart overflow the address space");
}
}  // namespace detail

/// Imports n elements of a kind from records `stride_bytes` apart whose first
/// components(kind) values of type T are the element's components (e.g. PCL's 16-byte
/// PointXYZ: points, stride 16).
template <Kind kind = Kind::point, class T>
Soa<T, components(kind)> import_strided(const T* first, std::size_t n, std::size_t stride_bytes) {
    constexpr std::size_t K = components(kind);
    detail::check_stride("tframe::import_strided", n, stride_bytes, K * sizeof(T));
    Soa<T, K> out(n);
    const auto* base = reinterpret_cast<const unsigned char*>(first);
    for (std::size_t i = 0; i < n; ++i) {
        T record[K];
        std::memcpy(record, base + i * stride_bytes, sizeof record);
        for (std::size_t k = 0; k < K; ++k) out.component(k)[i] = record[k];
    }
    return out;
}
/// Writes each element's components into records `stride_bytes` apart, leaving their
/// other bytes alone.
template <class U, std::size_t K, class T = std::remove_const_t<U>>
void export_strided(const SoaRef<U, K>& batch, T* first, std::size_t stride_bytes) {
    detail::check_stride("tframe::export_strided", batch.size(), stride_bytes, K * sizeof(T));
    auto* base = reinterpret_cast<unsigned char*>(first);
    for (std::size_t i = 0; i < batch.size(); ++i) {
        T record[K];
        for (std::size_t k = 0; k < K; ++k) record[k] = batch.component(k)[i];
        std::memcpy(base + i * stride_bytes, record, sizeof record);
    }
}
/// From / to a K×N Eigen matrix (one element per column, array-of-structs).
template <class T, int K>
    requires detail::counts_a_kind<std::size_t(K)>
Soa<T, std::size_t(K)> import_matrix(const Eigen::Matrix<T, K, Eigen::Dynamic>& m) {
    return import_strided<detail::kind_with<std::size_t(K)>>(m.data(), std::size_t(m.cols()), K * sizeof(T));
}
template <class U, std::size_t K, class T = std::remove_const_t<U>>
Eigen::Matrix<T, int(K), Eigen::Dynamic> export_matrix(const SoaRef<U, K>& batch) {
    Eigen::Matrix<T, int(K), Eigen::Dynamic> m(static_cast<Eigen::Index>(K), Eigen::Index(batch.size()));
    export_strided(batch, m.data(), K * sizeof(T));
    return m;
}


// ---- homogeneous matrices ----

/// Frames from 4×4 homogeneous matrices [R t; 0 0 0 1] (v_b = R v_a + t): element i is
/// Frame<T>::from_matrix(m[i], tolerance), its rules and errors, the index named.
template <class T>
FrameBatch<T> frames_from_matrices(std::span<const Eigen::Matrix<T, 4, 4>> m,
                                   T tolerance = Frame<T>::rigid_tolerance()) {
    FrameBatch<T> out(m.size());
    for (std::size_t i = 0; i < m.size(); ++i) {
        try {
            out.set(i, Frame<T>::from_matrix(m[i], tolerance));
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument("tframe::frames_from_matrices: matrix " + std::to_string(i) + ": " + e.what());
        }
    }
    return out;
}
template <class T>
FrameBatch<T> frames_from_matrices(const std::vector<Eigen::Matrix<T, 4, 4>>& m,
                                   T tolerance = Frame<T>::rigid_tolerance()) {
    return frames_from_matrices(std::span<const Eigen::Matrix<T, 4, 4>>(m), tolerance);
}

/// The homogeneous matrices of a batch's poses (of a moving batch too: its poses).
template <class U, std::size_t K, class T = std::remove_const_t<U>>
    requires(K == components(Kind::frame) || K == components(Kind::moving_frame))
std::vector<Eigen::Matrix<T, 4, 4>> to_matrices(const SoaRef<U, K>& batch) {
    std::vector<Eigen::Matrix<T, 4, 4>> out(batch.size());
    for (std::size_t i = 0; i < batch.size(); ++i) {
        if constexpr (K == components(Kind::frame)) out[i] = batch.get(i).matrix();
        else out[i] = batch.get(i).frame().matrix();
    }
    return out;
}

}  // namespace tframe
