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
// them). Every object carries its format version (save writes 3; 1 to 3 are read), from
// version 3 its class ("class": "Frame<double>"; a code in binary archives), and from
// version 2 ends with a CRC-32C of its values in one canonical byte order ("checksum":
// the same number in little- and big-endian archives and in JSON). Binary archives must
// carry it; in JSON it is checked when present and may be left out, so a file written or
// edited by hand loads. load_binary and load_json throw tframe::ArchiveError
// (docs/errors.md) and tell the failures apart: an archive of another class ("holds a
// MovingFrame<double> archive, not a Frame<double>"; in JSON of any version, by its
// fields), a truncated input ("truncated"), bytes after the archive ("trailing"), a
// corrupted one ("checksum mismatch"), a wrong version; they never allocate more than
// the archive's own data justifies: batches are read in blocks, growing only as data
// arrives.
//
// Invariants on load (docs/notation.md §2, detail::stored_motion): a stored rotation
// must be unit within 8ε (version 1: 1e-3) and is normalized as the constructors do; a
// stored q̇ or q̈ that misses its invariant (q·q̇ = 0, q·q̈ = −¼|ω|²) beyond 8ε is
// re-projected as set_rot_dt / set_rot_dtdt do, keeping ω and α; save writes frames by
// the same rule, so every saved frame loads bit-exact.
#pragma once

#include <cereal/archives/json.hpp>
#include <cereal/archives/portable_binary.hpp>
#include <cereal/cereal.hpp>
#include <cereal/types/array.hpp>
#include <cereal/types/string.hpp>
#include <cereal/types/vector.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <istream>
#include <iterator>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "tframe/batch.hpp"
#include "tframe/checked.hpp"
#include "tframe/detail/messages.hpp"
#include "tframe/error.hpp"
#include "tframe/json_screen.hpp"
#include "tframe/tframe.hpp"

namespace tframe {

/// A well-formed archive whose content is not a valid tframe value.
class ArchiveError : public FormatError {
public:
    using FormatError::FormatError;
};

namespace detail {

/// The format version save writes, and the oldest one load still reads.
///   1: the values as held, no checksum.
///   2: every object ends with a CRC-32C of its values ("checksum"), and what save
///      writes meets the invariants to within a few ε (see "Invariants on load" above).
///   3: every object says its class after its version ("class", ArchiveClass).
inline constexpr std::uint32_t kArchiveVersion = 3;
inline constexpr std::uint32_t kOldestArchiveVersion = 1;

/// The class of an archived object (version 3): in binary archives a code, 16 × the
/// class + 1 for float or 2 for double (0 for the wrappers, whose value says its own),
/// in JSON its name. The code is in the checksum in both.
struct ArchiveClass {
    std::uint32_t code;
    const char* name;
};
inline constexpr ArchiveClass kArchiveClasses[] = {
    {0x11, "Frame<float>"},        {0x12, "Frame<double>"},
    {0x21, "MovingFrame<float>"},  {0x22, "MovingFrame<double>"},
    {0x31, "MovingPoint<float>"},  {0x32, "MovingPoint<double>"},
    {0x41, "Points<float>"},       {0x42, "Points<double>"},
    {0x51, "MovingPoints<float>"}, {0x52, "MovingPoints<double>"},
    {0x61, "FrameBatch<float>"},   {0x62, "FrameBatch<double>"},
    {0x71, "MovingFrameBatch<float>"}, {0x72, "MovingFrameBatch<double>"},
    {0x80, "Named"},               {0x90, "Typed"},
};
/// The name of a class code, or nullptr.
inline const char* archive_class_name(std::uint32_t code) {
    for (const ArchiveClass& c : kArchiveClasses)
        if (c.code == code) return c.name;
    return nullptr;
}
/// The code of a class name, or 0.
inline std::uint32_t archive_class_code(std::string_view name) {
    for (const ArchiveClass& c : kArchiveClasses)
        if (name == c.name) return c.code;
    return 0;
}
template <class T>
inline constexpr std::uint32_t kScalarCode = std::is_same_v<T, float> ? 1 : 2;
/// The class code of X (ArchiveClass), 0 for a type that is not archived.
template <class X>
struct ArchiveClassOf {
    static constexpr std::uint32_t code = 0;
};
template <class T>
struct ArchiveClassOf<Frame<T>> {
    static constexpr std::uint32_t code = 0x10 | kScalarCode<T>;
};
template <class T>
struct ArchiveClassOf<MovingFrame<T>> {
    static constexpr std::uint32_t code = 0x20 | kScalarCode<T>;
};
template <class T>
struct ArchiveClassOf<MovingPoint<T>> {
    static constexpr std::uint32_t code = 0x30 | kScalarCode<T>;
};
template <class T, std::size_t K>
struct ArchiveClassOf<Soa<T, K>> {
    static constexpr std::uint32_t code = (K == components(Kind::point)          ? 0x40u
                                           : K == components(Kind::moving_point) ? 0x50u
                                           : K == components(Kind::frame)        ? 0x60u
                                                                                 : 0x70u) |
                                          kScalarCode<T>;
};
template <class F>
struct ArchiveClassOf<Named<F>> {
    static constexpr std::uint32_t code = 0x80;
};
template <class F, class C, class P>
struct ArchiveClassOf<Typed<F, C, P>> {
    static constexpr std::uint32_t code = 0x90;
};
/// "Frame<double>", … : what messages call the archive of X.
template <class X>
const char* archive_class_of() {
    const char* name = archive_class_name(ArchiveClassOf<X>::code);
    return name ? name : "tframe";
}

using Crc32cTable = std::array<std::array<std::uint32_t, 256>, 8>;
/// t[0][b] is the CRC of byte b; t[s][b] that of b followed by s zero bytes.
constexpr Crc32cTable make_crc32c_table() {
    Crc32cTable t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
        std::uint32_t c = i;
        for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
        t[0][i] = c;
    }
    for (std::size_t s = 1; s < 8; ++s)
        for (std::size_t i = 0; i < 256; ++i) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xFF];
    return t;
}
inline constexpr Crc32cTable kCrc32cTable = make_crc32c_table();

/// CRC-32C (Castagnoli polynomial 0x1EDC6F41, reflected 0x82F63B78; the checksum of
/// iSCSI, ext4 and SSE4.2's crc32 instruction), eight bytes per step ("slicing by 8").
/// It detects every error of up to 3 bits and every burst of up to 32 bits in the
/// archives tframe writes. crc32c("123456789") = 0xE3069283.
class Crc32c {
public:
    void bytes(const unsigned char* p, std::size_t n) {
        const Crc32cTable& t = kCrc32cTable;
        std::uint32_t c = crc_;
        for (; n >= 8; n -= 8, p += 8) {
            c ^= std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
            c = t[7][c & 0xFF] ^ t[6][(c >> 8) & 0xFF] ^ t[5][(c >> 16) & 0xFF] ^ t[4][c >> 24] ^ t[3][p[4]] ^
                t[2][p[5]] ^ t[1][p[6]] ^ t[0][p[7]];
        }
        for (; n > 0; --n, ++p) c = t[0][(c ^ *p) & 0xFF] ^ (c >> 8);
        crc_ = c;
    }
    std::uint32_t value() const { return ~crc_; }

private:
    std::uint32_t crc_ = 0xFFFFFFFFu;
};

/// The checksum of an object's values, each fed as its little-endian bytes: one value
/// has one checksum whatever the archive's or the machine's byte order (and the JSON
/// archive, which holds the same values, carries the same number).
class Checksum {
public:
    template <class T>
    void add(const T* values, std::size_t n) {
        static_assert(std::is_arithmetic_v<T>);
        if constexpr (std::endian::native == std::endian::little || sizeof(T) == 1) {
            crc_.bytes(reinterpret_cast<const unsigned char*>(values), n * sizeof(T));
        } else {
            for (std::size_t i = 0; i < n; ++i) {
                unsigned char b[sizeof(T)];
                std::memcpy(b, values + i, sizeof(T));
                std::reverse(b, b + sizeof(T));
                crc_.bytes(b, sizeof(T));
            }
        }
    }
    template <class T>
    void add(const T& value) {
        add(&value, 1);
    }
    std::uint32_t value() const { return crc_.value(); }

private:
    Crc32c crc_;
};

/// Writes one object: its version first, its checksum last (every field between goes
/// through field() or is added to sum()).
template <class Archive>
class ObjectWriter {
public:
    ObjectWriter(Archive& ar, std::uint32_t class_code) : ar_(ar) {
        ar_(cereal::make_nvp("tframe_version", kArchiveVersion));
        sum_.add(kArchiveVersion);
        if constexpr (cereal::traits::is_text_archive<Archive>::value)
            ar_(cereal::make_nvp("class", std::string(archive_class_name(class_code))));
        else
            ar_(cereal::make_nvp("class", class_code));
        sum_.add(class_code);
    }
    template <class V>
    void field(const char* name, const V& v) {
        if constexpr (std::is_arithmetic_v<V>)
            sum_.add(v);
        else
            sum_.add(v.data(), v.size());
        ar_(cereal::make_nvp(name, v));
    }
    Archive& archive() { return ar_; }
    Checksum& sum() { return sum_; }
    void finish() { ar_(cereal::make_nvp("checksum", sum_.value())); }

private:
    Archive& ar_;
    Checksum sum_;
};

/// Reads one object written by ObjectWriter (any version from kOldestArchiveVersion):
/// the class first (version 3), so that an archive of another class says so; finish()
/// compares the checksum (version 2) before the caller validates any value, so a
/// corrupted archive says so. In JSON the checksum may be left out (a file edited by
/// hand), and a field after the values is an error of any version (the archive of
/// another class: a MovingFrame read as a Frame); in binary the checksum is required.
template <class Archive>
class ObjectReader {
public:
    static constexpr bool kText = cereal::traits::is_text_archive<Archive>::value;

    ObjectReader(Archive& ar, std::uint32_t class_code) : ar_(ar), type_(archive_class_name(class_code)) {
        ar_(cereal::make_nvp("tframe_version", version_));
        if (version_ < kOldestArchiveVersion || version_ > kArchiveVersion)
            throw ArchiveError("tframe: unsupported archive version " + std::to_string(version_) + " for " + type_ +
                               " (this build reads versions " + std::to_string(kOldestArchiveVersion) + " to " +
                               std::to_string(kArchiveVersion) + ")");
        sum_.add(version_);
        if (version_ < 3) return;
        std::uint32_t stored = 0;
        std::string found;
        if constexpr (kText) {
            ar_(cereal::make_nvp("class", found));
            stored = archive_class_code(found);
            if (stored == 0) found = "'" + detail::excerpt(found) + "' (no tframe class)";
        } else {
            ar_(cereal::make_nvp("class", stored));
            const char* name = archive_class_name(stored);
            char code[16];
            std::snprintf(code, sizeof code, "0x%x", unsigned(stored));
            found = name ? name : std::string("class ") + code + " (no tframe class)";
        }
        if (stored != class_code)
            throw ArchiveError("tframe: wrong class: the archive holds " + found + ", not " + type_);
        sum_.add(stored);
    }
    std::uint32_t version() const { return version_; }
    template <class V>
    V field(const char* name) {
        V v{};
        ar_(cereal::make_nvp(name, v));
        if constexpr (std::is_arithmetic_v<V>)
            sum_.add(v);
        else
            sum_.add(v.data(), v.size());
        return v;
    }
    Archive& archive() { return ar_; }
    Checksum& sum() { return sum_; }
    void finish() {
        if constexpr (std::is_same_v<Archive, cereal::JSONInputArchive>) {
            const char* next = ar_.getNodeName();
            if (next == nullptr) return;  // the checksum left out
            if (version_ < 2 || std::string_view(next) != "checksum")
                throw ArchiveError(std::string("tframe: wrong class: the ") + type_ + " archive has a field '" +
                                   detail::excerpt(next) + "' after its values (an archive of another class?)");
        }
        if (version_ < 2) return;
        std::uint32_t stored = 0;
        ar_(cereal::make_nvp("checksum", stored));
        if (stored != sum_.value()) {
            char text[64];
            std::snprintf(text, sizeof text, "stored 0x%08x, computed 0x%08x", unsigned(stored), unsigned(sum_.value()));
            throw ArchiveError(std::string("tframe: checksum mismatch in a ") + type_ + " archive (" + text +
                               "): the archive is corrupted" +
                               (version_ < 3 ? ", or holds another class (version " + std::to_string(version_) +
                                                   " archives do not say their class)"
                                             : std::string()));
        }
    }
    /// ||q|² − 1| a stored rotation may show: version 1 wrote frames as held (a composed
    /// frame's q drifts), so it keeps the bound it always had, 1e-3; version 2 writes
    /// them within 4ε, and allows 8ε.
    template <class T>
    T unit_tolerance() const {
        return version_ < 2 ? T(1e-3) : kInvariantTolerance<T>;
    }

private:
    Archive& ar_;
    const char* type_;
    std::uint32_t version_ = 0;
    Checksum sum_;
};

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
    const Vec3<T> v(a[0], a[1], a[2]);
    return checked_finite<T, ArchiveError>(v, "tframe: archive", what);
}
template <class T>
Quat<T> quat(const std::array<T, 4>& a) {
    return {a[0], a[1], a[2], a[3]};
}

inline constexpr const char* kWhere = "tframe: archive";
inline constexpr const char* kSaving = "tframe: saving";

/// What save writes for a frame: the rule of stored_motion with no bound on |q|
/// (a drifted q is normalized, an inconsistent q̇ or q̈ re-projected); bit for bit the
/// frame itself when it meets the invariants, as every frame from the constructors and
/// setters does. So a saved frame loads bit-exact, and loads the same in any version.
template <class T>
Quat<T> archived_rot(const Quat<T>& q) {
    return stored_unit<T, ArchiveError>(q, std::numeric_limits<T>::infinity(), kSaving);
}
template <class T>
std::pair<Quat<T>, Rates<T>> archived_motion(const Quat<T>& q, const Quat<T>& q_dt, const Quat<T>& q_dtdt) {
    return stored_motion<T, ArchiveError>(q, q_dt, q_dtdt, std::numeric_limits<T>::infinity(), kSaving);
}

}  // namespace detail

// ---- scalar types ----

template <class Archive, class T>
void save(Archive& ar, const Frame<T>& f) {
    detail::ObjectWriter<Archive> w(ar, detail::ArchiveClassOf<Frame<T>>::code);
    w.field("pos", detail::arr(f.pos()));
    w.field("rot", detail::arr(detail::archived_rot(f.rot())));
    w.finish();
}
template <class Archive, class T>
void load(Archive& ar, Frame<T>& f) {
    detail::ObjectReader<Archive> r(ar, detail::ArchiveClassOf<Frame<T>>::code);
    const auto p = r.template field<std::array<T, 3>>("pos");
    const auto q = r.template field<std::array<T, 4>>("rot");
    r.finish();
    f = Frame<T>::from_unit(detail::vec(p, "position"),
                            detail::stored_unit<T, ArchiveError>(detail::quat(q), r.template unit_tolerance<T>(),
                                                                 detail::kWhere));
}

template <class Archive, class T>
void save(Archive& ar, const MovingFrame<T>& f) {
    using detail::arr;
    const auto [q, rates] = detail::archived_motion(f.rot(), f.rot_dt(), f.rot_dtdt());
    detail::ObjectWriter<Archive> w(ar, detail::ArchiveClassOf<MovingFrame<T>>::code);
    w.field("pos", arr(f.pos()));
    w.field("rot", arr(q));
    w.field("vel", arr(f.vel()));
    w.field("rot_dt", arr(rates.rot_dt));
    w.field("acc", arr(f.acc()));
    w.field("rot_dtdt", arr(rates.rot_dtdt));
    w.finish();
}
template <class Archive, class T>
void load(Archive& ar, MovingFrame<T>& f) {
    using A3 = std::array<T, 3>;
    using A4 = std::array<T, 4>;
    detail::ObjectReader<Archive> r(ar, detail::ArchiveClassOf<MovingFrame<T>>::code);
    const auto p = r.template field<A3>("pos");
    const auto q = r.template field<A4>("rot");
    const auto v = r.template field<A3>("vel");
    const auto qd = r.template field<A4>("rot_dt");
    const auto a = r.template field<A3>("acc");
    const auto qdd = r.template field<A4>("rot_dtdt");
    r.finish();
    using detail::quat;
    using detail::vec;
    const auto [unit, rates] = detail::stored_motion<T, ArchiveError>(quat(q), quat(qd), quat(qdd),
                                                                      r.template unit_tolerance<T>(), detail::kWhere);
    f = MovingFrame<T>::from_parts(detail::Unchecked{}, Frame<T>::from_unit(vec(p, "position"), unit),
                                   vec(v, "velocity"), rates.rot_dt, vec(a, "acceleration"), rates.rot_dtdt);
}

template <class Archive, class T>
void save(Archive& ar, const MovingPoint<T>& p) {
    detail::ObjectWriter<Archive> w(ar, detail::ArchiveClassOf<MovingPoint<T>>::code);
    w.field("pos", detail::arr(p.pos()));
    w.field("vel", detail::arr(p.vel()));
    w.field("acc", detail::arr(p.acc()));
    w.finish();
}
template <class Archive, class T>
void load(Archive& ar, MovingPoint<T>& p) {
    using A3 = std::array<T, 3>;
    detail::ObjectReader<Archive> r(ar, detail::ArchiveClassOf<MovingPoint<T>>::code);
    const auto x = r.template field<A3>("pos");
    const auto v = r.template field<A3>("vel");
    const auto a = r.template field<A3>("acc");
    r.finish();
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

/// Applies a frame rule to element i of a batch of frames (K = 7 or 21): `rot` for the
/// rotation, `motion` for {q, q̇, q̈}. Returns whether it changes anything, and writes
/// the result back when `write` (never through read-only arrays, P = const T*).
template <class T, std::size_t K, class RotRule, class MotionRule, class P>
bool apply_frame_rule(P const* c, std::size_t i, RotRule rot, MotionRule motion, bool write = true) {
    constexpr bool writable = std::is_same_v<P, T*>;
    const Quat<T> q = get4(c + layout::rot, i);
    if constexpr (K == components(Kind::frame)) {
        const Quat<T> u = rot(q);
        if (u.coeffs() == q.coeffs()) return false;
        if constexpr (writable)
            if (write) put4(c + layout::rot, i, u);
        return true;
    } else {
        const Quat<T> qd = get4(c + layout::rot_dt, i), qdd = get4(c + layout::rot_dtdt, i);
        const auto [u, rates] = motion(q, qd, qdd);
        if (u.coeffs() == q.coeffs() && rates.rot_dt.coeffs() == qd.coeffs() && rates.rot_dtdt.coeffs() == qdd.coeffs())
            return false;
        if constexpr (writable)
            if (write)
                put4(c + layout::rot, i, u), put4(c + layout::rot_dt, i, rates.rot_dt),
                    put4(c + layout::rot_dtdt, i, rates.rot_dtdt);
        return true;
    }
}
}  // namespace detail

/// Batches: the size, then each component array (in binary one block, in JSON an array
/// "c<k>"), then the checksum over all of them. A batch of frames is written as
/// archived_motion / archived_rot would write each element (a copy is made only when
/// some element needs it).
template <class Archive, class T, std::size_t K>
void save(Archive& ar, const Soa<T, K>& b) {
    const Soa<T, K>* out = &b;
    Soa<T, K> projected;
    if constexpr (is_frame_kind(detail::kind_with<K>)) {
        for (std::size_t i = 0; i < b.size(); ++i) {
            if (out == &b) {  // b itself is only read
                if (!detail::apply_frame_rule<T, K>(b.components(), i, detail::archived_rot<T>,
                                                    detail::archived_motion<T>, false))
                    continue;
                projected = b;  // the first element that changes: from here on, work on a copy
                out = &projected;
            }
            detail::apply_frame_rule<T, K>(projected.components(), i, detail::archived_rot<T>,
                                           detail::archived_motion<T>);
        }
    }
    detail::ObjectWriter<Archive> w(ar, detail::ArchiveClassOf<Soa<T, K>>::code);
    const std::uint64_t n = out->size();
    w.field("size", n);
    for (std::size_t k = 0; k < K; ++k) {
        w.sum().add(out->component(k), out->size());
        if constexpr (cereal::traits::is_text_archive<Archive>::value) {
            std::vector<T> column(out->component(k), out->component(k) + out->size());
            ar(cereal::make_nvp(detail::column_name(k), column));
        } else {
            ar(cereal::binary_data(out->component(k), out->size() * sizeof(T)));
        }
    }
    w.finish();
}

/// Reads a batch; every value must be finite, and a batch of frames follows the rule
/// of the scalar frames element by element (an error names the element).
template <class Archive, class T, std::size_t K>
void load(Archive& ar, Soa<T, K>& b) {
    detail::ObjectReader<Archive> r(ar, detail::ArchiveClassOf<Soa<T, K>>::code);
    const auto n = r.template field<std::uint64_t>("size");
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
        r.sum().add(columns[k].data(), columns[k].size());
    }
    r.finish();
    for (std::size_t k = 0; k < K; ++k)
        for (std::size_t i = 0; i < columns[k].size(); ++i)
            if (!std::isfinite(columns[k][i]))
                throw ArchiveError("tframe: batch archive holds a non-finite value (component " + std::to_string(k) +
                                   " of element " + std::to_string(i) + ")");
    Soa<T, K> fresh(static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < K; ++k) {
        std::copy(columns[k].begin(), columns[k].end(), fresh.component(k));
        std::vector<T>().swap(columns[k]);
    }
    if constexpr (is_frame_kind(detail::kind_with<K>)) {
        const T tol = r.template unit_tolerance<T>();
        const auto rot = [tol](const Quat<T>& q) {
            return detail::stored_unit<T, ArchiveError>(q, tol, "tframe: batch archive");
        };
        const auto motion = [tol](const Quat<T>& q, const Quat<T>& qd, const Quat<T>& qdd) {
            return detail::stored_motion<T, ArchiveError>(q, qd, qdd, tol, "tframe: batch archive");
        };
        for (std::size_t i = 0; i < fresh.size(); ++i) {
            try {
                detail::apply_frame_rule<T, K>(fresh.components(), i, rot, motion);
            } catch (const ArchiveError& e) {
                throw ArchiveError(std::string(e.what()) + " (element " + std::to_string(i) + " of " +
                                   std::to_string(n) + ")");
            }
        }
    }
    b = std::move(fresh);
}

// ---- checked wrappers ----

namespace detail {
/// Frame names: a JSON string, or in binary a length and the bytes. The length is
/// checked before anything is allocated (cereal's own string loader trusts it). Both
/// go into the object's checksum.
inline constexpr std::uint64_t kMaxFrameName = 4096;
template <class Archive>
void save_name(ObjectWriter<Archive>& w, const char* key, std::string_view name) {
    w.sum().add(static_cast<std::uint64_t>(name.size()));
    w.sum().add(name.data(), name.size());
    if constexpr (cereal::traits::is_text_archive<Archive>::value) {
        w.archive()(cereal::make_nvp(key, std::string(name)));
    } else {
        w.archive()(static_cast<std::uint64_t>(name.size()));
        w.archive()(cereal::binary_data(name.data(), name.size()));
    }
}
template <class Archive>
std::string load_name(ObjectReader<Archive>& r, const char* key) {
    std::string name;
    if constexpr (cereal::traits::is_text_archive<Archive>::value) {
        r.archive()(cereal::make_nvp(key, name));
    } else {
        std::uint64_t n = 0;
        r.archive()(n);
        if (n > kMaxFrameName)
            throw ArchiveError("tframe: archive holds a frame name of " + std::to_string(n) + " bytes (at most " +
                               std::to_string(kMaxFrameName) + ")");
        name.resize(static_cast<std::size_t>(n));
        r.archive()(cereal::binary_data(name.data(), name.size()));
    }
    if (name.size() > kMaxFrameName) throw ArchiveError("tframe: archive holds a frame name that is too long");
    r.sum().add(static_cast<std::uint64_t>(name.size()));
    r.sum().add(name.data(), name.size());
    return name;
}
}  // namespace detail

/// Named: the names (in the checksum), then the value as its own object.
template <class Archive, class F>
void save(Archive& ar, const Named<F>& x) {
    detail::ObjectWriter<Archive> w(ar, detail::ArchiveClassOf<Named<F>>::code);
    detail::save_name(w, "child", x.child());
    detail::save_name(w, "parent", x.parent());
    ar(cereal::make_nvp("value", x.value()));
    w.finish();
}
template <class Archive, class F>
void load(Archive& ar, Named<F>& x) {
    detail::ObjectReader<Archive> r(ar, detail::ArchiveClassOf<Named<F>>::code);
    const std::string child = detail::load_name(r, "child");
    const std::string parent = detail::load_name(r, "parent");
    F value;
    ar(cereal::make_nvp("value", value));
    r.finish();
    if constexpr (Named<F>::is_point)
        x = Named<F>(std::move(value), child);
    else
        x = Named<F>(std::move(value), child, parent);
}

template <class Archive, class F, class C, class P>
void save(Archive& ar, const Typed<F, C, P>& x) {
    detail::ObjectWriter<Archive> w(ar, detail::ArchiveClassOf<Typed<F, C, P>>::code);
    ar(cereal::make_nvp("value", x.value()));
    w.finish();
}
template <class Archive, class F, class C, class P>
void load(Archive& ar, Typed<F, C, P>& x) {
    detail::ObjectReader<Archive> r(ar, detail::ArchiveClassOf<Typed<F, C, P>>::code);
    ar(cereal::make_nvp("value", x.value()));
    r.finish();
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
        throw ArchiveError(std::string("JSON ") + e.message());
    }
}

/// Writes x to a portable binary archive (little-endian unless big_endian).
template <class X>
void save_binary(std::ostream& os, const X& x, bool big_endian = false) {
    cereal::PortableBinaryOutputArchive ar(os, big_endian ? cereal::PortableBinaryOutputArchive::Options::BigEndian()
                                                          : cereal::PortableBinaryOutputArchive::Options::LittleEndian());
    ar(x);
}
/// Reads x from a portable binary archive of either endianness: the whole input, which
/// must hold exactly one archive. The archive's first byte must say little (1) or big
/// (0) endian: cereal's own archive reads any other value as one of them, so a flipped
/// bit there would go unnoticed. Throws ArchiveError for an input that ends inside the
/// archive ("truncated"), bytes after it ("trailing"), an archive of another class, a
/// corrupted one (checksum) or a wrong version.
template <class X>
void load_binary(std::istream& is, X& x) {
    const char* what = detail::archive_class_of<X>();
    const auto first = is.peek();
    if (first != 0 && first != 1)
        throw ArchiveError(first == std::istream::traits_type::eof()
                               ? std::string("tframe: empty archive")
                               : "tframe: not a portable binary archive: its first byte, " + std::to_string(first) +
                                     ", should be 1 (little endian) or 0 (big endian)");
    try {
        cereal::PortableBinaryInputArchive ar(is);
        ar(x);
    } catch (const cereal::Exception& e) {
        throw ArchiveError(std::string("tframe: truncated archive: the input ends inside the ") + what +
                           " archive (" + e.what() + ")");
    }
    if (is.peek() != std::istream::traits_type::eof()) {
        is.ignore(std::numeric_limits<std::streamsize>::max());
        const auto n = is.gcount();
        throw ArchiveError("tframe: trailing bytes: " + std::to_string(n) + (n == 1 ? " byte" : " bytes") +
                           " after the end of the " + what + " archive (an input holds one archive)");
    }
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
/// rejected), which throws ArchiveError naming the byte offset. A missing field, a field
/// of another class, a value after the document: ArchiveError naming what was expected.
template <class X>
void load_json(std::istream& is, X& x) {
    const std::string text((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
    std::optional<ScreenedJson> checked;
    try {
        checked = screen_json(text);
    } catch (const JsonScreenError& e) {
        throw ArchiveError(std::string("JSON ") + e.message());
    }
    std::istringstream screened(checked->text());
    try {
        cereal::JSONInputArchive ar(screened);
        ar(cereal::make_nvp("tframe", x));
    } catch (const cereal::Exception& e) {
        throw ArchiveError(std::string("tframe: JSON archive: not a ") + detail::archive_class_of<X>() + " archive (" +
                           e.what() + ")");
    }
}

}  // namespace tframe
