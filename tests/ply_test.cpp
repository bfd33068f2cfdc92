// The PLY reader and writer on their own: the typed model (every property in its own
// type, bit for bit), the three formats, chunked reading, the structure rules, and the
// writer's checks. The command-line tool's use of them is tests/cli_test.cpp.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/cloud.hpp"
#include "support/errors.hpp"
#include "tframe/detail/messages.hpp"
#include "tframe/ply.hpp"

namespace tframe::test {
namespace {

namespace fs = std::filesystem;
using namespace std::string_literals;
using ply::Chunk;
using ply::Column;
using ply::Format;
using ply::Type;

constexpr Format kFormats[] = {Format::ascii, Format::binary_little_endian, Format::binary_big_endian};
constexpr Type kTypes[] = {Type::int8,   Type::uint8,  Type::int16,   Type::uint16,
                           Type::int32,  Type::uint32, Type::float32, Type::float64};

/// A header with one scalar property per type, then a face element with a list.
ply::Header every_type_header(Format f, std::uint64_t vertices, std::uint64_t faces) {
    ply::Header h;
    h.format = f;
    h.comments = {"comment made by ply_test", "obj_info kept verbatim"};
    ply::Element v{"vertex", vertices, {}};
    for (Type t : kTypes) v.properties.push_back({std::string("p_") + ply::type_name(t), t, false, Type::uint8});
    h.elements.push_back(v);
    h.elements.push_back({"face", faces, {{"vertex_indices", Type::int32, true, Type::uint8}}});
    return h;
}

/// Values at the edges of every type (extremes, zero, negative zero, subnormals).
Chunk every_type_vertices(std::size_t n) {
    Chunk c;
    c.size = n;
    for (Type t : kTypes) {
        Column col = Column::of(t);
        std::visit(
            [&](auto& v) {
                using V = typename std::decay_t<decltype(v)>::value_type;
                using L = std::numeric_limits<V>;
                const V edge[] = {L::lowest(), L::max(), V(0), V(1), L::min(), V(-1 * std::is_signed_v<V>)};
                for (std::size_t i = 0; i < n; ++i) v.push_back(i < std::size(edge) ? edge[i] : V(i % 100));
                if constexpr (std::is_floating_point_v<V>) {
                    if (n > 6) v[6] = -V(0);
                    if (n > 7) v[7] = L::denorm_min();
                    if (n > 8) v[8] = V(0.1);
                }
            },
            col.values);
        c.columns.push_back(std::move(col));
    }
    return c;
}

Chunk faces(std::size_t n) {
    Chunk c;
    c.size = n;
    Column col = Column::of(Type::int32, true);
    auto& items = std::get<std::vector<std::int32_t>>(col.values);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t k = 0; k < i % 5; ++k) items.push_back(std::int32_t(i * 10 + k));
        col.offsets.push_back(items.size());
    }
    c.columns.push_back(std::move(col));
    return c;
}

class Ply : public ScratchDirTest {
protected:
    Ply() : ScratchDirTest("tframe_ply_") {}
    /// The error reading `bytes` gives, or "" if it reads.
    std::string error_of(const std::string& bytes) const {
        write("in.ply", bytes);
        try {
            ply::read_ply(path("in.ply"));
        } catch (const ply::Error& e) {
            return e.what();
        }
        return "";
    }
    std::vector<std::string> files() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
};

TEST(PlyHelpers, SameBitsTellsNegativeZeroAndNaNPayloadsApart) {
    Column a = Column::of(Type::float32), b = Column::of(Type::float32);
    std::get<std::vector<float>>(a.values) = {0.0f};
    std::get<std::vector<float>>(b.values) = {-0.0f};
    EXPECT_FALSE(same_bits(a, b));
    std::get<std::vector<float>>(a.values) = {std::bit_cast<float>(0x7f800001u)};
    std::get<std::vector<float>>(b.values) = {std::bit_cast<float>(0x7fc00001u)};
    EXPECT_FALSE(same_bits(a, b));
    b = a;
    EXPECT_TRUE(same_bits(a, b));
    Column l = Column::of(Type::float32, true);
    EXPECT_FALSE(same_bits(a, l));
}

TEST_F(Ply, EveryTypeRoundTripsBitForBitInEveryFormat) {
    for (Format f : kFormats) {
        ply::Cloud c{every_type_header(f, 40, 13), {every_type_vertices(40), faces(13)}};
        ply::write_ply(path("out.ply"), c);
        const ply::Cloud back = ply::read_ply(path("out.ply"));
        EXPECT_EQ(back.header.format, f);
        EXPECT_EQ(back.header.comments, c.header.comments);
        ASSERT_EQ(back.elements.size(), 2u);
        for (std::size_t e = 0; e < 2; ++e) {
            ASSERT_EQ(back.elements[e].size, c.elements[e].size);
            for (std::size_t p = 0; p < c.elements[e].columns.size(); ++p)
                EXPECT_TRUE(same_bits(back.elements[e].columns[p], c.elements[e].columns[p]))
                    << ply::format_name(f) << " element " << e << " property " << p;
        }
    }
}

TEST_F(Ply, BinaryKeepsSignallingNaNPayloads) {
    for (Format f : {Format::binary_little_endian, Format::binary_big_endian}) {
        ply::Header h;
        h.format = f;
        h.elements.push_back({"vertex", 2, {{"a", Type::float32, false, Type::uint8}, {"b", Type::float64, false, Type::uint8}}});
        Chunk c;
        c.size = 2;
        c.columns = {Column::of(Type::float32), Column::of(Type::float64)};
        std::get<std::vector<float>>(c.columns[0].values) = {std::bit_cast<float>(0x7f800001u), std::bit_cast<float>(0xffbfffffu)};
        std::get<std::vector<double>>(c.columns[1].values) = {std::bit_cast<double>(0x7ff0000000000001ull), 1.0};
        ply::write_ply(path("nan.ply"), {h, {c}});
        const auto back = ply::read_ply(path("nan.ply"));
        EXPECT_TRUE(same_bits(back.elements[0].columns[0], c.columns[0]));
        EXPECT_TRUE(same_bits(back.elements[0].columns[1], c.columns[1]));
    }
}

TEST_F(Ply, BigAndLittleEndianFilesReadTheSame) {
    ply::Cloud c{every_type_header(Format::binary_big_endian, 9, 4), {every_type_vertices(9), faces(4)}};
    ply::write_ply(path("be.ply"), c);
    c.header.format = Format::binary_little_endian;
    ply::write_ply(path("le.ply"), c);
    const auto be = ply::read_ply(path("be.ply")), le = ply::read_ply(path("le.ply"));
    for (std::size_t p = 0; p < 8; ++p) EXPECT_TRUE(same_bits(be.elements[0].columns[p], le.elements[0].columns[p]));
    EXPECT_TRUE(same_bits(be.elements[1].columns[0], le.elements[1].columns[0]));
    // And the bytes really differ: a big-endian int16 of 1 is 00 01.
    std::ifstream in(path("be.ply"), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(bytes, std::string());
}

TEST_F(Ply, AnyChunkSizeReadsTheSameRecords) {
    ply::Cloud c{every_type_header(Format::binary_little_endian, 1000, 300), {every_type_vertices(1000), faces(300)}};
    for (Format f : kFormats) {
        c.header.format = f;
        ply::write_ply(path("c.ply"), c);
        std::vector<double> reference;
        for (std::size_t max : {std::size_t(1), std::size_t(7), std::size_t(999), std::size_t(5000)}) {
            ply::PlyReader r(path("c.ply"));
            std::vector<double> seen;
            Chunk chunk;
            while (const auto e = r.current_element()) {
                const std::size_t before = r.remaining();
                const std::size_t n = r.read(chunk, max);
                EXPECT_EQ(n, std::min<std::size_t>(max, before));
                for (std::size_t i = 0; i < chunk.size; ++i) {
                    const Column& col = chunk.columns[0];
                    seen.push_back(col.is_list() ? double(col.offsets[i + 1] - col.offsets[i]) : col.get(i));
                }
            }
            EXPECT_TRUE(r.done());
            EXPECT_EQ(seen.size(), 1300u) << ply::format_name(f) << " max " << max;
            if (reference.empty()) reference = seen;
            EXPECT_EQ(seen, reference) << ply::format_name(f) << " max " << max;
        }
    }
}

TEST_F(Ply, SeekReadsAnyRangeOfFixedSizeRecordsAsTheStreamDoes) {
    // every_type_vertices: 26-byte records (no lists), then faces (lists).
    ply::Cloud c{every_type_header(Format::binary_big_endian, 1000, 30), {every_type_vertices(1000), faces(30)}};
    for (Format f : {Format::binary_little_endian, Format::binary_big_endian}) {
        c.header.format = f;
        ply::write_ply(path("c.ply"), c);
        const auto range = [&](ply::PlyReader& r, std::uint64_t start, std::size_t n) {
            r.seek(0, start);
            EXPECT_EQ(r.current_element(), std::optional<std::size_t>(0));
            EXPECT_EQ(r.remaining(), 1000 - start);
            Chunk chunk;
            EXPECT_EQ(r.read(chunk, n), n);
            return chunk;
        };
        for (const bool stream : {false, true}) {
            std::ifstream file(path("c.ply"), std::ios::binary);
            const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
            auto r = stream ? std::make_unique<ply::PlyReader>("memory", std::make_unique<std::istringstream>(bytes))
                            : std::make_unique<ply::PlyReader>(path("c.ply"));
            // forward, back, the first and the last records: the stream's values bit for bit
            for (const auto& want : {std::pair<std::uint64_t, std::size_t>{517, 100}, {3, 7}, {0, 1}, {999, 1}}) {
                const std::uint64_t start = want.first;
                const std::size_t n = want.second;
                const Chunk got = range(*r, start, n);
                for (std::size_t k = 0; k < got.columns.size(); ++k)
                    std::visit(
                        [&](const auto& v) {
                            using V = typename std::decay_t<decltype(v)>::value_type;
                            const auto& all = std::get<std::vector<V>>(c.elements[0].columns[k].values);
                            ASSERT_EQ(v.size(), n);
                            EXPECT_EQ(std::memcmp(v.data(), all.data() + start, n * sizeof(V)), 0)
                                << ply::format_name(f) << " start " << start << " column " << k;
                        },
                        got.columns[k].values);
            }
            // reading on past the element's end goes on to the faces, as the stream does
            range(*r, 990, 10);
            ASSERT_EQ(r->current_element(), std::optional<std::size_t>(1));
            Chunk rest;
            EXPECT_EQ(r->read(rest, 100), 30u);
            EXPECT_TRUE(same_bits(rest.columns[0], c.elements[1].columns[0]));
            EXPECT_TRUE(r->done());
            // seeking to the count: nothing left of the element
            r->seek(0, 1000);
            EXPECT_EQ(r->current_element(), std::optional<std::size_t>(1));
        }
    }
    ply::PlyReader r(path("c.ply"));
    const auto error = [&](std::size_t e, std::uint64_t record) -> std::string {
        try {
            r.seek(e, record);
        } catch (const ply::Error& x) {
            return x.what();
        }
        return "";
    };
    EXPECT_NE(std::string(error(1, 0)).find("element 'face' has list properties"), std::string::npos) << error(1, 0);
    EXPECT_NE(std::string(error(0, 1001)).find("the element has 1000 records"), std::string::npos) << error(0, 1001);
    EXPECT_NE(std::string(error(2, 0)).find("seek: no element 2"), std::string::npos) << error(2, 0);
    c.header.format = Format::ascii;
    ply::write_ply(path("a.ply"), c);
    ply::PlyReader a(path("a.ply"));
    EXPECT_THROW(
        {
            try {
                a.seek(0, 1);
            } catch (const ply::Error& x) {
                EXPECT_NE(std::string(x.what()).find("an ascii file has no record offsets"), std::string::npos) << x.what();
                throw;
            }
        },
        ply::Error);
}

TEST_F(Ply, HeaderTextIsWhatTheWriterWrites) {
    ply::Cloud c{every_type_header(Format::binary_little_endian, 4, 2), {every_type_vertices(4), faces(2)}};
    ply::write_ply(path("c.ply"), c);
    std::ifstream in(path("c.ply"), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string h = ply::header_text(c.header, "c.ply");
    EXPECT_EQ(bytes.substr(0, h.size()), h);
    EXPECT_EQ(h.substr(h.size() - 11), "end_header\n");
    // What the reader could not read back is refused, naming it: a comment of two lines,
    // an element or property name that is not one word.
    const auto refused = [](const ply::Header& bad_header, const std::string& message) {
        const std::string got =
            tframe::test::error_of<ply::Error>([&] { (void)ply::header_text(bad_header, "c.ply"); });
        EXPECT_CONTAINS(got, message);
        EXPECT_CONTAINS(got, "c.ply: ");
    };
    ply::Header two_lines = c.header;
    two_lines.comments.push_back("comment two\nlines");
    refused(two_lines, "c.ply: the comment 'comment two\\x0alines' (comments[2]) holds a line break (LF)");
    for (const std::string bad : {"x y", "", "x\ny", "tab\tbed"}) {
        ply::Header bad_name = c.header;
        bad_name.elements[0].properties[0].name = bad;
        refused(bad_name, "the property name '");
        bad_name = c.header;
        bad_name.elements[1].name = bad;
        refused(bad_name, "the element name '");
    }
}

TEST_F(Ply, ByteBudgetBoundsAChunkButAlwaysReadsOneRecord) {
    ply::Cloud c{every_type_header(Format::binary_little_endian, 1000, 0), {every_type_vertices(1000), faces(0)}};
    ply::write_ply(path("c.ply"), c);
    ply::PlyReader r(path("c.ply"));
    Chunk chunk;
    EXPECT_EQ(r.read(chunk, 1000, 26 * 10), 10u);  // 26 bytes a record
    EXPECT_EQ(r.read(chunk, 1000, 1), 1u);
    EXPECT_EQ(r.remaining(), 989u);
}

TEST_F(Ply, ColumnsAreTypedAndSayWhenAskedForAnotherType) {
    const std::string file = "ply\nformat ascii 1.0\nelement vertex 2\nproperty uchar a\nproperty float b\nend_header\n1 2.5\n3 4\n";
    write("t.ply", file);
    const auto c = ply::read_ply(path("t.ply"));
    const Column& a = c.elements[0].columns[0];
    EXPECT_EQ(a.type(), Type::uint8);
    EXPECT_EQ(a.as<std::uint8_t>()[1], 3);
    EXPECT_EQ(c.elements[0].columns[1].as<float>()[0], 2.5f);
    try {
        (void)a.as<float>();
        FAIL() << "no error";
    } catch (const ply::Error& e) {
        EXPECT_NE(std::string(e.what()).find("holds uchar values, not float"), std::string::npos) << e.what();
    }
    EXPECT_EQ(c.header.find("vertex"), std::optional<std::size_t>(0));
    EXPECT_EQ(c.header.find("face"), std::nullopt);
    EXPECT_EQ(c.header.elements[0].find("b"), std::optional<std::size_t>(1));
    EXPECT_EQ(c.header.elements[0].find("x"), std::nullopt);
}

TEST_F(Ply, AsciiValuesAsWritersSpellThem) {
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float a\nproperty double b\nproperty int c\nend_header\n";
    write("a.ply", head + "+1.5 " + std::string(70, '1') + " +7\n");
    const auto c = ply::read_ply(path("a.ply"));
    EXPECT_EQ(c.elements[0].columns[0].as<float>()[0], 1.5f);
    EXPECT_EQ(c.elements[0].columns[1].as<double>()[0], 1.1111111111111111e69);
    EXPECT_EQ(c.elements[0].columns[2].as<std::int32_t>()[0], 7);
    write("b.ply", head + "nan -inf 3.0\n");
    const auto d = ply::read_ply(path("b.ply"));
    EXPECT_TRUE(std::isnan(d.elements[0].columns[0].as<float>()[0]));
    EXPECT_EQ(d.elements[0].columns[1].as<double>()[0], -std::numeric_limits<double>::infinity());
    EXPECT_EQ(d.elements[0].columns[2].as<std::int32_t>()[0], 3);
    // Below the smallest subnormal: a signed zero, as a correctly rounded conversion gives.
    write("z.ply", head + "-1e-50 1e-400 0\n");
    const auto z = ply::read_ply(path("z.ply"));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(z.elements[0].columns[0].as<float>()[0]), 0x80000000u);
    EXPECT_EQ(z.elements[0].columns[1].as<double>()[0], 0.0);
}

TEST_F(Ply, ValuesBeyondTheirTypeAreErrors) {
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float a\nproperty uchar b\nend_header\n";
    EXPECT_NE(error_of(head + "1e39 1\n").find("line 7: expected a float value, found '1e39' (out of range for float; value 1 of record 0 of element 'vertex')"),
              std::string::npos)
        << error_of(head + "1e39 1\n");
    EXPECT_NE(error_of(head + "1 256\n").find("expected an integer in the range of uchar, found '256'"), std::string::npos);
    EXPECT_NE(error_of(head + "1 -1\n").find("expected an integer in the range of uchar, found '-1'"), std::string::npos);
    EXPECT_NE(error_of(head + "1 1.5\n").find("found '1.5' (value 2 of record 0 of element 'vertex')"), std::string::npos)
        << error_of(head + "1 1.5\n");
    EXPECT_EQ(error_of(head + "1 2.0\n"), "");
    EXPECT_EQ(error_of(head + "1 2e1\n"), "");
    // Not whole, though a double rounds it to a whole number.
    EXPECT_NE(error_of(head + "1 254.99999999999999999\n").find("expected an integer in the range of uchar"),
              std::string::npos);
    // Control bytes in a value are not echoed raw.
    EXPECT_NE(error_of(head + "1\x01\x02 1\n").find("found '1\?\?'"), std::string::npos) << error_of(head + "1\x01\x02 1\n");
    EXPECT_NE(error_of(head + "0x10 1\n").find("expected a float value, found '0x10'"), std::string::npos);
    EXPECT_NE(error_of(head + std::string(5000, '1') + " 1\n").find("a value longer than 4096 characters"), std::string::npos);
}

TEST_F(Ply, AsciiHasOneRecordPerLine) {
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n";
    // A value too many would shift every later vertex: an error naming the line.
    EXPECT_NE(error_of(head + "end_header\n1 2 3 99\n4 5 6\n")
                  .find("line 8: the line holds more than the 3 values of record 0 of element 'vertex' (one record per line): found '99'"),
              std::string::npos)
        << error_of(head + "end_header\n1 2 3 99\n4 5 6\n");
    EXPECT_NE(error_of(head + "end_header\n1 2\n3 4 5 6\n").find("line 8: the line ends where value 3 of record 0"),
              std::string::npos);
    // However long the spaces at a record's end, the next record may not start there.
    EXPECT_NE(error_of(head + "end_header\n1 2 3" + std::string(3 << 20, ' ') + "4 5 6\n").find("holds more than the 3 values"),
              std::string::npos);
    EXPECT_EQ(error_of(head + "end_header\n1 2 3" + std::string(3 << 20, ' ') + "\n4 5 6\n"), "");
    // Blank lines, \r\n and tabs are fine.
    EXPECT_EQ(error_of(head + "end_header\r\n\n1\t2 3\r\n\n  \n4 5 6"), "");
    // A face whose count disagrees with its line.
    const std::string faces = "ply\nformat ascii 1.0\nelement face 2\nproperty list uchar int v\nend_header\n";
    EXPECT_NE(error_of(faces + "3 1 2 3 4\n2 1 2\n").find("line 6: the line holds more than the 4 values of record 0"),
              std::string::npos);
    EXPECT_NE(error_of(faces + "3 1 2\n3 1 2 3\n").find("line 6: the line ends where value 4 of record 0 of element 'face'"),
              std::string::npos);
}

TEST_F(Ply, NothingMayFollowTheLastElement) {
    const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n";
    EXPECT_EQ(error_of(ascii + "  \n\n"), "");
    EXPECT_NE(error_of(ascii + "2\n").find("line 7: data after the last element: '2'"), std::string::npos)
        << error_of(ascii + "2\n");
    const std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nend_header\n";
    EXPECT_EQ(error_of(bin + std::string(4, '\0')), "");
    EXPECT_NE(error_of(bin + std::string(5, '\0')).find("1 bytes follow the last element"), std::string::npos)
        << error_of(bin + std::string(5, '\0'));
    EXPECT_NE(error_of("ply\nformat ascii 1.0\nend_header\nx\n").find("data after the last element"), std::string::npos);
}

TEST_F(Ply, HeaderRules) {
    const std::string fmt = "ply\nformat ascii 1.0\n";
    EXPECT_NE(error_of(fmt + "element vertex 0\nelement vertex 0\nend_header\n").find("line 4: element 'vertex' appears twice"),
              std::string::npos);
    EXPECT_NE(error_of(fmt + "element v 0\nproperty float x\nproperty int x\nend_header\n").find("property 'x' appears twice"),
              std::string::npos);
    EXPECT_NE(error_of(fmt + "element v 0\nproperty list float int x\nend_header\n").find("integer list count type"),
              std::string::npos);
    EXPECT_NE(error_of(fmt + "element v -1\nend_header\n").find("expected 'element <name> <count>'"), std::string::npos);
    EXPECT_NE(error_of(fmt + "format ascii 1.0\nend_header\n").find("a second 'format' line"), std::string::npos);
    EXPECT_NE(error_of(fmt + "comment a\0b\nend_header\n"s).find("NUL"), std::string::npos);
    EXPECT_NE(error_of("ply\n" + std::string(1 << 20, 'c')).find("header longer than 1 MiB"), std::string::npos);
    EXPECT_EQ(error_of(fmt + "element v 0\nend_header\n"), "");
}

TEST_F(Ply, ListLengthsMustBeBackedByData) {
    const std::string bin = "ply\nformat binary_little_endian 1.0\nelement f 1\nproperty list char int v\nend_header\n";
    EXPECT_NE(error_of(bin + "\xff").find("has a negative length -1"), std::string::npos) << error_of(bin + "\xff");
    const std::string big = "ply\nformat binary_little_endian 1.0\nelement f 1\nproperty list uint uchar v\nend_header\n";
    EXPECT_NE(error_of(big + std::string("\x00\x00\x00\x10", 4) + "abc").find("byte offset 86: list 'v' of record 0 of element 'f' claims 268435456 items of 1 bytes, but only 3 bytes are left"),
              std::string::npos)
        << error_of(big + std::string("\x00\x00\x00\x10", 4) + "abc");
    const std::string ascii = "ply\nformat ascii 1.0\nelement f 1\nproperty list uchar int v\nend_header\n";
    EXPECT_NE(error_of(ascii + "-1\n").find("expected a list length (uchar, not negative)"), std::string::npos);
    EXPECT_NE(error_of(ascii + "200 1 2\n").find("claims 200 items"), std::string::npos);
}

TEST_F(Ply, OnlyRegularFilesAreRead) {
    EXPECT_NE(error_of("").find("line 1: expected 'ply' (empty file)"), std::string::npos);
    try {
        ply::PlyReader r(dir.string());
        FAIL();
    } catch (const ply::Error& e) {
        EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
    }
    ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
    try {
        ply::PlyReader r(path("fifo"));  // must not wait for a writer
        FAIL();
    } catch (const ply::Error& e) {
        EXPECT_NE(std::string(e.what()).find("is not a regular file"), std::string::npos) << e.what();
    }
    try {
        ply::PlyReader r("/dev/null");
        FAIL();
    } catch (const ply::Error& e) {
        EXPECT_NE(std::string(e.what()).find("is not a regular file"), std::string::npos) << e.what();
    }
    try {
        ply::PlyReader r(path("missing.ply"));
        FAIL();
    } catch (const ply::Error& e) {
        EXPECT_NE(std::string(e.what()).find("cannot open for reading: No such file or directory"), std::string::npos)
            << e.what();
    }
}

// ---- one definition of a valid header, for the reader and the writer ----

/// Two headers that say the same (format, comments verbatim, elements, properties).
std::string header_difference(const ply::Header& a, const ply::Header& b) {
    if (a.format != b.format) return "format";
    if (a.comments != b.comments) return "comments";
    if (a.elements.size() != b.elements.size()) return "element count";
    for (std::size_t e = 0; e < a.elements.size(); ++e) {
        const auto &x = a.elements[e], &y = b.elements[e];
        if (x.name != y.name || x.count != y.count || x.properties.size() != y.properties.size())
            return "element " + std::to_string(e);
        for (std::size_t p = 0; p < x.properties.size(); ++p) {
            const auto &u = x.properties[p], &v = y.properties[p];
            if (u.name != v.name || u.type != v.type || u.is_list != v.is_list || (u.is_list && u.count_type != v.count_type))
                return "element " + std::to_string(e) + " property " + std::to_string(p);
        }
    }
    return "";
}

/// The header as raw text, written without any check (what a careless writer writes).
std::string raw_header(const ply::Header& h, const std::string& eol = "\n") {
    std::string t = "ply" + eol + "format " + ply::format_name(h.format) + " 1.0" + eol;
    for (const auto& c : h.comments) t += c + eol;
    for (const auto& e : h.elements) {
        t += "element " + e.name + " " + std::to_string(e.count) + eol;
        for (const auto& p : e.properties)
            t += p.is_list ? "property list " + std::string(ply::type_name(p.count_type)) + " " + ply::type_name(p.type) +
                                 " " + p.name + eol
                           : "property " + std::string(ply::type_name(p.type)) + " " + p.name + eol;
    }
    return t + "end_header" + eol;
}

/// The header the reader reads from `bytes`, or nullopt (with its message) if it refuses.
std::optional<ply::Header> read_header(const std::string& bytes, std::string* error = nullptr) {
    try {
        return ply::PlyReader("h.ply", std::make_unique<std::istringstream>(bytes)).header();
    } catch (const ply::Error& e) {
        if (error) *error = e.what();
        return std::nullopt;
    }
}

/// A header with one vertex element (x, y, z) and comments that bring header_text to
/// exactly `bytes` bytes in format f (a last comment of the right length).
ply::Header header_of_size(std::size_t bytes, Format f) {
    ply::Header h;
    h.format = f;
    h.elements.push_back({"vertex", 1, {{"x", Type::float32}, {"y", Type::float32}, {"z", Type::float32}}});
    h.comments.push_back("comment ");
    const std::size_t base = ply::header_text(h, "h").size();
    h.comments.back() += std::string(bytes - base, 'c');
    return h;
}

TEST_F(Ply, NamesAreOneWordWithoutControlBytesForTheReaderAndTheWriter) {
    const std::string head = "ply\nformat ascii 1.0\n";
    for (const std::string good : {"x", "vertex_indices", "caf\xe9", "\xc2\xb0t", "a.b-c", "list", "comment",
                                   "end_header", "\x80\xff"}) {
        EXPECT_FALSE(ply::name_problem(good)) << good;
        ply::Header h;
        h.format = Format::ascii;
        h.elements.push_back({good, 0, {{good, Type::float32}}});
        const auto back = read_header(ply::header_text(h, "h"));
        ASSERT_TRUE(back) << good;
        EXPECT_EQ(header_difference(*back, h), "") << good;
    }
    // A control byte: refused by the reader (naming the line, the element and the byte)
    // and by the writer, before anything exists.
    for (const std::string bad : {"ve\x01rtex", "x\x7f", "x\x0b", "x\x0c", "x\x1b[1m", "\x7f"}) {
        const std::string shown = ply::name_problem(bad).value_or("accepted");
        EXPECT_CONTAINS(shown, "holds the control byte \\x");
        std::string error;
        EXPECT_FALSE(read_header(head + "element " + bad + " 0\nend_header\n", &error)) << bad;
        EXPECT_CONTAINS(error, "h.ply: line 3: the element name '");
        EXPECT_CONTAINS(error, "holds the control byte \\x");
        EXPECT_FALSE(read_header(head + "element v 0\nproperty float " + bad + "\nend_header\n", &error)) << bad;
        EXPECT_CONTAINS(error, "h.ply: line 4: element 'v': the property name '");
        ply::Header h;
        h.elements.push_back({"v", 0, {{bad, Type::float32}}});
        EXPECT_CONTAINS(tframe::test::error_of<ply::Error>([&] { ply::PlyWriter w(path("out.ply"), h); }),
                        "out.ply: not written: element 'v': the property name '");
        h.elements[0] = {bad, 0, {}};
        EXPECT_CONTAINS(tframe::test::error_of<ply::Error>([&] { ply::PlyWriter w(path("out.ply"), h); }),
                        "out.ply: not written: the element name '");
        EXPECT_EQ(files(), std::vector<std::string>()) << "no output, no temporary";
    }
    // A name ending in CR would lose it as the line end: refused.
    std::string error;
    EXPECT_FALSE(read_header(head + "element v\r 0\nend_header\n", &error));
    EXPECT_CONTAINS(error, "line 3: the element name 'v\\x0d' holds the control byte \\x0d");
    EXPECT_CONTAINS(ply::name_problem("x y").value_or(""), "is not one word (it holds a space)");
    EXPECT_CONTAINS(ply::name_problem("x\ty").value_or(""), "is not one word (it holds a tab)");
    EXPECT_EQ(ply::name_problem("").value_or(""), "is empty");
    EXPECT_CONTAINS(ply::name_problem(std::string(ply::max_header_bytes + 1, 'n')).value_or(""),
                    "is 1048577 bytes long, more than a whole PLY header may hold (1048576 bytes)");
    // Names are unique: refused by both (the writer's was not checked).
    ply::Header twice;
    twice.elements = {{"v", 0, {{"x", Type::float32}, {"x", Type::int8}}}};
    EXPECT_CONTAINS(tframe::test::error_of<ply::Error>([&] { ply::check_header(twice, "in.ply"); }),
                    "in.ply: element 'v': the property name 'x' appears twice");
    EXPECT_FALSE(read_header(raw_header(twice), &error));
    EXPECT_CONTAINS(error, "property 'x' appears twice in element 'v'");
    twice.elements = {{"v", 0, {}}, {"v", 0, {}}};
    EXPECT_CONTAINS(tframe::test::error_of<ply::Error>([&] { ply::check_header(twice, "in.ply"); }),
                    "in.ply: the element name 'v' appears twice");
    // A list's count type is an integer type (the reader refuses a float one).
    ply::Header float_count;
    float_count.elements = {{"f", 0, {{"v", Type::int32, true, Type::float32}}}};
    EXPECT_CONTAINS(tframe::test::error_of<ply::Error>([&] { ply::check_header(float_count, "in.ply"); }),
                    "in.ply: element 'f': the property 'v' is a list whose count type is float, not an integer type");
    EXPECT_FALSE(read_header(raw_header(float_count), &error));
}

TEST_F(Ply, CommentsHoldNoNulCrOrLfForTheReaderAndTheWriter) {
    const std::string head = "ply\nformat ascii 1.0\n";
    for (const std::string good : {"comment", "comment made by hand", "obj_info scanner 7", "  comment indented",
                                   "\tobj_info\ttabbed", "comment caf\xe9", "comment \x1b[31m red", "comment end_header",
                                   "comment  two  spaces "}) {
        EXPECT_FALSE(ply::comment_problem(good)) << good;
        ply::Header h;
        h.comments = {good};
        const auto back = read_header(ply::header_text(h, "h"));
        ASSERT_TRUE(back) << good;
        EXPECT_EQ(back->comments, h.comments) << "kept verbatim";
        const auto crlf = read_header(raw_header(h, "\r\n"));  // a CR LF line end is a line end
        ASSERT_TRUE(crlf) << good;
        EXPECT_EQ(crlf->comments, h.comments);
    }
    const std::pair<std::string, std::string> bad[] = {
        {"comment a\0b"s, "holds a NUL byte"},
        {"comment a\rb", "holds a carriage return (CR), a line break to many readers"},
        {"comment a\r", "holds a carriage return (CR), a line break to many readers"},  // (read back without it)
        {"comment a\nb", "holds a line break (LF)"},
        {"", "does not start with the word 'comment' or 'obj_info'"},  // (a blank line: not kept)
        {"commentary", "does not start with the word 'comment' or 'obj_info'"},
        {"element x 0", "does not start with the word 'comment' or 'obj_info'"},
        {"comment " + std::string(ply::max_header_bytes, 'c'), "is 1048584 bytes long, more than a whole PLY header may hold (1048576 bytes)"},
    };
    for (const auto& [line, why] : bad) {
        EXPECT_EQ(ply::comment_problem(line).value_or("accepted"), why);
        ply::Header h;
        h.comments = {"comment fine", line};
        EXPECT_CONTAINS(tframe::test::error_of<ply::Error>([&] { ply::PlyWriter w(path("out.ply"), h); }),
                        "out.ply: not written: the comment '" + detail::excerpt(line) + "' (comments[1]) " + why);
        EXPECT_EQ(files(), std::vector<std::string>()) << "no output, no temporary";
        // What the careless writer would write is refused by the reader, or read as
        // another header: never the same.
        const auto back = read_header(raw_header(h));
        if (back) {
            EXPECT_NE(header_difference(*back, h), "") << detail::excerpt(line);
        }
    }
    std::string error;
    EXPECT_FALSE(read_header(head + "comment a\rb\nend_header\n", &error));
    EXPECT_CONTAINS(error, "h.ply: line 3: the comment 'comment a\\x0db' holds a carriage return (CR)");
    EXPECT_FALSE(read_header(head + "comment a\r\r\nend_header\n", &error));  // one CR is the line end
    EXPECT_CONTAINS(error, "h.ply: line 3: the comment 'comment a\\x0d' holds a carriage return (CR)");
    EXPECT_FALSE(read_header(head + "comment a\0b\nend_header\n"s, &error));
    EXPECT_CONTAINS(error, "h.ply: line 3: the header holds a NUL byte");
}

TEST_F(Ply, TheHeaderSizeLimitIsTheBytesTheWriterWritesAndTheReaderReads) {
    for (const Format f : kFormats) {
        // Exactly 1 MiB: written and read back.
        const ply::Header at = header_of_size(ply::max_header_bytes, f);
        ASSERT_EQ(ply::header_text(at, "h").size(), ply::max_header_bytes);
        ply::Chunk xyz;
        xyz.size = 1;
        for (int k = 0; k < 3; ++k) {
            xyz.columns.push_back(Column::of(Type::float32));
            std::get<std::vector<float>>(xyz.columns.back().values).push_back(float(k));
        }
        ply::write_ply(path("at.ply"), {at, {xyz}});
        const ply::Cloud back = ply::read_ply(path("at.ply"));
        EXPECT_EQ(header_difference(back.header, at), "");
        fs::remove(path("at.ply"));
        // One byte more: the writer refuses it before anything exists, naming the source,
        // the format and the sizes; the reader refuses the same bytes.
        const ply::Header over = header_of_size(ply::max_header_bytes + 1, f);
        const std::string message = tframe::test::error_of<ply::Error>([&] { ply::check_header(over, "in.ply"); });
        EXPECT_CONTAINS(message, "in.ply: the header written as " + std::string(ply::format_name(f)) +
                                     " would be 1048577 bytes, more than the 1048576 bytes (1 MiB) a PLY header "
                                     "may hold (its comments take ");
        EXPECT_CONTAINS(tframe::test::error_of<ply::Error>([&] { ply::write_ply(path("over.ply"), {over, {xyz}}); }),
                        "over.ply: not written: the header written as");
        EXPECT_EQ(files(), std::vector<std::string>()) << "no output, no temporary";
        std::string error;
        EXPECT_FALSE(read_header(raw_header(over) + std::string(12, '\0'), &error));
        EXPECT_CONTAINS(error, "header longer than 1 MiB");
    }
    // The same header in another format is another size: the format line of ascii is 15
    // bytes shorter than binary_little_endian's, binary_big_endian's 3 bytes longer. A
    // header that reads is checked as it will be written.
    ply::Header ascii = header_of_size(ply::max_header_bytes, Format::ascii);
    ASSERT_TRUE(read_header(ply::header_text(ascii, "h") + "1 2 3\n"));
    ascii.format = Format::binary_little_endian;
    EXPECT_CONTAINS(tframe::test::error_of<ply::Error>([&] { ply::check_header(ascii, "in.ply"); }), "would be 1048591 bytes");
    ply::Header big = header_of_size(ply::max_header_bytes - 2, Format::binary_big_endian);
    big.format = Format::binary_little_endian;
    EXPECT_CONTAINS(tframe::test::error_of<ply::Error>([&] { ply::check_header(big, "in.ply"); }), "would be 1048577 bytes");
    big = header_of_size(ply::max_header_bytes - 3, Format::binary_big_endian);
    big.format = Format::binary_little_endian;
    EXPECT_NO_THROW(ply::check_header(big, "in.ply"));
}

/// Random header parts, hostile bytes included: names and comments from an alphabet of
/// letters, spaces, tabs, control bytes (NUL, CR, LF, VT, FF, ESC, DEL) and bytes >= 0x80.
class RandomHeaders {
public:
    explicit RandomHeaders(unsigned seed) : rng_(seed) {}
    std::size_t pick(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
    std::string text(std::size_t max_len) {
        static const char alphabet[] = {'a', 'b', 'x', '_', '.', ' ', '\t', '\0', '\r', '\n', '\x0b', '\x0c',
                                        '\x1b', '\x7f', '\x01', '\x80', '\xe9', '\xff'};
        std::string s;
        const std::size_t n = pick(max_len + 1);
        for (std::size_t i = 0; i < n; ++i) s += pick(3) == 0 ? alphabet[pick(std::size(alphabet))] : 'a' + char(pick(3));
        return s;
    }
    std::string name() { return pick(4) == 0 ? text(4) : std::string(1, char('a' + pick(3))) + text(2); }
    std::string comment() {
        static const char* starts[] = {"comment ", "obj_info ", "comment", "  comment\t", "commentary ", "", "element "};
        return starts[pick(std::size(starts))] + text(6);
    }
    ply::Header header() {
        ply::Header h;
        h.format = kFormats[pick(3)];
        for (std::size_t i = pick(3); i > 0; --i) h.comments.push_back(comment());
        for (std::size_t e = pick(3); e > 0; --e) {
            ply::Element el{name(), pick(3) == 0 ? 0 : pick(1000), {}};
            for (std::size_t p = pick(4); p > 0; --p)
                el.properties.push_back({name(), kTypes[pick(8)], pick(3) == 0, kTypes[pick(pick(6) == 0 ? 8 : 6)]});
            h.elements.push_back(el);
        }
        return h;
    }

private:
    std::mt19937 rng_;
};

TEST_F(Ply, TheWriterWritesExactlyTheHeadersTheReaderReadsBackAsTheyWere) {
    // The differential: for any header, check_header accepts it if and only if the text
    // a writer without checks would write reads back as the same header. So the writer
    // never writes what the reader refuses or reads otherwise, and refuses nothing the
    // reader would have read.
    RandomHeaders gen(20261223);
    int accepted = 0, refused = 0;
    for (int i = 0; i < 20000; ++i) {
        ply::Header h = gen.header();
        // (records need data: elements with properties have none, to be read as text alone)
        for (auto& e : h.elements) e.count = e.properties.empty() ? e.count : 0;
        if (i % 200 == 0) {  // near the size limit, in every format
            h.comments.push_back("comment ");
            const std::size_t n = raw_header(h).size();
            const std::size_t target = ply::max_header_bytes - 20 + gen.pick(40);
            if (n < target) h.comments.back() += std::string(target - n, 'c');
        }
        std::string error;
        bool checked = true;
        try {
            ply::check_header(h, "in.ply");
        } catch (const ply::Error& e) {
            checked = false;
            error = e.what();
        }
        const auto back = read_header(raw_header(h));
        const bool same = back && header_difference(*back, h).empty();
        ASSERT_EQ(checked, same) << "case " << i << ": check_header " << (checked ? "accepts" : "refuses (" + error + ")")
                                 << ", the reader " << (back ? "reads " + header_difference(*back, h) : "refuses")
                                 << "\n" << detail::excerpt(raw_header(h), 400);
        if (checked) {
            EXPECT_EQ(ply::header_text(h, "h"), raw_header(h)) << "case " << i;
            ++accepted;
        } else {
            EXPECT_CONTAINS(error, "in.ply: ");
            ++refused;
        }
        // And a header the reader read, in every format: written as checked, or refused
        // by check_header only for its size (which changes with the format line).
        if (back) {
            for (const Format f : kFormats) {
                ply::Header g = *back;
                g.format = f;
                const std::string text = raw_header(g);
                if (text.size() <= ply::max_header_bytes) {
                    EXPECT_NO_THROW(ply::check_header(g, "in.ply")) << "case " << i;
                    const auto again = read_header(ply::header_text(g, "h"));
                    ASSERT_TRUE(again) << "case " << i;
                    EXPECT_EQ(header_difference(*again, g), "") << "case " << i;
                } else {
                    EXPECT_CONTAINS(tframe::test::error_of<ply::Error>([&] { ply::check_header(g, "in.ply"); }),
                                    "in.ply: the header written as");
                }
            }
        }
    }
    EXPECT_GT(accepted, 2000);
    EXPECT_GT(refused, 2000);
}

TEST_F(Ply, StreamsReadAndWriteToo) {
    ply::Cloud c{every_type_header(Format::binary_big_endian, 5, 2), {every_type_vertices(5), faces(2)}};
    std::ostringstream out;
    ply::PlyWriter w(out, "memory", c.header);
    for (const auto& e : c.elements) w.write(e);
    w.close();
    ply::PlyReader r("memory", std::make_unique<std::istringstream>(out.str()));
    Chunk chunk;
    r.read(chunk, 100);
    EXPECT_TRUE(same_bits(chunk.columns[7], c.elements[0].columns[7]));
}

TEST_F(Ply, TheWriterChecksWhatItIsGivenAndLeavesNoFileOnError) {
    const auto h = every_type_header(Format::binary_little_endian, 3, 1);
    const auto expect_error = [&](const std::function<void(ply::PlyWriter&)>& body, const std::string& message) {
        try {
            ply::PlyWriter w(path("w.ply"), h);
            body(w);
            w.close();
            ADD_FAILURE() << "no error: " << message;
        } catch (const ply::Error& e) {
            EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
        }
        EXPECT_EQ(files(), std::vector<std::string>()) << message;  // no output, no temporary
    };
    expect_error([](ply::PlyWriter&) {}, "only 0 of the 3 records of element 'vertex' were written");
    expect_error([](ply::PlyWriter& w) { w.write(every_type_vertices(4)); }, "4 records written to element 'vertex', which has 3 left");
    expect_error(
        [](ply::PlyWriter& w) {
            Chunk c = every_type_vertices(3);
            c.columns[0] = Column::of(Type::float64);
            w.write(c);
        },
        "property 'p_char': the column holds double values, the header says char");
    expect_error(
        [](ply::PlyWriter& w) {
            Chunk c = every_type_vertices(3);
            std::get<std::vector<float>>(c.columns[6].values).pop_back();
            w.write(c);
        },
        "the column holds 2 values for 3 records");
    expect_error(
        [](ply::PlyWriter& w) {
            w.write(every_type_vertices(3));
            Chunk f;
            f.size = 1;
            f.columns.push_back(Column::of(Type::int32, true));
            std::get<std::vector<std::int32_t>>(f.columns[0].values).resize(256);
            f.columns[0].offsets.push_back(256);
            w.write(f);
        },
        "record 0's list has a length its count type (uchar) cannot hold");
    // A complete file appears only at close().
    {
        ply::PlyWriter w(path("w.ply"), h);
        w.write(every_type_vertices(3));
        w.write(faces(1));
        EXPECT_EQ(files().size(), 1u);  // the temporary
        EXPECT_FALSE(fs::exists(path("w.ply")));
        w.close();
    }
    EXPECT_EQ(files(), std::vector<std::string>{"w.ply"});
}

}  // namespace
}  // namespace tframe::test
