// tframe/cloud.hpp - point clouds whatever their file format: one typed model, one
// reader and one writer interface, one finder of the vertex columns.
//
//   auto in = tframe::cloud::open("scan.pcd");          // PLY or PCD, by its first line
//   tframe::cloud::Header h = tframe::cloud::convert(in->header(), tframe::cloud::format_of_path("out.ply"));
//   auto out = tframe::cloud::create("out.ply", h);    // through an OutputFile
//   tframe::cloud::Chunk chunk;
//   while (in->current_element()) { in->read(chunk, 1 << 16); out->write(chunk); }
//   out->close();
//
// The model: a file holds elements (PLY's vertex, face, ...; a PCD file one element,
// "vertex", its points), each a count of records; a record holds one value of each
// property in the property's own type, `count` values for a fixed-size array (a PCD
// field with COUNT > 1), or a list of any length (PLY lists). Values are read, held
// and written in their own types: untouched values, NaN payloads and padding bytes
// included, come back bit for bit. Chunks hold a column per property: count values per
// record one after the other (record i's at [i·count, (i+1)·count)), or a list's items
// with their offsets.
//
// Each format's rules (what it refuses, where memory goes, the non-finite policy) are
// in docs/robustness.md; tframe/ply.hpp and tframe/pcd.hpp hold the formats' own
// readers and writers. A new format is one reader/writer pair and one line in
// src/io/cloud.cpp (open, create, convert).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "tframe/error.hpp"

namespace tframe::cloud {

/// A malformed or unreadable cloud file, or a model used wrongly; the message says which
/// file, where, and what. PLY's Error is this one (ply::Error); PCD's derives from it.
class Error : public FormatError {
public:
    using FormatError::FormatError;
};

/// The value types. int64 and uint64 (PCD's I and U of SIZE 8) have no PLY type: PLY
/// refuses them (ply::check_header, convert), and they cannot be coordinates
/// (find_vertex_columns); every other column of theirs passes through byte for byte.
enum class Type { int8, uint8, int16, uint16, int32, uint32, float32, float64, int64, uint64 };

/// "char", "uchar", "short", "ushort", "int", "uint", "float", "double" (PLY's names);
/// "int64", "uint64" (not PLY types).
const char* type_name(Type t);
/// "int8", ..., "float64" (PLY's other spelling), "int64", "uint64".
const char* type_alias(Type t);
inline std::size_t type_size(Type t) {
    constexpr std::size_t sizes[] = {1, 1, 2, 2, 4, 4, 4, 8, 8, 8};
    return sizes[int(t)];
}
inline bool is_integer(Type t) { return t != Type::float32 && t != Type::float64; }
/// int64 or uint64: no PLY type holds them.
inline bool is_64_bit_integer(Type t) { return t == Type::int64 || t == Type::uint64; }

/// The C++ type that holds a type's values: value_t<Type::float32> is float.
template <Type> struct ValueOf;
template <> struct ValueOf<Type::int8> { using type = std::int8_t; };
template <> struct ValueOf<Type::uint8> { using type = std::uint8_t; };
template <> struct ValueOf<Type::int16> { using type = std::int16_t; };
template <> struct ValueOf<Type::uint16> { using type = std::uint16_t; };
template <> struct ValueOf<Type::int32> { using type = std::int32_t; };
template <> struct ValueOf<Type::uint32> { using type = std::uint32_t; };
template <> struct ValueOf<Type::float32> { using type = float; };
template <> struct ValueOf<Type::float64> { using type = double; };
template <> struct ValueOf<Type::int64> { using type = std::int64_t; };
template <> struct ValueOf<Type::uint64> { using type = std::uint64_t; };
template <Type t>
using value_t = typename ValueOf<t>::type;
/// The type of a C++ value type: type_of<float>() is Type::float32.
template <class V>
constexpr Type type_of() {
    if constexpr (std::is_same_v<V, std::int8_t>) return Type::int8;
    else if constexpr (std::is_same_v<V, std::uint8_t>) return Type::uint8;
    else if constexpr (std::is_same_v<V, std::int16_t>) return Type::int16;
    else if constexpr (std::is_same_v<V, std::uint16_t>) return Type::uint16;
    else if constexpr (std::is_same_v<V, std::int32_t>) return Type::int32;
    else if constexpr (std::is_same_v<V, std::uint32_t>) return Type::uint32;
    else if constexpr (std::is_same_v<V, float>) return Type::float32;
    else if constexpr (std::is_same_v<V, std::int64_t>) return Type::int64;
    else if constexpr (std::is_same_v<V, std::uint64_t>) return Type::uint64;
    else {
        static_assert(std::is_same_v<V, double>, "not a cloud value type");
        return Type::float64;
    }
}

struct Property {
    std::string name;
    Type type = Type::float32;  ///< the value type (of the items, for a list)
    bool is_list = false;
    Type count_type = Type::uint8;  ///< the list length's type
    std::uint32_t count = 1;        ///< values per record (not lists): PCD's COUNT
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
    /// The index of a property by name (the first, for a name that appears twice).
    std::optional<std::size_t> find(std::string_view property) const;
};

/// The values of one property over the records of a chunk, in the property's own type.
using Values = std::variant<std::vector<std::int8_t>, std::vector<std::uint8_t>, std::vector<std::int16_t>,
                            std::vector<std::uint16_t>, std::vector<std::int32_t>, std::vector<std::uint32_t>,
                            std::vector<float>, std::vector<double>, std::vector<std::int64_t>,
                            std::vector<std::uint64_t>>;

/// One property's column: `count` values per record, or for a list property every
/// record's items one after the other, record i's being items [offsets[i], offsets[i + 1]).
struct Column {
    Values values;
    std::vector<std::uint64_t> offsets;  ///< lists only: size() + 1 entries, from 0

    /// An empty column of values of type t (a list's items if list).
    static Column of(Type t, bool list = false);
    Type type() const { return Type(values.index()); }
    bool is_list() const { return !offsets.empty(); }
    /// Values (or items) held.
    std::size_t value_count() const;
    /// The values as V, which must be the column's type (else Error).
    template <class V>
    std::span<V> as() {
        auto* v = std::get_if<std::vector<V>>(&values);
        if (v == nullptr) wrong_type(type_of<std::remove_const_t<V>>());
        return *v;
    }
    template <class V>
    std::span<const V> as() const {
        const auto* v = std::get_if<std::vector<V>>(&values);
        if (v == nullptr) wrong_type(type_of<std::remove_const_t<V>>());
        return *v;
    }
    /// Value (or item) i converted to double (exact for every type but 64-bit integers
    /// beyond 2^53, which round to the nearest double).
    double get(std::size_t i) const;
    /// Record i's items converted to double (lists).
    std::vector<double> items(std::size_t record) const;

private:
    [[noreturn]] void wrong_type(Type asked) const;
};

/// Records of one element, column by column (one Column per property, in header order).
struct Chunk {
    std::size_t size = 0;
    std::vector<Column> columns;
};

// ---- a file's header, whatever its format ----

enum class Format { ply, pcd };
const char* format_name(Format f);  ///< "PLY", "PCD"

/// The sensor pose a PCD file names (VIEWPOINT tx ty tz qw qx qy qz): the origin of the
/// sensor frame and its orientation, in the cloud's frame.
using Viewpoint = std::array<double, 7>;
inline constexpr Viewpoint kIdentityViewpoint{0, 0, 0, 1, 0, 0, 0};

struct Header {
    Format format = Format::ply;
    /// How the records are stored: "ascii", "binary_little_endian", "binary_big_endian"
    /// (PLY); "ascii", "binary", "binary_compressed" (PCD).
    std::string encoding = "binary_little_endian";
    /// The comment lines, verbatim: "comment ..." and "obj_info ..." (PLY), "# ..." (PCD).
    std::vector<std::string> comments;
    std::vector<Element> elements;
    /// An organized cloud: the points are height rows of width (PCD WIDTH, HEIGHT; a
    /// PLY file says so with "obj_info pcd_organized W H"). Unorganized: height 1.
    std::uint64_t width = 0, height = 1;
    Viewpoint viewpoint = kIdentityViewpoint;
    /// The index of an element by name.
    std::optional<std::size_t> find(std::string_view element) const;
};

/// The format a file holds, from its first line ("ply"; a '#' comment or a line that
/// starts with a PCD keyword: VERSION, FIELDS, ...); nullopt if neither (a command then
/// reads it as PLY, whose reader says what it expected).
std::optional<Format> sniff(std::string_view first_bytes);
/// The format an output path asks for, by its extension (.ply, .pcd; any case). Error
/// (naming the path) for any other.
Format format_of_path(const std::string& path);

/// The header `in` becomes in format `to` (with `encoding`, or the format's binary one
/// when empty; a PCD input's binary_compressed stays so in PCD), the rules
/// (docs/robustness.md, "Between PLY and PCD"):
///   - to PCD: the vertex element alone (every other element must be empty); a list
///     property only with "obj_info pcd_count NAME K" (every record holds K items: a
///     field of COUNT K), else an Error; "comment X" lines become "# X"; PLY's
///     "obj_info pcd_organized W H" and "obj_info pcd_viewpoint tx ty tz qw qx qy qz"
///     give WIDTH, HEIGHT and VIEWPOINT; properties "_0", "_1", ... become padding "_";
///   - to PLY: a field of COUNT K > 1 becomes a list of K items (uchar length; ushort,
///     uint for longer) and an "obj_info pcd_count NAME K" line; padding fields "_"
///     become "_0", "_1", ... (PLY names are unique); an organized cloud and a viewpoint
///     other than identity are written as the obj_info lines above; "# X" comments
///     become "comment X".
/// So PCD -> PLY -> PCD gives the same header and values.
/// `source` starts every Error (the input file).
Header convert(const Header& in, Format to, const std::string& encoding, const std::string& source);

/// Checks `header` as its format's writer would (ply::check_header, pcd::check_header), so
/// that a caller can refuse it before creating any output; the Error starts with `source`.
void check_header(const Header& header, const std::string& source);

/// Reads a cloud file element by element, in order (chunks as the caller asks).
class Reader {
public:
    virtual ~Reader() = default;
    const Header& header() const { return header_; }
    const std::string& path() const { return path_; }
    virtual std::uint64_t file_size() const = 0;
    /// Bytes consumed so far (for progress).
    virtual std::uint64_t position() const = 0;
    /// The element now being read; nullopt at the end (the file checked to end there).
    virtual std::optional<std::size_t> current_element() const = 0;
    bool done() const { return !current_element(); }
    /// Records left in the current element.
    virtual std::uint64_t remaining() const = 0;
    /// Reads records of the current element into chunk: up to max_records, and no more
    /// once the values read reach max_bytes (at least one record). Returns the number read.
    virtual std::size_t read(Chunk& chunk, std::size_t max_records, std::size_t max_bytes = SIZE_MAX) = 0;
    /// Reads and checks the rest of the current element without keeping it.
    virtual void skip_element() = 0;
    /// Moves to record `record` of element `element` where the format allows (binary
    /// records of a fixed size); an Error saying why elsewhere.
    virtual void seek(std::size_t element, std::uint64_t record) = 0;
    /// Whether list items are kept (PLY; see PlyReader::keep_list_items).
    virtual void keep_list_items(bool keep) = 0;

protected:
    Reader(std::string path, Header header) : path_(std::move(path)), header_(std::move(header)) {}
    std::string path_;
    Header header_;
};

/// Writes a cloud file: the header, then the records element by element.
class Writer {
public:
    virtual ~Writer() = default;  ///< without close(), a path's file never appears
    /// Appends records of the current element (moving on when it is complete).
    virtual void write(const Chunk& chunk) = 0;
    /// Checks that every element got its records, and puts the file in place.
    virtual void close() = 0;
};

/// Opens a PLY or PCD file, by its content (a regular file; see PlyReader).
std::unique_ptr<Reader> open(const std::string& path);
/// Writes `header` (its format and encoding) to path through an OutputFile. A header the
/// format's reader would refuse is an Error before the file exists.
std::unique_ptr<Writer> create(const std::string& path, const Header& header);

/// A whole file in memory: one chunk per header element.
struct Cloud {
    Header header;
    std::vector<Chunk> elements;
};
/// Reads a PLY or PCD file whole (by its content).
Cloud read_cloud(const std::string& path);
/// Reads the rest of what `reader` holds.
Cloud read_cloud(Reader& reader);
/// Writes cloud.header's format and encoding to path (see create).
void write_cloud(const std::string& path, const Cloud& cloud);

/// The vertex element's coordinate columns, by name, for every format: x, y, z; the
/// normal nx, ny, nz (PLY) or normal_x, normal_y, normal_z (PCL), when all three are
/// there; a time column (one of `time_names`, the first present), when asked for.
struct VertexColumns {
    std::size_t element = 0;
    std::size_t x = 0, y = 0, z = 0;
    std::optional<std::array<std::size_t, 3>> normal;
    std::array<std::string, 3> normal_names;  ///< as the file names them
    std::optional<std::size_t> time;
    std::string time_name;
};
/// nullopt, with the reason in `why`, without an element "vertex" holding x, y and z as
/// single values (count 1, no list); a normal or time column that is a list or an array
/// is a reason too.
std::optional<VertexColumns> find_vertex_columns(const Header& h, std::string& why,
                                                 const std::vector<std::string>& time_names = {});

namespace detail {
/// Bytes from malloc or aligned_alloc (big_buffer), freed with std::free.
struct FreeBytes {
    void operator()(char* p) const noexcept { std::free(p); }
};
using MallocBytes = std::unique_ptr<char[], FreeBytes>;
}  // namespace detail

}  // namespace tframe::cloud
