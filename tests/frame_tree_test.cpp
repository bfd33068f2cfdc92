// The frame tree, chain files, the JSON screen and the robust rotations: each rule of
// frame_tree.hpp, json_screen.hpp and rotations.hpp, with hostile inputs.
#include <gtest/gtest.h>

// cereal first: it sets RapidJSON's macros (assertions that throw) before RapidJSON is
// included; the tests parse with kParseFullPrecisionFlag, as cereal and the chain loader do.
#include "tframe/serialize.hpp"
#include <rapidjson/document.h>

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/errors.hpp"
#include "support/random.hpp"
#include "tframe/frame_tree.hpp"
#include "tframe/json_screen.hpp"
#include "tframe/rotations.hpp"

namespace tframe::test {
namespace {

using Vec3d = Vec3<double>;
using Quatd = Quat<double>;
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------

/// The message of the FrameTreeError that f must throw (tests/support/errors.hpp).
template <class E = FrameTreeError, class F>
std::string error_of(F&& f) {
    return tframe::test::error_of<E>(f);
}

double from_chars_double(const std::string& s) {
    double x = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
    EXPECT_TRUE(r.ec == std::errc() && r.ptr == s.data() + s.size()) << s;
    return x;
}
std::uint64_t bits(double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}
double from_bits(std::uint64_t b) {
    double x;
    std::memcpy(&x, &b, sizeof x);
    return x;
}

/// The double RapidJSON 1.1.0 (full precision, as cereal and the chain loader parse)
/// reads from the screened text of `[token]`.
double rapidjson_reads(const std::string& token) {
    const ScreenedJson s = screen_json("[" + token + "]");
    rapidjson::Document d;
    d.Parse<rapidjson::kParseFullPrecisionFlag>(s.text().data(), s.text().size());
    EXPECT_FALSE(d.HasParseError()) << token << " -> " << s.text();
    if (d.HasParseError()) return std::nan("");
    return d[0].GetDouble();
}
/// The same without the screen (what the parser did before).
double rapidjson_reads_raw(const std::string& token) {
    rapidjson::Document d;
    const std::string t = "[" + token + "]";
    d.Parse<rapidjson::kParseFullPrecisionFlag>(t.data(), t.size());
    return d.HasParseError() ? std::nan("") : d[0].GetDouble();
}

std::string shortest(double x) {
    char b[32];
    const auto r = std::to_chars(b, b + sizeof b, x);
    return std::string(b, r.ptr);
}

// ---------------------------------------------------------------------------------
// The JSON screen
// ---------------------------------------------------------------------------------

TEST(JsonScreen, DeepNestingIsACleanErrorAtTheFirstLevelTooDeep) {
    const std::string deep(200000, '[');  // overflowed the stack of RapidJSON's parser
    const JsonScreenError e = [&] {
        try {
            (void)screen_json(deep);
        } catch (const JsonScreenError& x) {
            return x;
        }
        return JsonScreenError(0, "no exception");
    }();
    EXPECT_EQ(e.offset(), kJsonMaxDepth);
    EXPECT_CONTAINS(e.what(), "byte offset 64: nesting deeper than 64 levels");
    std::string objects;
    for (int i = 0; i < 1000; ++i) objects += "{\"a\":";
    EXPECT_CONTAINS(error_of<JsonScreenError>([&] { (void)screen_json(objects); }), "nesting deeper than 64");
    // 64 levels, mixed, are fine; closing brackets free a level.
    std::string ok;
    for (std::size_t i = 0; i < kJsonMaxDepth; ++i) ok += i % 2 ? "{\"k\":" : "[";
    for (std::size_t i = kJsonMaxDepth; i-- > 0;) ok += i % 2 ? "}" : "]";
    EXPECT_EQ(screen_json(ok + ok + ok).text(), ok + ok + ok);
    EXPECT_THROW((void)screen_json("[[[]]]", 2), JsonScreenError);
    EXPECT_NO_THROW((void)screen_json("[[]][[]]", 2));
}

TEST(JsonScreen, BracketsAndNumbersInsideStringsAreText) {
    const std::string text = R"({"a\"[[[[": "]]]] 0.)" + std::string(400, '0') + R"(1 \\", "b": "\u0000"})";
    EXPECT_EQ(screen_json(text, 1).text(), text);
}

TEST(JsonScreen, NumbersRapidJsonMisreadsAreReadExactlyOrRejected) {
    // Measured misreadings of RapidJSON 1.1.0 with full precision (json_screen.hpp).
    const std::string tiny = "0." + std::string(324, '0') + "1";  // 1e-325: RapidJSON says -2.2e307
    EXPECT_LT(rapidjson_reads_raw(tiny), -1e306);
    EXPECT_CONTAINS(error_of<JsonScreenError>([&] { (void)screen_json("[" + tiny + "]"); }),
                    "byte offset 1: number out of range for a double");
    for (int k = 324; k <= 400; ++k) {  // 1e-324 (RapidJSON: -NaN) … 1e-347 (-1.5e284) … beyond
        EXPECT_THROW((void)screen_json("1e-" + std::to_string(k)), JsonScreenError) << k;
        EXPECT_THROW((void)screen_json("0." + std::string(std::size_t(k - 1), '0') + "1"), JsonScreenError) << k;
    }
    EXPECT_CONTAINS(error_of<JsonScreenError>([] { (void)screen_json("1e-400"); }), "below half of the smallest");
    // Just below half of 2^-1074 rounds to 0 (RapidJSON: 2^-1074); just above, to 2^-1074.
    EXPECT_THROW((void)screen_json("2.4703282292062327e-324"), JsonScreenError);
    EXPECT_EQ(bits(rapidjson_reads("2.4703282292062328e-324")), bits(std::numeric_limits<double>::denorm_min()));
    // Above the largest double: RapidJSON says NaN or inf.
    EXPECT_TRUE(std::isnan(rapidjson_reads_raw("1.8e308")));
    for (const char* big : {"1.8e308", "1.7976931348623159e308", "-1e309", "1" "0000000000000000000000000000000000000000"
                                                                          "0000000000000000000000000000000000000000"
                                                                          "0000000000000000000000000000000000000000"
                                                                          "0000000000000000000000000000000000000000"
                                                                          "0000000000000000000000000000000000000000"
                                                                          "0000000000000000000000000000000000000000"
                                                                          "0000000000000000000000000000000000000000"
                                                                          "0000000000000000000000000000000000000000"
                                                                          "0000000000"})
        EXPECT_CONTAINS(error_of<JsonScreenError>([&] { (void)screen_json(big); }), "above the largest") << big;
    EXPECT_EQ(rapidjson_reads("1.7976931348623158e308"), std::numeric_limits<double>::max());
    // Long mantissas RapidJSON reads 1 ulp off (found by comparing with std::from_chars).
    for (const char* s : {"2.4895277582881589389272171182e-155", "3.6489233493422636968093712389333487e-20",
                          "4.12047643809409530490582672e-182", "8.8015653721974604925962590490218e-157",
                          "7.72426110098538615242940590426478402425497531868409930729558328764150025e-64"}) {
        EXPECT_NE(bits(rapidjson_reads_raw(s)), bits(from_chars_double(s))) << s;  // the flaw
        EXPECT_EQ(bits(rapidjson_reads(s)), bits(from_chars_double(s))) << s;      // screened: exact
    }
    // -0 keeps its sign (RapidJSON reads "-0" as the integer 0).
    EXPECT_FALSE(std::signbit(rapidjson_reads_raw("-0")));
    EXPECT_TRUE(std::signbit(rapidjson_reads("-0")));
    EXPECT_EQ(screen_json("-0").text(), "-0.0");
    // Zero with any exponent is zero (RapidJSON rejects 0e400).
    EXPECT_EQ(screen_json("[0e400, -0.000e-99999]").text(), "[0.0, -0.0]");
}

TEST(JsonScreen, EveryDoubleInCanonicalFormIsReadExactly) {
    // The screen's output form, std::to_chars shortest (+ ".0"), parsed by RapidJSON, is
    // the double itself: random bit patterns, subnormals, the ends of binades, powers of
    // two and ten and their neighbours, ±0, ±max, min, denorm_min.
    std::vector<double> values = {0.0,
                                  -0.0,
                                  std::numeric_limits<double>::max(),
                                  -std::numeric_limits<double>::max(),
                                  std::numeric_limits<double>::min(),
                                  std::numeric_limits<double>::denorm_min(),
                                  -std::numeric_limits<double>::denorm_min(),
                                  std::nextafter(std::numeric_limits<double>::min(), 0.0)};
    std::mt19937_64 rng(kSeed);
    for (int i = 0; i < 100000; ++i) {
        const std::uint64_t b = rng();
        values.push_back(from_bits(b));                                          // any
        values.push_back(from_bits(b & 0x800fffffffffffffULL));                  // subnormal
        values.push_back(from_bits((b & 0x800fffffffffffffULL) | (0x7feULL << 52)));  // near max
        values.push_back(std::ldexp(double(b >> 11), int(rng() % 140)));          // integers, large
    }
    for (int k = -1074; k <= 1023; ++k) {
        const double p = std::ldexp(1.0, k);
        values.insert(values.end(), {p, -p, std::nextafter(p, 0.0), std::nextafter(p, 2 * p)});
    }
    for (int k = -323; k <= 308; ++k) {
        const double p = from_chars_double("1e" + std::to_string(k));
        values.insert(values.end(), {p, std::nextafter(p, 0.0), std::nextafter(p, 1e308)});
    }
    std::size_t checked = 0;
    for (const double x : values) {
        if (!std::isfinite(x)) continue;
        const std::string token = shortest(x);
        ASSERT_EQ(bits(rapidjson_reads(token)), bits(x)) << token;
        // Canonical text is a fixed point of the screen.
        const std::string once = screen_json(token).text();
        ASSERT_EQ(screen_json(once).text(), once) << token;
        ++checked;
    }
    EXPECT_GT(checked, 390000u);
}

TEST(JsonScreen, AnyNumberTextIsReadAsItsCorrectlyRoundedDouble) {
    // Long mantissas, many zeros, exponents everywhere in range: the screened value is
    // std::from_chars's.
    std::mt19937_64 rng(kSeed + 1);
    for (int i = 0; i < 20000; ++i) {
        std::string m(std::size_t(1 + rng() % 60), '0');
        for (auto& c : m) c = char('0' + rng() % 10);
        m[0] = char('1' + rng() % 9);
        const std::string token = detail::cat({rng() % 2 ? "-" : "", m.substr(0, 1), ".", m.size() == 1 ? "0" : m.substr(1),
                                               "e", std::to_string(int(rng() % 600) - 300)});
        ASSERT_EQ(bits(rapidjson_reads(token)), bits(from_chars_double(token))) << token;
    }
}

TEST(JsonScreen, IntegersRapidJsonReadsExactlyKeepTheirText) {
    for (const char* s : {"0", "7", "-1", "18446744073709551615", "-9223372036854775808", "9007199254740993"})
        EXPECT_EQ(screen_json(s).text(), s);
    // Beyond 64 bits RapidJSON reads a double anyway: it gets the canonical one (here exact).
    EXPECT_EQ(screen_json("18446744073709551616").text(), "18446744073709551616.0");
    EXPECT_EQ(screen_json("-9223372036854775809").text(), "-9223372036854775808.0");
    // A fraction or an exponent stays a double.
    EXPECT_EQ(screen_json("[1.0, 1e0, 25E-1, 1e5, 0.1000]").text(), "[1.0, 1.0, 2.5, 1e+05, 0.1]");
}

TEST(JsonScreen, MalformedNumbersAndNulBytesAreRejected) {
    for (const char* s : {"01", "1.", "1.e5", "1e", "1e+", "-", "--1", "1.5.3", "1e5e5", "-01", "1-2", "0.5-"})
        EXPECT_CONTAINS(error_of<JsonScreenError>([&] { (void)screen_json(std::string("[") + s + "]"); }),
                        "byte offset 1: malformed number") << s;
    EXPECT_CONTAINS(error_of<JsonScreenError>([] { (void)screen_json(std::string("[1,\0 2]", 7)); }),
                    "byte offset 3: NUL byte");
    EXPECT_THROW((void)screen_json(std::string("[\"a\0\"]", 6)), JsonScreenError);
    // Not numbers for the screen: left to the parser.
    EXPECT_EQ(screen_json("[NaN, Infinity, -Infinity, +1, .5, true]").text(), "[NaN, Infinity, -Infinity, +1, .5, true]");
    // Cut anywhere, text never crashes the screen.
    const std::string text = R"({"a": [1.5e-3, -0, "x\"y", {"b": [true, null, 123456789012345678901234]}]})";
    for (std::size_t n = 0; n <= text.size(); ++n) {
        try {
            (void)screen_json(text.substr(0, n));
        } catch (const JsonScreenError&) {
        }
    }
}

TEST(JsonScreen, OffsetsOfTheScreenedTextMapBackToTheOriginal) {
    const std::string text = "[1e5, 2.50, 3] x";  // "1e+05", "2.5": the text moves
    const ScreenedJson s = screen_json(text);
    ASSERT_EQ(s.text(), "[1e+05, 2.5, 3] x");
    EXPECT_EQ(s.original_offset(0), 0u);
    EXPECT_EQ(s.original_offset(3), 1u);                   // inside a rewritten number: its start
    EXPECT_EQ(s.original_offset(s.text().find('3')), text.find('3'));
    EXPECT_EQ(s.original_offset(s.text().find('x')), text.find('x'));
}

TEST(JsonScreen, LoadJsonRejectsDeepNestingAndBadNumbersWithArchiveError) {
    Frame<double> out;
    std::istringstream deep(std::string(200000, '['));
    EXPECT_CONTAINS(error_of<ArchiveError>([&] { load_json(deep, out); }), "nesting deeper than 64 levels");
    std::istringstream tiny(R"({"tframe": {"tframe_version": 1, "pos": [0.)" + std::string(324, '0') +
                            R"(1, 0, 0], "rot": [1, 0, 0, 0]}})");
    EXPECT_CONTAINS(error_of<ArchiveError>([&] { load_json(tiny, out); }), "out of range for a double");
    // The deprecated check still rejects what it did, and now 1e-325 too.
    EXPECT_THROW(check_json_numbers("[1e-325]"), ArchiveError);
    EXPECT_THROW(check_json_numbers("[0." + std::string(400, '0') + "]"), ArchiveError);
    EXPECT_NO_THROW(check_json_numbers("[4.9406564584124654e-324, -0.0, 0]"));
}

TEST(JsonScreen, LoadJsonReadsLongAndSubnormalNumbersExactly) {
    const std::string x = "2.4895277582881589389272171182e-155", y = "1.5e-320", z = "-0";
    std::istringstream is(R"({"tframe": {"tframe_version": 1, "pos": [)" + x + ", " + y + ", " + z +
                          R"(], "rot": [1, 0, 0, 0]}})");
    Frame<double> f;
    load_json(is, f);
    EXPECT_EQ(bits(f.pos().x()), bits(from_chars_double(x)));
    EXPECT_EQ(bits(f.pos().y()), bits(from_chars_double(y)));
    EXPECT_TRUE(std::signbit(f.pos().z()));
    // Round trips stay bit-exact for subnormals and extremes.
    const Frame<double> g(Vec3d(std::numeric_limits<double>::denorm_min(), -std::numeric_limits<double>::max(), 0.1),
                          Quatd(0.5, 0.5, 0.5, 0.5));
    std::stringstream js;
    save_json(js, g);
    Frame<double> back;
    load_json(js, back);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(bits(back.pos()[i]), bits(g.pos()[i])) << i;
}

// ---------------------------------------------------------------------------------
// Rotations
// ---------------------------------------------------------------------------------

/// The reference: the same formula in long double on an axis normalized in long double.
Quatd reference_axis_angle(long double x, long double y, long double z, long double angle) {
    const long double s = std::max({std::fabs(x), std::fabs(y), std::fabs(z)});
    x /= s, y /= s, z /= s;
    const long double n = std::sqrt(x * x + y * y + z * z), h = angle / 2;
    return Quatd(double(std::cos(h)), double(std::sin(h) * x / n), double(std::sin(h) * y / n),
                 double(std::sin(h) * z / n));
}

TEST(Rotations, AxisAngleIgnoresTheAxisLengthFromSubnormalToHuge) {
    const double pi = std::numbers::pi;
    // 120° about (1, 1, 1) is (½, ½, ½, ½) whatever the axis length (the norm of
    // 1e154·(1,1,1) overflows, that of 1e-160·(1,1,1) underflows).
    for (const double s : {1.0, 1e154, 1e300, 1.7e308, 1e-160, 1e-310, 4.9406564584124654e-324}) {
        const Quatd q = quat_from_axis_angle(Vec3d(s, s, s), 2 * pi / 3);
        EXPECT_TRUE(approx_equal(q, Quatd(0.5, 0.5, 0.5, 0.5), 4e-16)) << s;
        EXPECT_EQ(q.coeffs(), quat_from_axis_angle(Vec3d(1, 1, 1), 2 * pi / 3).coeffs()) << s;
    }
    // Axes a power of two apart give the same bits.
    RandomFrames<double> r;
    for (int i = 0; i < 1000; ++i) {
        const Vec3d a = r.vec(1);
        const double angle = r.uniform(-10, 10);
        const Quatd q = quat_from_axis_angle(a, angle);
        for (const int k : {-1070, -600, -160, 160, 600, 1020}) {
            const Vec3d b = a * std::ldexp(1.0, k);
            if (!b.allFinite() || b.cwiseAbs().minCoeff() < std::numeric_limits<double>::min()) continue;
            ASSERT_EQ(quat_from_axis_angle(b, angle).coeffs(), q.coeffs()) << i << ", 2^" << k;
        }
        // Any scale: within a few ulp of the long-double reference.
        const double scale = std::pow(10.0, r.uniform(-300, 300));
        const Vec3d c = a * scale;
        ASSERT_TRUE(approx_equal(quat_from_axis_angle(c, angle), reference_axis_angle(c.x(), c.y(), c.z(), angle), 8e-16))
            << i;
    }
    // A subnormal axis with one non-zero component is exactly that axis.
    const Quatd qx = quat_from_axis_angle(Vec3d(4.9406564584124654e-324, 0, 0), pi / 2);
    EXPECT_EQ(qx.coeffs(), Quatd(std::cos(pi / 4), std::sin(pi / 4), 0, 0).coeffs());
}

TEST(Rotations, AxisAngleRejectsZeroAndNonFiniteInput) {
    EXPECT_CONTAINS(error_of<std::invalid_argument>([] { (void)quat_from_axis_angle(Vec3d(0, 0, 0), 1.0); }),
                    "tframe::quat_from_axis_angle: rotation axis (0, 0, 0) is zero");
    EXPECT_CONTAINS(error_of<std::invalid_argument>([] { (void)quat_from_axis_angle(Vec3d(-0.0, 0, -0.0), 1.0); }),
                    "is zero");
    const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
    EXPECT_THROW((void)quat_from_axis_angle(Vec3d(inf, 0, 0), 1.0), std::invalid_argument);
    EXPECT_THROW((void)quat_from_axis_angle(Vec3d(nan, 1, 0), 1.0), std::invalid_argument);
    EXPECT_THROW((void)quat_from_axis_angle(Vec3d(1, 0, 0), inf), std::invalid_argument);
    // Degrees are reduced exactly modulo 720 (the quaternion's period) before the product
    // in radians: 3.6e18° is exactly 10¹⁶ turns (the identity), 1e308° is 1e308 mod 720.
    EXPECT_EQ(quat_from_axis_angle_degrees(Vec3d(0, 0, 1), 3.6e18).coeffs(), Quatd::Identity().coeffs());
    EXPECT_EQ(quat_from_axis_angle_degrees(Vec3d(0, 0, 1), 3.6e18 + 720 * 1024.0 + 1024.0).coeffs(),
              quat_from_axis_angle_degrees(Vec3d(0, 0, 1), 1024.0).coeffs());
    EXPECT_EQ(quat_from_axis_angle_degrees(Vec3d(1, 0, 0), 1e308).coeffs(),
              quat_from_axis_angle_degrees(Vec3d(1, 0, 0), std::fmod(1e308, 720.0)).coeffs());
    EXPECT_EQ(quat_from_axis_angle_degrees(Vec3d(1, 0, 0), -1e308).coeffs(),
              quat_from_axis_angle_degrees(Vec3d(1, 0, 0), std::fmod(-1e308, 720.0)).coeffs());
    EXPECT_THROW((void)quat_from_axis_angle_degrees(Vec3d(1, 0, 0), inf), std::invalid_argument);
    EXPECT_TRUE(approx_equal(quat_from_axis_angle_degrees(Vec3d(0, 0, 1), 90.0),
                             Quatd(std::sqrt(0.5), 0, 0, std::sqrt(0.5)), 4e-16));
    // float too.
    EXPECT_TRUE(approx_equal(quat_from_axis_angle(Vec3<float>(1e30f, 1e30f, 1e30f), 2 * std::numbers::pi_v<float> / 3),
                             Quat<float>(0.5f, 0.5f, 0.5f, 0.5f), 1e-6f));
}

TEST(Rotations, RpyIsRzRyRxAsTheUrdfDefines) {
    RandomFrames<double> r;
    for (int i = 0; i < 1000; ++i) {
        const double roll = r.uniform(-4, 4), pitch = r.uniform(-4, 4), yaw = r.uniform(-4, 4);
        const Quatd q = quat_from_rpy(roll, pitch, yaw);
        const Mat3<double> R = (Eigen::AngleAxisd(yaw, Vec3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3d::UnitY()) *
                                Eigen::AngleAxisd(roll, Vec3d::UnitX()))
                                   .toRotationMatrix();
        ASSERT_LT((q.toRotationMatrix() - R).cwiseAbs().maxCoeff(), 2e-15) << i;
        ASSERT_LT(std::abs(q.squaredNorm() - 1), 1e-15) << i;
    }
    EXPECT_EQ(quat_from_rpy(0.0, 0.0, 0.0).coeffs(), Quatd::Identity().coeffs());
    EXPECT_THROW((void)quat_from_rpy(0.0, std::nan(""), 0.0), std::invalid_argument);
}

// ---------------------------------------------------------------------------------
// The frame tree
// ---------------------------------------------------------------------------------

/// χ_{n,(root)} by walking up and composing without names (the brute force).
Frame<double> to_root(const FrameTree<double>& t, FrameId n) {
    Frame<double> f;
    for (auto p = t.parent(n); p; n = *p, p = t.parent(n)) f = f >> t.edge(n);
    return f;
}

TEST(FrameTree, ResolvesEveryPairAsTheBruteForceComposition) {
    RandomFrames<double> r;
    std::mt19937_64 rng(kSeed);
    FrameTree<double> t;
    // Two trees of 150 frames, parents drawn among earlier frames, listed in random order.
    std::vector<std::pair<std::string, std::string>> edges;
    for (int k = 1; k < 300; ++k) {
        if (k == 150) continue;  // the root of the second tree
        const int base = k < 150 ? 0 : 150;
        edges.emplace_back(detail::cat({"f", std::to_string(k)}),
                           detail::cat({"f", std::to_string(base + int(rng() % std::uint64_t(k - base)))}));
    }
    std::shuffle(edges.begin(), edges.end(), rng);
    for (const auto& [child, parent] : edges) t.add(child, parent, r.frame(3));
    ASSERT_EQ(t.size(), 300u);
    for (int i = 0; i < 2000; ++i) {
        const std::string a = detail::cat({"f", std::to_string(rng() % 150)});
        const std::string b = detail::cat({"f", std::to_string(rng() % 150)});
        const Named<Frame<double>> f = t.resolve(a, b);
        EXPECT_EQ(f.child(), a);
        EXPECT_EQ(f.parent(), b);
        const Frame<double> expected = to_root(t, t.id(a)) >> !to_root(t, t.id(b));
        ASSERT_TRUE(approx_equal(f.value(), expected, 1e-11)) << a << " -> " << b;
        // The path is the unique one: up to the lowest common ancestor and down again.
        const FramePath p = t.path(t.id(a), t.id(b));
        for (const FrameId n : p.up) EXPECT_NE(n, p.common);
        if (!p.up.empty()) {
            EXPECT_EQ(*t.parent(p.up.back()), p.common);
        }
        if (!p.down.empty()) {
            EXPECT_EQ(*t.parent(p.down.front()), p.common);
        }
    }
    // A frame relative to itself is the identity; an ancestor and a descendant work both ways.
    EXPECT_TRUE(approx_equal(t.resolve("f7", "f7").value(), Frame<double>(), 0.0));
    const FrameId deep = t.id("f149");
    const Named<Frame<double>> up = t.resolve(deep, t.root(deep)), down = t.resolve(t.root(deep), deep);
    EXPECT_TRUE(approx_equal((up >> down).value(), Frame<double>(), 1e-12));
}

TEST(FrameTree, UnknownFramesAreErrorsEvenWhenBothEndsAreTheSame) {
    FrameTree<double> t;
    t.add("a", "b", Frame<double>());
    EXPECT_EQ(error_of([&] { (void)t.resolve("nosuch", "nosuch"); }), "no frame 'nosuch' in the frame tree");
    EXPECT_EQ(error_of([&] { (void)t.resolve("a", "x"); }), "no frame 'x' in the frame tree");
    EXPECT_EQ(error_of([&] { (void)t.resolve("x", "a"); }), "no frame 'x' in the frame tree");
    // A name only ever given as a parent is a root, and a frame.
    EXPECT_FALSE(t.parent(t.id("b")));
    EXPECT_NO_THROW((void)t.resolve("b", "b"));
    EXPECT_THROW((void)t.named_edge(t.id("b")), FrameTreeError);
    // With a source, messages say where.
    FrameTree<double> s("rig.json");
    s.add("a", "b", Frame<double>());
    EXPECT_EQ(error_of([&] { (void)s.resolve("nosuch", "nosuch"); }), "rig.json: no frame 'nosuch' in the chain file");
}

TEST(FrameTree, FramesInDifferentTreesNameWhereEachLeads) {
    FrameTree<double> t;
    t.add("scanner", "tripod", Frame<double>());
    t.add("tripod", "world", Frame<double>());
    t.add("map", "earth", Frame<double>());
    EXPECT_EQ(error_of([&] { (void)t.resolve("scanner", "map"); }),
              "the frame tree does not connect 'scanner' to 'map': 'scanner' leads up to 'world', 'map' leads up "
              "to 'earth'");
    EXPECT_EQ(error_of([&] { (void)t.resolve("world", "earth"); }),
              "the frame tree does not connect 'world' to 'earth': 'world' leads up to 'world', 'earth' leads up to "
              "'earth'");
}

TEST(FrameTree, CyclesAreRejectedWhenTheyCloseNamingTheCycle) {
    FrameTree<double> t;
    EXPECT_EQ(error_of([&] { t.add("a", "a", Frame<double>()); }), "frame 'a' cannot be its own parent");
    t.add("a", "b", Frame<double>());
    t.add("b", "c", Frame<double>());
    t.add("c", "d", Frame<double>());
    EXPECT_EQ(error_of([&] { t.add("d", "a", Frame<double>()); }),
              "frame 'd' with parent 'a' closes a cycle: 'd' -> 'a' -> 'b' -> 'c' -> 'd'");
    // The failed edge left nothing behind: d is still a root, and may get another parent.
    EXPECT_FALSE(t.parent(t.id("d")));
    t.add("d", "e", Frame<double>());
    EXPECT_EQ(t.root(t.id("a")), t.id("e"));
    // Joining two trees is no cycle.
    t.add("x", "y", Frame<double>());
    t.add("y", "a", Frame<double>());
    EXPECT_EQ(t.root(t.id("x")), t.id("e"));
}

TEST(FrameTree, AFrameDefinedTwiceAndBadNamesAreRejected) {
    FrameTree<double> t;
    t.add("a", "b", Frame<double>());
    EXPECT_EQ(error_of([&] { t.add("a", "c", Frame<double>()); }), "frame 'a' is defined twice (its parent is already 'b')");
    EXPECT_EQ(error_of([&] { t.add("", "c", Frame<double>()); }), "empty frame name");
    EXPECT_EQ(error_of([&] { t.add("c", "", Frame<double>()); }), "empty parent name");
    EXPECT_CONTAINS(error_of([&] { t.add(std::string("c\0d", 3), "b", Frame<double>()); }), "holds a NUL byte");
    EXPECT_CONTAINS(error_of([&] { t.add(std::string(kMaxFrameNameBytes + 1, 'n'), "b", Frame<double>()); }),
                    "frame name of 257 bytes (at most 256)");
    EXPECT_NO_THROW(t.add(std::string(kMaxFrameNameBytes, 'n'), "b", Frame<double>()));
    EXPECT_EQ(t.size(), 3u);
}

TEST(FrameTree, AResultThatOverflowsIsAnErrorNotInf) {
    FrameTree<double> t;
    t.add("a", "b", Frame<double>(Vec3d(1e308, 0, 0), Quatd::Identity()));
    t.add("b", "c", Frame<double>(Vec3d(1e308, 0, 0), Quatd::Identity()));
    EXPECT_EQ(error_of([&] { (void)t.resolve("a", "c"); }),
              "χ_{a,(c)} is not finite: composing the 2 frames between them overflows");
    EXPECT_NO_THROW((void)t.resolve("a", "b"));
}

TEST(FrameTree, ResolvesTwoBranchesOfFiftyThousandFramesInLinearTime) {
    // Two branches of 5·10⁴ frames under one root (quadratic in the old CLI: 7.9 s),
    // loaded from a chain file's text and resolved leaf to leaf.
    const int n = 50000;
    std::string text = "{\"frames\": [";
    for (int b = 0; b < 2; ++b)
        for (int k = 0; k < n; ++k)
            text += detail::cat({b || k ? ",\n" : "", "{\"name\": \"", std::string(1, char('a' + b)), std::to_string(k),
                                 "\", \"parent\": \"", k ? std::string(1, char('a' + b)) : "root",
                                 k ? std::to_string(k - 1) : "", "\", \"pos\": [0.001, 0, 0], \"rpy\": [0, 0, 0.00001]}"});
    text += "]}";
    const auto start = std::chrono::steady_clock::now();
    const ChainFile c = parse_chain(text, "two_branches.json");
    const Named<Frame<double>> f = c.tree.resolve("a49999", "b49999");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 5.0);  // a generous bound; it takes well under a second
    EXPECT_TRUE(approx_equal(f.value(), Frame<double>(), 1e-9));  // both branches are the same chain
    EXPECT_EQ(c.tree.path(c.tree.id("a49999"), c.tree.id("b49999")).length(), std::size_t(2 * n));
}

TEST(FrameTree, ComposesAPathWithEdgesOfAnotherKind) {
    // What robots will do: the tree gives the path, the caller the edges (here moving
    // frames standing in for joints), composed with the checked algebra.
    RandomFrames<double> r;
    FrameTree<double> t;
    t.add("tool", "flange", Frame<double>());
    t.add("flange", "base", Frame<double>());
    t.add("camera", "base", Frame<double>());
    std::vector<MovingFrame<double>> joint(t.size());
    for (auto& j : joint) j = r.moving_frame();
    const auto edge = [&](FrameId n) { return Named(joint[n], t.name(n), t.name(*t.parent(n))); };
    const Named<MovingFrame<double>> f = t.compose(t.path(t.id("tool"), t.id("camera")), edge);
    EXPECT_EQ(f.child(), "tool");
    EXPECT_EQ(f.parent(), "camera");
    const MovingFrame<double> expected =
        joint[t.id("tool")] >> joint[t.id("flange")] >> !joint[t.id("camera")];
    EXPECT_TRUE(approx_equal(f.value(), expected, 1e-12));
}

// ---------------------------------------------------------------------------------
// Chain files
// ---------------------------------------------------------------------------------

std::string chain_error(const std::string& text) {
    return error_of([&] { (void)parse_chain(text, "rig.json"); });
}

TEST(ChainFile, TheExampleFileLoadsAndResolves) {
    const ChainFile c = load_chain(TFRAME_DATA_DIR "/scanner_chain.json");
    ASSERT_EQ(c.from, "scanner");
    ASSERT_EQ(c.to, "world");
    const Named<Frame<double>> f = c.tree.resolve(*c.from, *c.to);
    const Frame<double> scanner(Vec3d(0, 0, 0.15), quat_from_rpy(0.0, 0.2618, 0.0));
    const Frame<double> tripod(Vec3d(2, -1, 1.2), quat_from_axis_angle_degrees(Vec3d(0, 0, 1), 90.0));
    EXPECT_TRUE(approx_equal(f.value(), scanner >> tripod, 1e-15));
    EXPECT_EQ(c.tree.source(), TFRAME_DATA_DIR "/scanner_chain.json");
}

TEST(ChainFile, EachFrameTakesOneRotationWhoseKeySaysItsOrderOrUnitOrNone) {
    const ChainFile c = parse_chain(R"({"frames": [
        {"name": "q", "parent": "w", "pos": [1, 2, 3], "quat_wxyz": [2, 0, 0, 2]},
        {"name": "x", "parent": "w", "quat_xyzw": [0, 0, 2, 2]},
        {"name": "r", "parent": "w", "rpy": [0.1, 0.2, 0.3], "comment": "any"},
        {"name": "s", "parent": "w", "axis_angle_deg": [1e154, 1e154, 1e154, 120]},
        {"name": "u", "parent": "w", "axis_angle_rad": [0, 0, 1, 1.5707963267948966]},
        {"name": "t", "parent": "w"}], "comment": {"nested": [1]}})");
    EXPECT_EQ(c.tree.edge(c.tree.id("q")).pos(), Vec3d(1, 2, 3));
    EXPECT_TRUE(approx_equal(c.tree.edge(c.tree.id("q")).rot(), Quatd(std::sqrt(0.5), 0, 0, std::sqrt(0.5)), 4e-16));
    // x, y, z, w: the same 90° about z as q's w, x, y, z.
    EXPECT_EQ(c.tree.edge(c.tree.id("x")).rot().coeffs(), c.tree.edge(c.tree.id("q")).rot().coeffs());
    EXPECT_EQ(c.tree.edge(c.tree.id("r")).rot().coeffs(), quat_from_rpy(0.1, 0.2, 0.3).coeffs());
    EXPECT_TRUE(approx_equal(c.tree.edge(c.tree.id("s")).rot(), Quatd(0.5, 0.5, 0.5, 0.5), 4e-16));
    // radians: 1.5707963… is 90°, not 1.57°.
    EXPECT_TRUE(approx_equal(c.tree.edge(c.tree.id("u")).rot(), Quatd(std::sqrt(0.5), 0, 0, std::sqrt(0.5)), 4e-16));
    EXPECT_TRUE(approx_equal(c.tree.edge(c.tree.id("t")), Frame<double>(), 0.0));
    EXPECT_FALSE(c.from);
    EXPECT_FALSE(c.to);
}

TEST(ChainFile, EveryMalformedFrameIsAnErrorNamingTheFileTheFrameAndWhatWasExpected) {
    const std::string head = R"({"frames": [{"name": "ok", "parent": "w"}, )";
    const auto frame = [&](const std::string& f) { return head + f + "]}"; };
    const struct {
        std::string text, message;
    } cases[] = {
        {frame(R"({"name": "a", "parent": "w", "quat_wxyz": [1, 0, 0, 0], "rpy": [0, 0, 0]})"),
         "rig.json: frames[1]: give at most one of \"quat_wxyz\", \"quat_xyzw\", \"rpy\", \"axis_angle_rad\" and "
         "\"axis_angle_deg\" (frame 'a')"},
        {frame(R"({"name": "a", "parent": "w", "rpy": [0, 0, 0], "axis_angle_deg": [1, 0, 0, 5]})"), "give at most one of"},
        {frame(R"({"name": "a", "parent": "w", "quat_wxyz": [1, 0, 0, 0], "quat_xyzw": [0, 0, 0, 1]})"),
         "give at most one of"},
        // The old keys, which did not say the order or the unit: refused with the new ones.
        {frame(R"({"name": "a", "parent": "w", "rot": [0, 0, 0, 1]})"),
         "rig.json: frames[1]: the key \"rot\" is no longer read: the quaternion's order is in its name: "
         "\"quat_wxyz\": [w, x, y, z] or \"quat_xyzw\": [x, y, z, w] (frame 'a')"},
        {frame(R"({"name": "a", "parent": "w", "quat": [0, 0, 0, 1]})"), "the key \"quat\" is no longer read"},
        {frame(R"({"name": "a", "parent": "w", "axis_angle": [0, 0, 1, 90]})"),
         "rig.json: frames[1]: the key \"axis_angle\" is no longer read: the angle's unit is in its name: "
         "\"axis_angle_deg\": [x, y, z, degrees] or \"axis_angle_rad\": [x, y, z, radians] (frame 'a')"},
        {frame(R"({"name": "a", "parent": "w", "rotation": [0, 0, 0, 1]})"),
         "rig.json: frames[1]: unknown key 'rotation' (expected \"name\", \"parent\", \"pos\", \"quat_wxyz\", "
         "\"quat_xyzw\", \"rpy\", \"axis_angle_rad\", \"axis_angle_deg\", \"comment\") (frame 'a')"},
        {frame(R"({"name": "a", "parent": "w", "pos": [1, 2, 3], "pos": [4, 5, 6]})"),
         "rig.json: frames[1]: key 'pos' appears twice (frame 'a')"},
        {frame(R"({"name": "a\u0000b", "parent": "w"})"), "rig.json: frames[1]: frame name 'a\\0…' holds a NUL byte"},
        {frame(R"({"name": "a", "parent": "w\u0000"})"), "parent name 'w\\0…' holds a NUL byte"},
        {frame(R"({"name": "", "parent": "w"})"), "rig.json: frames[1]: empty frame name (frame '')"},
        {frame(R"({"name": "a", "parent": "w", "axis_angle_deg": [0, 0, 0, 90]})"),
         "rig.json: frames[1]: tframe::quat_from_axis_angle: rotation axis (0, 0, 0) is zero"},
        {frame(R"({"name": "a", "parent": "w", "quat_xyzw": [0, 0, 0, 0]})"),
         "rig.json: frames[1]: tframe::Frame: rotation quaternion (w, x, y, z) = (0, 0, 0, 0) is zero"},
        {frame(R"({"name": "a", "parent": "w", "pos": [1e309, 0, 0]})"),
         "rig.json: byte offset 80: number out of range for a double ('1e309')"},
        {frame(R"({"name": "a", "parent": "w", "pos": [NaN, 0, 0]})"), "rig.json: byte offset 80: Invalid value."},
        {frame(R"({"name": "a", "parent": "w", "pos": [1, 2]})"),
         "rig.json: frames[1]: \"pos\" must be an array of 3 numbers [x, y, z] (frame 'a')"},
        {frame(R"({"name": "a", "parent": "w", "pos": [1, 2, "3"]})"), "\"pos\" must be an array of 3 numbers"},
        {frame(R"({"name": "a", "parent": "w", "quat_wxyz": [1, 0, 0]})"),
         "\"quat_wxyz\" must be an array of 4 numbers [w, x, y, z]"},
        {frame(R"({"name": "a", "parent": "w", "quat_xyzw": [1, 0, 0]})"),
         "\"quat_xyzw\" must be an array of 4 numbers [x, y, z, w]"},
        {frame(R"({"name": "a"})"), "rig.json: frames[1]: expected \"name\" and \"parent\" strings (frame 'a')"},
        {frame(R"({"name": 5, "parent": "w"})"), "rig.json: frames[1]: \"name\" must be a string"},
        {frame(R"([1, 2])"), "rig.json: frames[1]: expected an object"},
        {frame(R"({"name": "ok", "parent": "v"})"),
         "rig.json: frames[1]: frame 'ok' is defined twice (its parent is already 'w') (frame 'ok')"},
        {frame(R"({"name": "w", "parent": "ok"})"),
         "rig.json: frames[1]: frame 'w' with parent 'ok' closes a cycle: 'w' -> 'ok' -> 'w' (frame 'w')"},
        {frame(R"({"name": "a", "parent": ")" + std::string(300, 'p') + "\"}"), "parent name of 300 bytes (at most 256)"},
        {R"({"frames": [], "frames": []})", "rig.json: key 'frames' appears twice"},
        {R"({"frame": []})", "rig.json: unknown key 'frame' (expected \"frames\", \"from\", \"to\", \"comment\")"},
        {R"({"from": "a"})", "rig.json: expected an object with a \"frames\" array"},
        {R"([])", "rig.json: expected an object with a \"frames\" array"},
        {R"({"frames": [], "from": ""})", "rig.json: \"from\" '' is not a frame name"},
        {R"({"frames": [], "to": 3})", "rig.json: \"to\" must be a string"},
        {R"({"frames": [ {"name": )", "rig.json: byte offset 22: "},
        {"", "rig.json: byte offset 0: The document is empty."},
        {std::string(100000, '['), "rig.json: byte offset 64: nesting deeper than 64 levels"},
        {R"({"frames": [{"name": "a", "parent": "w", "pos": [0.)" + std::string(324, '0') + "1, 0, 0]}]}",
         "rig.json: byte offset 49: number out of range for a double"},
        {std::string("{\"frames\": []}\0 trailing", 24), "rig.json: byte offset 14: NUL byte"},
    };
    for (const auto& c : cases) EXPECT_CONTAINS(chain_error(c.text), c.message) << c.text.substr(0, 200);
}

TEST(ChainFile, FilesAreBoundedAndReportedByPath) {
    const fs::path dir = fs::temp_directory_path() / ("tframe_frame_tree_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string missing = (dir / "missing.json").string();
    EXPECT_CONTAINS(error_of([&] { (void)load_chain(missing); }), missing + ": cannot open the chain file");
    EXPECT_CONTAINS(error_of([&] { (void)load_chain(dir.string()); }), dir.string() + ": is a directory");
    const std::string big = (dir / "big.json").string();
    {
        std::ofstream out(big, std::ios::binary);
        const std::string block(1 << 20, ' ');
        for (std::size_t i = 0; i <= kMaxChainFileBytes >> 20; ++i) out << block;
    }
    EXPECT_CONTAINS(error_of([&] { (void)load_chain(big); }), big + ": the chain file is larger than 16 MiB");
    EXPECT_CONTAINS(error_of([&] { (void)parse_chain(std::string(kMaxChainFileBytes + 1, ' '), "x"); }),
                    "x: the chain file has 16777217 bytes (at most 16777216)");
    // Errors after loading name the file too.
    const std::string good = (dir / "good.json").string();
    std::ofstream(good) << R"({"frames": [{"name": "a", "parent": "b", "pos": [1e308, 0, 0]},
                                           {"name": "b", "parent": "c", "pos": [1e308, 0, 0]}]})";
    const ChainFile c = load_chain(good);
    EXPECT_EQ(error_of([&] { (void)c.tree.resolve("nosuch", "nosuch"); }), good + ": no frame 'nosuch' in the chain file");
    EXPECT_CONTAINS(error_of([&] { (void)c.tree.resolve("a", "c"); }), good + ": χ_{a,(c)} is not finite");
    fs::remove_all(dir);
}

}  // namespace
}  // namespace tframe::test
