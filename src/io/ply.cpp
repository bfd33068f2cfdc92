// src/io/ply.cpp - PLY reading and writing (include/tframe/ply.hpp).
#include "tframe/ply.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace tframe::ply {

namespace {

constexpr std::size_t kMaxHeaderBytes = 1 << 20;

struct TypeInfo {
    const char* name;
    const char* alias;
    Type type;
    std::size_t size;
    double lo, hi;  ///< range of an integer type (floats: ±inf)
    bool integer;
};

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr TypeInfo kTypes[] = {
    {"char", "int8", Type::int8, 1, -128, 127, true},
    {"uchar", "uint8", Type::uint8, 1, 0, 255, true},
    {"short", "int16", Type::int16, 2, -32768, 32767, true},
    {"ushort", "uint16", Type::uint16, 2, 0, 65535, true},
    {"int", "int32", Type::int32, 4, -2147483648.0, 2147483647.0, true},
    {"uint", "uint32", Type::uint32, 4, 0, 4294967295.0, true},
    {"float", "float32", Type::float32, 4, -kInf, kInf, false},
    {"double", "float64", Type::float64, 8, -kInf, kInf, false},
};

const TypeInfo& info(Type t) { return kTypes[int(t)]; }

bool parse_type(const std::string& s, Type& t) {
    for (const auto& i : kTypes)
        if (s == i.name || s == i.alias) {
            t = i.type;
            return true;
        }
    return false;
}

std::vector<std::string> words(const std::string& line) {
    std::istringstream ss(line);
    std::vector<std::string> w;
    for (std::string s; ss >> s;) w.push_back(s);
    return w;
}

bool parse_count(const std::string& s, std::uint64_t& v) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

/// a·b + c without overflow, saturating at the maximum.
std::uint64_t mul_add(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
    std::uint64_t m;
    if (__builtin_mul_overflow(a, b, &m)) return std::numeric_limits<std::uint64_t>::max();
    std::uint64_t s;
    if (__builtin_add_overflow(m, c, &s)) return std::numeric_limits<std::uint64_t>::max();
    return s;
}

template <class U>
U byteswap(U v) {
    unsigned char b[sizeof(U)];
    std::memcpy(b, &v, sizeof(U));
    std::reverse(b, b + sizeof(U));
    std::memcpy(&v, b, sizeof(U));
    return v;
}

template <class V>
double decode(const unsigned char* p, bool swap) {
    V v;
    std::memcpy(&v, p, sizeof(V));
    if (swap) v = byteswap(v);
    return double(v);
}

double decode(const unsigned char* p, Type t, bool swap) {
    switch (t) {
        case Type::int8: return decode<std::int8_t>(p, false);
        case Type::uint8: return decode<std::uint8_t>(p, false);
        case Type::int16: return decode<std::int16_t>(p, swap);
        case Type::uint16: return decode<std::uint16_t>(p, swap);
        case Type::int32: return decode<std::int32_t>(p, swap);
        case Type::uint32: return decode<std::uint32_t>(p, swap);
        case Type::float32: return decode<float>(p, swap);
        case Type::float64: return decode<double>(p, swap);
    }
    return 0;
}

bool host_little() { return std::endian::native == std::endian::little; }

}  // namespace

const char* type_name(Type t) { return info(t).name; }
std::size_t type_size(Type t) { return info(t).size; }
const char* format_name(Format f) {
    switch (f) {
        case Format::ascii: return "ascii";
        case Format::binary_little_endian: return "binary_little_endian";
        case Format::binary_big_endian: return "binary_big_endian";
    }
    return "?";
}

int Element::find(const std::string& property) const {
    for (std::size_t i = 0; i < properties.size(); ++i)
        if (properties[i].name == property) return int(i);
    return -1;
}

int Header::find(const std::string& element) const {
    for (std::size_t i = 0; i < elements.size(); ++i)
        if (elements[i].name == element) return int(i);
    return -1;
}

// ---- reading ----

PlyReader::PlyReader(const std::string& path)
    : PlyReader(path, std::make_unique<std::ifstream>(path, std::ios::binary)) {}

PlyReader::PlyReader(const std::string& name, std::unique_ptr<std::istream> in) : path_(name), in_(std::move(in)) {
    if (!in_ || !*in_) throw Error(name + ": cannot open for reading");
    in_->seekg(0, std::ios::end);
    file_size_ = std::uint64_t(in_->tellg());
    in_->seekg(0);
    parse_header();
    check_sizes();
    element_ = -1;
    advance_element();
}

PlyReader::~PlyReader() = default;

std::uint64_t PlyReader::position() const {
    const auto p = in_->tellg();
    return p < 0 ? file_size_ : std::uint64_t(p);
}

void PlyReader::fail(const std::string& what) const {
    if (header_.format == Format::ascii || data_start_ == 0)
        throw Error(path_ + ": line " + std::to_string(line_) + ": " + what);
    throw Error(path_ + ": byte offset " + std::to_string(position()) + ": " + what);
}

void PlyReader::parse_header() {
    std::string line;
    bool have_format = false;
    std::uint64_t bytes = 0;
    line_ = 0;
    while (true) {
        if (!std::getline(*in_, line)) {
            ++line_;
            fail(line_ == 1 ? "expected 'ply' (empty file)" : "expected 'end_header' before the end of the file");
        }
        ++line_;
        bytes += line.size() + 1;
        if (bytes > kMaxHeaderBytes) fail("header longer than 1 MiB: expected 'end_header'");
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line_ == 1) {
            if (line != "ply") fail("expected 'ply', found '" + line.substr(0, 40) + "' (not a PLY file)");
            continue;
        }
        const auto w = words(line);
        if (w.empty()) continue;
        if (w[0] == "end_header") break;
        if (w[0] == "comment" || w[0] == "obj_info") {
            header_.comments.push_back(line);
        } else if (w[0] == "format") {
            if (w.size() != 3) fail("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
            if (w[1] == "ascii")
                header_.format = Format::ascii;
            else if (w[1] == "binary_little_endian")
                header_.format = Format::binary_little_endian;
            else if (w[1] == "binary_big_endian")
                header_.format = Format::binary_big_endian;
            else
                fail("unknown format '" + w[1] + "' (expected ascii, binary_little_endian or binary_big_endian)");
            if (w[2] != "1.0") fail("unsupported PLY version '" + w[2] + "' (expected 1.0)");
            have_format = true;
        } else if (w[0] == "element") {
            std::uint64_t count;
            if (w.size() != 3 || !parse_count(w[2], count)) fail("expected 'element <name> <count>'");
            Element e;
            e.name = w[1];
            e.count = std::size_t(count);
            header_.elements.push_back(e);
        } else if (w[0] == "property") {
            if (header_.elements.empty()) fail("'property' before any 'element'");
            Property p;
            if (w.size() == 5 && w[1] == "list") {
                p.is_list = true;
                if (!parse_type(w[2], p.count_type) || !info(p.count_type).integer)
                    fail("expected an integer list count type, found '" + w[2] + "'");
                if (!parse_type(w[3], p.type)) fail("unknown property type '" + w[3] + "'");
                p.name = w[4];
            } else if (w.size() == 3) {
                if (!parse_type(w[1], p.type)) fail("unknown property type '" + w[1] + "'");
                p.name = w[2];
            } else {
                fail("expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
            }
            auto& e = header_.elements.back();
            if (e.find(p.name) >= 0) fail("property '" + p.name + "' appears twice in element '" + e.name + "'");
            e.properties.push_back(p);
        } else {
            fail("unknown header keyword '" + w[0] + "'");
        }
    }
    if (!have_format) fail("no 'format' line in the header");
    data_start_ = std::uint64_t(in_->tellg());
    ++line_;  // ascii data starts on the line after end_header
}

void PlyReader::check_sizes() {
    const std::uint64_t available = file_size_ - data_start_;
    std::uint64_t need = 0;
    for (const auto& e : header_.elements) {
        std::uint64_t per_record = 0;
        for (const auto& p : e.properties) {
            if (header_.format == Format::ascii)
                per_record += 2;  // at least one digit and a separator
            else
                per_record += p.is_list ? info(p.count_type).size : info(p.type).size;
        }
        need = mul_add(e.count, per_record, need);
        // (ascii: the last value of the file may end without a separator)
        if (need > available + (header_.format == Format::ascii ? 1 : 0))
            throw Error(path_ + ": the header declares " + std::to_string(e.count) + " '" + e.name +
                        "' records of at least " + std::to_string(per_record) + " bytes each, but only " +
                        std::to_string(available) + " bytes follow the header (which ends at byte offset " +
                        std::to_string(data_start_) + ")");
    }
}

void PlyReader::advance_element() {
    ++element_;
    while (element_ < int(header_.elements.size()) && header_.elements[std::size_t(element_)].count == 0) ++element_;
    if (element_ >= int(header_.elements.size())) {
        element_ = -1;
        remaining_ = 0;
        return;
    }
    remaining_ = header_.elements[std::size_t(element_)].count;
}

double PlyReader::read_binary(Type t) {
    unsigned char b[8];
    const std::size_t n = info(t).size;
    if (!in_->read(reinterpret_cast<char*>(b), std::streamsize(n)))
        fail("the file ends inside a " + std::string(type_name(t)) + " value (truncated)");
    return decode(b, t, (header_.format == Format::binary_big_endian) == host_little());
}

std::string PlyReader::next_token() {
    std::string tok;
    int c;
    std::size_t newlines = 0;  // counted once a token follows: at the end of the file the
                               // line stays that of the last value
    while ((c = in_->get()) != EOF && std::isspace(c))
        if (c == '\n') ++newlines;
    if (c == EOF) return tok;
    line_ += newlines;
    do {
        tok.push_back(char(c));
        if (tok.size() > 64) fail("expected a number, found '" + tok + "...'");
    } while ((c = in_->get()) != EOF && !std::isspace(c));
    if (c == '\n') in_->unget();
    return tok;
}

double PlyReader::read_ascii(Type t) {
    const std::string tok = next_token();
    if (tok.empty()) fail("the file ends where a " + std::string(type_name(t)) + " value was expected (truncated)");
    double v;
    const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (r.ec != std::errc() || r.ptr != tok.data() + tok.size())
        fail("expected a " + std::string(type_name(t)) + " value, found '" + tok + "'");
    const auto& i = info(t);
    if (i.integer && (v != std::floor(v) || v < i.lo || v > i.hi))
        fail("expected an integer in the range of " + std::string(i.name) + ", found '" + tok + "'");
    return v;
}

std::size_t PlyReader::read(Chunk& chunk, std::size_t max) {
    if (element_ < 0) {
        chunk.size = 0;
        return 0;
    }
    const Element& e = header_.elements[std::size_t(element_)];
    const std::size_t n = std::min(max, remaining_);
    const std::size_t np = e.properties.size();
    chunk.size = n;
    chunk.columns.resize(np);
    chunk.lists.resize(np);
    for (std::size_t p = 0; p < np; ++p) {
        if (e.properties[p].is_list) {
            chunk.columns[p].clear();
            chunk.lists[p].resize(n);
        } else {
            chunk.columns[p].resize(n);
            chunk.lists[p].clear();
        }
    }
    const bool ascii = header_.format == Format::ascii;
    bool has_list = false;
    std::size_t record_bytes = 0;
    for (const auto& p : e.properties) {
        has_list = has_list || p.is_list;
        record_bytes += info(p.type).size;
    }
    if (!ascii && !has_list && record_bytes > 0) {
        // Fixed-size records: one read for the whole chunk.
        std::vector<unsigned char> buf(n * record_bytes);
        if (!in_->read(reinterpret_cast<char*>(buf.data()), std::streamsize(buf.size())))
            fail("the file ends inside element '" + e.name + "' (truncated: " + std::to_string(remaining_) +
                 " records of " + std::to_string(record_bytes) + " bytes were still expected)");
        const bool swap = (header_.format == Format::binary_big_endian) == host_little();
        const unsigned char* q = buf.data();
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t p = 0; p < np; ++p) {
                const Type t = e.properties[p].type;
                chunk.columns[p][i] = decode(q, t, swap);
                q += info(t).size;
            }
    } else {
        const std::uint64_t end = file_size_;
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t p = 0; p < np; ++p) {
                const Property& prop = e.properties[p];
                if (!prop.is_list) {
                    chunk.columns[p][i] = ascii ? read_ascii(prop.type) : read_binary(prop.type);
                    continue;
                }
                const double c = ascii ? read_ascii(prop.count_type) : read_binary(prop.count_type);
                // Every item takes at least one byte (two in ascii): a count the rest of
                // the file cannot hold is an error, not an allocation.
                const std::uint64_t left = end - position();
                if (c < 0 || c > double(left))
                    fail("list '" + prop.name + "' of element '" + e.name + "' claims " +
                         std::to_string(static_cast<long long>(c)) + " items, more than the " + std::to_string(left) +
                         " bytes left");
                auto& items = chunk.lists[p][i];
                items.resize(std::size_t(c));
                for (auto& v : items) v = ascii ? read_ascii(prop.type) : read_binary(prop.type);
            }
        }
    }
    remaining_ -= n;
    if (remaining_ == 0) advance_element();
    return n;
}

// ---- writing ----

PlyWriter::PlyWriter(const std::string& path, const Header& header)
    : path_(path), out_(path, std::ios::binary | std::ios::trunc), header_(header) {
    if (!out_) throw Error(path + ": cannot open for writing");
    out_ << "ply\nformat " << format_name(header_.format) << " 1.0\n";
    for (const auto& c : header_.comments) out_ << c << '\n';
    for (const auto& e : header_.elements) {
        out_ << "element " << e.name << ' ' << e.count << '\n';
        for (const auto& p : e.properties) {
            if (p.is_list)
                out_ << "property list " << type_name(p.count_type) << ' ' << type_name(p.type) << ' ' << p.name << '\n';
            else
                out_ << "property " << type_name(p.type) << ' ' << p.name << '\n';
        }
    }
    out_ << "end_header\n";
    while (element_ < header_.elements.size() && header_.elements[element_].count == 0) ++element_;
}

void PlyWriter::write_value(double v, Type t) {
    if (header_.format == Format::ascii) {
        char buf[64];
        std::to_chars_result r;
        if (t == Type::float32)
            r = std::to_chars(buf, buf + sizeof buf, float(v));
        else if (t == Type::float64)
            r = std::to_chars(buf, buf + sizeof buf, v);
        else
            r = std::to_chars(buf, buf + sizeof buf, std::int64_t(v));
        out_.write(buf, r.ptr - buf);
        return;
    }
    const bool swap = (header_.format == Format::binary_big_endian) == host_little();
    const auto put = [&](auto x) {
        if (swap) x = byteswap(x);
        out_.write(reinterpret_cast<const char*>(&x), sizeof x);
    };
    switch (t) {
        case Type::int8: put(std::int8_t(v)); break;
        case Type::uint8: put(std::uint8_t(v)); break;
        case Type::int16: put(std::int16_t(v)); break;
        case Type::uint16: put(std::uint16_t(v)); break;
        case Type::int32: put(std::int32_t(v)); break;
        case Type::uint32: put(std::uint32_t(v)); break;
        case Type::float32: put(float(v)); break;
        case Type::float64: put(v); break;
    }
}

void PlyWriter::write(const Chunk& chunk) {
    std::size_t i = 0;
    while (i < chunk.size) {
        if (element_ >= header_.elements.size())
            throw Error(path_ + ": more records written than the header declares");
        const Element& e = header_.elements[element_];
        const std::size_t n = std::min(chunk.size - i, e.count - written_);
        const bool ascii = header_.format == Format::ascii;
        for (std::size_t r = i; r < i + n; ++r) {
            for (std::size_t p = 0; p < e.properties.size(); ++p) {
                const Property& prop = e.properties[p];
                if (ascii && p > 0) out_.put(' ');
                if (!prop.is_list) {
                    write_value(chunk.columns[p][r], prop.type);
                    continue;
                }
                const auto& items = chunk.lists[p][r];
                write_value(double(items.size()), prop.count_type);
                for (double v : items) {
                    if (ascii) out_.put(' ');
                    write_value(v, prop.type);
                }
            }
            if (ascii) out_.put('\n');
        }
        i += n;
        written_ += n;
        if (written_ == e.count) {
            written_ = 0;
            ++element_;
            while (element_ < header_.elements.size() && header_.elements[element_].count == 0) ++element_;
        }
    }
    if (!out_) throw Error(path_ + ": write failed (disk full?)");
}

void PlyWriter::close() {
    if (closed_) return;
    closed_ = true;
    out_.flush();
    if (!out_) throw Error(path_ + ": write failed (disk full?)");
    if (element_ < header_.elements.size())
        throw Error(path_ + ": only part of element '" + header_.elements[element_].name + "' was written");
    out_.close();
}

PlyWriter::~PlyWriter() = default;

Cloud read_ply(const std::string& path) {
    PlyReader r(path);
    Cloud c;
    c.header = r.header();
    c.elements.resize(c.header.elements.size());
    for (std::size_t e = 0; e < c.header.elements.size(); ++e) {
        c.elements[e].columns.resize(c.header.elements[e].properties.size());
        c.elements[e].lists.resize(c.header.elements[e].properties.size());
    }
    while (r.current_element() >= 0) {
        const auto e = std::size_t(r.current_element());
        const std::size_t n = r.remaining();
        r.read(c.elements[e], n);
    }
    return c;
}

void write_ply(const std::string& path, const Cloud& cloud) {
    PlyWriter w(path, cloud.header);
    for (const auto& chunk : cloud.elements) w.write(chunk);
    w.close();
}

}  // namespace tframe::ply
