// tframe/ply.hpp - PLY point clouds: read ascii, binary_little_endian and
// binary_big_endian, keep every element and property, write them back.
//
// Files are read element by element in chunks, so a cloud larger than memory streams
// through (PlyReader / PlyWriter); read_ply / write_ply hold a whole file. Malformed
// input raises tframe::ply::Error naming the file and the line (ascii, header) or byte
// offset (binary) and what was expected; no allocation is sized by an unchecked count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <istream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace tframe::ply {

/// A malformed or unreadable file; the message says which file, where, and what.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

enum class Format { ascii, binary_little_endian, binary_big_endian };
enum class Type { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

/// "char", "uchar", ... as PLY names them (the int8/float32 spellings are read too).
const char* type_name(Type t);
std::size_t type_size(Type t);
const char* format_name(Format f);

struct Property {
    std::string name;
    Type type = Type::float32;  ///< the value type (of the items, for a list)
    bool is_list = false;
    Type count_type = Type::uint8;  ///< the list length's type
};

struct Element {
    std::string name;
    std::size_t count = 0;
    std::vector<Property> properties;
    /// Index of a property by name, or -1.
    int find(const std::string& property) const;
};

struct Header {
    Format format = Format::binary_little_endian;
    std::vector<std::string> comments;  ///< comment and obj_info lines, verbatim
    std::vector<Element> elements;
    /// Index of an element by name, or -1.
    int find(const std::string& element) const;
};

/// Records of one element, column by column. Every value is held as a double, which
/// represents every PLY type exactly; lists keep their items per record.
struct Chunk {
    std::size_t size = 0;
    std::vector<std::vector<double>> columns;             ///< scalar properties (empty for lists)
    std::vector<std::vector<std::vector<double>>> lists;  ///< list properties (empty for scalars)
};

/// Reads a PLY file element by element, in order.
class PlyReader {
public:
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

    /// The element now being read (elements come in header order), or -1 at the end.
    int current_element() const { return element_; }
    /// Records left in the current element.
    std::size_t remaining() const { return remaining_; }
    /// Reads up to max records of the current element into chunk (resized to fit) and
    /// moves to the next element when this one is done. Returns the number read.
    std::size_t read(Chunk& chunk, std::size_t max);

private:
    void parse_header();
    void check_sizes();
    void advance_element();
    [[noreturn]] void fail(const std::string& what) const;
    double read_binary(Type t);
    double read_ascii(Type t);
    std::string next_token();

    std::string path_;
    std::unique_ptr<std::istream> in_;
    std::uint64_t file_size_ = 0;
    Header header_;
    int element_ = -1;
    std::size_t remaining_ = 0;
    std::size_t line_ = 1;  ///< ascii: the line being read
    std::uint64_t data_start_ = 0;
};

/// Writes a PLY file: the header, then records element by element in header order.
class PlyWriter {
public:
    PlyWriter(const std::string& path, const Header& header);
    /// Appends records of the next element(s), in header order.
    void write(const Chunk& chunk);
    /// Flushes and checks that every element got its count of records.
    void close();
    ~PlyWriter();

private:
    void write_value(double v, Type t);

    std::string path_;
    std::ofstream out_;
    Header header_;
    std::size_t element_ = 0;
    std::size_t written_ = 0;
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
