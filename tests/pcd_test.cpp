// The PCD reader and writer, and the format-neutral model they share with PLY: files
// PCL wrote (tests/data/pcd), every type in every DATA bit for bit, organized clouds
// with NaN points, padding and COUNT > 1 fields, PLY <-> PCD conversion, seeking, the
// header and data rules, and PCL reading what tframe writes (when pcl-tools is there).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/cloud.hpp"
#include "support/errors.hpp"
#include "tframe/cloud.hpp"
#include "tframe/pcd.hpp"
#include "tframe/ply.hpp"

namespace tframe::test {
namespace {

namespace fs = std::filesystem;
using cloud::Chunk;
using cloud::Cloud;
using cloud::Column;
using cloud::Header;
using cloud::Type;

constexpr Type kTypes[] = {Type::int8,   Type::uint8,  Type::int16,   Type::uint16,
                           Type::int32,  Type::uint32, Type::float32, Type::float64};
constexpr Type k64BitTypes[] = {Type::int64, Type::uint64};  // (PCD's I8 and U8; PLY has none)
const char* const kData[] = {"ascii", "binary", "binary_compressed"};

std::string data_file(const std::string& name) { return std::string(TFRAME_PCD_DATA_DIR) + "/" + name; }

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// A PCD header of one field per type (with_64_bit: int64 and uint64 too, which PLY
/// cannot hold), a float array (COUNT 3), padding fields, organized width x height.
Header every_type_header(const std::string& data, std::uint64_t width, std::uint64_t height, bool with_64_bit = false) {
    Header h;
    h.format = cloud::Format::pcd;
    h.encoding = data;
    h.comments = {"# .PCD v0.7 - Point Cloud Data file format", "# written by pcd_test"};
    cloud::Element e{"vertex", width * height, {}};
    for (Type t : kTypes) e.properties.push_back({std::string("p_") + cloud::type_alias(t), t, false, Type::uint8, 1});
    if (with_64_bit)
        for (Type t : k64BitTypes) e.properties.push_back({std::string("p_") + cloud::type_alias(t), t, false, Type::uint8, 2});
    e.properties.push_back({"_", Type::uint8, false, Type::uint8, 3});
    e.properties.push_back({"triple", Type::float32, false, Type::uint8, 3});
    e.properties.push_back({"_", Type::uint8, false, Type::uint8, 1});
    h.elements.push_back(e);
    h.width = width;
    h.height = height;
    h.viewpoint = {1.5, -2, 0.25, 0.5, 0.5, -0.5, 0.5};
    return h;
}

/// Values at the edges of every type; NaN with payloads in the float columns (ascii
/// cannot keep payloads: `finite_only`).
Chunk every_type_points(const Header& h, bool finite_only) {
    const auto& e = h.elements[0];
    Chunk c;
    c.size = std::size_t(e.count);
    for (const auto& p : e.properties) {
        Column col = Column::of(p.type);
        std::visit(
            [&](auto& v) {
                using V = typename std::decay_t<decltype(v)>::value_type;
                using L = std::numeric_limits<V>;
                const V edge[] = {L::lowest(), L::max(), V(0), V(1), L::min(), V(-1 * std::is_signed_v<V>)};
                for (std::size_t i = 0; i < c.size * p.count; ++i) v.push_back(i < std::size(edge) ? edge[i] : V(i % 100));
                if constexpr (std::is_floating_point_v<V>) {
                    if (v.size() > 6) v[6] = -V(0);
                    if (v.size() > 7) v[7] = L::denorm_min();
                    if (v.size() > 8) v[8] = V(0.1);
                    if (v.size() > 9) v[9] = finite_only ? V(1e-3) : std::bit_cast<V>(std::bit_cast<std::conditional_t<sizeof(V) == 4, std::uint32_t, std::uint64_t>>(L::quiet_NaN()) | 5);
                    if (v.size() > 10) v[10] = L::quiet_NaN();
                }
            },
            col.values);
        c.columns.push_back(std::move(col));
    }
    return c;
}

class Pcd : public ScratchDirTest {
protected:
    Pcd() : ScratchDirTest("tframe_pcd_") {}
    /// The error reading `bytes` as a whole PCD file gives, or "" if it reads.
    std::string read_error(const std::string& bytes) const {
        write("in.pcd", bytes);
        try {
            pcd::PcdReader r(path("in.pcd"));
            cloud::read_cloud(r);
        } catch (const pcd::Error& e) {
            return e.what();
        } catch (const std::exception& e) {
            return std::string("wrong exception type: ") + e.what();
        }
        return "";
    }
};

const std::string kXyzHeader =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";

// ---- files PCL wrote ----

TEST(PcdPcl, OrganizedCloudsReadTheSameInEveryDataPclWrites) {
    const Cloud bin = cloud::read_cloud(data_file("organized_binary.pcd"));
    const Cloud zip = cloud::read_cloud(data_file("organized_compressed.pcd"));
    const Cloud txt = cloud::read_cloud(data_file("organized_ascii.pcd"));
    for (const Cloud* c : {&bin, &zip, &txt}) {
        EXPECT_EQ(c->header.format, cloud::Format::pcd);
        EXPECT_EQ(c->header.width, 4u);
        EXPECT_EQ(c->header.height, 3u);
        EXPECT_EQ(c->header.viewpoint, (cloud::Viewpoint{0.5, -1, 2, 0.707107, 0, 0, 0.707107}));
        ASSERT_EQ(c->header.elements.size(), 1u);
        EXPECT_EQ(c->header.elements[0].name, "vertex");
        EXPECT_EQ(c->elements[0].size, 12u);
    }
    EXPECT_EQ(bin.header.encoding, "binary");
    EXPECT_EQ(zip.header.encoding, "binary_compressed");
    EXPECT_EQ(txt.header.encoding, "ascii");
    // binary keeps the padding; compressed and ascii drop it (as PCL writes them).
    const auto& e = bin.header.elements[0];
    ASSERT_EQ(e.properties.size(), 10u);
    EXPECT_EQ(e.properties[3].name, "_");
    EXPECT_EQ(e.properties[3].count, 4u);
    EXPECT_EQ(zip.header.elements[0].properties.size(), 9u);
    const auto desc = *e.find("desc");
    EXPECT_EQ(e.properties[desc].type, Type::int16);
    EXPECT_EQ(e.properties[desc].count, 3u);
    for (std::size_t p = 0, q = 0; p < e.properties.size(); ++p) {
        if (e.properties[p].name == "_") continue;
        EXPECT_TRUE(same_value_bits(bin.elements[0].columns[p], zip.elements[0].columns[q])) << e.properties[p].name;
        EXPECT_TRUE(same_value_bits(bin.elements[0].columns[p], txt.elements[0].columns[q])) << e.properties[p].name;
        ++q;
    }
    // Every third point is "no return": NaN in every float field.
    const auto x = bin.elements[0].columns[0].as<float>();
    for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(std::isnan(x[i]), i % 3 == 2) << i;
    const auto d = bin.elements[0].columns[desc].as<std::int16_t>();
    EXPECT_EQ(std::vector<std::int16_t>(d.begin() + 18, d.begin() + 21), (std::vector<std::int16_t>{-32768, 32767, 0}));
    // The padding bytes as PCL wrote them (it reads no padding from ascii: zeros).
    const auto pad = bin.elements[0].columns[3].as<std::uint8_t>();
    EXPECT_EQ(pad.size(), 48u);
    EXPECT_TRUE(std::all_of(pad.begin(), pad.end(), [](std::uint8_t b) { return b == 0; }));
}

TEST(PcdPcl, PackedColoursAreTheirBits) {
    const Cloud bin = cloud::read_cloud(data_file("xyzrgb_binary.pcd"));
    const Cloud zip = cloud::read_cloud(data_file("xyzrgb_compressed.pcd"));
    const Cloud txt = cloud::read_cloud(data_file("xyzrgb_ascii.pcd"));
    // (PCL read the source's rgb 4278190335 as a float; its ascii writer writes the bits, TYPE U.)
    EXPECT_EQ(bin.header.elements[0].properties[3].type, Type::float32);
    EXPECT_EQ(txt.header.elements[0].properties[3].type, Type::uint32);
    EXPECT_EQ(bin.elements[0].columns[3].as<float>()[0], 4278190335.0f);
    EXPECT_EQ(txt.elements[0].columns[3].as<std::uint32_t>()[0], std::bit_cast<std::uint32_t>(4278190335.0f));
    EXPECT_TRUE(same_value_bits(bin.elements[0].columns[3], zip.elements[0].columns[3]));
}

TEST(PcdPcl, SixtyFourBitFieldsReadTheSameInEveryDataPclWrites) {
    // int64_source.pcd's values, which PCL read (through a double: each one a double holds)
    const std::vector<std::uint64_t> stamps{1700000000123456768u, 0u, 9223372036854775808u};
    const std::vector<std::int64_t> ids{std::numeric_limits<std::int64_t>::min(), std::int64_t(1) << 62, -1,
                                        std::int64_t(1) << 53, 0, -(std::int64_t(1) << 52)};
    for (const char* name : {"int64_binary.pcd", "int64_compressed.pcd", "int64_ascii.pcd", "int64_source.pcd"}) {
        SCOPED_TRACE(name);
        const Cloud c = cloud::read_cloud(data_file(name));
        const auto& e = c.header.elements[0];
        ASSERT_EQ(e.properties.size(), 5u);
        EXPECT_EQ(e.properties[3].type, Type::uint64);
        EXPECT_EQ(e.properties[4].type, Type::int64);
        EXPECT_EQ(e.properties[4].count, 2u);
        const auto s = c.elements[0].columns[3].as<std::uint64_t>();
        const auto i = c.elements[0].columns[4].as<std::int64_t>();
        EXPECT_EQ(std::vector<std::uint64_t>(s.begin(), s.end()), stamps);
        EXPECT_EQ(std::vector<std::int64_t>(i.begin(), i.end()), ids);
    }
}

// ---- the model, bit for bit ----

TEST_F(Pcd, EveryTypeRoundTripsBitForBitInEveryData) {
    for (const char* data : kData) {
        SCOPED_TRACE(data);
        const bool ascii = std::string(data) == "ascii";
        const Header h = every_type_header(data, 7, 3, true);
        const Chunk c = every_type_points(h, ascii);
        cloud::write_cloud(path("out.pcd"), {h, {c}});
        const Cloud back = cloud::read_cloud(path("out.pcd"));
        EXPECT_EQ(back.header.width, 7u);
        EXPECT_EQ(back.header.height, 3u);
        EXPECT_EQ(back.header.viewpoint, h.viewpoint);
        EXPECT_EQ(back.header.comments, h.comments);
        ASSERT_EQ(back.header.elements[0].properties.size(), h.elements[0].properties.size());
        for (std::size_t p = 0; p < c.columns.size(); ++p) {
            const auto& want = h.elements[0].properties[p];
            const auto& got = back.header.elements[0].properties[p];
            EXPECT_EQ(got.name, want.name);
            EXPECT_EQ(got.type, want.type);
            EXPECT_EQ(got.count, want.count);
            if (ascii && (c.columns[p].type() == Type::float32 || c.columns[p].type() == Type::float64)) {
                // ascii: the same values (NaN stays NaN), not the same payloads.
                for (std::size_t i = 0; i < c.columns[p].value_count(); ++i) {
                    const double a = c.columns[p].get(i), b = back.elements[0].columns[p].get(i);
                    EXPECT_TRUE(a == b ? std::signbit(a) == std::signbit(b) : std::isnan(a) && std::isnan(b)) << p << " " << i;
                }
            } else {
                EXPECT_TRUE(same_value_bits(c.columns[p], back.elements[0].columns[p])) << want.name;
            }
        }
    }
}

TEST_F(Pcd, BinaryBytesAreKeptExactlyPaddingIncluded) {
    // PCL's file, read and written again: the same data bytes (PCL's page padding aside).
    const std::string in = data_file("organized_binary.pcd");
    cloud::write_cloud(path("again.pcd"), cloud::read_cloud(in));
    const std::string a = slurp(in), b = slurp(path("again.pcd"));
    const std::string marker = "DATA binary\n";
    const auto da = a.find(marker) + marker.size(), db = b.find(marker) + marker.size();
    const std::size_t bytes = 12 * (12 + 4 + 16 + 6 + 1);
    ASSERT_EQ(b.size(), db + bytes);
    EXPECT_EQ(a.substr(da, bytes), b.substr(db));
    EXPECT_EQ(a.find_first_not_of('\0', da + bytes), std::string::npos);
}

TEST_F(Pcd, AnyChunkSizeAndSeekReadTheSamePoints) {
    for (const char* data : {"binary", "binary_compressed"}) {
        SCOPED_TRACE(data);
        const Header h = every_type_header(data, 50, 2);
        const Chunk c = every_type_points(h, false);
        cloud::write_cloud(path("c.pcd"), {h, {c}});
        for (std::size_t chunk : {1u, 7u, 100u}) {
            const auto r = cloud::open(path("c.pcd"));
            Chunk part;
            std::size_t at = 0;
            while (r->current_element()) {
                r->read(part, chunk);
                for (std::size_t p = 0; p < c.columns.size(); ++p)
                    for (std::size_t i = 0; i < part.columns[p].value_count(); ++i)
                        ASSERT_EQ(std::bit_cast<std::uint64_t>(part.columns[p].get(i)),
                                  std::bit_cast<std::uint64_t>(c.columns[p].get(at * h.elements[0].properties[p].count + i)));
                at += part.size;
            }
            EXPECT_EQ(at, 100u);
        }
        const auto r = cloud::open(path("c.pcd"));
        for (std::uint64_t to : {60u, 3u, 99u, 100u}) {
            r->seek(0, to);
            EXPECT_EQ(r->remaining(), 100 - to);
            Chunk part;
            if (to == 100) {
                EXPECT_TRUE(r->done());
                continue;
            }
            r->read(part, 2);
            EXPECT_EQ(part.columns[0].get(0), c.columns[0].get(std::size_t(to)));
        }
        EXPECT_CONTAINS(tframe::test::error_of<pcd::Error>([&] { r->seek(0, 101); }), "the cloud has 100 points");
    }
    cloud::write_cloud(path("a.pcd"), {every_type_header("ascii", 2, 1), {every_type_points(every_type_header("ascii", 2, 1), true)}});
    EXPECT_CONTAINS(tframe::test::error_of<pcd::Error>([&] { cloud::open(path("a.pcd"))->seek(0, 1); }), "an ascii file has no point offsets");
}

// ---- PLY <-> PCD ----

TEST_F(Pcd, PlyAndPcdConvertBothWaysKeepingTheOrganizedLayoutAndEveryValue) {
    const Cloud pcl = cloud::read_cloud(data_file("organized_binary.pcd"));
    Cloud as_ply{cloud::convert(pcl.header, cloud::Format::ply, "", "organized_binary.pcd"), pcl.elements};
    cloud::write_cloud(path("o.ply"), as_ply);
    const ply::Cloud plain = ply::read_ply(path("o.ply"));  // PLY's own reader reads it
    const auto& pe = plain.header.elements[0];
    EXPECT_EQ(pe.properties[3].name, "_0");
    EXPECT_TRUE(pe.properties[3].is_list);
    EXPECT_TRUE(pe.properties[*pe.find("desc")].is_list);
    EXPECT_NE(std::find(plain.header.comments.begin(), plain.header.comments.end(), "obj_info pcd_organized 4 3"),
              plain.header.comments.end());
    const Cloud ply_back = cloud::read_cloud(path("o.ply"));
    EXPECT_EQ(ply_back.header.width, 4u);
    EXPECT_EQ(ply_back.header.height, 3u);
    EXPECT_EQ(ply_back.header.viewpoint, pcl.header.viewpoint);
    // The arrays come back as arrays ("obj_info pcd_count NAME K"), the padding as "_".
    const Header again = cloud::convert(ply_back.header, cloud::Format::pcd, "binary", "o.ply");
    cloud::write_cloud(path("o.pcd"), {again, ply_back.elements});
    const Cloud pcd_back = cloud::read_cloud(path("o.pcd"));
    ASSERT_EQ(pcd_back.header.elements[0].properties.size(), pcl.header.elements[0].properties.size());
    for (std::size_t p = 0; p < pcd_back.elements[0].columns.size(); ++p) {
        const auto& want = pcl.header.elements[0].properties[p];
        const auto& got = pcd_back.header.elements[0].properties[p];
        EXPECT_EQ(got.name, want.name);
        EXPECT_EQ(got.count, want.count);
        EXPECT_TRUE(same_value_bits(pcl.elements[0].columns[p], pcd_back.elements[0].columns[p])) << want.name;
    }
    EXPECT_EQ(pcd_back.header.width, 4u);
    EXPECT_EQ(pcd_back.header.height, 3u);
    EXPECT_EQ(pcd_back.header.viewpoint, pcl.header.viewpoint);
    // Through the neutral model alone (a PCD array kept as count), PCD -> PLY -> PCD.
    for (const char* data : kData) {
        SCOPED_TRACE(data);
        const Header h = every_type_header(data, 5, 2);
        const Chunk c = every_type_points(h, true);
        Cloud ply{cloud::convert(h, cloud::Format::ply, "binary_big_endian", "mem"), {c}};
        cloud::write_cloud(path("e.ply"), ply);
        Cloud back = cloud::read_cloud(path("e.ply"));
        EXPECT_EQ(back.header.width, 5u);
        EXPECT_EQ(back.header.height, 2u);
        EXPECT_EQ(back.header.viewpoint, h.viewpoint);
        for (std::size_t p = 0; p < c.columns.size(); ++p)
            EXPECT_TRUE(same_value_bits(c.columns[p], back.elements[0].columns[p])) << p;
    }
}

TEST_F(Pcd, PlyBecomesPcdWithItsVerticesAlone) {
    ply::Header h;
    h.format = ply::Format::ascii;
    h.comments = {"comment from a scanner"};
    h.elements = {{"vertex", 2, {{"x", Type::float32}, {"y", Type::float32}, {"z", Type::float32}}},
                  {"face", 0, {{"vertex_indices", Type::int32, true, Type::uint8}}}};
    Chunk v;
    v.size = 2;
    for (float base : {1.f, 2.f, 3.f}) {
        Column c = Column::of(Type::float32);
        std::get<std::vector<float>>(c.values) = {base, -base};
        v.columns.push_back(c);
    }
    ply::write_ply(path("m.ply"), {h, {v, Chunk{0, {Column::of(Type::int32, true)}}}});
    const Cloud in = cloud::read_cloud(path("m.ply"));
    const Header out = cloud::convert(in.header, cloud::Format::pcd, "", "m.ply");
    EXPECT_EQ(out.encoding, "binary");
    EXPECT_EQ(out.comments, (std::vector<std::string>{"# .PCD v0.7 - Point Cloud Data file format", "# from a scanner"}));
    EXPECT_EQ(out.width, 2u);
    EXPECT_EQ(out.height, 1u);
    cloud::write_cloud(path("m.pcd"), {out, {in.elements[0]}});
    const Cloud back = cloud::read_cloud(path("m.pcd"));
    EXPECT_TRUE(same_value_bits(back.elements[0].columns[2], v.columns[2]));
    h.elements[1].count = 1;
    Chunk face{1, {Column::of(Type::int32, true)}};
    face.columns[0].offsets = {0, 0};
    ply::write_ply(path("f.ply"), {h, {v, face}});
    auto withface = cloud::open(path("f.ply"))->header();
    EXPECT_CONTAINS(tframe::test::error_of<cloud::Error>([&] { cloud::convert(withface, cloud::Format::pcd, "", "f.ply"); }),
                    "f.ply: cannot be written as PCD: element 'face' holds 1 records");
}

// ---- the rules: header ----

TEST_F(Pcd, HeaderRules) {
    EXPECT_EQ(read_error(kXyzHeader + "DATA ascii\n1 2 3\n4 5 6\n"), "");
    EXPECT_CONTAINS(read_error(""), "in.pcd: line 1: expected a PCD header (empty file)");
    EXPECT_CONTAINS(read_error("VERSION 0.7\nFIELDS x\nSIZE 4\nTYPE F\nWIDTH 1\nPOINTS 1\n"), "expected 'DATA");
    EXPECT_CONTAINS(read_error("VERSION 0.8\n"), "line 1: unsupported PCD version '0.8'");
    EXPECT_CONTAINS(read_error("FIELDS x x\n"), "line 1: the field 'x' appears twice");
    EXPECT_CONTAINS(read_error("FIELDS x\nSIZE 4 4\n"), "line 2: 'SIZE' gives 2 values for the 1 fields");
    EXPECT_CONTAINS(read_error("SIZE 4\n"), "'SIZE' before 'FIELDS'");
    EXPECT_EQ(read_error("FIELDS s\nSIZE 8\nTYPE U\nCOUNT 1\nWIDTH 2\nDATA ascii\n18446744073709551615\n0\n"), "");
    EXPECT_CONTAINS(read_error("FIELDS s\nSIZE 8\nTYPE U\nWIDTH 1\nDATA ascii\n18446744073709551616\n"),
                    "expected an integer in the range of U8, found '18446744073709551616' (point 0, field 's')");
    EXPECT_CONTAINS(read_error("FIELDS s\nSIZE 8\nTYPE U\nWIDTH 1\nDATA ascii\n-1\n"), "in the range of U8, found '-1'");
    EXPECT_CONTAINS(read_error("FIELDS s\nSIZE 8\nTYPE I\nWIDTH 1\nDATA ascii\n9223372036854775808\n"),
                    "in the range of I8, found '9223372036854775808'");
    EXPECT_CONTAINS(read_error("FIELDS x\nSIZE 16\nTYPE I\nWIDTH 1\nDATA ascii\n1\n"),
                    "field 'x': TYPE 'I' with SIZE 16 is not a type (I1 I2 I4 I8 U1 U2 U4 U8 F4 F8)");
    EXPECT_CONTAINS(read_error("FIELDS x\nSIZE 3\nTYPE F\nWIDTH 1\nDATA ascii\n1\n"), "field 'x': TYPE 'F' with SIZE 3 is not a type");
    EXPECT_CONTAINS(read_error("FIELDS x\nSIZE 4\nTYPE F\nCOUNT 0\nWIDTH 1\nDATA ascii\n1\n"), "field 'x': COUNT '0'");
    EXPECT_CONTAINS(read_error("FIELDS x\nSIZE 4\nTYPE F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n"),
                    "POINTS 3 is not WIDTH x HEIGHT = 2 x 2");
    EXPECT_CONTAINS(read_error("FIELDS x\nSIZE 4\nTYPE F\nWIDTH 4294967296\nHEIGHT 4294967296\nDATA binary\n"),
                    "WIDTH x HEIGHT overflows");
    EXPECT_CONTAINS(read_error("FIELDS x\nSIZE 4\nTYPE F\nWIDTH 1\nHEIGHT 0\nDATA binary\n"), "HEIGHT 0");
    EXPECT_CONTAINS(read_error("FIELDS x\nSIZE 4\nTYPE F\nWIDTH 1\nVIEWPOINT 0 0 0 1 0 0 inf\nDATA ascii\n1\n"),
                    "VIEWPOINT value 7 'inf' is not a finite number");
    EXPECT_CONTAINS(read_error("FIELDS x\nSIZE 4\nTYPE F\nWIDTH 1\nDATA lzf\n"), "unknown DATA 'lzf'");
    EXPECT_CONTAINS(read_error("FIELDS x\nSIZE 4\nTYPE F\nWIDTH 1\nWIDTH 1\n"), "line 5: a second 'WIDTH' line");
    EXPECT_CONTAINS(read_error("FIELDS x\nBOGUS 1\n"), "line 2: unknown header keyword 'BOGUS'");
    EXPECT_CONTAINS(read_error("# only a comment\n"), "expected 'DATA");
    EXPECT_CONTAINS(read_error("FIELDS x\x01y\n"), "holds a control byte");
    EXPECT_CONTAINS(read_error("FIELDS x\nSIZE 4\nTYPE F\nWIDTH 1000000\nDATA binary\n1234"),
                    "the header declares 1000000 points of at least 4 bytes each, but only 4 bytes follow");
    EXPECT_CONTAINS(read_error(std::string(2 << 20, '#')), "header longer than 1 MiB");
}

TEST_F(Pcd, TheVersion06HeaderReads) {
    // No VIEWPOINT, COLUMNS for FIELDS, no COUNT, WIDTH and HEIGHT from POINTS.
    write("old.pcd", "# .PCD v.6 - Point Cloud Data file format\nVERSION .6\nCOLUMNS x y z i\nSIZE 4 4 4 2\n"
                     "TYPE F F F U\nPOINTS 2\nDATA ascii\n1 2 3 7\n4 5 6 65535\n");
    const Cloud c = cloud::read_cloud(path("old.pcd"));
    EXPECT_EQ(c.header.width, 2u);
    EXPECT_EQ(c.header.height, 1u);
    EXPECT_EQ(c.header.viewpoint, cloud::kIdentityViewpoint);
    EXPECT_EQ(c.elements[0].columns[3].as<std::uint16_t>()[1], 65535);
}

// ---- the rules: data ----

TEST_F(Pcd, AsciiHasOnePointPerLine) {
    EXPECT_EQ(read_error(kXyzHeader + "DATA ascii\n\n1 2 3\n\n  4 5 6  \n\n"), "");
    EXPECT_CONTAINS(read_error(kXyzHeader + "DATA ascii\n1 2\n3 4 5 6\n"),
                    "in.pcd: line 12: the line ends where point 0, field 'z' was expected");
    EXPECT_CONTAINS(read_error(kXyzHeader + "DATA ascii\n1 2 3 4\n4 5 6\n"), "line 12: the line holds more than the 3 values of point 0");
    EXPECT_CONTAINS(read_error(kXyzHeader + "DATA ascii\n1 2 3\n4 5 x\n"),
                    "line 13: expected a number (F4), found 'x' (point 1, field 'z')");
    EXPECT_CONTAINS(read_error(kXyzHeader + "DATA ascii\n1 2 3\n4 5 1e39\n"), "out of range; point 1, field 'z'");
    EXPECT_CONTAINS(read_error(kXyzHeader + "DATA ascii\n1 2 3\n\n\n\n\n\n\n"), "the file ends where point 1 was expected");
    EXPECT_CONTAINS(read_error(kXyzHeader + "DATA ascii\n1 2 3\n4 5 6\n7 8 9\n"), "data after the last point: '7 8 9'");
    EXPECT_CONTAINS(read_error("FIELDS a\nSIZE 1\nTYPE U\nCOUNT 2\nWIDTH 1\nDATA ascii\n1 256\n"),
                    "expected an integer in the range of U1, found '256' (point 0, field 'a' (value 2 of 2))");
    EXPECT_CONTAINS(read_error(kXyzHeader + "DATA ascii\n" + std::string(3 << 20, '1')), "a line longer than 1 MiB");
}

TEST_F(Pcd, BinaryIsExactlyItsPointsThenNulPadding) {
    std::string pts(24, '\0');
    EXPECT_EQ(read_error(kXyzHeader + "DATA binary\n" + pts), "");
    EXPECT_EQ(read_error(kXyzHeader + "DATA binary\n" + pts + std::string(4000, '\0')), "");
    EXPECT_CONTAINS(read_error(kXyzHeader + "DATA binary\n" + pts.substr(0, 20)),
                    "the header declares 2 points of at least 12 bytes each, but only 20 bytes follow");
    const std::string at = std::to_string(kXyzHeader.size() + 12 + 24 + 3);
    EXPECT_CONTAINS(read_error(kXyzHeader + "DATA binary\n" + pts + std::string(3, '\0') + "x"),
                    "byte offset " + at + ": 1 bytes follow the last point");
}

TEST_F(Pcd, CompressedDataIsCheckedBeforeItIsDecompressed) {
    const auto sizes = [](std::uint32_t compressed, std::uint32_t raw) {
        std::string s(8, '\0');
        std::memcpy(s.data(), &compressed, 4);
        std::memcpy(s.data() + 4, &raw, 4);
        return s;
    };
    const std::string h = kXyzHeader + "DATA binary_compressed\n";
    EXPECT_CONTAINS(read_error(h + "\x01"), "the file ends inside the sizes of the compressed data");
    EXPECT_CONTAINS(read_error(h + sizes(2, 25) + "ab"), "the compressed data says it holds 25 bytes, but 2 points of 12 bytes take 24");
    EXPECT_CONTAINS(read_error(h + sizes(100, 24) + "ab"), "claims 100 bytes, but only 2 follow");
    EXPECT_CONTAINS(read_error("FIELDS x\nSIZE 4\nTYPE F\nWIDTH 100000\nDATA binary_compressed\n" + sizes(2, 400000) + "ab"),
                    "expand to 400000, more than LZF can");
    EXPECT_CONTAINS(read_error(h + sizes(3, 24) + "\xff\xff\xff"), "the LZF data is corrupt");
    // A real block, and NUL padding after it as PCL writes.
    cloud::write_cloud(path("z.pcd"), {every_type_header("binary_compressed", 3, 1),
                                       {every_type_points(every_type_header("binary_compressed", 3, 1), false)}});
    const std::string good = slurp(path("z.pcd"));
    EXPECT_EQ(read_error(good + std::string(100, '\0')), "");
    EXPECT_CONTAINS(read_error(good + "!"), "1 bytes follow the last point");
    EXPECT_CONTAINS(read_error(good.substr(0, good.size() - 1)), "only");
}

TEST_F(Pcd, TheWriterRefusesWhatTheReaderWouldBeforeTheFileExists) {
    Header h = every_type_header("binary", 2, 1);
    const Chunk c = every_type_points(h, false);
    const auto refused = [&](const Header& bad) {
        const std::string e = tframe::test::error_of<cloud::Error>([&] { cloud::write_cloud(path("w.pcd"), {bad, {c}}); });
        EXPECT_FALSE(fs::exists(path("w.pcd")));
        EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0);
        return e;
    };
    Header bad = h;
    bad.width = 3;
    EXPECT_CONTAINS(refused(bad), "w.pcd: not written: WIDTH 3 x HEIGHT 1 is not the 2 points");
    bad = h;
    bad.comments = {"no hash"};
    EXPECT_CONTAINS(refused(bad), "the comment 'no hash' (comments[0]) does not start with '#'");
    bad = h;
    bad.elements[0].properties[0].name = "p_float32";
    EXPECT_CONTAINS(refused(bad), "the field 'p_float32' appears twice");
    bad = h;
    bad.elements[0].properties[0].name = "two words";
    EXPECT_CONTAINS(refused(bad), "is not a name");
    bad = h;
    bad.encoding = "binary_little_endian";
    EXPECT_CONTAINS(refused(bad), "'binary_little_endian' is not a PCD encoding");
    bad = h;
    bad.viewpoint[0] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_CONTAINS(refused(bad), "the VIEWPOINT is not finite");
    // Incomplete: the file never appears.
    {
        pcd::PcdWriter w(path("w.pcd"), h);
        EXPECT_CONTAINS(tframe::test::error_of<cloud::Error>([&] { w.close(); }), "only 0 of the 2 points were written");
    }
    EXPECT_FALSE(fs::exists(path("w.pcd")));
}

TEST_F(Pcd, OnlyRegularFilesAreRead) {
    EXPECT_CONTAINS(tframe::test::error_of<cloud::Error>([&] { cloud::open(dir.string()); }), "is a directory");
    ASSERT_EQ(::mkfifo(path("fifo.pcd").c_str(), 0600), 0);
    EXPECT_CONTAINS(tframe::test::error_of<cloud::Error>([&] { cloud::open(path("fifo.pcd")); }), "is not a regular file");
    EXPECT_CONTAINS(tframe::test::error_of<cloud::Error>([&] { cloud::open(path("none.pcd")); }), "cannot open for reading");
}

// ---- the commands: either format in, the output's extension's out ----

std::string tool(const std::string& args) { return std::string(TFRAME_CLI) + " " + args + " 2>&1"; }

TEST_F(Pcd, TransformKeepsAnOrganizedCloudOrganizedItsNanPointsInPlaceAndMovesTheViewpoint) {
    for (const char* in : {"organized_binary.pcd", "organized_compressed.pcd", "organized_ascii.pcd"}) {
        SCOPED_TRACE(in);
        const auto r = run_command_line(tool("transform " + data_file(in) + " " + path("out.pcd") +
                                             " --pos 1,2,3 --quat-wxyz 0,0,0,1 --quiet"));  // a half turn about z
        ASSERT_EQ(r.code, 0) << r.output;
        const Cloud a = cloud::read_cloud(data_file(in));
        const Cloud b = cloud::read_cloud(path("out.pcd"));
        EXPECT_EQ(b.header.encoding, a.header.encoding == "ascii" ? "binary" : a.header.encoding);
        EXPECT_EQ(b.header.width, 4u);
        EXPECT_EQ(b.header.height, 3u);
        const auto& e = a.header.elements[0];
        const auto col = [&](const Cloud& c, const char* name) { return c.elements[0].columns[*e.find(name)].as<float>(); };
        for (std::size_t i = 0; i < 12; ++i) {
            if (i % 3 == 2) {
                EXPECT_TRUE(std::isnan(col(b, "x")[i]) && std::isnan(col(b, "y")[i]) && std::isnan(col(b, "z")[i])) << i;
                EXPECT_TRUE(std::isnan(col(b, "normal_x")[i])) << i;
                continue;
            }
            EXPECT_FLOAT_EQ(col(b, "x")[i], 1 - col(a, "x")[i]);
            EXPECT_FLOAT_EQ(col(b, "y")[i], 2 - col(a, "y")[i]);
            EXPECT_FLOAT_EQ(col(b, "z")[i], 3 + col(a, "z")[i]);
            EXPECT_FLOAT_EQ(col(b, "normal_x")[i] + 1.0f, 1.0f - col(a, "normal_x")[i]);
            EXPECT_FLOAT_EQ(col(b, "normal_z")[i], col(a, "normal_z")[i]);
        }
        for (const char* untouched : {"curvature", "desc", "label"})
            EXPECT_TRUE(same_value_bits(a.elements[0].columns[*e.find(untouched)], b.elements[0].columns[*e.find(untouched)]))
                << untouched;
        // VIEWPOINT 0.5 -1 2, q = (0.707107, 0, 0, 0.707107): through the half turn and the shift.
        const auto& v = b.header.viewpoint;
        EXPECT_NEAR(v[0], 0.5, 1e-12);
        EXPECT_NEAR(v[1], 3, 1e-12);
        EXPECT_NEAR(v[2], 5, 1e-12);
        EXPECT_NEAR(std::abs(v[3]), std::sqrt(0.5), 1e-12);  // (the quaternion, normalized first)
        EXPECT_NEAR(std::abs(v[6]), std::sqrt(0.5), 1e-12);
        EXPECT_LT(v[3] * v[6], 0);
    }
}

TEST_F(Pcd, TransformConvertsPlyToPcdAndBackByExtension) {
    const std::string bunny = std::string(TFRAME_EXAMPLES_DIR) + "/bunny.ply";
    auto r = run_command_line(tool("transform " + bunny + " " + path("b.ply") + " --pos 1,2,3 --quiet"));
    ASSERT_EQ(r.code, 0) << r.output;
    // the bunny has faces: a PCD holds the vertices alone
    r = run_command_line(tool("transform " + bunny + " " + path("b.pcd") + " --pos 1,2,3 --quiet"));
    EXPECT_EQ(r.code, 1);
    EXPECT_CONTAINS(r.output, "bunny.ply: cannot be written as PCD: element 'face' holds 3674 records");
    EXPECT_FALSE(fs::exists(path("b.pcd")));
    // vertices alone: PLY -> PCD (ascii) -> PLY gives the PLY's transform
    Cloud vertices = cloud::read_cloud(path("b.ply"));
    vertices.header.elements.resize(1);
    vertices.elements.resize(1);
    cloud::write_cloud(path("v.ply"), vertices);
    r = run_command_line(tool("transform " + path("v.ply") + " " + path("v.PCD") + " --ascii --quiet"));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(slurp(path("v.PCD")).substr(0, 42), "# .PCD v0.7 - Point Cloud Data file format");
    r = run_command_line(tool("transform " + path("v.PCD") + " " + path("back.ply") + " --quiet"));
    ASSERT_EQ(r.code, 0) << r.output;
    const Cloud back = cloud::read_cloud(path("back.ply"));
    EXPECT_EQ(back.header.format, cloud::Format::ply);
    for (std::size_t p = 0; p < 3; ++p) EXPECT_TRUE(same_value_bits(back.elements[0].columns[p], vertices.elements[0].columns[p]));
    r = run_command_line(tool("info " + path("v.PCD")));
    EXPECT_CONTAINS(r.output, "v.PCD: PCD ascii, 1839 point(s), unorganized");
    r = run_command_line(tool("info " + data_file("organized_compressed.pcd")));
    EXPECT_CONTAINS(r.output, "PCD binary_compressed, 12 point(s), organized: 4 x 3");
    EXPECT_CONTAINS(r.output, "    short desc[3]");
    EXPECT_CONTAINS(r.output, "4 vertices with NaN coordinates (missing points)");
}

TEST_F(Pcd, SixtyFourBitFieldsPassThroughAreRefusedByPlyAndAreNoCoordinates) {
    // PCD to PCD: the 64-bit columns byte for byte, every value (also beyond 2^53)
    auto r = run_command_line(tool("transform " + data_file("int64_binary.pcd") + " " + path("o.pcd") +
                                   " --pos 1,2,3 --quiet"));
    ASSERT_EQ(r.code, 0) << r.output;
    const Cloud in = cloud::read_cloud(data_file("int64_binary.pcd")), out = cloud::read_cloud(path("o.pcd"));
    EXPECT_TRUE(same_value_bits(in.elements[0].columns[3], out.elements[0].columns[3]));
    EXPECT_TRUE(same_value_bits(in.elements[0].columns[4], out.elements[0].columns[4]));
    Header h = in.header;
    Chunk c = in.elements[0];
    c.columns[3].as<std::uint64_t>()[0] = std::numeric_limits<std::uint64_t>::max();
    c.columns[3].as<std::uint64_t>()[1] = (std::uint64_t(1) << 53) + 1;  // (no double holds it)
    for (const char* data : kData) {
        h.encoding = data;
        cloud::write_cloud(path("w.pcd"), {h, {c}});
        EXPECT_TRUE(same_value_bits(cloud::read_cloud(path("w.pcd")).elements[0].columns[3], c.columns[3])) << data;
    }
    // to PLY: an error naming the field, before the output exists
    try {
        cloud::convert(in.header, cloud::Format::ply, "", "int64_binary.pcd");
        ADD_FAILURE() << "converted";
    } catch (const cloud::Error& e) {
        EXPECT_CONTAINS(e.what(), "int64_binary.pcd: cannot be written as PLY: the field 'stamp' is uint64 (TYPE U SIZE 8), "
                                  "which PLY has no type for (its integers are 8 to 32 bits); write PCD");
    }
    r = run_command_line(tool("transform " + data_file("int64_binary.pcd") + " " + path("o.ply") + " --quiet"));
    EXPECT_EQ(r.code, 1);
    EXPECT_CONTAINS(r.output, "the field 'stamp' is uint64 (TYPE U SIZE 8), which PLY has no type for");
    EXPECT_FALSE(fs::exists(path("o.ply")));
    ply::Header p;
    p.elements.push_back({"vertex", 0, {{"t", Type::int64, false, Type::uint8, 1}}});
    try {
        ply::check_header(p, "mem");
        ADD_FAILURE() << "accepted";
    } catch (const ply::Error& e) {
        EXPECT_CONTAINS(e.what(), "mem: element 'vertex': the property 't' is int64, which PLY has no type for");
    }
    // a coordinate must not be one (a double cannot hold its values)
    write("i.pcd", "FIELDS x y z\nSIZE 8 4 4\nTYPE I F F\nWIDTH 1\nDATA ascii\n1 2 3\n");
    r = run_command_line(tool("transform " + path("i.pcd") + " " + path("o2.pcd") + " --quiet"));
    EXPECT_NE(r.code, 0);
    EXPECT_CONTAINS(r.output, "the vertex property 'x' is int64; a coordinate must be float, double or an integer of at most 32 bits");
    EXPECT_FALSE(fs::exists(path("o2.pcd")));
}

// ---- PCL reads what tframe writes ----

TEST_F(Pcd, PclReadsWhatTframeWrites) {
#ifndef TFRAME_PCL_CONVERT
    GTEST_SKIP() << "pcl_convert_pcd_ascii_binary (pcl-tools) was not found at configure time";
#else
    for (const char* data : kData) {
        SCOPED_TRACE(data);
        const bool ascii = std::string(data) == "ascii";
        // (64-bit fields from binary files: PCL reads ascii integers through a double)
        Header h = every_type_header(data, 4, 3, !ascii);
        // (PCL drops padding in ascii and compressed output: none here)
        auto& props = h.elements[0].properties;
        props.erase(std::remove_if(props.begin(), props.end(), [](const auto& p) { return p.name == "_"; }), props.end());
        const Chunk c = every_type_points(h, true);
        cloud::write_cloud(path("t.pcd"), {h, {c}});
        const auto run = run_command_line(std::string(TFRAME_PCL_CONVERT) + " " + path("t.pcd") + " " + path("p.pcd") +
                                          " 1 2>&1");
        ASSERT_EQ(run.code, 0) << run.output;
        const Cloud back = cloud::read_cloud(path("p.pcd"));
        EXPECT_EQ(back.header.width, 4u);
        EXPECT_EQ(back.header.height, 3u);
        for (std::size_t p = 0; p < c.columns.size(); ++p) {
            if (ascii) {
                for (std::size_t i = 0; i < c.columns[p].value_count(); ++i) {
                    const double a = c.columns[p].get(i), b = back.elements[0].columns[p].get(i);
                    // PCL reads ascii floats with strtod into float: the same value for the
                    // shortest round-trip text tframe writes (denormals and NaN aside).
                    EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b)) ||
                                (std::fpclassify(a) == FP_SUBNORMAL))
                        << props[p].name << " " << i << " " << a << " " << b;
                }
            } else {
                EXPECT_TRUE(same_value_bits(c.columns[p], back.elements[0].columns[p])) << props[p].name;
            }
        }
    }
#endif
}

}  // namespace
}  // namespace tframe::test
