// src/io/pcd.cpp - PCD reading and writing (include/tframe/pcd.hpp).
//
// binary records move a buffer at a time, deinterleaved into the typed columns as PLY's
// are (src/io/io_detail.hpp); binary_compressed is one LZF block (liblzf), decompressed
// once into a buffer the file's size bounds, whose fields the chunks are cut from.
// Values are little-endian in the file (PCL writes the host's order; every host it runs
// on is little-endian); a big-endian host swaps them.
#include "tframe/pcd.hpp"

#include <liblzf/lzf.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_set>

#include "src/io/io_detail.hpp"
#include "tframe/detail/messages.hpp"
#include "tframe/output_file.hpp"

namespace tframe::pcd {

using cloud::Chunk;
using cloud::Column;
using cloud::Element;
using cloud::Header;
using cloud::Property;
using cloud::Type;
using namespace cloud::detail;

namespace {

constexpr bool kSwap = std::endian::native == std::endian::big;
/// More than LZF can expand: a back reference of 3 bytes stands for at most 264.
constexpr std::uint64_t kMaxExpansion = 128;

std::vector<std::string_view> split(std::string_view line) {
    std::vector<std::string_view> w;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        const std::size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > start) w.push_back(line.substr(start, i - start));
    }
    return w;
}

template <class U>
bool parse_uint(std::string_view s, U& v) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string quoted(std::string_view text) {
    std::string q(1, '\'');
    q += tframe::detail::excerpt(text);
    q += '\'';
    return q;
}

std::optional<Type> type_from(char letter, unsigned size) {
    switch (letter) {
        case 'I': return size == 1 ? Type::int8 : size == 2 ? Type::int16 : size == 4 ? Type::int32 : size == 8 ? std::optional(Type::int64) : std::nullopt;
        case 'U': return size == 1 ? Type::uint8 : size == 2 ? Type::uint16 : size == 4 ? Type::uint32 : size == 8 ? std::optional(Type::uint64) : std::nullopt;
        case 'F': return size == 4 ? Type::float32 : size == 8 ? std::optional(Type::float64) : std::nullopt;
        default: return std::nullopt;
    }
}

/// A float field PCL writes in ascii as the integer of its bits (packed colours).
bool is_packed_colour(const Property& p) { return p.type == Type::float32 && (p.name == "rgb" || p.name == "rgba"); }

std::size_t property_bytes(const Property& p) { return cloud::type_size(p.type) * p.count; }

/// The record's size, saturating (a header whose records could not fit is refused by
/// the size checks).
std::uint64_t record_size(const Element& e) {
    std::uint64_t b = 0;
    for (const auto& p : e.properties) b = mul_add(p.count, cloud::type_size(p.type), b);
    return b;
}

bool is_name_byte_ok(std::string_view name) {
    return std::none_of(name.begin(), name.end(), [](char c) { return is_control(c); });
}

std::string number_text(double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

/// The one type and count-1 fields, K of them (the fused path), or nullopt.
std::optional<Type> common_type(const Element& e) {
    if (e.properties.empty()) return std::nullopt;
    for (const auto& p : e.properties)
        if (p.type != e.properties[0].type || p.count != 1) return std::nullopt;
    return e.properties[0].type;
}

void prepare_columns(Chunk& chunk, const Element& e, std::size_t n) {
    chunk.columns.resize(e.properties.size());
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
        Column& c = chunk.columns[p];
        const Property& prop = e.properties[p];
        if (c.type() != prop.type || c.values.valueless_by_exception()) c = Column::of(prop.type);
        c.offsets.clear();
        std::visit([&](auto& v) { v.resize(n * prop.count); }, c.values);
    }
    chunk.size = n;
}

}  // namespace

const char* data_name(Data d) {
    switch (d) {
        case Data::ascii: return "ascii";
        case Data::binary: return "binary";
        case Data::binary_compressed: return "binary_compressed";
    }
    return "?";
}

Data data_of(const Header& header, const std::string& source) {
    for (Data d : {Data::ascii, Data::binary, Data::binary_compressed})
        if (header.encoding == data_name(d)) return d;
    throw Error(source + ": '" + header.encoding + "' is not a PCD encoding (ascii, binary, binary_compressed)");
}

char type_letter(Type t) {
    if (t == Type::float32 || t == Type::float64) return 'F';
    return t == Type::int8 || t == Type::int16 || t == Type::int32 || t == Type::int64 ? 'I' : 'U';
}

// ---- a valid header ----

namespace {

std::string checked_header_text(const Header& h, const std::string& source) {
    const auto fail = [&](const std::string& what) { throw Error(source + ": " + what); };
    if (h.format != cloud::Format::pcd) fail("the header is not a PCD header");
    const Data data = data_of(h, source);
    if (h.elements.size() != 1) fail("a PCD file holds one element (its points), not " + std::to_string(h.elements.size()));
    const Element& e = h.elements[0];
    if (e.properties.empty()) fail("a PCD file needs at least one field");
    std::string text;
    for (std::size_t i = 0; i < h.comments.size(); ++i) {
        const std::string& c = h.comments[i];
        if (c.empty() || c[0] != '#') fail("the comment " + quoted(c) + " (comments[" + std::to_string(i) + "]) does not start with '#'");
        if (c.find_first_of(std::string_view("\0\r\n", 3)) != std::string::npos)
            fail("the comment " + quoted(c) + " (comments[" + std::to_string(i) + "]) holds a NUL, CR or LF byte");
        if (c.size() > max_header_bytes) fail("the comment (comments[" + std::to_string(i) + "]) is longer than a PCD header may be");
        text += c;
        text += '\n';
        if (text.size() > max_header_bytes) break;
    }
    std::unordered_set<std::string_view> names;
    std::string fields = "FIELDS", sizes = "SIZE", types = "TYPE", counts = "COUNT";
    for (const auto& p : e.properties) {
        const std::string where = "the field " + quoted(p.name);
        if (p.name.empty() || p.name.find_first_of(" \t") != std::string::npos || !is_name_byte_ok(p.name))
            fail(where + " is not a name (one word, no control bytes)");
        if (p.name.size() > max_header_bytes) fail(where + " is longer than a PCD header may be");
        if (p.name != "_" && !names.insert(p.name).second) fail(where + " appears twice");
        if (p.is_list) fail(where + " is a list (a PCD field holds a fixed count of values)");
        if (p.count < 1) fail(where + " has COUNT 0");
        // (appended in steps: GCC 12 warns of " " + std::string&& falsely, -Wrestrict)
        fields += ' ';
        fields += p.name;
        sizes += ' ';
        sizes += std::to_string(cloud::type_size(p.type));
        types += ' ';
        // ascii: a packed colour's float is written as its bits, TYPE U (as PCL does).
        types += data == Data::ascii && is_packed_colour(p) ? 'U' : type_letter(p.type);
        counts += ' ';
        counts += std::to_string(p.count);
        if (fields.size() > max_header_bytes) fail("the FIELDS line is longer than a PCD header may be");
    }
    if (h.height < 1) fail("HEIGHT is 0 (an unorganized cloud has HEIGHT 1)");
    std::uint64_t wh;
    if (__builtin_mul_overflow(h.width, h.height, &wh) || wh != e.count)
        fail("WIDTH " + std::to_string(h.width) + " x HEIGHT " + std::to_string(h.height) + " is not the " +
             std::to_string(e.count) + " points");
    for (double v : h.viewpoint)
        if (!std::isfinite(v)) fail("the VIEWPOINT is not finite");
    if (data == Data::binary_compressed && mul_add(record_size(e), e.count, 0) > 0xf0000000u)
        fail("binary_compressed holds at most 3.75 GiB of points (its sizes are 32-bit; this cloud takes " +
             std::to_string(mul_add(record_size(e), e.count, 0)) + " bytes); write binary");
    text += "VERSION 0.7\n" + fields + "\n" + sizes + "\n" + types + "\n" + counts + "\n";
    text += "WIDTH " + std::to_string(h.width) + "\nHEIGHT " + std::to_string(h.height) + "\nVIEWPOINT";
    for (double v : h.viewpoint) text += " " + number_text(v);
    text += "\nPOINTS " + std::to_string(e.count) + "\nDATA " + data_name(data) + "\n";
    if (text.size() > max_header_bytes)
        fail("the header would be " + std::to_string(text.size()) + " bytes, more than the " +
             std::to_string(max_header_bytes) + " bytes (1 MiB) a PCD header may hold");
    return text;
}

}  // namespace

void check_header(const Header& header, const std::string& source) { (void)checked_header_text(header, source); }
std::string header_text(const Header& header, const std::string& source) { return checked_header_text(header, source); }

// ---- reading ----

PcdReader::PcdReader(const std::string& path) : cloud::Reader(path, Header{}) {
    const int fd = open_regular<Error>(path, file_size_, "a PCD file");
    in_ = std::make_unique<Source>(fd);
    start();
}

PcdReader::PcdReader(const std::string& name, std::unique_ptr<std::istream> in) : cloud::Reader(name, Header{}) {
    if (!in || !*in) throw Error(name + ": cannot open for reading");
    in->seekg(0, std::ios::end);
    const auto end = in->tellg();
    in->seekg(0);
    if (end < 0 || !*in) throw Error(name + ": cannot determine the size of the input (not seekable)");
    file_size_ = std::uint64_t(end);
    in_ = std::make_unique<Source>(std::move(in));
    start();
}

void PcdReader::start() {
    parse_header();
    check_sizes();
    if (data_ == Data::binary_compressed) load_compressed();
    remaining_ = header_.elements[0].count;
    if (remaining_ == 0) check_end();
}

PcdReader::~PcdReader() = default;

std::uint64_t PcdReader::position() const { return in_->position(); }

std::optional<std::size_t> PcdReader::current_element() const {
    if (remaining_ == 0) return std::nullopt;
    return 0;
}

void PcdReader::fail(const std::string& what) const {
    if (in_->error() != 0) throw Error(path_ + ": read error: " + std::strerror(in_->error()));
    if (data_ == Data::ascii || !in_data_) throw Error(path_ + ": line " + std::to_string(line_) + ": " + what);
    throw Error(path_ + ": byte offset " + std::to_string(position()) + ": " + what);
}

void PcdReader::parse_header() {
    header_.format = cloud::Format::pcd;
    Element e;
    e.name = "vertex";
    std::vector<std::string_view> sizes, types, counts;
    std::vector<std::string> size_words, type_words, count_words;
    std::unordered_set<std::string> seen;
    std::optional<std::uint64_t> width, height, points;
    bool have_fields = false;
    HeaderLineReader lines(*in_, line_, max_header_bytes,
                           {"expected a PCD header (empty file)", "expected 'DATA' before the end of the file",
                            "header longer than 1 MiB (" + std::to_string(max_header_bytes) + " bytes): expected 'DATA'",
                            "expected 'DATA ...' and its line end before the end of the file",
                            "the header holds a NUL byte (not a PCD header)"});
    while (true) {
        const std::string line = lines.next([this](const std::string& what) { fail(what); });
        if (!line.empty() && line[0] == '#') {
            header_.comments.push_back(line);
            continue;
        }
        const auto w = split(line);
        if (w.empty()) continue;
        std::string key(w[0]);
        if (key == "COLUMNS") key = "FIELDS";
        static const std::unordered_set<std::string> kKeys = {"VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH",
                                                              "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
        if (!kKeys.count(key))
            fail("unknown header keyword " + quoted(w[0]) +
                 " (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS or DATA)");
        if (!seen.insert(key).second) fail("a second '" + key + "' line");
        const auto one_number = [&](std::uint64_t& v) {
            if (w.size() != 2 || !parse_uint(w[1], v)) fail("expected '" + key + " <count>' (a whole number)");
        };
        if (key == "VERSION") {
            if (w.size() != 2 || !(w[1] == "0.7" || w[1] == ".7" || w[1] == "0.6" || w[1] == ".6"))
                fail("unsupported PCD version " + (w.size() > 1 ? quoted(w[1]) : std::string("''")) + " (expected 0.7 or 0.6)");
        } else if (key == "FIELDS") {
            if (w.size() < 2) fail("expected 'FIELDS <name> ...' (at least one field)");
            std::unordered_set<std::string_view> names;
            for (std::size_t i = 1; i < w.size(); ++i) {
                if (!is_name_byte_ok(w[i])) fail("the field name " + quoted(w[i]) + " holds a control byte");
                if (w[i] != "_" && !names.insert(w[i]).second) fail("the field " + quoted(w[i]) + " appears twice in FIELDS");
                Property p;
                p.name = std::string(w[i]);
                e.properties.push_back(p);
            }
            have_fields = true;
        } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
            if (!have_fields) fail("'" + key + "' before 'FIELDS'");
            if (w.size() - 1 != e.properties.size())
                fail("'" + key + "' gives " + std::to_string(w.size() - 1) + " values for the " +
                     std::to_string(e.properties.size()) + " fields");
            auto& dst = key == "SIZE" ? size_words : key == "TYPE" ? type_words : count_words;
            for (std::size_t i = 1; i < w.size(); ++i) dst.emplace_back(w[i]);
        } else if (key == "WIDTH") {
            width.emplace();
            one_number(*width);
        } else if (key == "HEIGHT") {
            height.emplace();
            one_number(*height);
        } else if (key == "POINTS") {
            points.emplace();
            one_number(*points);
        } else if (key == "VIEWPOINT") {
            if (w.size() != 8) fail("expected 'VIEWPOINT tx ty tz qw qx qy qz' (7 numbers)");
            for (std::size_t i = 0; i < 7; ++i) {
                double v;
                const auto r = std::from_chars(w[i + 1].data(), w[i + 1].data() + w[i + 1].size(), v);
                if (r.ec != std::errc() || r.ptr != w[i + 1].data() + w[i + 1].size() || !std::isfinite(v))
                    fail("VIEWPOINT value " + std::to_string(i + 1) + " " + quoted(w[i + 1]) + " is not a finite number");
                header_.viewpoint[i] = v;
            }
        } else {  // DATA
            if (w.size() != 2) fail("expected 'DATA ascii', 'DATA binary' or 'DATA binary_compressed'");
            if (w[1] == "ascii") data_ = Data::ascii;
            else if (w[1] == "binary") data_ = Data::binary;
            else if (w[1] == "binary_compressed") data_ = Data::binary_compressed;
            else fail("unknown DATA " + quoted(w[1]) + " (expected ascii, binary or binary_compressed)");
            break;
        }
    }
    if (!have_fields) fail("no 'FIELDS' line in the header");
    if (size_words.empty()) fail("no 'SIZE' line in the header");
    if (type_words.empty()) fail("no 'TYPE' line in the header");
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
        Property& p = e.properties[i];
        const std::string field = "field " + quoted(p.name) + ": ";
        unsigned size = 0;
        if (!parse_uint(size_words[i], size)) fail(field + "SIZE " + quoted(size_words[i]) + " is not a whole number");
        if (type_words[i].size() != 1) fail(field + "TYPE " + quoted(type_words[i]) + " is not I, U or F");
        const char letter = type_words[i][0];
        const auto t = type_from(letter, size);
        if (!t) fail(field + "TYPE " + quoted(type_words[i]) + " with SIZE " + std::to_string(size) +
                     " is not a type (I1 I2 I4 I8 U1 U2 U4 U8 F4 F8)");
        p.type = *t;
        if (!count_words.empty()) {
            if (!parse_uint(count_words[i], p.count) || p.count == 0)
                fail(field + "COUNT " + quoted(count_words[i]) + " is not a whole number from 1 to 4294967295");
        }
    }
    if (!width && !height) {
        if (!points) fail("the header gives none of WIDTH, HEIGHT and POINTS");
        width = *points;
        height = 1;
    }
    if (!width) fail("no 'WIDTH' line in the header (HEIGHT is given)");
    if (!height) height = 1;
    if (*height == 0) fail("HEIGHT 0 (an unorganized cloud has HEIGHT 1)");
    std::uint64_t wh;
    if (__builtin_mul_overflow(*width, *height, &wh)) fail("WIDTH x HEIGHT overflows");
    if (points && *points != wh)
        fail("POINTS " + std::to_string(*points) + " is not WIDTH x HEIGHT = " + std::to_string(*width) + " x " +
             std::to_string(*height));
    header_.width = *width;
    header_.height = *height;
    e.count = wh;
    header_.encoding = data_name(data_);
    header_.elements.push_back(std::move(e));
    data_start_ = position();
    ++line_;
    in_data_ = true;
}

void PcdReader::check_sizes() {
    const Element& e = header_.elements[0];
    const std::uint64_t available = file_size_ - std::min(file_size_, data_start_);
    const std::uint64_t record = record_size(e);
    std::uint64_t per_record = record;
    if (data_ == Data::ascii) {
        per_record = 0;
        for (const auto& p : e.properties) per_record = mul_add(p.count, 2, per_record);
    }
    if (data_ != Data::binary_compressed && mul_add(e.count, per_record, 0) > available + (data_ == Data::ascii ? 1 : 0))
        throw Error(path_ + ": the header declares " + std::to_string(e.count) + " points of at least " +
                    std::to_string(per_record) + " bytes each, but only " + std::to_string(available) +
                    " bytes follow the header (which ends at byte offset " + std::to_string(data_start_) + ")");
    if (record > (std::uint64_t(1) << 40))
        throw Error(path_ + ": a point of " + std::to_string(record) + " bytes is more than tframe reads (1 TiB)");
    record_bytes_ = std::size_t(record);
    field_offset_.clear();
    std::size_t off = 0;
    for (const auto& p : e.properties) {
        field_offset_.push_back(off);
        off += property_bytes(p);
    }
}

void PcdReader::load_compressed() {
    const Element& e = header_.elements[0];
    if (in_->fill(8) < 8) fail("the file ends inside the sizes of the compressed data (truncated)");
    const auto compressed = load<std::uint32_t>(in_->data(), kSwap);
    const auto uncompressed = load<std::uint32_t>(in_->data() + 4, kSwap);
    const std::uint64_t need = mul_add(e.count, record_bytes_, 0);
    if (uncompressed != need)
        fail("the compressed data says it holds " + std::to_string(uncompressed) + " bytes, but " +
             std::to_string(e.count) + " points of " + std::to_string(record_bytes_) + " bytes take " +
             std::to_string(need));
    const std::uint64_t left = file_size_ - std::min(file_size_, position() + 8);
    if (compressed > left)
        fail("the compressed data claims " + std::to_string(compressed) + " bytes, but only " + std::to_string(left) +
             " follow (truncated)");
    if (std::uint64_t(uncompressed) > kMaxExpansion * compressed)
        fail("the compressed data claims " + std::to_string(compressed) + " bytes that expand to " +
             std::to_string(uncompressed) + ", more than LZF can (at most " + std::to_string(kMaxExpansion) + " times)");
    in_->consume(8);
    const auto packed = big_buffer(compressed);
    for (std::size_t got = 0; got < compressed;) {
        const std::size_t avail = in_->fill(1);
        if (avail == 0) fail("the file ends inside the compressed data (truncated)");
        const std::size_t k = std::min<std::size_t>(avail, compressed - got);
        std::memcpy(packed.get() + got, in_->data(), k);
        in_->consume(k);
        got += k;
    }
    unpacked_ = big_buffer(uncompressed);
    if (uncompressed > 0) {
        const unsigned out = lzf_decompress(packed.get(), compressed, unpacked_.get(), uncompressed);
        if (out != uncompressed)
            fail("the LZF data is corrupt: it " +
                 (out == 0 ? std::string(errno == E2BIG ? "expands to more than" : "does not decode to")
                           : "decodes to " + std::to_string(out) + " bytes, not") +
                 " the " + std::to_string(uncompressed) + " bytes the file says it holds");
    }
    check_end();
}

void PcdReader::check_end() {
    if (data_ == Data::ascii) {
        while (true) {
            const std::size_t avail = in_->fill(1);
            if (avail == 0) return;
            const char* p = in_->data();
            std::size_t i = 0;
            while (i < avail && (is_space(p[i]) || p[i] == '\n')) {
                if (p[i] == '\n') ++line_;
                ++i;
            }
            in_->consume(i);
            if (i < avail) {
                in_->fill(40);
                const std::string_view rest(in_->data(), std::min<std::size_t>(in_->available(), 40));
                fail("data after the last point: '" + printable(rest.substr(0, rest.find('\n'))) +
                     "' (the header declares no more points)");
            }
        }
    }
    // binary: PCL pads its files with NUL bytes (to a page); nothing else may follow.
    while (true) {
        const std::size_t avail = in_->fill(1);
        if (avail == 0) return;
        const char* p = in_->data();
        const auto* bad = std::find_if(p, p + avail, [](char c) { return c != '\0'; });
        if (bad != p + avail) {
            in_->consume(std::size_t(bad - p));
            const std::uint64_t extra = file_size_ > position() ? file_size_ - position() : 0;
            fail(std::to_string(extra) + " bytes follow the last point (the header declares no more; only NUL padding "
                 "may follow)");
        }
        in_->consume(avail);
    }
}

std::size_t PcdReader::read(Chunk& chunk, std::size_t max_records, std::size_t max_bytes) {
    chunk.size = 0;
    if (remaining_ == 0) {
        chunk.columns.clear();
        return 0;
    }
    const std::size_t per = std::max<std::size_t>(1, record_bytes_);
    std::size_t n = std::size_t(std::min<std::uint64_t>(std::max<std::size_t>(max_records, 1), remaining_));
    n = std::min(n, std::max<std::size_t>(1, max_bytes / per));
    if (data_ == Data::ascii) {
        read_ascii(chunk, n, max_bytes);
    } else {
        prepare_columns(chunk, header_.elements[0], n);
        if (data_ == Data::binary)
            read_binary(chunk, n);
        else
            read_compressed(chunk, n);
    }
    remaining_ -= chunk.size;
    record_index_ += chunk.size;
    if (remaining_ == 0 && data_ != Data::binary_compressed) check_end();
    return chunk.size;
}

void PcdReader::skip_element() {
    Chunk scratch;
    while (remaining_ > 0) read(scratch, 1 << 16, kBufferBytes);
}

void PcdReader::seek(std::size_t element, std::uint64_t record) {
    const Element& e = header_.elements[0];
    if (element != 0)
        throw Error(path_ + ": seek: no element " + std::to_string(element) + " (a PCD file holds one, its points)");
    if (data_ == Data::ascii)
        throw Error(path_ + ": seek to point " + std::to_string(record) +
                    ": an ascii file has no point offsets (points are lines of any length)");
    if (record > e.count)
        throw Error(path_ + ": seek to point " + std::to_string(record) + ": the cloud has " + std::to_string(e.count) +
                    " points");
    if (data_ == Data::binary) {
        in_->seek(mul_add(record, record_bytes_, data_start_));
        if (in_->error() != 0) fail("cannot seek");
    }
    record_index_ = record;
    remaining_ = e.count - record;
    if (remaining_ == 0 && data_ == Data::binary) check_end();
}

void PcdReader::read_binary(Chunk& chunk, std::size_t n) {
    const Element& e = header_.elements[0];
    if (record_bytes_ == 0) return;
    const auto type = common_type(e);
    std::size_t done = 0;
    while (done < n) {
        if (record_bytes_ > kBufferBytes) {
            // A point larger than the buffer: field by field, value by value.
            for (std::size_t p = 0; p < e.properties.size(); ++p)
                std::visit(
                    [&](auto& v) {
                        using V = typename std::decay_t<decltype(v)>::value_type;
                        V* dst = v.data() + done * e.properties[p].count;
                        for (std::size_t k = 0; k < e.properties[p].count;) {
                            const std::size_t avail = in_->fill(sizeof(V)) / sizeof(V);
                            if (avail == 0)
                                fail("the file ends inside point " + std::to_string(record_index_ + done) + ", field " +
                                     quoted(e.properties[p].name) + " (truncated)");
                            const std::size_t m = std::min<std::size_t>(avail, e.properties[p].count - k);
                            for (std::size_t i = 0; i < m; ++i) dst[k + i] = load<V>(in_->data() + i * sizeof(V), kSwap);
                            in_->consume(m * sizeof(V));
                            k += m;
                        }
                    },
                    chunk.columns[p].values);
            ++done;
            continue;
        }
        const std::size_t want = std::min(n - done, std::max<std::size_t>(1, kBufferBytes / record_bytes_));
        const std::size_t avail = in_->fill(want * record_bytes_);
        const std::size_t k = std::min(want, avail / record_bytes_);
        if (k == 0)
            fail("the file ends inside point " + std::to_string(record_index_ + done) + " (truncated: " +
                 std::to_string(remaining_ - done) + " points of " + std::to_string(record_bytes_) +
                 " bytes were still expected)");
        const char* src = in_->data();
        const bool one_pass = type && with_type(*type, [&](auto v) {
            return with_count(e.properties.size(), [&](auto count) {
                deinterleave<decltype(v), count(), kSwap>(src, k, chunk.columns, done);
            });
        });
        for (std::size_t p = 0; p < e.properties.size() && !one_pass; ++p)
            std::visit(
                [&](auto& v) {
                    using V = typename std::decay_t<decltype(v)>::value_type;
                    const std::size_t c = e.properties[p].count;
                    const char* s = src + field_offset_[p];
                    V* dst = v.data() + done * c;
                    if (c == 1) {
                        for (std::size_t i = 0; i < k; ++i) dst[i] = load<V>(s + i * record_bytes_, kSwap);
                    } else {
                        for (std::size_t i = 0; i < k; ++i)
                            for (std::size_t j = 0; j < c; ++j)
                                dst[i * c + j] = load<V>(s + i * record_bytes_ + j * sizeof(V), kSwap);
                    }
                },
                chunk.columns[p].values);
        in_->consume(k * record_bytes_);
        done += k;
    }
}

void PcdReader::read_compressed(Chunk& chunk, std::size_t n) {
    const Element& e = header_.elements[0];
    std::size_t start = 0;  // of the field's block in unpacked_
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
        const std::size_t bytes = property_bytes(e.properties[p]);
        std::visit(
            [&](auto& v) {
                using V = typename std::decay_t<decltype(v)>::value_type;
                const char* src = unpacked_.get() + start + std::size_t(record_index_) * bytes;
                const std::size_t m = n * e.properties[p].count;
                if constexpr (!kSwap) {
                    if (m > 0) std::memcpy(v.data(), src, m * sizeof(V));
                } else {
                    for (std::size_t i = 0; i < m; ++i) v[i] = load<V>(src + i * sizeof(V), true);
                }
            },
            chunk.columns[p].values);
        start += bytes * std::size_t(e.count);
    }
}

void PcdReader::read_ascii(Chunk& chunk, std::size_t n, std::size_t max_bytes) {
    const Element& e = header_.elements[0];
    prepare_columns(chunk, e, 0);
    std::size_t bytes = 0, r = 0;
    for (; r < n && (r == 0 || bytes < max_bytes); ++r) {
        // One line: blank lines are skipped; the line must fit the buffer (1 MiB).
        std::string_view line;
        while (true) {
            std::size_t avail = in_->available();
            const void* nl = avail > 0 ? std::memchr(in_->data(), '\n', avail) : nullptr;
            if (nl == nullptr) {
                avail = in_->fill(kBufferBytes);
                nl = avail > 0 ? std::memchr(in_->data(), '\n', avail) : nullptr;
            }
            if (avail == 0)
                fail("the file ends where point " + std::to_string(record_index_ + r) + " was expected (truncated: " +
                     std::to_string(remaining_ - r) + " points missing)");
            const char* p = in_->data();
            std::size_t len = nl ? std::size_t(static_cast<const char*>(nl) - p) : avail;
            if (!nl && avail >= kBufferBytes) fail("a line longer than 1 MiB (one point per line)");
            line = std::string_view(p, len);
            const std::size_t consumed = nl ? len + 1 : len;
            if (std::all_of(line.begin(), line.end(), is_space)) {
                in_->consume(consumed);
                if (nl) ++line_;
                continue;
            }
            // Parse it in place, then consume.
            std::size_t at = 0, value_index = 0;
            for (std::size_t f = 0; f < e.properties.size(); ++f) {
                const Property& prop = e.properties[f];
                for (std::uint32_t k = 0; k < prop.count; ++k, ++value_index) {
                    while (at < line.size() && is_space(line[at])) ++at;
                    const std::string place = "point " + std::to_string(record_index_ + r) + ", field " +
                                              quoted(prop.name) +
                                              (prop.count > 1 ? " (value " + std::to_string(k + 1) + " of " +
                                                                    std::to_string(prop.count) + ")"
                                                              : std::string());
                    if (at == line.size())
                        fail("the line ends where " + place + " was expected (one point per line)");
                    std::size_t end = at;
                    while (end < line.size() && !is_space(line[end])) ++end;
                    const std::string_view tok = line.substr(at, end - at);
                    at = end;
                    std::visit(
                        [&](auto& v) {
                            using V = typename std::decay_t<decltype(v)>::value_type;
                            V x{};
                            const Parsed result = parse_ascii(tok, x);
                            if (result != Parsed::ok) {
                                const std::string found = "found '" + printable(tok) + "'";
                                if constexpr (std::is_integral_v<V>)
                                    fail("expected an integer in the range of " + std::string(1, type_letter(prop.type)) +
                                         std::to_string(sizeof(V)) + ", " + found + " (" + place + ")");
                                else
                                    fail("expected a number (F" + std::to_string(sizeof(V)) + "), " + found + " (" +
                                         (result == Parsed::out_of_range ? "out of range; " : "") + place + ")");
                            }
                            v.push_back(x);
                        },
                        chunk.columns[f].values);
                }
            }
            while (at < line.size() && is_space(line[at])) ++at;
            if (at < line.size())
                fail("the line holds more than the " + std::to_string(value_index) + " values of point " +
                     std::to_string(record_index_ + r) + " (one point per line): found '" +
                     printable(line.substr(at, 40)) + "'");
            in_->consume(consumed);
            if (nl) ++line_;
            break;
        }
        bytes += record_bytes_;
    }
    chunk.size = r;
}

// ---- writing ----

PcdWriter::PcdWriter(const std::string& path, const Header& header) : name_(path), header_(header) {
    const std::string text = header_text(header_, name_ + ": not written");  // before the file exists
    data_ = data_of(header_, name_);
    record_bytes_ = std::size_t(record_size(header_.elements[0]));
    buffer_.resize(kBufferBytes);
    file_ = std::make_unique<OutputFile>(path);
    put(text.data(), text.size());
}

PcdWriter::~PcdWriter() = default;

void PcdWriter::flush() {
    if (used_ == 0) return;
    file_->write(buffer_.data(), used_);
    used_ = 0;
}

void PcdWriter::put(const char* data, std::size_t n) {
    if (n > buffer_.size() - used_) flush();
    if (n >= buffer_.size()) {
        file_->write(data, n);
        return;
    }
    std::memcpy(buffer_.data() + used_, data, n);
    used_ += n;
}

void PcdWriter::write(const Chunk& chunk) {
    if (chunk.size == 0) return;
    if (closed_) throw Error(name_ + ": write after close");
    const Element& e = header_.elements[0];
    if (chunk.size > e.count - written_)
        throw Error(name_ + ": " + std::to_string(chunk.size) + " points written, and the header has " +
                    std::to_string(e.count - written_) + " left");
    if (chunk.columns.size() != e.properties.size())
        throw Error(name_ + ": a chunk of " + std::to_string(chunk.columns.size()) + " columns for " +
                    std::to_string(e.properties.size()) + " fields");
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
        const Property& prop = e.properties[p];
        const Column& c = chunk.columns[p];
        const std::string what = name_ + ": field '" + prop.name + "': ";
        if (c.type() != prop.type)
            throw Error(what + "the column holds " + cloud::type_name(c.type()) + " values, the header says " +
                        cloud::type_name(prop.type));
        if (c.is_list()) {
            // A list of prop.count items per record (a PLY list from a PCD array).
            for (std::size_t r = 0; r < chunk.size; ++r)
                if (c.offsets.size() != chunk.size + 1 || c.offsets[r + 1] - c.offsets[r] != prop.count)
                    throw Error(what + "record " + std::to_string(written_ + r) + " holds a list of another length than COUNT " +
                                std::to_string(prop.count));
        }
        if (c.value_count() != chunk.size * prop.count)
            throw Error(what + "the column holds " + std::to_string(c.value_count()) + " values for " +
                        std::to_string(chunk.size) + " points of COUNT " + std::to_string(prop.count));
    }
    if (data_ == Data::binary_compressed) {
        if (!packed_) packed_ = big_buffer(std::size_t(e.count) * record_bytes_);
        std::size_t start = 0;
        for (std::size_t p = 0; p < e.properties.size(); ++p) {
            const std::size_t bytes = property_bytes(e.properties[p]);
            std::visit(
                [&](const auto& v) {
                    using V = typename std::decay_t<decltype(v)>::value_type;
                    char* dst = packed_.get() + start + std::size_t(written_) * bytes;
                    for (std::size_t i = 0; i < v.size(); ++i) store<V>(dst + i * sizeof(V), v[i], kSwap);
                },
                chunk.columns[p].values);
            start += bytes * std::size_t(e.count);
        }
    } else if (data_ == Data::binary) {
        const auto type = common_type(e);
        const std::size_t per_buffer = std::max<std::size_t>(1, buffer_.size() / std::max<std::size_t>(1, record_bytes_));
        std::vector<char> big;
        for (std::size_t done = 0; done < chunk.size && record_bytes_ > 0;) {
            const std::size_t k = std::min(per_buffer, chunk.size - done);
            char* base;
            if (k * record_bytes_ > buffer_.size()) {  // a point larger than the buffer
                big.resize(record_bytes_);
                base = big.data();
            } else {
                if (k * record_bytes_ > buffer_.size() - used_) flush();
                base = buffer_.data() + used_;
            }
            const bool one_pass = type && with_type(*type, [&](auto v) {
                return with_count(e.properties.size(), [&](auto count) {
                    interleave<decltype(v), count(), kSwap>(chunk.columns, done, k, base);
                });
            });
            std::size_t offset = 0;
            for (std::size_t p = 0; p < e.properties.size() && !one_pass; ++p)
                std::visit(
                    [&](const auto& v) {
                        using V = typename std::decay_t<decltype(v)>::value_type;
                        const std::size_t c = e.properties[p].count;
                        const V* src = v.data() + done * c;
                        char* dst = base + offset;
                        for (std::size_t i = 0; i < k; ++i)
                            for (std::size_t j = 0; j < c; ++j)
                                store<V>(dst + i * record_bytes_ + j * sizeof(V), src[i * c + j], kSwap);
                        offset += c * sizeof(V);
                    },
                    chunk.columns[p].values);
            if (base == big.data())
                put(big.data(), record_bytes_);
            else
                used_ += k * record_bytes_;
            done += k;
        }
    } else {
        constexpr std::size_t kRoom = 64;
        for (std::size_t r = 0; r < chunk.size; ++r) {
            bool first = true;
            for (std::size_t p = 0; p < e.properties.size(); ++p) {
                const Property& prop = e.properties[p];
                std::visit(
                    [&](const auto& v) {
                        using V = typename std::decay_t<decltype(v)>::value_type;
                        for (std::size_t j = 0; j < prop.count; ++j) {
                            if (buffer_.size() - used_ < kRoom) flush();
                            char* out = buffer_.data() + used_;
                            if (!first) *out++ = ' ';
                            first = false;
                            const V x = v[r * prop.count + j];
                            std::to_chars_result res;
                            if constexpr (std::is_same_v<V, float>) {
                                if (is_packed_colour(prop))
                                    res = std::to_chars(out, buffer_.data() + buffer_.size(), std::bit_cast<std::uint32_t>(x));
                                else
                                    res = std::to_chars(out, buffer_.data() + buffer_.size(), x);
                            } else if constexpr (std::is_floating_point_v<V>) {
                                res = std::to_chars(out, buffer_.data() + buffer_.size(), x);
                            } else {
                                res = std::to_chars(out, buffer_.data() + buffer_.size(), +x);  // (+: int8 as a number)
                            }
                            used_ = std::size_t(res.ptr - buffer_.data());
                        }
                    },
                    chunk.columns[p].values);
            }
            if (buffer_.size() - used_ < 1) flush();
            buffer_[used_++] = '\n';
        }
    }
    written_ += chunk.size;
}

void PcdWriter::close() {
    if (closed_) return;
    const Element& e = header_.elements[0];
    if (written_ != e.count)
        throw Error(name_ + ": only " + std::to_string(written_) + " of the " + std::to_string(e.count) +
                    " points were written");
    if (data_ == Data::binary_compressed) {
        const std::size_t in_len = packed_ ? std::size_t(e.count) * record_bytes_ : 0;
        const std::size_t room = in_len + in_len / 16 + 64;
        const auto out = big_buffer(room);
        unsigned compressed = 0;
        if (in_len > 0) {
            compressed = lzf_compress(packed_.get(), unsigned(in_len), out.get(), unsigned(room));
            if (compressed == 0) throw Error(name_ + ": LZF compression failed");
        }
        char sizes[8];
        store<std::uint32_t>(sizes, compressed, kSwap);
        store<std::uint32_t>(sizes + 4, std::uint32_t(in_len), kSwap);
        put(sizes, 8);
        flush();
        if (compressed > 0) file_->write(out.get(), compressed);
        packed_.reset();
    }
    flush();
    closed_ = true;
    file_->commit();
}

}  // namespace tframe::pcd
