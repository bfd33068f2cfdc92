// src/io/ply.cpp - PLY reading and writing (include/tframe/ply.hpp).
//
// Binary records move a buffer at a time: the reader fills a 1 MiB buffer and
// deinterleaves it straight into the typed columns; the writer interleaves columns into
// its buffer and hands it to the file in one call. The one byte-order rule: values are
// swapped exactly when the format's byte order is not the host's (needs_swap).
#include "tframe/ply.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_set>

#include "tframe/detail/messages.hpp"
#include "tframe/output_file.hpp"
#include "src/io/io_detail.hpp"

namespace tframe::ply {

using namespace cloud::detail;
using cloud::detail::Source;

namespace {

constexpr std::size_t kMaxToken = 4096;  ///< longest ascii value (a 70-digit number is fine)

/// The types' sizes and names are the model's (src/io/cloud.cpp); PLY's are the first
/// eight, char to double (int64 and uint64 are PCD's alone).
struct TypeInfo {
    std::size_t size;
    bool integer;
};
TypeInfo info(Type t) { return {cloud::type_size(t), is_integer(t)}; }

bool parse_type(const std::string& s, Type& t) {
    for (int i = 0; i <= int(Type::float64); ++i)
        if (s == type_name(Type(i)) || s == cloud::type_alias(Type(i))) {
            t = Type(i);
            return true;
        }
    return false;
}

/// The first word of a header line (as words() splits it).
std::string_view first_word(std::string_view line) {
    std::size_t i = 0;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    return line.substr(i, j - i);
}

/// The words of a header line: split at spaces and tabs (and only there).
std::vector<std::string> words(std::string_view line) {
    std::vector<std::string> w;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        const std::size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > start) w.emplace_back(line.substr(start, i - start));
    }
    return w;
}

bool parse_count(const std::string& s, std::uint64_t& v) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

/// The one byte-order rule.
bool needs_swap(Format f) {
    if (f == Format::ascii) return false;
    return (f == Format::binary_big_endian) != (std::endian::native == std::endian::big);
}

/// Value bytes of one record held in memory (lists: their count only).
std::size_t fixed_bytes(const Element& e) {
    std::size_t b = 0;
    for (const auto& p : e.properties) b += p.is_list ? sizeof(std::uint64_t) : info(p.type).size;
    return b;
}

bool has_lists(const Element& e) {
    return std::any_of(e.properties.begin(), e.properties.end(), [](const Property& p) { return p.is_list; });
}

/// Gives chunk a column of the right type per property. Values are kept (a packed read
/// resizes them: reading chunks of one size fills no memory twice); `empty` clears them
/// for reads that append.
void prepare_columns(Chunk& chunk, const Element& e, bool empty) {
    chunk.columns.resize(e.properties.size());
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
        Column& c = chunk.columns[p];
        const Property& prop = e.properties[p];
        if (c.type() != prop.type || c.values.valueless_by_exception()) c = Column::of(prop.type, prop.is_list);
        if (empty) std::visit([](auto& v) { v.clear(); }, c.values);
        c.offsets.clear();
        if (prop.is_list) c.offsets.push_back(0);
    }
}

/// The one type every property of e has, if it has one (and no lists).
std::optional<Type> common_type(const Element& e) {
    if (e.properties.empty() || has_lists(e)) return std::nullopt;
    for (const auto& p : e.properties)
        if (p.type != e.properties[0].type) return std::nullopt;
    return e.properties[0].type;
}


/// A name or comment from a header, quoted for a message (bytes outside printable
/// ASCII as \xHH, cut at 64 bytes).
std::string quoted(std::string_view text) {
    std::string q(1, '\'');  // (built in steps: GCC 12 warns of "'" + std::string&& falsely, -Wrestrict)
    q += detail::excerpt(text);
    q += '\'';
    return q;
}

std::string too_long(std::size_t n) {
    return "is " + std::to_string(n) + " bytes long, more than a whole PLY header may hold (" +
           std::to_string(max_header_bytes) + " bytes)";
}

}  // namespace

// ---- a valid header: the rules of both the reader and the writer ----

std::optional<std::string> name_problem(std::string_view name) {
    if (name.empty()) return "is empty";
    if (name.size() > max_header_bytes) return too_long(name.size());
    for (char c : name)
        if (c == ' ' || c == '\t')
            return std::string("is not one word (it holds a ") + (c == ' ' ? "space" : "tab") + ")";
    for (char c : name)
        if (is_control(c))
            return "holds the control byte " + detail::excerpt(std::string_view(&c, 1)) +
                   " (a name is one word of bytes that are not control bytes)";
    return std::nullopt;
}

std::optional<std::string> comment_problem(std::string_view line) {
    if (line.size() > max_header_bytes) return too_long(line.size());
    if (line.find('\0') != std::string_view::npos) return std::string("holds a NUL byte");
    if (line.find('\n') != std::string_view::npos) return std::string("holds a line break (LF)");
    if (line.find('\r') != std::string_view::npos)
        return std::string("holds a carriage return (CR), a line break to many readers");
    const std::string_view w = first_word(line);
    if (w != "comment" && w != "obj_info")
        return std::string("does not start with the word 'comment' or 'obj_info'");
    return std::nullopt;
}

namespace {

/// Text with a cap: counts every byte added, keeps them only while the total is within
/// max_header_bytes (a header over the limit is measured, never built).
struct CappedText {
    std::string text;
    std::uint64_t size = 0;
    void add(std::string_view s) {
        size += s.size();
        if (size <= max_header_bytes) text += s;
    }
};

/// The header's text (header_text), every rule of a valid header checked first; an
/// Error starts with `source`.
std::string checked_header_text(const Header& header, const std::string& source) {
    const auto fail = [&](const std::string& what) { throw Error(source + ": " + what); };
    CappedText h;
    h.add("ply\nformat ");
    h.add(format_name(header.format));
    h.add(" 1.0\n");
    std::uint64_t comment_bytes = 0;
    for (std::size_t i = 0; i < header.comments.size(); ++i) {
        const std::string& c = header.comments[i];
        if (const auto why = comment_problem(c))
            fail("the comment " + quoted(c) + " (comments[" + std::to_string(i) + "]) " + *why);
        h.add(c);
        h.add("\n");
        comment_bytes += c.size() + 1;
    }
    std::unordered_set<std::string_view> elements, properties;
    for (const auto& e : header.elements) {
        if (const auto why = name_problem(e.name)) fail("the element name " + quoted(e.name) + " " + *why);
        if (!elements.insert(e.name).second) fail("the element name " + quoted(e.name) + " appears twice");
        h.add("element ");
        h.add(e.name);
        h.add(" " + std::to_string(e.count) + "\n");
        properties.clear();
        for (const auto& p : e.properties) {
            const std::string where = "element " + quoted(e.name) + ": the property ";
            if (const auto why = name_problem(p.name)) fail(where + "name " + quoted(p.name) + " " + *why);
            if (!properties.insert(p.name).second) fail(where + "name " + quoted(p.name) + " appears twice");
            if (!p.is_list && p.count != 1)
                fail(where + quoted(p.name) + " holds " + std::to_string(p.count) +
                     " values per record; a PLY property holds one (or a list)");
            if (cloud::is_64_bit_integer(p.type) || (p.is_list && cloud::is_64_bit_integer(p.count_type)))
                fail(where + quoted(p.name) + " is " + type_name(p.is_list && cloud::is_64_bit_integer(p.count_type) ? p.count_type : p.type) +
                     ", which PLY has no type for (its integers are 8 to 32 bits)");
            if (p.is_list && !is_integer(p.count_type))
                fail(where + quoted(p.name) + " is a list whose count type is " + type_name(p.count_type) +
                     ", not an integer type");
            if (p.is_list) {
                h.add("property list ");
                h.add(type_name(p.count_type));
                h.add(" ");
            } else {
                h.add("property ");
            }
            h.add(type_name(p.type));
            h.add(" ");
            h.add(p.name);
            h.add("\n");
        }
    }
    h.add("end_header\n");
    if (h.size > max_header_bytes)
        fail("the header written as " + std::string(format_name(header.format)) + " would be " +
             std::to_string(h.size) + " bytes, more than the " + std::to_string(max_header_bytes) +
             " bytes (1 MiB) a PLY header may hold (its comments take " + std::to_string(comment_bytes) +
             " of them)");
    return std::move(h.text);
}

}  // namespace

void check_header(const Header& header, const std::string& source) { (void)checked_header_text(header, source); }

std::string header_text(const Header& header, const std::string& name) { return checked_header_text(header, name); }

const char* format_name(Format f) {
    switch (f) {
        case Format::ascii: return "ascii";
        case Format::binary_little_endian: return "binary_little_endian";
        case Format::binary_big_endian: return "binary_big_endian";
    }
    return "?";
}

std::optional<std::size_t> Header::find(std::string_view element) const {
    for (std::size_t i = 0; i < elements.size(); ++i)
        if (elements[i].name == element) return i;
    return std::nullopt;
}

// ---- reading ----

PlyReader::PlyReader(const std::string& path) : path_(path) {
    const int fd = open_regular<Error>(path, file_size_, "a PLY file");
    in_ = std::make_unique<Source>(fd);
    parse_header();
    check_sizes();
    element_ = std::size_t(-1);
    next_element();
}

PlyReader::PlyReader(const std::string& name, std::unique_ptr<std::istream> in) : path_(name) {
    if (!in || !*in) throw Error(name + ": cannot open for reading");
    in->seekg(0, std::ios::end);
    const auto end = in->tellg();
    in->seekg(0);
    if (end < 0 || !*in) throw Error(name + ": cannot determine the size of the input (not seekable)");
    file_size_ = std::uint64_t(end);
    in_ = std::make_unique<Source>(std::move(in));
    parse_header();
    check_sizes();
    element_ = std::size_t(-1);
    next_element();
}

PlyReader::~PlyReader() = default;

std::uint64_t PlyReader::position() const { return in_->position(); }

std::optional<std::size_t> PlyReader::current_element() const {
    if (done()) return std::nullopt;
    return element_;
}

void PlyReader::fail(const std::string& what) const {
    if (in_->error() != 0) throw Error(path_ + ": read error: " + std::strerror(in_->error()));
    if (header_.format == Format::ascii || !in_data_)
        throw Error(path_ + ": line " + std::to_string(line_) + ": " + what);
    throw Error(path_ + ": byte offset " + std::to_string(position()) + ": " + what);
}

void PlyReader::parse_header() {
    bool have_format = false;
    std::unordered_set<std::string> element_names, property_names;  // (linear in the header, however many)
    HeaderLineReader lines(*in_, line_, max_header_bytes,
                           {"expected 'ply' (empty file)", "expected 'end_header' before the end of the file",
                            "header longer than 1 MiB (" + std::to_string(max_header_bytes) + " bytes): expected 'end_header'",
                            "expected 'end_header' before the end of the file",
                            "the header holds a NUL byte (not a PLY header)"});
    while (true) {
        const std::string line = lines.next([this](const std::string& what) { fail(what); });
        if (line_ == 1) {
            if (line != "ply") fail("expected 'ply', found '" + line.substr(0, 40) + "' (not a PLY file)");
            continue;
        }
        const auto w = words(line);
        if (w.empty()) continue;
        if (w[0] == "end_header") {
            if (w.size() != 1) fail("expected nothing after 'end_header'");
            break;
        }
        if (w[0] == "comment" || w[0] == "obj_info") {
            if (const auto why = comment_problem(line)) fail("the comment " + quoted(line) + " " + *why);
            header_.comments.push_back(line);
        } else if (w[0] == "format") {
            if (have_format) fail("a second 'format' line");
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
            if (const auto why = name_problem(w[1])) fail("the element name " + quoted(w[1]) + " " + *why);
            if (!element_names.insert(w[1]).second) fail("element " + quoted(w[1]) + " appears twice in the header");
            property_names.clear();
            Element e;
            e.name = w[1];
            e.count = count;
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
            } else if (w.size() == 3 && w[1] != "list") {
                if (!parse_type(w[1], p.type)) fail("unknown property type '" + w[1] + "'");
                p.name = w[2];
            } else {
                fail("expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
            }
            auto& e = header_.elements.back();
            if (const auto why = name_problem(p.name))
                fail("element " + quoted(e.name) + ": the property name " + quoted(p.name) + " " + *why);
            if (!property_names.insert(p.name).second)
                fail("property " + quoted(p.name) + " appears twice in element " + quoted(e.name));
            e.properties.push_back(p);
        } else {
            fail("unknown header keyword '" + w[0] + "'");
        }
    }
    if (!have_format) fail("no 'format' line in the header");
    data_start_ = position();
    ++line_;  // ascii data starts on the line after end_header
    in_data_ = true;
}

void PlyReader::check_sizes() {
    const std::uint64_t available = file_size_ - std::min(file_size_, data_start_);
    const bool ascii = header_.format == Format::ascii;
    std::uint64_t need = 0;
    for (const auto& e : header_.elements) {
        std::uint64_t per_record = 0;
        for (const auto& p : e.properties)
            per_record += ascii ? 2 : info(p.is_list ? p.count_type : p.type).size;  // ascii: a digit and a separator
        need = mul_add(e.count, per_record, need);
        // (ascii: the last value of the file may end without a separator)
        if (need > available + (ascii ? 1 : 0))
            throw Error(path_ + ": the header declares " + std::to_string(e.count) + " '" + e.name +
                        "' records of at least " + std::to_string(per_record) + " bytes each, but only " +
                        std::to_string(available) + " bytes follow the header (which ends at byte offset " +
                        std::to_string(data_start_) + ")");
    }
}

void PlyReader::next_element() {
    ++element_;
    while (element_ < header_.elements.size() && header_.elements[element_].count == 0) ++element_;
    record_index_ = 0;
    if (element_ >= header_.elements.size()) {
        element_ = header_.elements.size();
        remaining_ = 0;
        check_end();
        return;
    }
    remaining_ = header_.elements[element_].count;
}

void PlyReader::check_end() {
    if (header_.format == Format::ascii) {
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
                fail("data after the last element: '" + std::string(rest.substr(0, rest.find('\n'))) +
                     "' (the header declares no more records)");
            }
        }
    }
    if (!in_->at_end()) {
        const std::uint64_t extra = file_size_ > position() ? file_size_ - position() : 0;
        fail(std::to_string(extra) + " bytes follow the last element (the header declares no more records)");
    }
}

// -- binary --

std::uint64_t PlyReader::read_binary_count(const Property& p, std::size_t record) {
    const std::size_t s = info(p.count_type).size;
    const std::string which = "list '" + p.name + "' of record " + std::to_string(record_index_ + record) +
                              " of element '" + header_.elements[element_].name + "'";
    if (in_->fill(s) < s) fail("the file ends inside the length of " + which + " (truncated)");
    const std::uint64_t count = with_type(p.count_type, [&](auto v) -> std::uint64_t {
        using C = decltype(v);
        const C c = load<C>(in_->data(), needs_swap(header_.format));
        if constexpr (std::is_signed_v<C>)
            if (c < 0) fail(which + " has a negative length " + std::to_string(c));
        return std::uint64_t(c);
    });
    // Every item takes info(type).size bytes: a count the rest of the file cannot hold is
    // an error (reported at the count), not an allocation.
    const std::uint64_t end = position() + s;
    const std::uint64_t left = file_size_ > end ? file_size_ - end : 0;
    const std::size_t item = info(p.type).size;
    if (count > left / item)
        fail(which + " claims " + std::to_string(count) + " items of " + std::to_string(item) +
             " bytes, but only " + std::to_string(left) + " bytes are left");
    in_->consume(s);
    return count;
}

void PlyReader::read_binary(Chunk& chunk, std::size_t n, std::size_t max_bytes) {
    const Element& e = header_.elements[element_];
    const bool swap = needs_swap(header_.format);
    if (!has_lists(e)) {
        // Packed records: a buffer at a time, deinterleaved into the columns.
        const std::size_t record = fixed_bytes(e);
        if (record > 0) n = std::min(n, std::max<std::size_t>(1, max_bytes / record));
        for (std::size_t p = 0; p < e.properties.size(); ++p)
            std::visit([&](auto& v) { v.resize(n); }, chunk.columns[p].values);
        chunk.size = n;
        if (record == 0) return;  // records without properties take no bytes
        std::size_t done = 0;
        while (done < n) {
            const std::size_t want = std::min(n - done, std::max<std::size_t>(1, kBufferBytes / record));
            const std::size_t avail = in_->fill(want * record);
            const std::size_t k = std::min(want, avail / record);
            if (k == 0)
                fail("the file ends inside element '" + e.name + "' (truncated: " + std::to_string(remaining_ - done) +
                     " records of " + std::to_string(record) + " bytes were still expected)");
            const auto fused = [&](auto v, auto count) {
                using V = decltype(v);
                if (swap)
                    deinterleave<V, count(), true>(in_->data(), k, chunk.columns, done);
                else
                    deinterleave<V, count(), false>(in_->data(), k, chunk.columns, done);
            };
            const auto type = common_type(e);
            const bool one_pass = type && with_type(*type, [&](auto v) {
                return with_count(e.properties.size(), [&](auto count) { fused(v, count); });
            });
            std::size_t offset = 0;
            for (std::size_t p = 0; p < e.properties.size() && !one_pass; ++p) {
                std::visit(
                    [&](auto& v) {
                        using V = typename std::decay_t<decltype(v)>::value_type;
                        const char* src = in_->data() + offset;
                        V* dst = v.data() + done;
                        if (swap)
                            for (std::size_t i = 0; i < k; ++i) dst[i] = load<V>(src + i * record, true);
                        else
                            for (std::size_t i = 0; i < k; ++i) dst[i] = load<V>(src + i * record, false);
                        offset += sizeof(V);
                    },
                    chunk.columns[p].values);
            }
            in_->consume(k * record);
            done += k;
        }
        chunk.size = n;
        return;
    }
    // Records with lists: value by value.
    std::size_t bytes = 0, r = 0;
    for (; r < n && (r == 0 || bytes < max_bytes); ++r) {
        for (std::size_t p = 0; p < e.properties.size(); ++p) {
            const Property& prop = e.properties[p];
            Column& c = chunk.columns[p];
            const std::uint64_t items = prop.is_list ? read_binary_count(prop, r) : 1;
            std::visit(
                [&](auto& v) {
                    using V = typename std::decay_t<decltype(v)>::value_type;
                    for (std::uint64_t k = 0; k < items;) {
                        const std::size_t want = std::size_t(std::min<std::uint64_t>(items - k, kBufferBytes / sizeof(V)));
                        const std::size_t got = std::min(want, in_->fill(want * sizeof(V)) / sizeof(V));
                        if (got == 0)
                            fail("the file ends inside a " + std::string(type_name(prop.type)) + " value of '" +
                                 prop.name + "' (truncated)");
                        if (keep_lists_ || !prop.is_list)
                            for (std::size_t i = 0; i < got; ++i) v.push_back(load<V>(in_->data() + i * sizeof(V), swap));
                        in_->consume(got * sizeof(V));
                        k += got;
                    }
                    bytes += std::size_t(items) * sizeof(V);
                },
                c.values);
            if (prop.is_list) c.offsets.push_back(c.offsets.back() + items);
        }
    }
    chunk.size = r;
}

// -- ascii --

std::string_view PlyReader::ascii_token(std::size_t record, std::size_t value_index) {
    // Spaces within the line; a line end or the end of the file ends the record early.
    while (true) {
        const std::size_t avail = in_->fill(kMaxToken + 1);
        const char* p = in_->data();
        std::size_t i = 0;
        while (i < avail && is_space(p[i])) ++i;
        if (i == avail) {
            in_->consume(i);
            if (avail == 0) record_ends_early(record, value_index);
            continue;
        }
        in_->consume(i);
        break;
    }
    const std::size_t avail = in_->fill(kMaxToken + 1);
    const char* p = in_->data();
    if (p[0] == '\n') record_ends_early(record, value_index);
    std::size_t len = 0;
    while (len < avail && !is_space(p[len]) && p[len] != '\n') ++len;
    if (len > kMaxToken) fail("a value longer than " + std::to_string(kMaxToken) + " characters");
    in_->consume(len);
    return {p, len};
}

void PlyReader::record_ends_early(std::size_t record, std::size_t value_index) {
    const Element& e = header_.elements[element_];
    const std::string what = "value " + std::to_string(value_index + 1) + " of record " +
                             std::to_string(record_index_ + record) + " of element '" + e.name + "' was expected";
    if (in_->available() == 0) fail("the file ends where " + what + " (truncated)");
    fail("the line ends where " + what + " (one record per line)");
}

void PlyReader::read_ascii_value(Column& column, Type t, std::size_t record, std::size_t value_index, bool keep) {
    const std::string_view tok = ascii_token(record, value_index);
    std::visit(
        [&](auto& v) {
            using V = typename std::decay_t<decltype(v)>::value_type;
            V x{};
            const Parsed result = parse_ascii(tok, x);
            if (result != Parsed::ok) {
                const std::string place = "value " + std::to_string(value_index + 1) + " of record " +
                                          std::to_string(record_index_ + record) + " of element '" +
                                          header_.elements[element_].name + "'";
                const std::string found = "found '" + printable(tok) + "'";
                if constexpr (std::is_integral_v<V>)
                    fail("expected an integer in the range of " + std::string(type_name(t)) + ", " + found + " (" +
                         place + ")");
                else
                    fail("expected a " + std::string(type_name(t)) + " value, " + found + " (" +
                         (result == Parsed::out_of_range ? "out of range for " + std::string(type_name(t)) + "; " : "") +
                         place + ")");
            }
            if (keep) v.push_back(x);
        },
        column.values);
}

std::uint64_t PlyReader::read_ascii_count(const Property& p, std::size_t record) {
    const std::string_view tok = ascii_token(record, 0);
    std::uint64_t count = 0;
    bool ok = with_type(p.count_type, [&](auto v) {
        using C = decltype(v);
        C c{};
        if (parse_ascii(tok, c) != Parsed::ok) return false;
        if constexpr (std::is_signed_v<C>)
            if (c < 0) return false;
        count = std::uint64_t(c);
        return true;
    });
    if (!ok)
        fail("expected a list length (" + std::string(type_name(p.count_type)) + ", not negative) for '" + p.name +
             "', found '" + printable(tok) + "' (record " + std::to_string(record_index_ + record) + " of element '" +
             header_.elements[element_].name + "')");
    // Every item takes at least two bytes (a digit and a separator), but the last one.
    const std::uint64_t left = file_size_ > position() ? file_size_ - position() : 0;
    if (count > left / 2 + 1)
        fail("list '" + p.name + "' of record " + std::to_string(record_index_ + record) + " of element '" +
             header_.elements[element_].name + "' claims " + std::to_string(count) +
             " items (at least 2 bytes each), but only " + std::to_string(left) + " bytes are left");
    return count;
}

void PlyReader::read_ascii(Chunk& chunk, std::size_t n, std::size_t max_bytes) {
    const Element& e = header_.elements[element_];
    if (e.properties.empty()) {  // records without properties take no line
        chunk.size = n;
        return;
    }
    std::size_t bytes = 0, r = 0;
    for (; r < n && (r == 0 || bytes < max_bytes); ++r) {
        // Blank lines between records are skipped.
        while (true) {
            const std::size_t avail = in_->fill(1);
            if (avail == 0) break;
            const char* p = in_->data();
            std::size_t i = 0;
            while (i < avail && is_space(p[i])) ++i;
            if (i < avail && p[i] == '\n') {
                in_->consume(i + 1);
                ++line_;
                continue;
            }
            in_->consume(i);
            if (i < avail) break;
        }
        std::size_t value_index = 0;
        for (std::size_t p = 0; p < e.properties.size(); ++p) {
            const Property& prop = e.properties[p];
            Column& c = chunk.columns[p];
            if (!prop.is_list) {
                read_ascii_value(c, prop.type, r, value_index++);
                bytes += info(prop.type).size;
                continue;
            }
            const std::uint64_t items = read_ascii_count(prop, r);
            ++value_index;
            for (std::uint64_t k = 0; k < items; ++k) read_ascii_value(c, prop.type, r, value_index++, keep_lists_);
            c.offsets.push_back(c.offsets.back() + items);
            bytes += std::size_t(items) * info(prop.type).size + sizeof(std::uint64_t);
        }
        // The record must end its line: spaces (any number of them), then a line end or
        // the end of the file.
        while (true) {
            const std::size_t avail = in_->fill(kMaxToken + 1);
            const char* p = in_->data();
            std::size_t i = 0;
            while (i < avail && is_space(p[i])) ++i;
            in_->consume(i);
            if (i == avail && avail > 0) continue;  // only spaces so far: read on
            if (i == avail) break;                  // the end of the file
            if (p[i] == '\n') {
                in_->consume(1);
                ++line_;
                break;
            }
            std::size_t len = 0;
            while (len < in_->available() && !is_space(p[i + len]) && p[i + len] != '\n' && len < 40) ++len;
            fail("the line holds more than the " + std::to_string(value_index) + " values of record " +
                 std::to_string(record_index_ + r) + " of element '" + e.name + "' (one record per line): found '" +
                 printable(std::string_view(p + i, len)) + "'");
        }
    }
    chunk.size = r;
}

std::size_t PlyReader::read(Chunk& chunk, std::size_t max_records, std::size_t max_bytes) {
    chunk.size = 0;
    if (done()) {
        chunk.columns.clear();
        return 0;
    }
    const Element& e = header_.elements[element_];
    prepare_columns(chunk, e, header_.format == Format::ascii || has_lists(e));
    // Records without properties take neither bytes nor memory: all of them at once
    // (an element of 2^64 - 1 such records must not take 2^64 / max_records calls).
    const std::uint64_t at_most = e.properties.empty() ? std::numeric_limits<std::size_t>::max() : std::max<std::size_t>(max_records, 1);
    const std::size_t n = std::size_t(std::min<std::uint64_t>(at_most, remaining_));
    if (header_.format == Format::ascii)
        read_ascii(chunk, n, max_bytes);
    else
        read_binary(chunk, n, max_bytes);
    remaining_ -= chunk.size;
    record_index_ += chunk.size;
    if (remaining_ == 0) next_element();
    return chunk.size;
}

void PlyReader::skip_element() {
    if (done()) return;
    const std::size_t e = element_;
    Chunk scratch;
    // Every value is read and checked; list items are not kept (a list of 4·10⁸ items
    // costs a buffer, not 4·10⁸ values).
    const bool keep = keep_lists_;
    keep_lists_ = false;
    try {
        while (!done() && element_ == e) read(scratch, 1 << 16, kBufferBytes);
    } catch (...) {
        keep_lists_ = keep;
        throw;
    }
    keep_lists_ = keep;
}

void PlyReader::seek(std::size_t element, std::uint64_t record) {
    const std::string where = path_ + ": seek to record " + std::to_string(record) + " of element ";
    if (element >= header_.elements.size())
        throw Error(path_ + ": seek: no element " + std::to_string(element) + " (the header declares " +
                    std::to_string(header_.elements.size()) + ")");
    const Element& e = header_.elements[element];
    if (header_.format == Format::ascii)
        throw Error(where + "'" + e.name + "': an ascii file has no record offsets (records are lines of any length)");
    std::uint64_t offset = data_start_;
    for (std::size_t k = 0; k <= element; ++k) {
        const Element& before = header_.elements[k];
        if (has_lists(before))
            throw Error(where + "'" + e.name + "': element '" + before.name +
                        "' has list properties, so record offsets are not fixed");
        if (k < element) offset = mul_add(before.count, fixed_bytes(before), offset);
    }
    if (record > e.count)
        throw Error(where + "'" + e.name + "': the element has " + std::to_string(e.count) + " records");
    in_->seek(mul_add(record, fixed_bytes(e), offset));
    if (in_->error() != 0) fail("cannot seek");
    element_ = element;
    record_index_ = record;
    remaining_ = e.count - record;
    if (remaining_ == 0) next_element();  // past it, and past the empty ones after it
}

// ---- writing ----

PlyWriter::PlyWriter(const std::string& path, const Header& header)
    : name_(path), header_(header), buffer_(kBufferBytes) {
    const std::string text = header_text(header_, name_ + ": not written");  // before the file exists
    file_ = std::make_unique<OutputFile>(path);
    write_header(text);
}

PlyWriter::PlyWriter(std::ostream& out, const std::string& name, const Header& header)
    : name_(name), stream_(&out), header_(header), buffer_(kBufferBytes) {
    write_header(header_text(header_, name_ + ": not written"));
}

PlyWriter::~PlyWriter() = default;

void PlyWriter::flush() {
    if (used_ == 0) return;
    if (file_) {
        file_->write(buffer_.data(), used_);
    } else {
        stream_->write(buffer_.data(), std::streamsize(used_));
        if (!*stream_) throw Error(name_ + ": cannot write (stream error)");
    }
    used_ = 0;
}

void PlyWriter::put(const char* data, std::size_t n) {
    if (n > buffer_.size() - used_) flush();
    if (n >= buffer_.size()) {
        if (file_)
            file_->write(data, n);
        else if (!stream_->write(data, std::streamsize(n)))
            throw Error(name_ + ": cannot write (stream error)");
        return;
    }
    std::memcpy(buffer_.data() + used_, data, n);
    used_ += n;
}

void PlyWriter::write_header(const std::string& text) {
    put(text.data(), text.size());
    skip_empty_elements();
}

void PlyWriter::skip_empty_elements() {
    while (element_ < header_.elements.size() && written_ == header_.elements[element_].count) {
        ++element_;
        written_ = 0;
    }
}

namespace {

/// The largest list length a count type can hold.
std::uint64_t max_count(Type t) {
    return with_type(t, [](auto v) { return std::uint64_t(std::numeric_limits<decltype(v)>::max()); });
}

/// The writers' walk over record r of a chunk, in file order: on_count(n, property)
/// before the n values of a list, on_value(x) for every value (of its column's type).
template <class OnCount, class OnValue>
void for_each_value(const Element& e, const Chunk& chunk, std::size_t r, OnCount on_count, OnValue on_value) {
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
        const Property& prop = e.properties[p];
        const Column& c = chunk.columns[p];
        std::uint64_t begin = r, end = r + 1;
        if (prop.is_list) {
            begin = c.offsets[r];
            end = c.offsets[r + 1];
            on_count(end - begin, prop);
        }
        std::visit(
            [&](const auto& v) {
                for (std::uint64_t k = begin; k < end; ++k) on_value(v[std::size_t(k)]);
            },
            c.values);
    }
}

}  // namespace

void PlyWriter::write(const Chunk& chunk) {
    if (chunk.size == 0) return;
    if (closed_) throw Error(name_ + ": write after close");
    if (element_ >= header_.elements.size()) throw Error(name_ + ": more records written than the header declares");
    const Element& e = header_.elements[element_];
    if (chunk.size > e.count - written_)
        throw Error(name_ + ": " + std::to_string(chunk.size) + " records written to element '" + e.name + "', which has " +
                    std::to_string(e.count - written_) + " left");
    if (chunk.columns.size() != e.properties.size())
        throw Error(name_ + ": a chunk of " + std::to_string(chunk.columns.size()) + " columns for element '" + e.name +
                    "', which has " + std::to_string(e.properties.size()) + " properties");
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
        const Property& prop = e.properties[p];
        const Column& c = chunk.columns[p];
        const std::string what = name_ + ": element '" + e.name + "', property '" + prop.name + "': ";
        if (c.type() != prop.type)
            throw Error(what + "the column holds " + type_name(c.type()) + " values, the header says " + type_name(prop.type));
        if (c.is_list() != prop.is_list) throw Error(what + (prop.is_list ? "expected a list column" : "expected a scalar column"));
        if (!prop.is_list && c.value_count() != chunk.size)
            throw Error(what + "the column holds " + std::to_string(c.value_count()) + " values for " +
                        std::to_string(chunk.size) + " records");
        if (prop.is_list) {
            if (c.offsets.size() != chunk.size + 1 || c.offsets.front() != 0 || c.offsets.back() != c.value_count())
                throw Error(what + "the list offsets do not match the records and items");
            for (std::size_t r = 0; r < chunk.size; ++r)
                if (c.offsets[r + 1] < c.offsets[r] || c.offsets[r + 1] - c.offsets[r] > max_count(prop.count_type))
                    throw Error(what + "record " + std::to_string(written_ + r) + "'s list has a length its count type (" +
                                type_name(prop.count_type) + ") cannot hold");
        }
    }
    if (header_.format == Format::ascii)
        write_ascii(e, chunk);
    else
        write_binary(e, chunk);
    written_ += chunk.size;
    skip_empty_elements();
}

void PlyWriter::write_binary(const Element& e, const Chunk& chunk) {
    const bool swap = needs_swap(header_.format);
    if (!has_lists(e)) {
        const std::size_t record = fixed_bytes(e);
        if (record == 0) return;
        const std::size_t per_buffer = std::max<std::size_t>(1, buffer_.size() / record);
        for (std::size_t done = 0; done < chunk.size;) {
            const std::size_t k = std::min(per_buffer, chunk.size - done);
            if (k * record > buffer_.size() - used_) flush();
            char* base = buffer_.data() + used_;
            const auto type = common_type(e);
            const bool one_pass = type && with_type(*type, [&](auto v) {
                return with_count(e.properties.size(), [&](auto count) {
                    using V = decltype(v);
                    if (swap)
                        interleave<V, count(), true>(chunk.columns, done, k, base);
                    else
                        interleave<V, count(), false>(chunk.columns, done, k, base);
                });
            });
            std::size_t offset = 0;
            for (std::size_t c = 0; c < chunk.columns.size() && !one_pass; ++c)
                std::visit(
                    [&](const auto& v) {
                        using V = typename std::decay_t<decltype(v)>::value_type;
                        const V* src = v.data() + done;
                        char* dst = base + offset;
                        if (swap)
                            for (std::size_t i = 0; i < k; ++i) store<V>(dst + i * record, src[i], true);
                        else
                            for (std::size_t i = 0; i < k; ++i) store<V>(dst + i * record, src[i], false);
                        offset += sizeof(V);
                    },
                    chunk.columns[c].values);
            used_ += k * record;
            done += k;
        }
        return;
    }
    char tmp[8];
    const auto value = [&](auto x) {
        store<decltype(x)>(tmp, x, swap);
        put(tmp, sizeof x);
    };
    const auto count = [&](std::uint64_t n, const Property& prop) {
        with_type(prop.count_type, [&](auto v) { value(decltype(v)(n)); });
    };
    for (std::size_t r = 0; r < chunk.size; ++r) for_each_value(e, chunk, r, count, value);
}

void PlyWriter::write_ascii(const Element& e, const Chunk& chunk) {
    constexpr std::size_t kRoom = 64;  // enough for any value and its separator
    const auto value = [&](auto x, bool first) {
        if (buffer_.size() - used_ < kRoom) flush();
        char* p = buffer_.data() + used_;
        if (!first) *p++ = ' ';
        std::to_chars_result r;
        if constexpr (std::is_floating_point_v<decltype(x)>)
            r = std::to_chars(p, buffer_.data() + buffer_.size(), x);
        else
            r = std::to_chars(p, buffer_.data() + buffer_.size(), std::int64_t(x));
        used_ = std::size_t(r.ptr - buffer_.data());
    };
    if (e.properties.empty()) return;  // such records take no line (as the reader reads them)
    for (std::size_t r = 0; r < chunk.size; ++r) {
        bool first = true;
        const auto next = [&](auto x) {
            value(x, first);
            first = false;
        };
        for_each_value(e, chunk, r, [&](std::uint64_t n, const Property&) { next(n); }, next);
        if (buffer_.size() - used_ < 1) flush();
        buffer_[used_++] = '\n';
    }
}

void PlyWriter::close() {
    if (closed_) return;
    if (element_ < header_.elements.size())
        throw Error(name_ + ": only " + std::to_string(written_) + " of the " +
                    std::to_string(header_.elements[element_].count) + " records of element '" +
                    header_.elements[element_].name + "' were written");
    flush();
    closed_ = true;
    if (file_) {
        file_->commit();
    } else {
        stream_->flush();
        if (!*stream_) throw Error(name_ + ": cannot write (stream error)");
    }
}

Cloud read_ply(const std::string& path) {
    PlyReader r(path);
    Cloud c;
    c.header = r.header();
    c.elements.resize(c.header.elements.size());
    for (std::size_t e = 0; e < c.header.elements.size(); ++e) {
        c.elements[e].columns.clear();
        for (const auto& p : c.header.elements[e].properties) c.elements[e].columns.push_back(Column::of(p.type, p.is_list));
    }
    while (const auto e = r.current_element()) r.read(c.elements[*e], std::size_t(r.remaining()));
    return c;
}

void write_ply(const std::string& path, const Cloud& cloud) {
    PlyWriter w(path, cloud.header);
    for (const auto& chunk : cloud.elements) w.write(chunk);
    w.close();
}

}  // namespace tframe::ply
