// src/io/cloud.cpp - the format-neutral cloud model (include/tframe/cloud.hpp): the
// typed columns, the formats' registration (sniff, open, create, convert) and the one
// finder of the vertex columns. PLY's reader and writer sit behind the interface
// through the two adapters below; PCD's implement it themselves (src/io/pcd.cpp).
#include "tframe/cloud.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

#include "src/io/io_detail.hpp"
#include "tframe/pcd.hpp"
#include "tframe/ply.hpp"

namespace tframe::cloud {

namespace {

/// The types' names (their sizes are cloud.hpp's type_size): PLY's own and its other
/// spelling; the 64-bit integers, which PLY has not, as PCD users name them.
struct TypeNames {
    const char* name;
    const char* alias;
};

constexpr TypeNames kTypes[] = {
    {"char", "int8"},    {"uchar", "uint8"},    {"short", "int16"},   {"ushort", "uint16"}, {"int", "int32"},
    {"uint", "uint32"},  {"float", "float32"},  {"double", "float64"}, {"int64", "int64"},  {"uint64", "uint64"},
};

}  // namespace

const char* type_name(Type t) { return kTypes[int(t)].name; }
const char* type_alias(Type t) { return kTypes[int(t)].alias; }

const char* format_name(Format f) { return f == Format::ply ? "PLY" : "PCD"; }

std::optional<std::size_t> Element::find(std::string_view property) const {
    for (std::size_t i = 0; i < properties.size(); ++i)
        if (properties[i].name == property) return i;
    return std::nullopt;
}

std::optional<std::size_t> Header::find(std::string_view element) const {
    for (std::size_t i = 0; i < elements.size(); ++i)
        if (elements[i].name == element) return i;
    return std::nullopt;
}

// ---- columns ----

Column Column::of(Type t, bool list) {
    Column c;
    detail::with_type(t, [&](auto v) { c.values = std::vector<decltype(v)>(); });
    if (list) c.offsets.push_back(0);
    return c;
}

std::size_t Column::value_count() const {
    return std::visit([](const auto& v) { return v.size(); }, values);
}

double Column::get(std::size_t i) const {
    return std::visit([&](const auto& v) { return double(v.at(i)); }, values);
}

std::vector<double> Column::items(std::size_t record) const {
    if (record + 1 >= offsets.size()) throw Error("tframe::cloud::Column::items: no list record " + std::to_string(record));
    std::vector<double> out;
    for (std::uint64_t k = offsets[record]; k < offsets[record + 1]; ++k) out.push_back(get(std::size_t(k)));
    return out;
}

void Column::wrong_type(Type asked) const {
    throw Error(std::string("tframe::cloud::Column: the column holds ") + type_name(type()) + " values, not " +
                type_name(asked));
}

// ---- the formats ----

std::optional<Format> sniff(std::string_view first) {
    const std::string_view line = first.substr(0, first.find('\n'));
    if (line == "ply" || line == "ply\r") return Format::ply;
    if (!line.empty() && line[0] == '#') return Format::pcd;
    for (const char* key : {"VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT",
                            "POINTS", "DATA"}) {
        const std::string_view k(key);
        if (line.size() > k.size() && line.substr(0, k.size()) == k && (line[k.size()] == ' ' || line[k.size()] == '\t'))
            return Format::pcd;
    }
    return std::nullopt;
}

Format format_of_path(const std::string& path) {
    const auto dot = path.find_last_of("./");
    std::string ext = dot == std::string::npos || path[dot] != '.' ? "" : path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == "ply") return Format::ply;
    if (ext == "pcd") return Format::pcd;
    throw Error(path + ": the output's extension says no format: expected .ply or .pcd");
}

namespace {

const std::string kPcdMagic = "# .PCD v0.7 - Point Cloud Data file format";

ply::Format ply_format(const std::string& encoding, const std::string& source) {
    if (encoding == "ascii") return ply::Format::ascii;
    if (encoding == "binary_little_endian") return ply::Format::binary_little_endian;
    if (encoding == "binary_big_endian") return ply::Format::binary_big_endian;
    throw Error(source + ": '" + encoding + "' is not a PLY encoding (ascii, binary_little_endian, binary_big_endian)");
}

bool is_padding_name(std::string_view name) {
    if (name.empty() || name[0] != '_') return false;
    return std::all_of(name.begin() + 1, name.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// The numbers after `key` in an obj_info line "obj_info KEY n1 n2 ...", if it is one.
std::optional<std::vector<double>> obj_info_numbers(const std::string& line, std::string_view key) {
    const std::string prefix = "obj_info " + std::string(key) + " ";
    if (line.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
    std::vector<double> out;
    const char* p = line.data() + prefix.size();
    const char* end = line.data() + line.size();
    while (p < end) {
        while (p < end && (*p == ' ' || *p == '\t')) ++p;
        if (p == end) break;
        double v;
        const auto r = std::from_chars(p, end, v);
        if (r.ec != std::errc()) return std::nullopt;
        out.push_back(v);
        p = r.ptr;
    }
    return out;
}

/// "obj_info pcd_count NAME K": the name and K (1 < K < 2^32), if the line is one.
std::optional<std::pair<std::string, std::uint32_t>> pcd_count(const std::string& line) {
    const std::string prefix = "obj_info pcd_count ";
    if (line.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
    const auto space = line.find(' ', prefix.size());
    if (space == std::string::npos) return std::nullopt;
    std::uint32_t k = 0;
    const char* b = line.data() + space + 1;
    const char* e = line.data() + line.size();
    const auto r = std::from_chars(b, e, k);
    if (r.ec != std::errc() || r.ptr != e || k < 2) return std::nullopt;
    return std::pair{line.substr(prefix.size(), space - prefix.size()), k};
}

std::string number_text(double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

/// The cloud view of a PLY header: its organized layout and viewpoint from obj_info lines.
Header from_ply(const ply::Header& p) {
    Header h;
    h.format = Format::ply;
    h.encoding = ply::format_name(p.format);
    h.comments = p.comments;
    h.elements = p.elements;
    const auto v = h.find("vertex");
    h.width = v ? h.elements[*v].count : 0;
    for (const auto& c : p.comments) {
        if (const auto n = obj_info_numbers(c, "pcd_organized"); n && n->size() == 2 && v) {
            const double w = (*n)[0], ht = (*n)[1];
            if (w >= 0 && ht >= 1 && w == std::floor(w) && ht == std::floor(ht) && w * ht == double(h.elements[*v].count) &&
                w < 1e18 && ht < 1e18) {
                h.width = std::uint64_t(w);
                h.height = std::uint64_t(ht);
            }
        } else if (const auto k = pcd_count(c); k && v) {
            // A list every record of which holds K items: a PCD field of COUNT K.
            if (const auto at = h.elements[*v].find(k->first); at && h.elements[*v].properties[*at].is_list)
                h.elements[*v].properties[*at].count = k->second;
        } else if (const auto q = obj_info_numbers(c, "pcd_viewpoint"); q && q->size() == 7) {
            if (std::all_of(q->begin(), q->end(), [](double x) { return std::isfinite(x); }))
                std::copy(q->begin(), q->end(), h.viewpoint.begin());
        }
    }
    return h;
}

ply::Header to_ply(const Header& h, const std::string& source) {
    ply::Header p;
    p.format = ply_format(h.encoding, source);
    p.comments = h.comments;
    p.elements = h.elements;
    return p;
}

class PlyCloudReader final : public Reader {
public:
    explicit PlyCloudReader(const std::string& path) : Reader(path, Header{}), r_(path) { header_ = from_ply(r_.header()); }
    std::uint64_t file_size() const override { return r_.file_size(); }
    std::uint64_t position() const override { return r_.position(); }
    std::optional<std::size_t> current_element() const override { return r_.current_element(); }
    std::uint64_t remaining() const override { return r_.remaining(); }
    std::size_t read(Chunk& chunk, std::size_t max_records, std::size_t max_bytes) override {
        return r_.read(chunk, max_records, max_bytes);
    }
    void skip_element() override { r_.skip_element(); }
    void seek(std::size_t element, std::uint64_t record) override { r_.seek(element, record); }
    void keep_list_items(bool keep) override { r_.keep_list_items(keep); }

private:
    ply::PlyReader r_;
};

/// PLY's writer behind the interface. A list property of a fixed length (count > 1:
/// a PCD array) is given its offsets when the chunk has none.
class PlyCloudWriter final : public Writer {
public:
    PlyCloudWriter(const std::string& path, const Header& h) : header_(h), w_(path, to_ply(h, path + ": not written")) {
        skip_empty();
    }
    void write(const Chunk& chunk) override {
        if (chunk.size == 0) return;
        const Element* e = element_ < header_.elements.size() ? &header_.elements[element_] : nullptr;
        bool fix = false;
        if (e && chunk.columns.size() == e->properties.size())
            for (std::size_t p = 0; p < e->properties.size(); ++p)
                fix = fix || (e->properties[p].is_list && !chunk.columns[p].is_list());
        if (!fix) {
            w_.write(chunk);
        } else {
            scratch_ = chunk;
            for (std::size_t p = 0; p < e->properties.size(); ++p) {
                const Property& prop = e->properties[p];
                Column& c = scratch_.columns[p];
                if (!prop.is_list || c.is_list()) continue;
                c.offsets.resize(chunk.size + 1);
                for (std::size_t r = 0; r <= chunk.size; ++r) c.offsets[r] = std::uint64_t(r) * prop.count;
            }
            w_.write(scratch_);
        }
        written_ += chunk.size;
        skip_empty();
    }
    void close() override { w_.close(); }

private:
    void skip_empty() {
        while (element_ < header_.elements.size() && written_ >= header_.elements[element_].count) {
            ++element_;
            written_ = 0;
        }
    }
    Header header_;
    ply::PlyWriter w_;
    Chunk scratch_;
    std::size_t element_ = 0;
    std::uint64_t written_ = 0;
};

}  // namespace

std::unique_ptr<Reader> open(const std::string& path) {
    std::uint64_t size = 0;
    const int fd = detail::open_regular<Error>(path, size, "a PLY file or a PCD file");
    char first[64];
    ssize_t got;
    do got = ::read(fd, first, sizeof first);
    while (got < 0 && errno == EINTR);
    ::close(fd);
    const auto format = sniff(std::string_view(first, got > 0 ? std::size_t(got) : 0));
    // (neither: the PLY reader says what it expected and found)
    if (format == Format::pcd) return std::make_unique<pcd::PcdReader>(path);
    return std::make_unique<PlyCloudReader>(path);
}

void check_header(const Header& header, const std::string& source) {
    if (header.format == Format::pcd)
        pcd::check_header(header, source);
    else
        ply::check_header(to_ply(header, source), source);
}

std::unique_ptr<Writer> create(const std::string& path, const Header& header) {
    if (header.format == Format::pcd) return std::make_unique<pcd::PcdWriter>(path, header);
    return std::make_unique<PlyCloudWriter>(path, header);
}

Cloud read_cloud(const std::string& path) { return read_cloud(*open(path)); }

Cloud read_cloud(Reader& reader) {
    Reader* r = &reader;
    Cloud c;
    c.header = r->header();
    c.elements.resize(c.header.elements.size());
    for (std::size_t e = 0; e < c.header.elements.size(); ++e)
        for (const auto& p : c.header.elements[e].properties) c.elements[e].columns.push_back(Column::of(p.type, p.is_list));
    Chunk part;
    while (const auto e = r->current_element()) {
        // (read whole: one chunk per element, appended to in pieces of at most 2^24 records)
        Chunk& whole = c.elements[*e];
        r->read(part, std::size_t(1) << 24);
        if (whole.size == 0) {
            whole = std::move(part);
            part = Chunk{};
            continue;
        }
        for (std::size_t p = 0; p < whole.columns.size(); ++p) {
            Column& dst = whole.columns[p];
            const Column& src = part.columns[p];
            const std::uint64_t base = dst.is_list() ? dst.offsets.back() : 0;
            std::visit(
                [&](auto& v) {
                    const auto& s = std::get<std::decay_t<decltype(v)>>(src.values);
                    v.insert(v.end(), s.begin(), s.end());
                },
                dst.values);
            if (dst.is_list())
                for (std::size_t i = 1; i < src.offsets.size(); ++i) dst.offsets.push_back(base + src.offsets[i]);
        }
        whole.size += part.size;
    }
    return c;
}

void write_cloud(const std::string& path, const Cloud& cloud) {
    const auto w = create(path, cloud.header);
    for (const auto& chunk : cloud.elements) w->write(chunk);
    w->close();
}

Header convert(const Header& in, Format to, const std::string& encoding, const std::string& source) {
    Header out = in;
    out.format = to;
    if (to == in.format) {
        if (!encoding.empty()) out.encoding = encoding;
        else if (to == Format::ply) out.encoding = "binary_little_endian";
        else if (out.encoding != "binary_compressed") out.encoding = "binary";
        return out;
    }
    out.comments.clear();
    if (to == Format::pcd) {
        out.encoding = encoding.empty() ? "binary" : encoding;
        out.comments.push_back(kPcdMagic);
        for (const auto& c : in.comments) {
            if (obj_info_numbers(c, "pcd_organized") || obj_info_numbers(c, "pcd_viewpoint") || pcd_count(c)) continue;
            std::string_view text(c);
            if (text.substr(0, 8) == "comment ") text.remove_prefix(8);
            else if (text == "comment") text = "";
            out.comments.push_back(text.empty() ? "#" : "# " + std::string(text));
        }
        const auto v = in.find("vertex");
        if (!v) throw Error(source + ": cannot be written as PCD: no 'vertex' element (PCD holds points)");
        for (std::size_t e = 0; e < in.elements.size(); ++e)
            if (e != *v && in.elements[e].count > 0)
                throw Error(source + ": cannot be written as PCD: element '" + in.elements[e].name + "' holds " +
                            std::to_string(in.elements[e].count) + " records, and PCD holds the vertices alone");
        out.elements = {in.elements[*v]};
        for (auto& p : out.elements[0].properties) {
            if (p.is_list && p.count > 1) {
                p.is_list = false;  // (each record's list is checked to hold count items)
            } else if (p.is_list) {
                throw Error(source + ": cannot be written as PCD: the vertex property '" + p.name +
                            "' is a list (PCD fields hold a fixed count of values; 'obj_info pcd_count " + p.name +
                            " K' says every record holds K)");
            }
            if (is_padding_name(p.name)) p.name = "_";
        }
        const std::uint64_t n = out.elements[0].count;
        if (!(in.height >= 1 && in.width * in.height == n)) {
            out.width = n;
            out.height = 1;
        }
        return out;
    }
    // to PLY
    for (const auto& e : in.elements)
        for (const auto& p : e.properties)
            if (is_64_bit_integer(p.type))
                throw Error(source + ": cannot be written as PLY: the field '" + p.name + "' is " + type_name(p.type) +
                            " (TYPE " + (p.type == Type::int64 ? "I" : "U") +
                            " SIZE 8), which PLY has no type for (its integers are 8 to 32 bits); write PCD");
    out.encoding = encoding.empty() ? "binary_little_endian" : encoding;
    for (const auto& c : in.comments) {
        if (c.compare(0, 6, "# .PCD") == 0) continue;  // the PCD magic line
        std::string_view text(c);
        text.remove_prefix(std::min<std::size_t>(1, text.size()));
        if (!text.empty() && text[0] == ' ') text.remove_prefix(1);
        out.comments.push_back(text.empty() ? "comment" : "comment " + std::string(text));
    }
    if (in.height > 1)
        out.comments.push_back("obj_info pcd_organized " + std::to_string(in.width) + " " + std::to_string(in.height));
    if (in.viewpoint != kIdentityViewpoint) {
        std::string line = "obj_info pcd_viewpoint";
        for (double x : in.viewpoint) line += " " + number_text(x);
        out.comments.push_back(line);
    }
    std::size_t padding = 0;
    for (auto& e : out.elements)
        for (auto& p : e.properties) {
            if (p.name == "_") p.name += std::to_string(padding++);
            if (!p.is_list && p.count > 1) {
                p.is_list = true;
                p.count_type = p.count <= 0xff ? Type::uint8 : p.count <= 0xffff ? Type::uint16 : Type::uint32;
                out.comments.push_back("obj_info pcd_count " + p.name + " " + std::to_string(p.count));
            }
        }
    return out;
}

// ---- the vertex columns ----

std::optional<VertexColumns> find_vertex_columns(const Header& h, std::string& why,
                                                 const std::vector<std::string>& time_names) {
    const auto v = h.find("vertex");
    if (!v) {
        why = "no 'vertex' element";
        return std::nullopt;
    }
    const auto& e = h.elements[*v];
    // (wide: a 64-bit integer is fine, a time column read as double; not a coordinate)
    const auto scalar = [&](const std::string& name, bool required, bool wide = false) -> std::optional<std::size_t> {
        const auto i = e.find(name);
        if (!i) {
            if (required) why = "the vertex element has no property '" + name + "'";
            return std::nullopt;
        }
        if (e.properties[*i].is_list) {
            why = "the vertex property '" + name + "' is a list; a coordinate must be a single value";
            return std::nullopt;
        }
        if (!wide && is_64_bit_integer(e.properties[*i].type)) {
            why = "the vertex property '" + name + "' is " + type_name(e.properties[*i].type) +
                  "; a coordinate must be float, double or an integer of at most 32 bits";
            return std::nullopt;
        }
        if (e.properties[*i].count != 1) {
            why = "the vertex property '" + name + "' holds " + std::to_string(e.properties[*i].count) +
                  " values per point; a coordinate must be a single value";
            return std::nullopt;
        }
        return i;
    };
    const auto x = scalar("x", true), y = x ? scalar("y", true) : std::nullopt, z = y ? scalar("z", true) : std::nullopt;
    if (!z) return std::nullopt;
    VertexColumns c;
    c.element = *v;
    c.x = *x;
    c.y = *y;
    c.z = *z;
    for (const std::array<std::string, 3>& names : {std::array<std::string, 3>{"nx", "ny", "nz"},
                                                   std::array<std::string, 3>{"normal_x", "normal_y", "normal_z"}}) {
        if (!(e.find(names[0]) && e.find(names[1]) && e.find(names[2]))) continue;
        const auto sx = scalar(names[0], true), sy = scalar(names[1], true), sz = scalar(names[2], true);
        if (!sx || !sy || !sz) return std::nullopt;
        c.normal = std::array<std::size_t, 3>{*sx, *sy, *sz};
        c.normal_names = names;
        break;
    }
    for (const auto& name : time_names) {
        if (!e.find(name)) continue;
        const auto t = scalar(name, true, true);
        if (!t) return std::nullopt;
        c.time = t;
        c.time_name = name;
        break;
    }
    return c;
}

}  // namespace tframe::cloud
