// src/io/io_detail.hpp - what the cloud readers and writers share (src/io/ply.cpp,
// src/io/pcd.cpp): the input buffer, opening a regular file, values in and out of bytes,
// ascii numbers, text fit for a message. Internal: not installed.
#pragma once

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <istream>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "tframe/cloud.hpp"

namespace tframe::cloud::detail {

inline constexpr std::size_t kBufferBytes = std::size_t(1) << 20;

/// n bytes for a whole block (PCD's binary_compressed data), freed with std::free: not
/// zero-filled (a vector's resize wrote every byte once more: 30 % of a 10^7-point
/// transform) and, from 2 MiB, in the kernel's huge pages where it gives them
/// (madvise), so that first touching them faults 512 times less. Throws bad_alloc.
inline MallocBytes big_buffer(std::size_t n) {
    constexpr std::size_t kHuge = std::size_t(2) << 20;
    void* p = nullptr;
    if (n >= kHuge) {
        p = std::aligned_alloc(kHuge, (n + kHuge - 1) / kHuge * kHuge);
        if (p != nullptr) (void)::madvise(p, (n + kHuge - 1) / kHuge * kHuge, MADV_HUGEPAGE);
    } else {
        p = std::malloc(std::max<std::size_t>(n, 1));
    }
    if (p == nullptr) throw std::bad_alloc();
    return MallocBytes(static_cast<char*>(p));
}

/// a·b + c without overflow, saturating at the maximum.
inline std::uint64_t mul_add(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
    std::uint64_t m;
    if (__builtin_mul_overflow(a, b, &m)) return std::numeric_limits<std::uint64_t>::max();
    std::uint64_t s;
    if (__builtin_add_overflow(m, c, &s)) return std::numeric_limits<std::uint64_t>::max();
    return s;
}


template <class U>
U bswap(U u) {
    if constexpr (sizeof(U) == 2) return __builtin_bswap16(u);
    else if constexpr (sizeof(U) == 4) return __builtin_bswap32(u);
    else return __builtin_bswap64(u);
}

template <class V>
V load(const char* p, bool swap) {
    if constexpr (sizeof(V) == 1) {
        V v;
        std::memcpy(&v, p, 1);
        return v;
    } else {
        using U = std::conditional_t<sizeof(V) == 2, std::uint16_t,
                                     std::conditional_t<sizeof(V) == 4, std::uint32_t, std::uint64_t>>;
        U u;
        std::memcpy(&u, p, sizeof u);
        if (swap) u = bswap(u);
        return std::bit_cast<V>(u);
    }
}

template <class V>
void store(char* p, V v, bool swap) {
    if constexpr (sizeof(V) == 1) {
        std::memcpy(p, &v, 1);
    } else {
        using U = std::conditional_t<sizeof(V) == 2, std::uint16_t,
                                     std::conditional_t<sizeof(V) == 4, std::uint32_t, std::uint64_t>>;
        U u = std::bit_cast<U>(v);
        if (swap) u = bswap(u);
        std::memcpy(p, &u, sizeof u);
    }
}

/// Calls f(V{}) with V the value type of t.
template <class F>
decltype(auto) with_type(Type t, F&& f) {
    switch (t) {
        case Type::int8: return f(std::int8_t{});
        case Type::uint8: return f(std::uint8_t{});
        case Type::int16: return f(std::int16_t{});
        case Type::uint16: return f(std::uint16_t{});
        case Type::int32: return f(std::int32_t{});
        case Type::uint32: return f(std::uint32_t{});
        case Type::float32: return f(float{});
        case Type::int64: return f(std::int64_t{});
        case Type::uint64: return f(std::uint64_t{});
        case Type::float64: break;
    }
    return f(double{});
}

/// Calls f(std::integral_constant<std::size_t, K>{}) for k = K in 1..8; false otherwise.
template <class F>
bool with_count(std::size_t k, F&& f) {
    switch (k) {
        case 1: f(std::integral_constant<std::size_t, 1>{}); return true;
        case 2: f(std::integral_constant<std::size_t, 2>{}); return true;
        case 3: f(std::integral_constant<std::size_t, 3>{}); return true;
        case 4: f(std::integral_constant<std::size_t, 4>{}); return true;
        case 5: f(std::integral_constant<std::size_t, 5>{}); return true;
        case 6: f(std::integral_constant<std::size_t, 6>{}); return true;
        case 7: f(std::integral_constant<std::size_t, 7>{}); return true;
        case 8: f(std::integral_constant<std::size_t, 8>{}); return true;
        default: return false;
    }
}

/// Records of K values of type V into K columns (starting at element `at`), in one pass:
/// 3x faster than a pass per column for x, y, z floats.
template <class V, std::size_t K, bool Swap>
void deinterleave(const char* records, std::size_t n, std::vector<Column>& columns, std::size_t at) {
    V* c[K];
    for (std::size_t k = 0; k < K; ++k) c[k] = std::get<std::vector<V>>(columns[k].values).data() + at;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = 0; k < K; ++k) c[k][i] = load<V>(records + (i * K + k) * sizeof(V), Swap);
}

template <class V, std::size_t K, bool Swap>
void interleave(const std::vector<Column>& columns, std::size_t at, std::size_t n, char* records) {
    const V* c[K];
    for (std::size_t k = 0; k < K; ++k) c[k] = std::get<std::vector<V>>(columns[k].values).data() + at;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = 0; k < K; ++k) store<V>(records + (i * K + k) * sizeof(V), c[k][i], Swap);
}

/// Text from a file, fit for a one-line message: control bytes shown as '?'.
inline std::string printable(std::string_view text) {
    std::string out(text.substr(0, 80));
    for (char& c : out)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    return out;
}

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

inline bool is_control(char c) { return static_cast<unsigned char>(c) < 0x20 || c == '\x7f'; }

/// The input: a file descriptor or a stream, through one buffer of kBufferBytes.

class Source {
public:
    explicit Source(int fd) : fd_(fd), buf_(new char[kBufferBytes]) {}
    explicit Source(std::unique_ptr<std::istream> in) : stream_(std::move(in)), buf_(new char[kBufferBytes]) {}
    ~Source() {
        if (fd_ >= 0) ::close(fd_);
    }
    Source(const Source&) = delete;
    Source& operator=(const Source&) = delete;

    const char* data() const { return buf_.get() + begin_; }
    std::size_t available() const { return end_ - begin_; }
    std::uint64_t position() const { return offset_ + begin_; }
    void consume(std::size_t n) { begin_ += n; }
    /// Makes at least n (≤ 1 MiB) bytes available unless the input ends first.
    std::size_t fill(std::size_t n) {
        if (available() >= n) return available();
        if (begin_ > 0) {
            std::memmove(buf_.get(), buf_.get() + begin_, available());
            offset_ += begin_;
            end_ -= begin_;
            begin_ = 0;
        }
        while (end_ < n && !eof_) {
            const std::size_t got = raw_read(buf_.get() + end_, kBufferBytes - end_);
            if (got == 0) eof_ = true;
            end_ += got;
        }
        return available();
    }
    bool at_end() { return fill(1) == 0; }
    /// The next byte read is the one at file offset `to` (the buffer is dropped).
    void seek(std::uint64_t to) {
        if (stream_) {
            stream_->clear();
            stream_->seekg(std::streamoff(to));
            if (!*stream_) error_ = EIO;
        } else if (::lseek(fd_, off_t(to), SEEK_SET) < 0) {
            error_ = errno;
        }
        begin_ = end_ = 0;
        offset_ = to;
        eof_ = false;
    }
    int error() const { return error_; }

private:
    std::size_t raw_read(char* p, std::size_t n) {
        if (stream_) {
            stream_->read(p, std::streamsize(n));
            return std::size_t(stream_->gcount());
        }
        while (true) {
            const ssize_t r = ::read(fd_, p, n);
            if (r >= 0) return std::size_t(r);
            if (errno == EINTR) continue;
            error_ = errno;
            return 0;
        }
    }

    int fd_ = -1;
    std::unique_ptr<std::istream> stream_;
    std::unique_ptr<char[]> buf_;
    std::size_t begin_ = 0, end_ = 0;
    std::uint64_t offset_ = 0;  ///< file offset of buf_[0]
    bool eof_ = false;
    int error_ = 0;
};


/// What a format says when its header ends badly (HeaderLineReader), each to follow
/// "PATH: line N: ".
struct HeaderMessages {
    std::string empty_file;   ///< nothing at all: "expected 'ply' (empty file)"
    std::string ends_early;   ///< nothing after line 1: "expected 'end_header' before the end of the file"
    std::string too_long;     ///< beyond the header's size limit
    std::string no_line_end;  ///< a last line without its LF
    std::string nul_byte;     ///< a line holding a NUL byte
};

/// A text header line by line (PLY's, PCD's): up to '\n' (not kept; a '\r' before it
/// dropped), within max_bytes for the whole header, no NUL byte. `line`, the reader's
/// line number (which its messages name), counts the lines from 1; the input after the
/// last line read is the data.
class HeaderLineReader {
public:
    HeaderLineReader(Source& in, std::uint64_t& line, std::size_t max_bytes, HeaderMessages messages)
        : in_(in), line_(line), max_bytes_(max_bytes), m_(std::move(messages)) {
        line_ = 0;
    }
    /// The next line; `fail(what)` (which throws) when there is none as the rules want.
    template <class Fail>
    std::string next(Fail&& fail) {
        ++line_;
        std::size_t n = 0;
        while (true) {
            const std::size_t avail = in_.fill(n + 1);
            const void* nl = avail > n ? std::memchr(in_.data() + n, '\n', avail - n) : nullptr;
            if (nl != nullptr) {
                n = std::size_t(static_cast<const char*>(nl) - in_.data());
                break;
            }
            if (avail <= n || avail >= max_bytes_) {
                n = avail;
                break;
            }
            n = avail;
        }
        const bool has_newline = n < in_.available() && in_.data()[n] == '\n';
        if (!has_newline && n == 0) fail(line_ == 1 ? m_.empty_file : m_.ends_early);
        bytes_ += n + 1;
        if (bytes_ > max_bytes_) fail(m_.too_long);
        if (!has_newline) fail(m_.no_line_end);
        std::string text(in_.data(), n);
        in_.consume(n + 1);
        if (!text.empty() && text.back() == '\r') text.pop_back();
        if (text.find('\0') != std::string::npos) fail(m_.nul_byte);
        return text;
    }

private:
    Source& in_;
    std::uint64_t& line_;
    std::size_t max_bytes_;
    HeaderMessages m_;
    std::uint64_t bytes_ = 0;
};

/// Opens a regular file for reading, its size in `size`; an E naming the path otherwise
/// (`kind`: "a PLY file", "a PCD file", "a PLY file or a PCD file": what is read).
template <class E>
int open_regular(const std::string& path, std::uint64_t& size, const char* kind) {
    // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) throw E(path + ": cannot open for reading: " + std::strerror(errno));
    struct stat st;
    if (::fstat(fd, &st) != 0) {
        const int err = errno;
        ::close(fd);
        throw E(path + ": cannot inspect: " + std::strerror(err));
    }
    if (!S_ISREG(st.st_mode)) {
        ::close(fd);
        if (S_ISDIR(st.st_mode)) throw E(path + ": is a directory, not " + std::string(kind));
        throw E(path + ": is not a regular file (a pipe, FIFO, socket or device): reading " + std::string(kind) +
                " needs a file whose size can be checked");
    }
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    size = std::uint64_t(st.st_size);
    return fd;
}

enum class Parsed { ok, malformed, out_of_range };

/// Parses an ascii value of type V: an optional sign ('+' too), then what
/// std::from_chars reads (integers may be written "3.0" or "1e2"; floats may be inf or
/// nan). A float value beyond the type's range is out_of_range; one below its smallest
/// subnormal rounds to a signed zero.
template <class V>
Parsed parse_ascii(std::string_view tok, V& out) {
    if (tok.size() > 1 && tok[0] == '+' && tok[1] != '-' && tok[1] != '+') tok.remove_prefix(1);
    const char* b = tok.data();
    const char* e = b + tok.size();
    if constexpr (std::is_integral_v<V> && sizeof(V) == 8) {
        // (64-bit: every value, also beyond long long's range for uint64)
        V v;
        const auto r = std::from_chars(b, e, v);
        if (r.ptr == e && r.ec == std::errc()) {
            out = v;
            return Parsed::ok;
        }
        if (r.ptr == e && r.ec == std::errc::result_out_of_range) return Parsed::out_of_range;
    }
    if constexpr (std::is_integral_v<V>) {
        long long v;
        auto r = std::from_chars(b, e, v);
        if (r.ec == std::errc() && r.ptr == e) {
            if (!std::in_range<V>(v)) return Parsed::out_of_range;  // (uint64's max is no long long)
            out = V(v);
            return Parsed::ok;
        }
        // An integral value written with a fraction or exponent ("3.0", "1e2"), with at
        // most 15 significant digits: a double holds those exactly, so a text that is
        // not whole ("4294967294.9999999") never reads as a whole number.
        int digits = 0;
        bool leading = true;
        for (const char* c = b; c != e && *c != 'e' && *c != 'E'; ++c) {
            if (*c < '0' || *c > '9') continue;
            leading = leading && *c == '0';
            digits += leading ? 0 : 1;
        }
        double d;
        r = std::from_chars(b, e, d);
        if (r.ec != std::errc() || r.ptr != e || digits > 15 || !(d == std::floor(d))) return Parsed::malformed;
        if (d < double(std::numeric_limits<V>::min()) || d > double(std::numeric_limits<V>::max()))
            return Parsed::out_of_range;
        out = V(d);
        return Parsed::ok;
    } else {
        auto r = std::from_chars(b, e, out);
        if (r.ptr != e) return Parsed::malformed;
        if (r.ec == std::errc()) return Parsed::ok;
        if (r.ec != std::errc::result_out_of_range) return Parsed::malformed;
        // Out of range: overflow is an error; a value below the smallest subnormal rounds
        // to a signed zero, as a correctly rounded conversion would.
        long double wide;
        r = std::from_chars(b, e, wide);
        if (r.ec == std::errc() && r.ptr == e) {
            if (std::fabs(wide) > (long double)std::numeric_limits<V>::max()) return Parsed::out_of_range;
            out = V(wide);
            return Parsed::ok;
        }
        const std::string_view t(b, tok.size() - std::size_t(b - tok.data()));
        const auto ex = t.find_first_of("eE");
        if (ex != std::string_view::npos && ex + 1 < t.size() && t[ex + 1] == '-') {
            out = t[0] == '-' ? -V(0) : V(0);
            return Parsed::ok;
        }
        return Parsed::out_of_range;
    }
}

}  // namespace tframe::cloud::detail
