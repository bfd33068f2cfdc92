// Portable serialization: every scalar type, the checked wrappers and every batch,
// through cereal's portable binary archive (little and big endian) and JSON, bit-exact;
// malformed archives are errors, never crashes or unjustified allocations.
#include <gtest/gtest.h>

#include <cereal/archives/json.hpp>
#include <cereal/archives/portable_binary.hpp>

#include <algorithm>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>

#include "support/random.hpp"
#include "tframe/serialize.hpp"

namespace tframe::test {
namespace {

enum class Kind { little, big, json };

template <class X>
std::string save_to(const X& x, Kind kind) {
    std::ostringstream os;
    if (kind == Kind::json) {
        cereal::JSONOutputArchive ar(os);
        ar(cereal::make_nvp("x", x));
    } else {
        cereal::PortableBinaryOutputArchive ar(
            os, kind == Kind::big ? cereal::PortableBinaryOutputArchive::Options::BigEndian()
                                  : cereal::PortableBinaryOutputArchive::Options::LittleEndian());
        ar(x);
    }
    return os.str();
}

template <class X>
void load_from(const std::string& bytes, X& x, Kind kind) {
    std::istringstream is(bytes);
    if (kind == Kind::json) {
        cereal::JSONInputArchive ar(is);
        ar(cereal::make_nvp("x", x));
    } else {
        cereal::PortableBinaryInputArchive ar(is);
        ar(x);
    }
}

/// Bit-exact equality of the stored components.
template <class T>
bool same_bits(const T* a, const T* b, std::size_t n) {
    return n == 0 || std::memcmp(a, b, n * sizeof(T)) == 0;
}
template <class T>
bool same(const Frame<T>& a, const Frame<T>& b) {
    return same_bits(a.pos().data(), b.pos().data(), 3) && same_bits(a.rot().coeffs().data(), b.rot().coeffs().data(), 4);
}
template <class T>
bool same(const MovingFrame<T>& a, const MovingFrame<T>& b) {
    return same(a.frame(), b.frame()) && same_bits(a.vel().data(), b.vel().data(), 3) &&
           same_bits(a.acc().data(), b.acc().data(), 3) && same_bits(a.rot_dt().coeffs().data(), b.rot_dt().coeffs().data(), 4) &&
           same_bits(a.rot_dtdt().coeffs().data(), b.rot_dtdt().coeffs().data(), 4);
}
template <class T>
bool same(const MovingPoint<T>& a, const MovingPoint<T>& b) {
    return same_bits(a.pos.data(), b.pos.data(), 3) && same_bits(a.vel.data(), b.vel.data(), 3) &&
           same_bits(a.acc.data(), b.acc.data(), 3);
}
template <class T, std::size_t K>
bool same(const Soa<T, K>& a, const Soa<T, K>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < K; ++k)
        if (!same_bits(a.component(k), b.component(k), a.size())) return false;
    return true;
}

template <class T>
class Serialize : public ::testing::Test {
protected:
    RandomFrames<T> rnd;
    template <class X>
    void round_trip(const X& x, X fresh, const char* what) {
        for (Kind kind : {Kind::little, Kind::big, Kind::json}) {
            X y = fresh;
            load_from(save_to(x, kind), y, kind);
            EXPECT_TRUE(same(x, y)) << what << ", archive " << int(kind);
        }
    }
};
using FloatAndDouble = ::testing::Types<float, double>;
TYPED_TEST_SUITE(Serialize, FloatAndDouble);

TYPED_TEST(Serialize, ScalarTypesRoundTripBitExact) {
    using T = TypeParam;
    for (int i = 0; i < 20; ++i) {
        this->round_trip(this->rnd.frame(), Frame<T>(), "Frame");
        this->round_trip(this->rnd.moving_frame(20, 10), MovingFrame<T>(), "MovingFrame");
        this->round_trip(this->rnd.moving_point(), MovingPoint<T>(), "MovingPoint");
    }
    // Extremes survive too.
    const T tiny = std::numeric_limits<T>::denorm_min(), big = std::numeric_limits<T>::max();
    this->round_trip(MovingPoint<T>(Vec3<T>(tiny, -big, T(-0.0))), MovingPoint<T>(), "extremes");
}

TYPED_TEST(Serialize, BatchesRoundTripAsBlocks) {
    using T = TypeParam;
    Points<T> p(1003);
    MovingPoints<T> mp(1003);
    FrameBatch<T> fb(1003);
    MovingFrameBatch<T> mfb(1003);
    for (std::size_t i = 0; i < 1003; ++i) {
        p.set(i, this->rnd.vec(3));
        mp.set(i, this->rnd.moving_point());
        fb.set(i, this->rnd.frame());
        mfb.set(i, this->rnd.moving_frame());
    }
    this->round_trip(p, Points<T>(), "Points");
    this->round_trip(mp, MovingPoints<T>(), "MovingPoints");
    this->round_trip(fb, FrameBatch<T>(), "FrameBatch");
    this->round_trip(mfb, MovingFrameBatch<T>(7), "MovingFrameBatch");
    this->round_trip(Points<T>(0), Points<T>(5), "empty");
    // A block, not per element: the binary archive is the raw arrays plus a small header.
    EXPECT_LE(save_to(mfb, Kind::little).size(), 21 * 1003 * sizeof(T) + 32);
}

TYPED_TEST(Serialize, CheckedWrappersKeepTheirNames) {
    using T = TypeParam;
    const Named f(this->rnd.moving_frame(), "tool", "flange");
    for (Kind kind : {Kind::little, Kind::big, Kind::json}) {
        Named<MovingFrame<T>> g(MovingFrame<T>(), "x", "y");
        load_from(save_to(f, kind), g, kind);
        EXPECT_EQ(g.child(), "tool");
        EXPECT_EQ(g.parent(), "flange");
        EXPECT_TRUE(same(g.value(), f.value()));
        Named<Points<T>> pts(Points<T>(3), "lidar"), back(Points<T>(), "none");
        load_from(save_to(pts, kind), back, kind);
        EXPECT_EQ(back.frame(), "lidar");
        EXPECT_EQ(back.value().size(), 3u);
    }
    struct A {};
    struct B {};
    const Typed<Frame<T>, A, B> t(this->rnd.frame());
    Typed<Frame<T>, A, B> u{Frame<T>()};
    load_from(save_to(t, Kind::big), u, Kind::big);
    EXPECT_TRUE(same(u.value(), t.value()));
}

TEST(SerializeFormat, BigEndianArchivesReallyAreBigEndian) {
    const Frame<double> f(Vec3<double>(1, 2, 3), Quat<double>(1, 0, 0, 0));
    const std::string le = save_to(f, Kind::little), be = save_to(f, Kind::big);
    ASSERT_EQ(le.size(), be.size());
    EXPECT_NE(le, be);
    // The version field (2) right after the archive's endianness byte; the checksum, of
    // the values in one canonical byte order, is the same number in both.
    EXPECT_EQ(le.substr(1, 4), std::string("\x02\x00\x00\x00", 4));
    EXPECT_EQ(be.substr(1, 4), std::string("\x00\x00\x00\x02", 4));
    std::string tail = be.substr(be.size() - 4);
    std::reverse(tail.begin(), tail.end());
    EXPECT_EQ(le.substr(le.size() - 4), tail);
}

TEST(SerializeErrors, TruncatedArchivesThrowAtEveryLength) {
    RandomFrames<double> rnd;
    MovingFrameBatch<double> b(5);
    for (std::size_t i = 0; i < 5; ++i) b.set(i, rnd.moving_frame());
    const std::string bytes = save_to(b, Kind::little);
    for (std::size_t len = 0; len < bytes.size(); ++len) {
        MovingFrameBatch<double> out;
        EXPECT_THROW(load_from(bytes.substr(0, len), out, Kind::little), std::exception) << len;
    }
    const std::string json = save_to(b, Kind::json);
    for (std::size_t len = 0; len < json.size(); len += 7) {
        MovingFrameBatch<double> out;
        EXPECT_THROW(load_from(json.substr(0, len), out, Kind::json), std::exception) << len;
    }
}

TEST(SerializeErrors, AHugeSizeIsNotAnAllocation) {
    Points<float> p(10);
    std::string bytes = save_to(p, Kind::little);
    const std::uint64_t huge = std::uint64_t(1) << 60;  // 2^60 points claimed, 120 bytes present
    std::memcpy(&bytes[5], &huge, 8);                   // after the endianness byte and the version
    Points<float> out;
    EXPECT_THROW(load_from(bytes, out, Kind::little), cereal::Exception);
    EXPECT_EQ(out.size(), 0u);  // untouched
}

TEST(SerializeErrors, JsonNumbersNoDoubleCanHoldAreScreened) {
    // RapidJSON 1.1.0 (inside cereal) can crash on these; load_json rejects them first.
    Frame<double> out;
    std::istringstream huge(R"({"tframe": {"tframe_version": 1, "pos": [1e2147483647, 0, 0], "rot": [1, 0, 0, 0]}})");
    try {
        load_json(huge, out);
        ADD_FAILURE() << "no exception";
    } catch (const ArchiveError& e) {
        EXPECT_NE(std::string(e.what()).find("out of range for a double ('1e2147483647')"), std::string::npos)
            << e.what();
    }
    EXPECT_NO_THROW(check_json_numbers(R"({"note": "1e999999", "x": [1.7976931348623157e308, -2e-300]})"));
    EXPECT_NO_THROW(check_json_numbers("[4.9406564584124654e-324, -0.0, 0]"));  // denorm_min as cereal writes it
    EXPECT_THROW(check_json_numbers("[0." + std::string(400, '0') + "]"), ArchiveError);
    EXPECT_THROW(check_json_numbers("[1" + std::string(400, '0') + "]"), ArchiveError);
    // The entry points round-trip like the archives.
    const Frame<double> f(Vec3<double>(1, 2, 3), Quat<double>(0, 1, 0, 0));
    std::stringstream js, bs;
    save_json(js, f);
    load_json(js, out);
    EXPECT_TRUE(same(out, f));
    save_binary(bs, f, true);
    load_binary(bs, out);
    EXPECT_TRUE(same(out, f));
}

TEST(SerializeErrors, WrongVersionAndCorruptValuesAreNamed) {
    const Frame<double> f;
    std::string bytes = save_to(f, Kind::little);
    bytes[1] = 7;
    Frame<double> out;
    try {
        load_from(bytes, out, Kind::little);
        ADD_FAILURE() << "no exception";
    } catch (const ArchiveError& e) {
        EXPECT_NE(std::string(e.what()).find("unsupported archive version 7 for Frame"), std::string::npos) << e.what();
    }
    // A rotation that is not unit, and a NaN.
    std::string q = save_to(f, Kind::little);
    const double two = 2;
    std::memcpy(&q[5 + 3 * 8], &two, 8);  // w
    EXPECT_THROW(load_from(q, out, Kind::little), ArchiveError);
    std::string n = save_to(f, Kind::little);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::memcpy(&n[5], &nan, 8);
    EXPECT_THROW(load_from(n, out, Kind::little), ArchiveError);
    EXPECT_THROW(load_from(std::string("{\"x\": {\"tframe_version\": 1, \"pos\": [1, 2]}}"), out, Kind::json),
                 std::exception);
}

}  // namespace
}  // namespace tframe::test
