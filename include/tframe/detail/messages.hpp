// tframe/detail/messages.hpp - the text of the errors the checks throw: values printed
// so that they read back exactly (max_digits10), vectors and quaternions in the order
// the notation uses (w first).
#pragma once

#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace tframe::detail {

/// Throws Error("<where>: <what> <value> <why>"), the value printed to round-trip.
template <class Error = std::invalid_argument, class Printable>
[[noreturn]] inline void throw_invalid(const char* where, const char* what, const Printable& value,
                                       const char* why) {
    std::ostringstream msg;
    msg.precision(std::numeric_limits<double>::max_digits10);
    msg << where << ": " << what << ' ' << value << ' ' << why;
    throw Error(msg.str());
}

struct QuatText {
    double w, x, y, z;
};
inline std::ostream& operator<<(std::ostream& os, const QuatText& q) {
    return os << '(' << q.w << ", " << q.x << ", " << q.y << ", " << q.z << ')';
}
struct VecText {
    double x, y, z;
};
inline std::ostream& operator<<(std::ostream& os, const VecText& v) {
    return os << '(' << v.x << ", " << v.y << ", " << v.z << ')';
}

}  // namespace tframe::detail
