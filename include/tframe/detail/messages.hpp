// tframe/detail/messages.hpp - the text of the errors the checks throw: values printed
// so that they read back exactly (max_digits10), vectors and quaternions in the order
// the notation uses (w first).
#pragma once

#include <cstddef>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace tframe::detail {

/// "float" or "double": the scalar type T as messages name it.
template <class T>
constexpr const char* scalar_name() {
    return std::is_same_v<T, float> ? "float" : "double";
}

/// Text taken from an input, for a message: at most `max` bytes, each byte outside
/// printable ASCII written as \xHH, and "..." when cut, so that a message stays one short
/// readable line whatever the input holds.
inline std::string excerpt(std::string_view text, std::size_t max = 64) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (i == max) return out + "...";
        const auto c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7f) {
            out += char(c);
        } else {
            out += "\\x";
            out += kHex[c >> 4];
            out += kHex[c & 15];
        }
    }
    return out;
}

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
