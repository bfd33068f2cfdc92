// tframe/ply.hpp - PLY point clouds: read ascii, binary_little_endian and
// binary_big_endian, keep every element and property, write them back.
//
// The model is typed: a property is read, held and written in its own type (a float
// cloud costs what its file costs; untouched values, NaN payloads included, come back
// bit for bit). Files are read element by element in chunks, so a cloud larger than
// memory streams through (PlyReader / PlyWriter); read_ply / write_ply hold a whole file.
//
// Malformed input raises tframe::ply::Error naming the file, the line (ascii, header) or
// byte offset (binary), and what was expected; no allocation is sized by a count the
// file cannot back with data. The rules (docs/robustness.md):
//   - ascii: one record per line (blank lines between records are skipped); a record
//     that ends early or has values left over on its line is an error;
//   - binary: records are packed, in the byte order the format line names;
//   - after the last element nothing may follow (whitespace only, in ascii);
//   - the header follows the rules of a valid header below, which the writer checks too.
//
// Writing goes through tframe::OutputFile (tframe/output_file.hpp) when given a path:
// the file appears complete, or not at all; a header the reader would refuse is an
// Error before the file is created.
#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "tframe/cloud.hpp"

namespace tframe {
class OutputFile;
}
namespace tframe::cloud::detail {
class Source;
}

namespace tframe::ply {

/// A malformed or unreadable file; the message says which file, where, and what. It is
/// the cloud model's error (tframe/cloud.hpp), which PCD's derives from too.
using Error = cloud::Error;

enum class Format { ascii, binary_little_endian, binary_big_endian };
const char* format_name(Format f);

// The typed model is the format-neutral one (tframe/cloud.hpp); PLY spells its types
// "char", "uchar", ... (the int8/float32 spellings are read too).
using cloud::Chunk;
using cloud::Column;
using cloud::Element;
using cloud::is_integer;
using cloud::Property;
using cloud::Type;
using cloud::type_name;
using cloud::type_of;
using cloud::type_size;
using cloud::value_t;
using cloud::ValueOf;
using cloud::Values;

struct Header {
    Format format = Format::binary_little_endian;
    std::vector<std::string> comments;  ///< comment and obj_info lines, verbatim
    std::vector<Element> elements;
    /// The index of an element by name.
    std::optional<std::size_t> find(std::string_view element) const;
};

/// Reads a PLY file element by element, in order. Memory: one chunk as the caller asks
/// for it, plus a 1 MiB buffer.
class PlyReader {
public:
    /// Opens a regular file (never blocks on a FIFO: pipes, FIFOs, devices and
    /// directories are errors, as the reader must know the file's size).
    explicit PlyReader(const std::string& path);
    /// Reads from any seekable stream; `name` stands for the file in messages.
    PlyReader(const std::string& name, std::unique_ptr<std::istream> in);
    ~PlyReader();
    PlyReader(const PlyReader&) = delete;
    PlyReader& operator=(const PlyReader&) = delete;

    const Header& header() const { return header_; }
    const std::string& path() const { return path_; }
    std::uint64_t file_size() const { return file_size_; }
    /// Bytes consumed so far (for progress).
    std::uint64_t position() const;

    /// The element now being read (elements come in header order); nullopt at the end.
    std::optional<std::size_t> current_element() const;
    /// True when every element has been read (and the file was checked to end there).
    bool done() const { return element_ >= header_.elements.size(); }
    /// Records left in the current element.
    std::uint64_t remaining() const { return remaining_; }

    /// Reads records of the current element into chunk (columns typed as the header
    /// says, resized to fit): up to max_records, and no more once the values read reach
    /// max_bytes (at least one record). Moves to the next element when this one is done;
    /// after the last, checks that nothing follows. Returns the number read.
    std::size_t read(Chunk& chunk, std::size_t max_records, std::size_t max_bytes = SIZE_MAX);
    /// Reads and checks the rest of the current element without keeping it.
    void skip_element();
    /// Random access (binary files): moves to record `record` of element `element`
    /// (forward or back), which then becomes the current element, with count − record
    /// records remaining. The offset is computed, not read: the element and every element
    /// before it must hold fixed-size records (no list properties). An ascii file, such
    /// an element, or record > count is an Error saying so (checked before it moves).
    /// This is how a worker reads its range of a file far larger than memory.
    void seek(std::size_t element, std::uint64_t record);
    /// Whether read() keeps the items of list properties (the default). Without, every
    /// item is still read and checked, but a list column holds only its offsets (each
    /// record's length), so memory follows the chunk, not the lists; such a chunk cannot
    /// be written.
    void keep_list_items(bool keep) { keep_lists_ = keep; }

private:
    void parse_header();
    void check_sizes();
    void next_element();
    void check_end();
    [[noreturn]] void fail(const std::string& what) const;
    void read_binary(Chunk& chunk, std::size_t n, std::size_t max_bytes);
    void read_ascii(Chunk& chunk, std::size_t n, std::size_t max_bytes);
    void read_ascii_value(Column& column, Type t, std::size_t record, std::size_t value_index, bool keep = true);
    std::uint64_t read_ascii_count(const Property& p, std::size_t record);
    std::uint64_t read_binary_count(const Property& p, std::size_t record);
    std::string_view ascii_token(std::size_t record, std::size_t value_index);
    [[noreturn]] void record_ends_early(std::size_t record, std::size_t value_index);

    std::string path_;
    std::unique_ptr<cloud::detail::Source> in_;
    std::uint64_t file_size_ = 0;
    Header header_;
    std::size_t element_ = 0;
    std::uint64_t remaining_ = 0;
    std::uint64_t record_index_ = 0;  ///< of the next record in the current element
    std::uint64_t line_ = 1;          ///< ascii: the line being read
    std::uint64_t data_start_ = 0;
    bool in_data_ = false;
    bool keep_lists_ = true;
};

// ---- A valid header: one definition, for the reader and the writer ----
//
// PlyReader refuses a header that breaks one of these rules, and the writer refuses to
// write one (before its output exists), so whatever the writer writes reads back as it
// was written (docs/robustness.md, "A valid PLY header"):
//   - the header, from "ply" through "end_header" and its line end, is at most
//     max_header_bytes (1 MiB): the bytes of the file for the reader, the exact bytes
//     it will write (header_text, in the header's own format) for the writer. So no
//     name or comment is longer than that either;
//   - it holds no NUL byte; its lines end in LF or CR LF;
//   - an element or property name is one word: at least one byte, and no space, tab or
//     other control byte (0x00-0x1f, 0x7f); every other byte (UTF-8, Latin-1) is kept as
//     it is. Element names are unique, and property names within their element;
//   - a comment is a line whose first word is `comment` or `obj_info`, kept verbatim
//     (leading spaces and tabs included); it holds no NUL, CR or LF (a CR is a line
//     break to many readers); tabs and every other byte are its text;
//   - a list's count type is an integer type (char to uint).

/// The most bytes a PLY header may take (1 MiB), for the reader and the writer alike.
inline constexpr std::size_t max_header_bytes = std::size_t(1) << 20;

/// Why `name` cannot be an element or property name ("is empty", "holds the control
/// byte \x01 ..."), to follow the quoted name in a message; nullopt if it can be one.
std::optional<std::string> name_problem(std::string_view name);
/// Why `line` cannot be a comment line of a header (a Header::comments entry, as
/// "comment made by hand"), to follow the quoted line in a message; nullopt if it can.
std::optional<std::string> comment_problem(std::string_view line);

/// Checks `header` against the rules above as the writer would write it (its names,
/// comments and count types, names unique, and the size of header_text(header) in the
/// header's format), so that a caller can refuse it before creating any output. The
/// Error starts with `source`, the file or argument the header came from (the input
/// file when a tool copies one), and names the element, property or comment.
void check_header(const Header& header, const std::string& source);

/// The header's text as PlyWriter writes it (up to and including "end_header\n"),
/// after check_header(header, name).
std::string header_text(const Header& header, const std::string& name);

/// Writes a PLY file: the header, then records element by element in header order.
/// Chunks hold columns of the header's types (a mismatch is an Error).
class PlyWriter {
public:
    /// Writes to path through an OutputFile: the file appears at close(), complete. A
    /// header the reader would refuse is an Error ("PATH: not written: ...") before the
    /// file or its temporary is created.
    PlyWriter(const std::string& path, const Header& header);
    /// Writes to a stream; `name` stands for it in messages.
    PlyWriter(std::ostream& out, const std::string& name, const Header& header);
    ~PlyWriter();  ///< without close(), a path's file never appears
    PlyWriter(const PlyWriter&) = delete;
    PlyWriter& operator=(const PlyWriter&) = delete;

    /// Appends records of the current element (moving on when it is complete).
    void write(const Chunk& chunk);
    /// Checks that every element got its count of records, flushes, and (for a path)
    /// puts the file in place.
    void close();

private:
    void put(const char* data, std::size_t n);
    void flush();
    void write_header(const std::string& text);
    void write_binary(const Element& e, const Chunk& chunk);
    void write_ascii(const Element& e, const Chunk& chunk);
    void skip_empty_elements();

    std::string name_;
    std::unique_ptr<OutputFile> file_;
    std::ostream* stream_ = nullptr;
    Header header_;
    std::vector<char> buffer_;
    std::size_t used_ = 0;
    std::size_t element_ = 0;
    std::uint64_t written_ = 0;
    bool closed_ = false;
};

/// A whole file in memory.
struct Cloud {
    Header header;
    std::vector<Chunk> elements;  ///< one chunk per header element
};
Cloud read_ply(const std::string& path);
void write_ply(const std::string& path, const Cloud& cloud);

}  // namespace tframe::ply
