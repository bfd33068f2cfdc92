// tframe/serialize.hpp - portable serialization with cereal (paper §4: "platform
// independent"): every scalar type, the checked wrappers, and every batch, to
// cereal's portable binary archive (endianness-independent) or its JSON archive.
//
//   std::ofstream os("frames.bin", std::ios::binary);
//   tframe::save_binary(os, trajectory);          // or cereal::PortableBinaryOutputArchive
//   ...
//   tframe::MovingFrameBatch<double> back;
//   tframe::load_binary(is, back);                // load_json screens untrusted JSON first (json_screen.hpp)
//
// Round trips are bit-exact for float and double (q̇ and q̈ are stored as the classes hold
// them). Every object carries its format version (1); reading a truncated, corrupted or
// wrong-version archive throws (cereal::Exception or tframe::ArchiveError, both
// std::runtime_error) and never allocates more than the archive's own data justifies:
// batches are read in blocks, growing only as data arrives.
#pragma once

#include <cereal/archives/json.hpp>
#include <cereal/archives/portable_binary.hpp>
#include <cereal/cereal.hpp>
#include <cereal/types/array.hpp>
#include <cereal/types/string.hpp>
#include <cereal/types/vector.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <istream>
#include <iterator>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tframe/batch.hpp"
#include "tframe/checked.hpp"
#include "tframe/json_screen.hpp"
#include "tframe/tframe.hpp"

namespace tframe {

/// A well-formed archive whose content is not a valid tframe value.
class ArchiveError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

namespace detail {

inline constexpr std::uint32_t kArchiveVersion = 1;

inline void check_version(std::uint32_t version, const char* type);

/// Every object starts with its format version, checked on reading.
template <class Archive>
void save_version(Archive& ar) {
    ar(cereal::make_nvp("tframe_version", kArchiveVersion));
}
template <class Archive>
void load_version(Archive& ar, const char* type) {
    std::uint32_t version = 0;
    ar(cereal::make_nvp("tframe_version", version));
    check_version(version, type);
}

inline void check_version(std::uint32_t version, const char* type) {
    if (version != kArchiveVersion)
        throw ArchiveError(std::string("tframe: unsupported archive version ") + std::to_string(version) + " for " +
                           type + " (this build reads version " + std::to_string(kArchiveVersion) + ")");
}

template <class T, std::size_t N>
std::array<T, N> to_array(const T* p) {
    std::array<T, N> a;
    for (std::size_t i = 0; i < N; ++i) a[i] = p[i];
    return a;
}
template <class T>
std::array<T, 3> arr(const Vec3<T>& v) {
    return {v.x(), v.y(), v.z()};
}
template <class T>
std::array<T, 4> arr(const Quat<T>& q) {
    return {q.w(), q.x(), q.y(), q.z()};
}
template <class T>
Vec3<T> vec(const std::array<T, 3>& a, const char* what) {
    for (T x : a)
        if (!std::isfinite(x)) throw ArchiveError(std::string("tframe: archive holds a non-finite ") + what);
    return {a[0], a[1], a[2]};
}
template <class T>
Quat<T> quat(const std::array<T, 4>& a, const char* what) {
    for (T x : a)
        if (!std::isfinite(x)) throw ArchiveError(std::string("tframe: archive holds a non-finite ") + what);
    return {a[0], a[1], a[2], a[3]};
}
/// A stored rotation must be unit (to rounding): anything else is corruption.
template <class T>
Quat<T> unit_quat(const std::array<T, 4>& a) {
    const Quat<T> q = quat(a, "rotation");
    if (!(std::abs(q.squaredNorm() - T(1)) <= T(1e-3)))
        throw ArchiveError("tframe: archive holds a rotation that is not a unit quaternion (|q|² = " +
                           std::to_string(double(q.squaredNorm())) + ")");
    return q;
}

}  // namespace detail

// ---- scalar types ----

template <class Archive, class T>
void save(Archive& ar, const Frame<T>& f) {
    detail::save_version(ar);
    ar(cereal::make_nvp("pos", detail::arr(f.pos())), cereal::make_nvp("rot", detail::arr(f.rot())));
}
template <class Archive, class T>
void load(Archive& ar, Frame<T>& f) {
    detail::load_version(ar, "Frame");
    std::array<T, 3> p;
    std::array<T, 4> q;
    ar(cereal::make_nvp("pos", p), cereal::make_nvp("rot", q));
    f = Frame<T>::from_unit(detail::vec(p, "position"), detail::unit_quat(q));
}

template <class Archive, class T>
void save(Archive& ar, const MovingFrame<T>& f) {
    detail::save_version(ar);
    using detail::arr;
    ar(cereal::make_nvp("pos", arr(f.pos())), cereal::make_nvp("rot", arr(f.rot())),
       cereal::make_nvp("vel", arr(f.vel())), cereal::make_nvp("rot_dt", arr(f.rot_dt())),
       cereal::make_nvp("acc", arr(f.acc())), cereal::make_nvp("rot_dtdt", arr(f.rot_dtdt())));
}
template <class Archive, class T>
void load(Archive& ar, MovingFrame<T>& f) {
    detail::load_version(ar, "MovingFrame");
    std::array<T, 3> p, v, a;
    std::array<T, 4> q, qd, qdd;
    ar(cereal::make_nvp("pos", p), cereal::make_nvp("rot", q), cereal::make_nvp("vel", v),
       cereal::make_nvp("rot_dt", qd), cereal::make_nvp("acc", a), cereal::make_nvp("rot_dtdt", qdd));
    f = MovingFrame<T>::from_parts(detail::Unchecked{},
                                   Frame<T>::from_unit(detail::vec(p, "position"), detail::unit_quat(q)),
                                   detail::vec(v, "velocity"), detail::quat(qd, "rot_dt"),
                                   detail::vec(a, "acceleration"), detail::quat(qdd, "rot_dtdt"));
}

template <class Archive, class T>
void save(Archive& ar, const MovingPoint<T>& p) {
    detail::save_version(ar);
    ar(cereal::make_nvp("pos", detail::arr(p.pos)), cereal::make_nvp("vel", detail::arr(p.vel)),
       cereal::make_nvp("acc", detail::arr(p.acc)));
}
template <class Archive, class T>
void load(Archive& ar, MovingPoint<T>& p) {
    detail::load_version(ar, "MovingPoint");
    std::array<T, 3> x, v, a;
    ar(cereal::make_nvp("pos", x), cereal::make_nvp("vel", v), cereal::make_nvp("acc", a));
    p = MovingPoint<T>(detail::vec(x, "position"), detail::vec(v, "velocity"), detail::vec(a, "acceleration"));
}

// ---- batches: one block per component array ----

namespace detail {
/// Elements read per block: memory grows with the data actually present.
inline constexpr std::size_t kArchiveBlock = std::size_t(1) << 16;

/// The name of component k of a batch in text archives ("c" + k: spelled out, as GCC 12
/// reports a false -Wrestrict on string concatenation here).
inline const char* column_name(std::size_t k) {
    static constexpr const char* names[21] = {"c0",  "c1",  "c2",  "c3",  "c4",  "c5",  "c6",
                                              "c7",  "c8",  "c9",  "c10", "c11", "c12", "c13",
                                              "c14", "c15", "c16", "c17", "c18", "c19", "c20"};
    return names[k];
}
}  // namespace detail

template <class Archive, class T, std::size_t K>
void save(Archive& ar, const Soa<T, K>& b) {
    detail::save_version(ar);
    const std::uint64_t n = b.size();
    ar(cereal::make_nvp("size", n));
    for (std::size_t k = 0; k < K; ++k) {
        if constexpr (cereal::traits::is_text_archive<Archive>::value) {
            std::vector<T> column(b.component(k), b.component(k) + b.size());
            ar(cereal::make_nvp(detail::column_name(k), column));
        } else {
            ar(cereal::binary_data(b.component(k), b.size() * sizeof(T)));
        }
    }
}

template <class Archive, class T, std::size_t K>
void load(Archive& ar, Soa<T, K>& b) {
    detail::load_version(ar, "batch");
    std::uint64_t n = 0;
    ar(cereal::make_nvp("size", n));
    std::vector<std::vector<T>> columns(K);
    for (std::size_t k = 0; k < K; ++k) {
        if constexpr (cereal::traits::is_text_archive<Archive>::value) {
            ar(cereal::make_nvp(detail::column_name(k), columns[k]));
            if (columns[k].size() != n)
                throw ArchiveError("tframe: batch archive: component " + std::to_string(k) + " holds " +
                                   std::to_string(columns[k].size()) + " values, the size says " + std::to_string(n));
        } else {
            for (std::uint64_t done = 0; done < n;) {  // grows only as the data arrives
                const std::size_t m = std::size_t(std::min<std::uint64_t>(detail::kArchiveBlock, n - done));
                columns[k].resize(std::size_t(done) + m);
                ar(cereal::binary_data(columns[k].data() + done, m * sizeof(T)));
                done += m;
            }
        }
        for (T x : columns[k])
            if (!std::isfinite(x)) throw ArchiveError("tframe: batch archive holds a non-finite value");
    }
    Soa<T, K> fresh(static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < K; ++k) std::copy(columns[k].begin(), columns[k].end(), fresh.component(k));
    if constexpr (K == 7 || K == 21)
        for (std::size_t i = 0; i < fresh.size(); ++i) {
            std::array<T, 4> q;
            for (std::size_t c = 0; c < 4; ++c) q[c] = fresh.component(detail::layout::rot + c)[i];
            (void)detail::unit_quat(q);
        }
    b = std::move(fresh);
}

// ---- checked wrappers ----

namespace detail {
/// Frame names: a JSON string, or in binary a length and the bytes. The length is
/// checked before anything is allocated (cereal's own string loader trusts it).
inline constexpr std::uint64_t kMaxFrameName = 4096;
template <class Archive>
void save_name(Archive& ar, const char* key, std::string_view name) {
    if constexpr (cereal::traits::is_text_archive<Archive>::value) {
        ar(cereal::make_nvp(key, std::string(name)));
    } else {
        ar(static_cast<std::uint64_t>(name.size()));
        ar(cereal::binary_data(name.data(), name.size()));
    }
}
template <class Archive>
std::string load_name(Archive& ar, const char* key) {
    std::string name;
    if constexpr (cereal::traits::is_text_archive<Archive>::value) {
        ar(cereal::make_nvp(key, name));
    } else {
        std::uint64_t n = 0;
        ar(n);
        if (n > kMaxFrameName)
            throw ArchiveError("tframe: archive holds a frame name of " + std::to_string(n) + " bytes (at most " +
                               std::to_string(kMaxFrameName) + ")");
        name.resize(static_cast<std::size_t>(n));
        ar(cereal::binary_data(name.data(), name.size()));
    }
    if (name.size() > kMaxFrameName) throw ArchiveError("tframe: archive holds a frame name that is too long");
    return name;
}
}  // namespace detail

template <class Archive, class F>
void save(Archive& ar, const Named<F>& x) {
    detail::save_version(ar);
    detail::save_name(ar, "child", x.child());
    detail::save_name(ar, "parent", x.parent());
    ar(cereal::make_nvp("value", x.value()));
}
template <class Archive, class F>
void load(Archive& ar, Named<F>& x) {
    detail::load_version(ar, "Named");
    const std::string child = detail::load_name(ar, "child");
    const std::string parent = detail::load_name(ar, "parent");
    F value;
    ar(cereal::make_nvp("value", value));
    if constexpr (Named<F>::is_point)
        x = Named<F>(std::move(value), child);
    else
        x = Named<F>(std::move(value), child, parent);
}

template <class Archive, class F, class C, class P>
void save(Archive& ar, const Typed<F, C, P>& x) {
    detail::save_version(ar);
    ar(cereal::make_nvp("value", x.value()));
}
template <class Archive, class F, class C, class P>
void load(Archive& ar, Typed<F, C, P>& x) {
    detail::load_version(ar, "Typed");
    ar(cereal::make_nvp("value", x.value()));
}

// ---- entry points ----

namespace detail {
/// The check of tframe 0.1: a number whose decimal exponent, measured from its last
/// digit, lies outside [-347, 340] (from its first digit, above 340), on which RapidJSON
/// 1.1.0 can read out of its table of powers of ten, e.g. "0.000…0" with 400 zeros.
inline void check_json_exponents(std::string_view text) {
    bool in_string = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\')
                ++i;
            else if (c == '"')
                in_string = false;
            continue;
        }
        if (c == '"') {
            in_string = true;
            continue;
        }
        if (!(c == '-' || (c >= '0' && c <= '9'))) continue;
        const std::size_t start = i;
        long int_digits = 0, frac_digits = 0, exponent = 0, exp_digits = 0, exp_sign = 1;
        enum { integer, fraction, exp } part = integer;
        for (; i < text.size(); ++i) {
            const char d = text[i];
            if (d >= '0' && d <= '9') {
                if (part == integer)
                    ++int_digits;
                else if (part == fraction)
                    ++frac_digits;
                else if (++exp_digits <= 6)
                    exponent = exponent * 10 + (d - '0');
            } else if (d == '.') {
                part = fraction;
            } else if (d == 'e' || d == 'E') {
                part = exp;
            } else if (d == '-' && part == exp) {
                exp_sign = -1;
            } else if (!(d == '-' || d == '+')) {
                break;
            }
        }
        const long e = exp_sign * exponent;
        if (exp_digits > 6 || e - frac_digits < -347 || e + int_digits > 340)
            throw ArchiveError("tframe: JSON number at byte offset " + std::to_string(start) +
                               " is out of range for a double ('" +
                               std::string(text.substr(start, std::min<std::size_t>(i - start, 40))) + "')");
        --i;
    }
}

}  // namespace detail

/// Deprecated: screen the text with screen_json (json_screen.hpp) and parse its result;
/// load_json does. Throws ArchiveError if screen_json rejects the text (nesting deeper
/// than kJsonMaxDepth, a malformed number, a number out of double range: 1e-325 too) or
/// if a number's exponent lies outside the range above. A text that passes can still be
/// misread by RapidJSON (mantissas of over 19 digits can come back 1 ulp off, "-0" as
/// +0): only screen_json's output is read exactly.
inline void check_json_numbers(std::string_view text) {
    detail::check_json_exponents(text);
    try {
        (void)screen_json(text);
    } catch (const JsonScreenError& e) {
        throw ArchiveError(std::string("tframe: JSON ") + e.what());
    }
}

/// Writes x to a portable binary archive (little-endian unless big_endian).
template <class X>
void save_binary(std::ostream& os, const X& x, bool big_endian = false) {
    cereal::PortableBinaryOutputArchive ar(os, big_endian ? cereal::PortableBinaryOutputArchive::Options::BigEndian()
                                                          : cereal::PortableBinaryOutputArchive::Options::LittleEndian());
    ar(x);
}
/// Reads x from a portable binary archive of either endianness.
template <class X>
void load_binary(std::istream& is, X& x) {
    cereal::PortableBinaryInputArchive ar(is);
    ar(x);
}
/// Writes x as JSON.
template <class X>
void save_json(std::ostream& os, const X& x) {
    cereal::JSONOutputArchive ar(os);
    ar(cereal::make_nvp("tframe", x));
}
/// Reads x from JSON written by save_json: the safe way to read JSON from an untrusted
/// source. The text is screened first (screen_json: nesting at most kJsonMaxDepth,
/// every number read as its correctly rounded double, numbers out of double range
/// rejected), which throws ArchiveError naming the byte offset.
template <class X>
void load_json(std::istream& is, X& x) {
    const std::string text((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
    std::optional<ScreenedJson> checked;
    try {
        checked = screen_json(text);
    } catch (const JsonScreenError& e) {
        throw ArchiveError(std::string("tframe: JSON ") + e.what());
    }
    std::istringstream screened(checked->text());
    cereal::JSONInputArchive ar(screened);
    ar(cereal::make_nvp("tframe", x));
}

}  // namespace tframe
