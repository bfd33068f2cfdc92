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

#include <fstream>
#include <iterator>

#include "data/archives/samples.hpp"
#include "support/compare.hpp"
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

/// A little-endian binary archive of one scalar object (or batch) as version 1 wrote it:
/// the version 1, no class, no checksum.
std::string as_version_1(std::string bytes) {
    bytes[1] = 1;
    bytes.erase(5, 4);
    bytes.resize(bytes.size() - 4);
    return bytes;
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
    return same_bits(a.pos().data(), b.pos().data(), 3) && same_bits(a.vel().data(), b.vel().data(), 3) &&
           same_bits(a.acc().data(), b.acc().data(), 3);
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
    // The version field (3) right after the archive's endianness byte, then the class
    // (Frame<double>: 0x12); the checksum, of the values in one canonical byte order, is
    // the same number in both.
    EXPECT_EQ(le.substr(1, 8), std::string("\x03\x00\x00\x00\x12\x00\x00\x00", 8));
    EXPECT_EQ(be.substr(1, 8), std::string("\x00\x00\x00\x03\x00\x00\x00\x12", 8));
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
    std::memcpy(&bytes[9], &huge, 8);                   // after the endianness byte, the version, the class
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

/// The stored values of a moving frame, written as an archive field by field, with no
/// check: version 2 with a correct checksum (what a foreign writer might produce), or
/// version 1 (no checksum), in the archive kind asked for.
template <class T>
struct Stored {
    Vec3<T> pos = Vec3<T>::Zero(), vel = Vec3<T>::Zero(), acc = Vec3<T>::Zero();
    Quat<T> rot = Quat<T>::Identity(), rot_dt{0, 0, 0, 0}, rot_dtdt{0, 0, 0, 0};

    explicit Stored(const MovingFrame<T>& f)
        : pos(f.pos()), vel(f.vel()), acc(f.acc()), rot(f.rot()), rot_dt(f.rot_dt()), rot_dtdt(f.rot_dtdt()) {}

    template <class Archive>
    void write(Archive& ar, std::uint32_t version) const {
        using detail::arr;
        if (version == 1) {
            ar(cereal::make_nvp("tframe_version", version), cereal::make_nvp("pos", arr(pos)),
               cereal::make_nvp("rot", arr(rot)), cereal::make_nvp("vel", arr(vel)),
               cereal::make_nvp("rot_dt", arr(rot_dt)), cereal::make_nvp("acc", arr(acc)),
               cereal::make_nvp("rot_dtdt", arr(rot_dtdt)));
            return;
        }
        detail::ObjectWriter<Archive> w(ar, detail::ArchiveClassOf<MovingFrame<T>>::code);
        w.field("pos", arr(pos)), w.field("rot", arr(rot)), w.field("vel", arr(vel));
        w.field("rot_dt", arr(rot_dt)), w.field("acc", arr(acc)), w.field("rot_dtdt", arr(rot_dtdt));
        w.finish();
    }
    std::string archive(std::uint32_t version, Kind kind = Kind::little) const {
        std::ostringstream os;
        if (kind == Kind::json) {
            cereal::JSONOutputArchive ar(os);
            ar.setNextName("x");
            ar.startNode();
            write(ar, version);
            ar.finishNode();
        } else {
            cereal::PortableBinaryOutputArchive ar(
                os, kind == Kind::big ? cereal::PortableBinaryOutputArchive::Options::BigEndian()
                                      : cereal::PortableBinaryOutputArchive::Options::LittleEndian());
            write(ar, version);
        }
        return os.str();
    }
};

template <class F>
std::string archive_error(F&& f) {
    try {
        f();
    } catch (const ArchiveError& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("<not an ArchiveError: ") + e.what() + ">";
    }
    return "<no exception>";
}

template <class T>
T unit_error(const Quat<T>& q) {
    return std::abs(q.squaredNorm() - T(1));
}

TYPED_TEST(Serialize, LoadedRotationsAreUnitWithinAFewUlpOrRejected) {
    using T = TypeParam;
    const T eps = std::numeric_limits<T>::epsilon();
    for (int i = 0; i < 50; ++i) {
        const MovingFrame<T> f = this->rnd.moving_frame(2, 10);
        for (Kind kind : {Kind::little, Kind::big, Kind::json}) {
            Stored<T> s(f);
            // Off by about 6ε: accepted and normalized as the constructors do, keeping ω and α.
            s.rot = Quat<T>(f.rot().coeffs() * (T(1) + T(3) * eps));
            MovingFrame<T> g;
            load_from(s.archive(2, kind), g, kind);
            EXPECT_LE(unit_error(g.rot()), T(4) * eps);
            EXPECT_TRUE(close_vec(g.ang_vel_local(), f.ang_vel_local(), 1000 * double(eps) * 10, "ω"));
            EXPECT_TRUE(close_vec(g.ang_acc_local(), f.ang_acc_local(), 1000 * double(eps) * 100, "α"));
            // Off by 1e-4 (float: 1e-3 / 2): rejected in version 2, naming the value...
            const T off = std::is_same_v<T, float> ? T(5e-4) : T(1e-4);
            s.rot = Quat<T>(f.rot().coeffs() * std::sqrt(T(1) + off));
            const std::string msg = archive_error([&] { load_from(s.archive(2, kind), g, kind); });
            EXPECT_NE(msg.find("tframe: archive: rotation quaternion (w, x, y, z) = ("), std::string::npos) << msg;
            EXPECT_NE(msg.find("is not a unit quaternion: |q|² = 1.000"), std::string::npos) << msg;
            // ...normalized in version 1, which wrote composed frames as they were.
            load_from(s.archive(1, kind), g, kind);
            EXPECT_LE(unit_error(g.rot()), T(4) * eps);
            // Further off, or zero: rejected in both.
            s.rot = Quat<T>(f.rot().coeffs() * T(1.01));
            for (std::uint32_t v : {1u, 2u, 3u})
                EXPECT_NE(archive_error([&] { load_from(s.archive(v, kind), g, kind); }).find("is not a unit quaternion"),
                          std::string::npos);
            s.rot = Quat<T>(0, 0, 0, 0);
            EXPECT_NE(archive_error([&] { load_from(s.archive(1, kind), g, kind); }).find("is not a unit quaternion"),
                      std::string::npos);
        }
    }
}

TYPED_TEST(Serialize, LoadedRatesMeetTheirInvariantsAndKeepOmegaAndAlpha) {
    using T = TypeParam;
    const double tol = std::is_same_v<T, float> ? 1e-5 : 1e-13;
    for (int i = 0; i < 50; ++i) {
        const MovingFrame<T> f = this->rnd.moving_frame(2, 10);
        Stored<T> s(f);
        // q̇ with a component along q (q·q̇ ≠ 0), q̈ whose real part disagrees with ω.
        s.rot_dt = Quat<T>(f.rot_dt().coeffs() + T(0.5) * f.rot().coeffs());
        s.rot_dtdt = Quat<T>(f.rot_dtdt().coeffs() - T(2) * f.rot().coeffs());
        for (std::uint32_t v : {1u, 2u}) {
            MovingFrame<T> g;
            load_from(s.archive(v), g, Kind::little);
            EXPECT_TRUE(same(g.frame(), f.frame()));
            // The loaded frame is the one the setters build from the stored values.
            MovingFrame<T> h = f;
            h.set_rot_dt(s.rot_dt);
            h.set_rot_dtdt(s.rot_dtdt);
            EXPECT_TRUE(close_quat(g.rot_dt(), h.rot_dt(), tol, "q̇"));
            EXPECT_TRUE(close_quat(g.rot_dtdt(), h.rot_dtdt(), tol, "q̈"));
            EXPECT_LE(std::abs(double(g.rot().coeffs().dot(g.rot_dt().coeffs()))), tol * double(g.rot_dt().norm()));
            EXPECT_TRUE(close_vec(g.ang_vel_local(), f.ang_vel_local(), tol * 10, "ω"));
            EXPECT_TRUE(close_vec(g.ang_acc_local(), f.ang_acc_local(), tol * 100, "α"));
        }
    }
    // A finite q̇ whose ω overflows, or whose q̈ would: rejected, naming the values.
    const T big = std::numeric_limits<T>::max() / 2;
    Stored<T> s{MovingFrame<T>()};
    s.rot_dt = Quat<T>(0, big, big, 0);
    const std::string msg = archive_error([&] {
        MovingFrame<T> g;
        load_from(s.archive(2), g, Kind::little);
    });
    EXPECT_NE(msg.find("tframe: archive: angular velocity (local) ("), std::string::npos) << msg;
    EXPECT_NE(msg.find("not all finite"), std::string::npos) << msg;
    s.rot_dt = Quat<T>(0, std::sqrt(big), 0, 0);  // ω fine, −¼|ω|² overflows
    EXPECT_NE(archive_error([&] {
                  MovingFrame<T> g;
                  load_from(s.archive(1), g, Kind::little);
              }).find("not all finite"),
              std::string::npos);
}

TYPED_TEST(Serialize, SaveWritesDriftedFramesNormalizedAndTheyLoadBitExact) {
    using T = TypeParam;
    MovingFrame<T> chain = this->rnd.moving_frame();
    for (int i = 0; i < 1000; ++i) chain = chain >> this->rnd.moving_frame(1, 1);
    MovingFrameBatch<T> batch(3);
    batch.set(0, this->rnd.moving_frame()), batch.set(1, chain), batch.set(2, chain >> !chain);
    for (Kind kind : {Kind::little, Kind::big, Kind::json}) {
        MovingFrame<T> once, twice;
        load_from(save_to(chain, kind), once, kind);
        load_from(save_to(once, kind), twice, kind);
        EXPECT_TRUE(same(once, twice));
        EXPECT_LE(unit_error(once.rot()), T(4) * std::numeric_limits<T>::epsilon());
        MovingFrameBatch<T> b1, b2;
        load_from(save_to(batch, kind), b1, kind);
        load_from(save_to(b1, kind), b2, kind);
        EXPECT_TRUE(same(b1, b2));
        EXPECT_TRUE(same(b1.get(1), once));
        EXPECT_TRUE(same(b1.get(0), batch.get(0)));  // a constructed frame is kept as it is
    }
}

TYPED_TEST(Serialize, BatchesFollowTheFrameRuleElementByElement) {
    using T = TypeParam;
    MovingFrameBatch<T> b(4);
    for (std::size_t i = 0; i < 4; ++i) b.set(i, this->rnd.moving_frame());
    // Forge element 2 in a version 1 archive (no checksum): q̇ along q, then q off by 1 %.
    std::string bytes = as_version_1(save_to(b, Kind::little));
    const std::size_t column = 5 + 8, n = 4;           // endianness, version, size
    auto at = [&](std::size_t k, std::size_t i) { return column + (k * n + i) * sizeof(T); };
    T x;
    std::memcpy(&x, &bytes[at(detail::layout::rot_dt, 2)], sizeof(T));
    x += T(0.25);
    std::memcpy(&bytes[at(detail::layout::rot_dt, 2)], &x, sizeof(T));
    MovingFrameBatch<T> out;
    load_from(bytes, out, Kind::little);
    const MovingFrame<T> e = out.get(2);
    EXPECT_LE(std::abs(double(e.rot().coeffs().dot(e.rot_dt().coeffs()))), 1e-5 * double(e.rot_dt().norm()));
    EXPECT_TRUE(same(out.get(1), b.get(1)));
    std::memcpy(&x, &bytes[at(detail::layout::rot, 2)], sizeof(T));
    x = T(x * 1.5 + 0.5);
    std::memcpy(&bytes[at(detail::layout::rot, 2)], &x, sizeof(T));
    const std::string msg = archive_error([&] { load_from(bytes, out, Kind::little); });
    EXPECT_NE(msg.find("is not a unit quaternion"), std::string::npos) << msg;
    EXPECT_NE(msg.find("(element 2 of 4)"), std::string::npos) << msg;
}

TEST(SerializeChecksum, IsCrc32cOfTheValuesInOneByteOrder) {
    detail::Crc32c crc;
    crc.bytes(reinterpret_cast<const unsigned char*>("123456789"), 9);
    EXPECT_EQ(crc.value(), 0xE3069283u);  // the standard check value
    detail::Crc32c split;                 // any split of the bytes gives the same sum
    split.bytes(reinterpret_cast<const unsigned char*>("1234"), 4);
    split.bytes(reinterpret_cast<const unsigned char*>("56789"), 5);
    EXPECT_EQ(split.value(), crc.value());
    // Little-endian, big-endian and JSON archives of one value carry one checksum.
    const MovingFrame<double> f = samples::moving_frame_double();
    const std::string le = save_to(f, Kind::little), json = save_to(f, Kind::json);
    std::uint32_t sum;
    std::memcpy(&sum, &le[le.size() - 4], 4);
    EXPECT_NE(json.find("\"checksum\": " + std::to_string(sum)), std::string::npos) << json;
}

/// Flips every bit of an archive in turn: each copy must fail to load through
/// load_binary, with a message that says what is wrong (the checksum, or the version for
/// a flip there or in the endianness byte).
template <class X>
void every_bit_flip_is_rejected(const X& x, bool big_endian, const char* what) {
    std::ostringstream os;
    save_binary(os, x, big_endian);
    const std::string bytes = os.str();
    int checksum = 0, version = 0, cls = 0, other = 0;
    for (std::size_t i = 0; i < bytes.size(); ++i)
        for (int bit = 0; bit < 8; ++bit) {
            std::string flipped = bytes;
            flipped[i] = char(flipped[i] ^ (1 << bit));
            X y = x;
            try {
                std::istringstream is(flipped);
                load_binary(is, y);
                ADD_FAILURE() << what << ": flip of bit " << bit << " of byte " << i << " loads";
            } catch (const ArchiveError& e) {
                const std::string m = e.what();
                if (m.find("checksum mismatch") != std::string::npos || m.find("first byte") != std::string::npos)
                    ++checksum;
                else if (m.find("unsupported archive version") != std::string::npos)
                    ++version;
                else if (m.find("wrong class") != std::string::npos)
                    ++cls;
                else
                    ++other;
            } catch (const cereal::Exception&) {
                ++other;  // a size that runs past the end of the data
            }
        }
    EXPECT_GT(checksum, 0) << what;
    EXPECT_GE(version, 4 * 8 - 1) << what;  // the version field (3 -> 2 reads on: its checksum fails)
    EXPECT_GE(cls, 4 * 8) << what;      // and the class field
    EXPECT_LE(other, 8 * 16) << what;   // only length fields may fail otherwise
}

TEST(SerializeChecksum, EverySingleBitFlipOfABinaryArchiveIsRejected) {
    for (bool big : {false, true}) {
        every_bit_flip_is_rejected(samples::frame(), big, "Frame<double>");
        every_bit_flip_is_rejected(samples::moving_frame_float(), big, "MovingFrame<float>");
        every_bit_flip_is_rejected(samples::moving_point(), big, "MovingPoint<double>");
        every_bit_flip_is_rejected(samples::points(), big, "Points<float>");
        every_bit_flip_is_rejected(samples::frames(), big, "FrameBatch<float>");
        every_bit_flip_is_rejected(samples::named_frame(), big, "Named<Frame<double>>");
        struct A {};
        struct B {};
        every_bit_flip_is_rejected(Typed<MovingFrame<float>, A, B>(samples::moving_frame_float()), big, "Typed");
    }
}

TEST(SerializeChecksum, JsonChecksIfPresentAndMayLeaveItOut) {
    const Frame<double> f = samples::frame();
    std::string json = save_to(f, Kind::json);
    const std::size_t at = json.find("3.5");
    ASSERT_NE(at, std::string::npos);
    std::string edited = json;
    edited.replace(at, 3, "3.25");
    Frame<double> out;
    EXPECT_NE(archive_error([&] { load_from(edited, out, Kind::json); }).find("checksum mismatch in a Frame<double> archive"),
              std::string::npos);
    // Without its checksum (written by hand, or edited and the checksum removed) it loads.
    const std::size_t c = edited.find(",\n        \"checksum\"");
    ASSERT_NE(c, std::string::npos) << edited;
    edited.erase(c, edited.find('\n', c + 2) - c);
    load_from(edited, out, Kind::json);
    EXPECT_EQ(out.pos(), Vec3<double>(1, -2, 3.25));
    // The binary archive requires it.
    std::string bin = save_to(f, Kind::little);
    bin.resize(bin.size() - 4);
    EXPECT_THROW(load_from(bin, out, Kind::little), cereal::Exception);
}

std::string read_file(const std::string& path) {
    std::ifstream is(path, std::ios::binary);
    EXPECT_TRUE(is.good()) << path;
    return std::string((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
}

/// Every sample archive of every version loads as the value the current code saves and
/// loads back (bit for bit); version 3 files are what the current code writes, byte for
/// byte.
template <class X>
void sample_loads(const char* name, const X& x) {
    X expected = x;
    load_from(save_to(x, Kind::little), expected, Kind::little);
    for (std::uint32_t v : {1u, 2u})
        for (auto [kind, ext] : {std::pair{Kind::little, "le"}, std::pair{Kind::big, "be"}, std::pair{Kind::json, "json"}}) {
            const std::string file = std::string(TFRAME_ARCHIVE_DIR) + "/" + name + ".v" + std::to_string(v) + "." + ext;
            const std::string bytes = read_file(file);
            X y = x;
            if (kind == Kind::json) {
                std::istringstream is(bytes);
                load_json(is, y);
            } else {
                std::istringstream is(bytes);
                load_binary(is, y);
            }
            if constexpr (requires { y.value(); })
                EXPECT_TRUE(same(y.value(), expected.value())) << file;
            else
                EXPECT_TRUE(same(y, expected)) << file;
            if (v == detail::kArchiveVersion && kind != Kind::json) {
                std::ostringstream os;
                save_binary(os, x, kind == Kind::big);
                EXPECT_EQ(os.str(), bytes) << file;
            }
        }
}

TEST(SampleArchives, EveryVersionStillLoads) {
    sample_loads("frame", samples::frame());
    sample_loads("moving_frame_double", samples::moving_frame_double());
    sample_loads("moving_frame_float", samples::moving_frame_float());
    sample_loads("moving_point", samples::moving_point());
    sample_loads("points", samples::points());
    sample_loads("frames", samples::frames());
    sample_loads("moving_frames", samples::moving_frames());
    sample_loads("named_frame", samples::named_frame());
    sample_loads("named", samples::named());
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
    // A rotation that is not unit, and a NaN: in version 2 the checksum says so first,
    // in version 1 (no checksum) the values do.
    std::string q = save_to(f, Kind::little);
    const double two = 2;
    std::memcpy(&q[9 + 3 * 8], &two, 8);  // w
    EXPECT_NE(archive_error([&] { load_from(q, out, Kind::little); }).find("checksum mismatch"), std::string::npos);
    q = as_version_1(q);
    EXPECT_NE(archive_error([&] { load_from(q, out, Kind::little); }).find("(2, 0, 0, 0) is not a unit quaternion"),
              std::string::npos);
    std::string n = save_to(f, Kind::little);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::memcpy(&n[9], &nan, 8);
    n = as_version_1(n);
    EXPECT_NE(archive_error([&] { load_from(n, out, Kind::little); }).find("position (nan, 0, 0) is not finite"),
              std::string::npos);
    EXPECT_THROW(load_from(std::string("{\"x\": {\"tframe_version\": 1, \"pos\": [1, 2]}}"), out, Kind::json),
                 std::exception);
}


// ---- what a failed load says: another class, a truncated input, trailing bytes, corruption ----

template <class X>
std::string binary_of(const X& x, bool big = false) {
    std::ostringstream os;
    save_binary(os, x, big);
    return os.str();
}
template <class X>
std::string json_of(const X& x) {
    std::ostringstream os;
    save_json(os, x);
    return os.str();
}
template <class Y>
std::string load_binary_error(const std::string& bytes) {
    return archive_error([&] {
        std::istringstream is(bytes);
        Y y{};
        load_binary(is, y);
    });
}
template <class Y>
std::string load_json_error(const std::string& text) {
    return archive_error([&] {
        std::istringstream is(text);
        Y y{};
        load_json(is, y);
    });
}

TEST(SerializeErrors, AnArchiveOfAnotherClassSaysWhichItHolds) {
    for (bool big : {false, true}) {
        const std::string mf = binary_of(samples::moving_frame_double(), big);
        EXPECT_EQ(load_binary_error<Frame<double>>(mf),
                  "tframe: wrong class: the archive holds MovingFrame<double>, not Frame<double>");
        EXPECT_EQ(load_binary_error<MovingFrame<double>>(binary_of(samples::frame(), big)),
                  "tframe: wrong class: the archive holds Frame<double>, not MovingFrame<double>");
        EXPECT_EQ(load_binary_error<MovingFrame<double>>(binary_of(samples::moving_frame_float(), big)),
                  "tframe: wrong class: the archive holds MovingFrame<float>, not MovingFrame<double>");
        EXPECT_EQ(load_binary_error<MovingFrameBatch<float>>(binary_of(samples::frames(), big)),
                  "tframe: wrong class: the archive holds FrameBatch<float>, not MovingFrameBatch<float>");
        EXPECT_EQ(load_binary_error<Points<float>>(binary_of(samples::named_frame(), big)),
                  "tframe: wrong class: the archive holds Named, not Points<float>");
    }
    // JSON says it by the class, and in archives of every version by the fields: a
    // moving frame is never read as a frame that drops its motion.
    EXPECT_EQ(load_json_error<Frame<double>>(json_of(samples::moving_frame_double())),
              "tframe: wrong class: the archive holds MovingFrame<double>, not Frame<double>");
    EXPECT_EQ(load_json_error<Frame<double>>(R"({"tframe": {"tframe_version": 3, "class": "Frame", "pos": [0, 0, 0]}})"),
              "tframe: wrong class: the archive holds 'Frame' (no tframe class), not Frame<double>");
    for (const char* v : {"v1", "v2"}) {
        const std::string old = read_file(std::string(TFRAME_ARCHIVE_DIR) + "/moving_frame_double." + v + ".json");
        EXPECT_EQ(load_json_error<Frame<double>>(old),
                  "tframe: wrong class: the Frame<double> archive has a field 'vel' after its values (an archive of "
                  "another class?)")
            << v;
        const std::string frame = read_file(std::string(TFRAME_ARCHIVE_DIR) + "/frame." + v + ".json");
        EXPECT_NE(load_json_error<MovingFrame<double>>(frame).find("tframe: JSON archive: not a MovingFrame<double> "
                                                                   "archive ("),
                  std::string::npos)
            << v;
    }
    // Before version 3 a binary archive does not say its class: the checksum fails, and says so.
    const std::string old = read_file(std::string(TFRAME_ARCHIVE_DIR) + "/moving_frame_double.v2.le");
    EXPECT_NE(load_binary_error<Frame<double>>(old).find(
                  "the archive is corrupted, or holds another class (version 2 archives do not say their class)"),
              std::string::npos);
}

TEST(SerializeErrors, ATruncatedInputAndTrailingBytesAreNamedAsSuch) {
    const std::string bytes = binary_of(samples::moving_frames());
    EXPECT_EQ(load_binary_error<MovingFrameBatch<double>>(""), "tframe: empty archive");
    for (std::size_t len = 1; len < bytes.size(); ++len) {
        const std::string m = load_binary_error<MovingFrameBatch<double>>(bytes.substr(0, len));
        EXPECT_EQ(m.rfind("tframe: truncated archive: the input ends inside the MovingFrameBatch<double> archive (", 0),
                  0u)
            << len << ": " << m;
    }
    EXPECT_EQ(load_binary_error<MovingFrameBatch<double>>(bytes + "x"),
              "tframe: trailing bytes: 1 byte after the end of the MovingFrameBatch<double> archive (an input holds "
              "one archive)");
    EXPECT_EQ(load_binary_error<MovingFrameBatch<double>>(bytes + bytes),
              "tframe: trailing bytes: " + std::to_string(bytes.size()) +
                  " bytes after the end of the MovingFrameBatch<double> archive (an input holds one archive)");
    // Corruption is the checksum's, and says nothing of truncation or classes.
    std::string flipped = bytes;
    flipped[bytes.size() / 2] = char(flipped[bytes.size() / 2] ^ 0x10);
    const std::string m = load_binary_error<MovingFrameBatch<double>>(flipped);
    EXPECT_NE(m.find("checksum mismatch in a MovingFrameBatch<double> archive"), std::string::npos) << m;
    EXPECT_NE(m.find("): the archive is corrupted"), std::string::npos) << m;
    EXPECT_EQ(m.find("class"), std::string::npos) << m;
    // JSON: a text cut short, or a value after the document.
    const std::string json = json_of(samples::moving_frame_double());
    EXPECT_NE(load_json_error<MovingFrame<double>>(json.substr(0, json.size() / 2)).rfind("tframe: ", 0), std::string::npos);
    EXPECT_EQ(load_json_error<MovingFrame<double>>(json.substr(0, json.size() / 2)).find("<not an ArchiveError"),
              std::string::npos);
    EXPECT_EQ(load_json_error<MovingFrame<double>>(json + "\n{}").find("<no exception>"), std::string::npos);
    EXPECT_EQ(load_json_error<MovingFrame<double>>(json + "\n  \n"), "<no exception>");  // whitespace is no value
}

}  // namespace
}  // namespace tframe::test
