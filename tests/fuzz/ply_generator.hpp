// tests/fuzz/ply_generator.hpp - a structure-aware PLY generator for fuzzing.
//
// generate_ply(bytes) reads its input as a stream of choices and builds a PLY file
// from them: a header (any format, elements and properties of every type and spelling,
// lists anywhere, counts at the limits, comments, a 1 MiB header now and then, a
// missing end_header) and data that mostly follows it, with the mistakes hostile or
// careless writers make (ascii records split across lines or with extra values, blank
// lines, \r\n, odd number spellings; binary truncated mid-value; list lengths that
// disagree; bytes after the last element). An exhausted input reads as zeros, and the
// first option of every choice is the ordinary one, so a short input gives a plain
// valid file and each further byte moves it one step away.
//
// Header-only, no dependency on tframe: the harness only ever sees the bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace tframe_fuzz {

/// The fuzzer's bytes, read as choices; zeros once they run out.
class Choices {
public:
    Choices(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
    std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : std::uint8_t(0); }
    /// A choice among n options (n >= 1), 0 when exhausted.
    std::size_t pick(std::size_t n) {
        if (n <= 1) return 0;
        if (n <= 256) return std::size_t(byte()) % n;
        return std::size_t(u32()) % n;
    }
    /// True with probability about 1/n (never once exhausted).
    bool rarely(unsigned n) { return n > 0 && byte() % n == n - 1; }
    std::uint32_t u32() {
        std::uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v = (v << 8) | byte();
        return v;
    }
    std::uint64_t u64() { return (std::uint64_t(u32()) << 32) | u32(); }
    bool exhausted() const { return pos_ >= size_; }

private:
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t pos_ = 0;
};

namespace detail {

// Index i: the type's PLY name, its sized spelling, its size in bytes.
struct TypeSpec {
    const char* name;
    const char* alias;
    unsigned size;
    bool integer;
    bool is_signed;
};
inline constexpr TypeSpec kTypes[] = {
    {"float", "float32", 4, false, true}, {"double", "float64", 8, false, true},
    {"uchar", "uint8", 1, true, false},   {"char", "int8", 1, true, true},
    {"ushort", "uint16", 2, true, false}, {"short", "int16", 2, true, true},
    {"uint", "uint32", 4, true, false},   {"int", "int32", 4, true, true},
};
inline constexpr std::size_t kTypeCount = sizeof(kTypes) / sizeof(kTypes[0]);

struct Prop {
    std::string name;
    std::size_t type = 0;        ///< index into kTypes
    bool list = false;
    std::size_t count_type = 2;  ///< index into kTypes (uchar by default)
};

struct Elem {
    std::string name;
    std::vector<Prop> props;
    std::uint64_t declared = 0;  ///< the count in the header
    std::uint64_t records = 0;   ///< the records actually written
    bool count_ok = true;        ///< the header count is a plain number
};

enum class Fmt { ascii, little, big };

class Generator {
public:
    explicit Generator(Choices& c) : c_(c) {}

    std::string run() {
        fmt_ = Fmt(c_.pick(3));
        eol_ = c_.rarely(8) ? "\r\n" : "\n";
        magic();
        format_line();
        const std::size_t elements = std::size_t(1) + c_.pick(4) - (c_.rarely(16) ? 1 : 0);
        for (std::size_t e = 0; e < elements; ++e) {
            comments();
            elems_.push_back(element(e));
            header_element(elems_.back());
        }
        comments();
        if (!end_header()) return out_;
        const std::size_t data_start = out_.size();
        for (const Elem& e : elems_) body(e);
        trailing();
        truncate(data_start);
        return out_;
    }

private:
    void line(const std::string& s) { out_ += s + eol_; }

    void magic() {
        switch (c_.pick(16)) {
            case 1: out_ += "PLY" + eol_; break;
            case 2: out_ += "ply \n"; break;
            case 3: break;  // no magic at all
            case 4: out_ += "\xef\xbb\xbfply" + eol_; break;  // a byte-order mark
            default: line("ply");
        }
    }

    void format_line() {
        static const char* names[] = {"ascii", "binary_little_endian", "binary_big_endian"};
        std::string version = "1.0";
        switch (c_.pick(24)) {
            case 1: version = "2.0"; break;
            case 2: version = "1"; break;
            case 3: version = ""; break;
            case 4: line("format binary_middle_endian 1.0"); return;
            case 5: return;  // no format line
            case 6: line(std::string("format ") + names[int(fmt_)] + " 1.0 extra"); return;
            case 7: line(std::string("format ") + names[int(fmt_)] + " 1.0"); break;  // twice
            default: break;
        }
        line(std::string("format ") + names[int(fmt_)] + (version.empty() ? "" : " " + version));
    }

    void comments() {
        const std::size_t n = c_.rarely(4) ? 1 + c_.pick(3) : 0;
        for (std::size_t i = 0; i < n; ++i) {
            switch (c_.pick(6)) {
                case 0: line("comment made by a fuzzer"); break;
                case 1: line("obj_info generated"); break;
                case 2: line("comment"); break;
                case 3: line("comment end_header"); break;  // a keyword inside a comment
                case 4:
                    if (c_.rarely(8)) huge_comment();
                    else line("comment x");
                    break;
                default: line("comment \t tabs\tand  spaces "); break;
            }
        }
    }

    // A comment that brings the header to about 1 MiB (just under, at, or over).
    void huge_comment() {
        static const std::size_t sizes[] = {100, 1 << 20, (1 << 20) - 64, (1 << 20) + 1, 2 << 20};
        const std::size_t n = sizes[c_.pick(5)];
        if (c_.rarely(2)) {
            out_ += "comment " + std::string(n, 'c') + eol_;  // one long line
        } else {
            for (std::size_t k = 0; k < n; k += 64) out_ += "comment " + std::string(55, 'm') + eol_;
        }
    }

    std::string element_name(std::size_t index) {
        static const char* names[] = {"vertex", "face", "edge", "material", "vertex", "range_grid", "x", "Vertex"};
        if (index == 0 && !c_.rarely(8)) return "vertex";
        if (index == 1 && !c_.rarely(4)) return "face";
        if (c_.rarely(32)) return "";
        return names[c_.pick(8)];
    }

    Prop property(const std::string& element, std::size_t index) {
        static const char* names[] = {"x",     "y",         "z",     "nx",   "ny",
                                      "nz",    "red",       "green", "blue", "alpha",
                                      "intensity", "vertex_indices", "vertex_index", "s", "confidence"};
        Prop p;
        if (element == "vertex" && index < 3 && !c_.rarely(8)) {
            p.name = names[index];
            p.type = c_.rarely(4) ? c_.pick(kTypeCount) : (c_.rarely(3) ? 1 : 0);
        } else if (element == "face" && index == 0 && !c_.rarely(4)) {
            p.name = "vertex_indices";
            p.list = true;
            p.type = c_.rarely(4) ? c_.pick(kTypeCount) : 7;
        } else {
            p.name = names[c_.pick(15)];
            p.type = c_.pick(kTypeCount);
        }
        if (!p.list && c_.rarely(10)) p.list = true;  // lists anywhere, x/y/z included
        if (p.list) {
            // uchar usually; any type now and then, float and double included
            p.count_type = c_.rarely(3) ? c_.pick(kTypeCount) : 2;
        }
        return p;
    }

    Elem element(std::size_t index) {
        Elem e;
        e.name = element_name(index);
        std::size_t nprops = 0;
        if (e.name == "vertex")
            nprops = 3 + c_.pick(5) - (c_.rarely(16) ? 3 : 0);
        else
            nprops = c_.rarely(8) ? 0 : 1 + c_.pick(3);
        for (std::size_t i = 0; i < nprops; ++i) e.props.push_back(property(e.name, i));
        // Counts: small mostly, the limits sometimes; the records written follow the
        // count, or miss it by one, or stop early when the count is beyond any file.
        static const std::uint64_t limits[] = {0,
                                               1,
                                               2,
                                               255,
                                               256,
                                               65536,
                                               2147483647ull,
                                               2147483648ull,
                                               4294967295ull,
                                               4294967296ull,
                                               4294967297ull,
                                               9223372036854775807ull,
                                               9223372036854775808ull,
                                               18446744073709551615ull};
        if (c_.rarely(6))
            e.declared = limits[c_.pick(sizeof(limits) / sizeof(limits[0]))];
        else
            e.declared = c_.pick(6);
        e.records = e.declared <= 64 ? e.declared : c_.pick(4);
        switch (c_.pick(16)) {
            case 1: e.records += 1; break;
            case 2: e.records = e.records > 0 ? e.records - 1 : 0; break;
            default: break;
        }
        return e;
    }

    void header_element(Elem& e) {
        std::string count = std::to_string(e.declared);
        switch (c_.pick(40)) {
            case 1: count = "-1"; e.count_ok = false; break;
            case 2: count = "18446744073709551616"; e.count_ok = false; break;  // 2^64
            case 3: count = "+" + count; e.count_ok = false; break;
            case 4: count = "0x10"; e.count_ok = false; break;
            case 5: count = count + ".0"; e.count_ok = false; break;
            case 6: count = ""; e.count_ok = false; break;
            case 7: count = std::string(70, '9'); e.count_ok = false; break;
            default: break;
        }
        line("element " + e.name + (count.empty() ? "" : " " + count));
        for (const Prop& p : e.props) {
            comments();
            line(property_line(p));
        }
    }

    std::string type_word(std::size_t t) {
        switch (c_.pick(24)) {
            case 1: return kTypes[t].alias;
            case 2: return kTypes[t].alias;
            case 3: return "float128";
            case 4: return "int64";
            case 5: return "Float";
            default: return kTypes[t].name;
        }
    }

    std::string property_line(const Prop& p) {
        if (c_.rarely(64)) return "property " + p.name;  // the type is missing
        if (p.list) {
            if (c_.rarely(64)) return "property list " + type_word(p.count_type) + " " + p.name;
            return "property list " + type_word(p.count_type) + " " + type_word(p.type) + " " + p.name;
        }
        return "property " + type_word(p.type) + " " + p.name;
    }

    bool end_header() {
        switch (c_.pick(32)) {
            case 1: return false;  // the file ends in the header
            case 2: out_ += "end_header"; return false;  // no newline, nothing after
            case 3: out_ += "end_header extra" + eol_; return true;
            case 4: out_ += "end_header \n"; return true;
            default: out_ += "end_header" + eol_; return true;
        }
    }

    // ---- data ----

    void body(const Elem& e) {
        for (std::uint64_t r = 0; r < e.records; ++r) {
            if (fmt_ == Fmt::ascii)
                ascii_record(e);
            else
                binary_record(e);
            if (out_.size() > (8u << 20)) return;  // keep every input cheap
        }
    }

    // An integer-looking or float-looking ascii token for a value of type t.
    std::string ascii_value(std::size_t t) {
        const TypeSpec& ts = kTypes[t];
        switch (c_.pick(ts.integer ? 12 : 10)) {
            case 0: case 1: case 2: return std::to_string(c_.pick(100));
            case 3: return ts.integer ? std::to_string(c_.pick(7)) : "0.5";
            default: break;
        }
        if (ts.integer) {
            static const char* odd[] = {"-1",  "255", "256", "127", "-128", "-129", "65535", "65536",
                                        "-32769", "2147483647", "2147483648", "4294967295", "4294967296",
                                        "+1",  "1.0", "1e2", "0x10", "-0", "", "x", "99999999999999999999"};
            return odd[c_.pick(sizeof(odd) / sizeof(odd[0]))];
        }
        static const char* odd[] = {"-0",   "+1",    "1e39",  "-1e39", "1e309", "nan",    "NaN",  "-nan", "inf",
                                    "-inf", "Infinity", "1e-50", "1e-320", "0x1p3", "0x10", "1.",  ".5",   "1e",
                                    "--1",  "1,5",   "abc",   "3.4028235e38", "3.4028236e38", "1.7976931348623157e308",
                                    "4.9e-324", "1_0"};
        const std::size_t k = c_.pick(sizeof(odd) / sizeof(odd[0]) + 2);
        if (k == sizeof(odd) / sizeof(odd[0])) return std::string(70, '7');  // 70 digits
        if (k == sizeof(odd) / sizeof(odd[0]) + 1) return "0." + std::string(69, '0') + "1";
        return odd[k];
    }

    // What separates two values of one ascii record: a space mostly.
    std::string separator() {
        switch (c_.pick(24)) {
            case 1: return "\t";
            case 2: return "   ";
            case 3: return eol_;  // the record continues on the next line
            case 4: return "";    // two values run together
            case 5: return " \x0b ";
            default: return " ";
        }
    }

    void ascii_record(const Elem& e) {
        if (c_.rarely(24)) out_ += eol_;  // a blank line
        if (c_.rarely(32)) out_ += "   ";  // leading blanks
        bool first = true;
        auto value = [&](const std::string& v) {
            if (!first) out_ += separator();
            first = false;
            out_ += v;
        };
        for (const Prop& p : e.props) {
            if (p.list) {
                const std::uint64_t n = c_.rarely(4) ? c_.pick(10) : 3;
                std::uint64_t claimed = n;
                switch (c_.pick(20)) {
                    case 1: claimed = n + 1; break;
                    case 2: claimed = n > 0 ? n - 1 : 0; break;
                    case 3: claimed = 4294967295ull; break;
                    default: break;
                }
                value(c_.rarely(16) ? std::string("-1") : std::to_string(claimed));
                for (std::uint64_t i = 0; i < n; ++i) value(ascii_value(p.type));
            } else {
                value(ascii_value(p.type));
            }
        }
        switch (c_.pick(24)) {
            case 1: out_ += " 99"; break;  // an extra value on the line
            case 2: out_ += " "; break;    // trailing blank
            case 3: out_ += "\r\n"; return;
            case 4: out_ += "\n\n"; return;
            case 5: return;                // no end of line: the next record joins it
            default: break;
        }
        out_ += eol_;
    }

    template <class U>
    void put(U v, unsigned size) {
        unsigned char b[8];
        for (unsigned i = 0; i < size; ++i) {
            const unsigned shift = fmt_ == Fmt::big ? 8 * (size - 1 - i) : 8 * i;
            b[i] = static_cast<unsigned char>((std::uint64_t(v) >> shift) & 0xffu);
        }
        out_.append(reinterpret_cast<const char*>(b), size);
    }

    void binary_value(std::size_t t) {
        const TypeSpec& ts = kTypes[t];
        const std::size_t k = c_.pick(8);
        if (ts.integer) {
            std::uint64_t v = c_.pick(100);
            if (k == 5) v = ~std::uint64_t(0);           // all ones: -1 or the maximum
            if (k == 6) v = std::uint64_t(1) << (8 * ts.size - 1);  // the sign bit
            if (k == 7) v = c_.u64();
            put(v, ts.size);
            return;
        }
        if (ts.size == 4) {
            static const std::uint32_t bits[] = {0x3f800000u, 0x7f800001u, 0xff800000u, 0x7fc00000u,
                                                 0x00000001u, 0x80000000u, 0x7f7fffffu, 0x7f800000u};
            std::uint32_t v;
            if (k < 4) {
                const float f = float(c_.pick(1000)) / 8.0f - 50.0f;
                std::memcpy(&v, &f, 4);
            } else {
                v = k == 7 ? c_.u32() : bits[c_.pick(8)];
            }
            put(v, 4);
        } else {
            static const std::uint64_t bits[] = {0x3ff0000000000000ull, 0x7ff0000000000001ull,
                                                 0xfff0000000000000ull, 0x7ff8000000000000ull,
                                                 0x0000000000000001ull, 0x8000000000000000ull,
                                                 0x7fefffffffffffffull, 0x47d2ced32a16a1b1ull};  // ~1e38
            std::uint64_t v;
            if (k < 4) {
                const double d = double(c_.pick(1000)) / 8.0 - 50.0;
                std::memcpy(&v, &d, 8);
            } else {
                v = k == 7 ? c_.u64() : bits[c_.pick(8)];
            }
            put(v, 8);
        }
    }

    void binary_count(const Prop& p, std::uint64_t n) {
        const TypeSpec& ct = kTypes[p.count_type];
        if (!ct.integer) {  // a float count: the reader must say no or read it as a number
            if (ct.size == 4) {
                const float f = float(n);
                std::uint32_t v;
                std::memcpy(&v, &f, 4);
                put(v, 4);
            } else {
                const double d = double(n);
                std::uint64_t v;
                std::memcpy(&v, &d, 8);
                put(v, 8);
            }
            return;
        }
        put(n, ct.size);
    }

    void binary_record(const Elem& e) {
        for (const Prop& p : e.props) {
            if (p.list) {
                const std::uint64_t n = c_.rarely(4) ? c_.pick(10) : 3;
                std::uint64_t claimed = n;
                switch (c_.pick(20)) {
                    case 1: claimed = n + 1; break;
                    case 2: claimed = ~std::uint64_t(0); break;  // -1, or the type's maximum
                    case 3: claimed = 0x7fffffffu; break;
                    default: break;
                }
                binary_count(p, claimed);
                for (std::uint64_t i = 0; i < n; ++i) binary_value(p.type);
            } else {
                binary_value(p.type);
            }
        }
    }

    void trailing() {
        switch (c_.pick(12)) {
            case 1: out_ += fmt_ == Fmt::ascii ? "\n\n  \n" : std::string(1, '\0'); break;
            case 2: out_ += "garbage after the last element" + eol_; break;
            case 3: out_ += fmt_ == Fmt::ascii ? "1 2 3" + eol_ : std::string(12, '\x01'); break;
            case 4: out_ += std::string(1 + c_.pick(7), '\xff'); break;
            default: break;
        }
    }

    // Cut the file at some point of its data: mid-value, mid-record, mid-line.
    void truncate(std::size_t data_start) {
        if (!c_.rarely(8) || out_.size() <= data_start) return;
        const std::size_t span = out_.size() - data_start;
        out_.resize(data_start + c_.pick(span > 65535 ? 65535 : span));
    }

    Choices& c_;
    Fmt fmt_ = Fmt::ascii;
    std::string eol_ = "\n";
    std::vector<Elem> elems_;
    std::string out_;
};

}  // namespace detail

/// The PLY file the choices in data[0, size) describe.
inline std::string generate_ply(const std::uint8_t* data, std::size_t size) {
    Choices c(data, size);
    return detail::Generator(c).run();
}

}  // namespace tframe_fuzz
