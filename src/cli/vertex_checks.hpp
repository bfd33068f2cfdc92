// src/cli/vertex_checks.hpp - the rules for the coordinates a command moves (transform,
// deskew; docs/robustness.md): a point with a NaN coordinate is a missing point (as in
// organized scans) and is written as NaN, NaN, NaN; an infinite input coordinate is an
// error; so is a result the property's type cannot hold (a float beyond ±3.4e38, an
// integer out of its range after rounding to nearest). Each error names the file and
// the vertex.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace tframe::cli {

/// Where a chunk's three columns come from.
struct Place {
    const std::string& file;
    std::uint64_t first_vertex;  ///< the index of the chunk's first vertex in the file
    const char* names[3];        ///< the three properties
    const char* what;            ///< "point" or "normal"
};

[[noreturn]] inline void vertex_error(const Place& at, std::size_t i, const std::string& what) {
    throw std::runtime_error(at.file + ": vertex " + std::to_string(at.first_vertex + i) + ": " + what);
}

inline std::string number(double a) {
    std::ostringstream s;
    s.precision(17);
    s << a;
    return s.str();
}
inline std::string triple(double a, double b, double c) {
    return '(' + number(a) + ", " + number(b) + ", " + number(c) + ')';
}

/// Whether every coordinate is finite (one vectorized pass; the detailed checks below
/// run only when not).
template <class T>
bool all_finite(const T* x, const T* y, const T* z, std::size_t n) {
    constexpr T kMax = std::numeric_limits<T>::max();
    unsigned char ok = 1;
    for (std::size_t i = 0; i < n; ++i)
        ok &= static_cast<unsigned char>(int(std::abs(x[i]) <= kMax) & int(std::abs(y[i]) <= kMax) &
                                         int(std::abs(z[i]) <= kMax));
    return ok != 0;
}

/// Refuses infinite inputs; returns the indices of missing (NaN) points.
template <class T>
std::vector<std::size_t> check_inputs(const T* x, const T* y, const T* z, std::size_t n, const Place& at) {
    std::vector<std::size_t> missing;
    if (all_finite(x, y, z, n)) return missing;
    for (std::size_t i = 0; i < n; ++i) {
        if (!(std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(z[i]))) [[unlikely]] {
            if (std::isnan(x[i]) || std::isnan(y[i]) || std::isnan(z[i]))
                missing.push_back(i);
            else
                vertex_error(at, i, std::string("(") + at.names[0] + ", " + at.names[1] + ", " + at.names[2] +
                                        ") = " + triple(double(x[i]), double(y[i]), double(z[i])) +
                                        " is infinite (NaN marks a missing point; infinity is refused)");
        }
    }
    return missing;
}

/// After the move (`done`: "transformed", "deskewed"): missing points become NaN, NaN,
/// NaN; any other non-finite result overflowed `type` ("float", "double").
template <class T>
void check_outputs(T* x, T* y, T* z, std::size_t n, const std::vector<std::size_t>& missing, const Place& at,
                   const char* done, const char* type) {
    if (all_finite(x, y, z, n)) return;
    std::size_t next = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(z[i])) [[likely]]
            continue;
        while (next < missing.size() && missing[next] < i) ++next;
        if (next < missing.size() && missing[next] == i) {
            x[i] = y[i] = z[i] = std::numeric_limits<T>::quiet_NaN();
            continue;
        }
        vertex_error(at, i, std::string("the ") + done + " " + at.what + " overflows " + type + ": " +
                                triple(double(x[i]), double(y[i]), double(z[i])));
    }
}

/// move() on the columns x, y, z (n each, in place) between the two checks: infinite
/// inputs refused, missing points kept missing, overflows (`done`: "transformed",
/// "deskewed"; `type`: "float", "double") refused.
template <class T, class Move>
void checked_move(T* x, T* y, T* z, std::size_t n, const Place& at, const char* done, const char* type,
                  const Move& move) {
    const auto missing = check_inputs(x, y, z, n, at);
    move();
    check_outputs(x, y, z, n, missing, at, done, type);
}

}  // namespace tframe::cli
