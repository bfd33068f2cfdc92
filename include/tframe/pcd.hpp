// tframe/pcd.hpp - PCD point clouds (PCL's format): read VERSION 0.7 and 0.6 headers
// with DATA ascii, binary and binary_compressed (LZF), keep every field, write them back.
//
// The model is tframe/cloud.hpp's: one element, "vertex", of POINTS records; a field
// with COUNT k is a property with count k (its column holds k values per record);
// padding fields ("_") are properties like any other, kept byte for byte; an organized
// cloud keeps its WIDTH and HEIGHT (Header::width, height), NaN points included.
//
// Malformed input raises tframe::pcd::Error naming the file, the line (header, ascii)
// or byte offset (binary), the field, and what was expected; no allocation is sized by a
// count the file cannot back with data. The rules (docs/robustness.md, "PCD"):
//   - header: '#' lines are comments (kept verbatim); VERSION (0.7, .7, 0.6, .6; may be
//     absent), FIELDS (or COLUMNS), SIZE, TYPE, COUNT (default 1), WIDTH, HEIGHT
//     (default: POINTS by 1), VIEWPOINT (default 0 0 0 1 0 0 0), POINTS (default
//     WIDTH·HEIGHT; else it must equal it), DATA last; each keyword once; at most 1 MiB;
//   - types I1 U1 I2 U2 I4 U4 F4 F8; field names are one word, unique but for "_";
//   - ascii: one point per line (blank lines skipped), exactly its values; floats
//     are written in the fewest digits that read back the same value, except a float
//     field named "rgb" or "rgba" (a packed colour, often a NaN pattern): written as
//     PCL writes it, TYPE U with the float's bits, so the bits survive and read back as
//     a U4 field;
//   - binary: packed little-endian records; binary_compressed: compressed and
//     uncompressed sizes (uint32 each), then one LZF block holding the fields one after
//     the other (every point's x, then every point's y, ...). The uncompressed size must
//     be POINTS times the record size, and at most 128 times the compressed size (more
//     than LZF can expand): its buffer is bounded by the file's size;
//   - nothing may follow the last point: whitespace only in ascii, NUL bytes only in
//     binary and binary_compressed (PCL pads its files so, to a page).
//
// Writing goes through tframe::OutputFile: the file appears complete, or not at all. A
// header the reader would refuse is an Error before the file is created. binary and
// ascii stream; binary_compressed holds the cloud until close() (one LZF block).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <istream>
#include <memory>
#include <string>
#include <vector>

#include "tframe/cloud.hpp"

namespace tframe {
class OutputFile;
}
namespace tframe::cloud::detail {
class Source;
}

namespace tframe::pcd {

/// A malformed or unreadable file; the message says which file, where, and what.
class Error : public cloud::Error {
public:
    using cloud::Error::Error;
};

enum class Data { ascii, binary, binary_compressed };
const char* data_name(Data d);  ///< "ascii", "binary", "binary_compressed"
/// The encoding of a header (Header::encoding) as PCD DATA; Error for another.
Data data_of(const cloud::Header& header, const std::string& source);

/// PCD's spelling of a type: its TYPE letter ('I', 'U', 'F') and SIZE.
char type_letter(cloud::Type t);

/// The most bytes a PCD header may take (1 MiB), for the reader and the writer alike.
inline constexpr std::size_t max_header_bytes = std::size_t(1) << 20;

/// Checks a header as the writer would write it (format PCD; one element of count-1 or
/// array properties, no lists; names one word; WIDTH·HEIGHT = the element's count; a
/// finite VIEWPOINT; comments starting with '#'); the Error starts with `source`.
void check_header(const cloud::Header& header, const std::string& source);
/// The header's text as PcdWriter writes it (through the "DATA ..." line and its LF).
std::string header_text(const cloud::Header& header, const std::string& source);

class PcdReader final : public cloud::Reader {
public:
    /// Opens a regular file (pipes, FIFOs, devices and directories are errors).
    explicit PcdReader(const std::string& path);
    /// Reads from any seekable stream; `name` stands for the file in messages.
    PcdReader(const std::string& name, std::unique_ptr<std::istream> in);
    ~PcdReader() override;

    Data data() const { return data_; }
    std::uint64_t file_size() const override { return file_size_; }
    std::uint64_t position() const override;
    std::optional<std::size_t> current_element() const override;
    std::uint64_t remaining() const override { return remaining_; }
    std::size_t read(cloud::Chunk& chunk, std::size_t max_records, std::size_t max_bytes = SIZE_MAX) override;
    void skip_element() override;
    /// binary and binary_compressed: any point, forward or back; ascii: an Error.
    void seek(std::size_t element, std::uint64_t record) override;
    void keep_list_items(bool) override {}  // (PCD has no lists)

private:
    void start();
    void parse_header();
    void check_sizes();
    void load_compressed();
    void check_end();
    [[noreturn]] void fail(const std::string& what) const;
    void read_binary(cloud::Chunk& chunk, std::size_t n);
    void read_compressed(cloud::Chunk& chunk, std::size_t n);
    void read_ascii(cloud::Chunk& chunk, std::size_t n, std::size_t max_bytes);

    std::unique_ptr<cloud::detail::Source> in_;
    std::uint64_t file_size_ = 0;
    Data data_ = Data::ascii;
    std::size_t record_bytes_ = 0;
    std::vector<std::size_t> field_offset_;  ///< of each field in a record (binary)
    std::uint64_t remaining_ = 0;
    std::uint64_t record_index_ = 0;
    std::uint64_t line_ = 1;
    std::uint64_t data_start_ = 0;
    bool in_data_ = false;
    /// binary_compressed: the decompressed fields (cloud::detail::big_buffer: neither
    /// zero-filled nor in small pages; every byte is written before it is read)
    cloud::detail::MallocBytes unpacked_;
};

class PcdWriter final : public cloud::Writer {
public:
    /// Writes to path through an OutputFile: the file appears at close(), complete. A
    /// header the reader would refuse is an Error ("PATH: not written: ...") before the
    /// file or its temporary is created.
    PcdWriter(const std::string& path, const cloud::Header& header);
    ~PcdWriter() override;
    PcdWriter(const PcdWriter&) = delete;
    PcdWriter& operator=(const PcdWriter&) = delete;

    void write(const cloud::Chunk& chunk) override;
    void close() override;

private:
    void put(const char* data, std::size_t n);
    void flush();

    std::string name_;
    std::unique_ptr<OutputFile> file_;
    cloud::Header header_;
    Data data_ = Data::binary;
    std::size_t record_bytes_ = 0;
    std::vector<char> buffer_;
    std::size_t used_ = 0;
    std::uint64_t written_ = 0;
    /// binary_compressed: the fields, until close() (as PcdReader::unpacked_)
    cloud::detail::MallocBytes packed_;
    bool closed_ = false;
};

}  // namespace tframe::pcd
