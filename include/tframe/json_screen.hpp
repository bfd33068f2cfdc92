// tframe/json_screen.hpp - screens untrusted JSON text before RapidJSON 1.1.0 parses it
// (tframe::load_json, inside cereal, and the chain files of the frame tree).
//
//   const tframe::ScreenedJson s = tframe::screen_json(untrusted);   // throws JsonScreenError
//   doc.Parse<rapidjson::kParseFullPrecisionFlag>(s.text().data(), s.text().size());
//   if (doc.HasParseError()) report(s.original_offset(doc.GetErrorOffset()));
//
// What RapidJSON 1.1.0 gets wrong, measured against std::from_chars (correctly rounded)
// on generated number strings, with kParseFullPrecisionFlag (what cereal sets):
//
//   - below the smallest subnormal, 2⁻¹⁰⁷⁴ ≈ 4.94e-324, it returns garbage: "1e-324" is
//     −NaN, "0." + 324 zeros + "1" (1e-325) is −2.2e307, 1e-347 is −1.5e284, and from
//     about 348 zeros on it reads out of its table of powers of ten (SIGSEGV);
//     "2.4703282292062327e-324" (just below half of 2⁻¹⁰⁷⁴, so 0) comes back as 2⁻¹⁰⁷⁴;
//   - above the largest double it does not fail: "1.8e308" is NaN, "1.7976931348623159e308"
//     is inf ("1e309" is an error);
//   - mantissas longer than 19 digits are 1 ulp off in about 2 of 10⁵ cases (random
//     20-59 digit mantissas, exponents ±300);
//   - "-0" is read as the integer 0: the sign is lost;
//   - nesting is parsed by recursion and the DOM is destroyed by recursion: 200 000 '['
//     overflow the stack.
//   Without kParseFullPrecisionFlag (RapidJSON's default) about 30 % of 17-digit numbers
//   are off by 1-2 ulp: parse screened text with that flag.
//   Every other input tried parses exactly, in particular the shortest round-trip form of
//   every double: 1.4·10⁷ values (random bit patterns, subnormals, the ends of every
//   binade, every power of two and ten and its neighbours, ±0, ±max, min, denorm_min)
//   with no error (tests/frame_tree_test.cpp repeats this on each build).
//
// So the screen rewrites each number to a form RapidJSON parses exactly (the rule below),
// rejects what no double can hold, and bounds the nesting depth. It changes nothing else:
// strings, whitespace and punctuation pass through byte for byte; checking the rest of the
// syntax is left to the parser.
#pragma once

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "tframe/error.hpp"

namespace tframe {

/// The nesting depth screen_json allows by default: arrays and objects inside one
/// another, counting the outermost as 1.
inline constexpr std::size_t kJsonMaxDepth = 64;

/// Thrown by screen_json; what() names the byte offset (in the text given to it) and what
/// was expected, e.g. "byte offset 64: nesting deeper than 64 levels".
class JsonScreenError : public FormatError {
public:
    JsonScreenError(std::size_t offset, const std::string& message)
        : FormatError("byte offset " + std::to_string(offset) + ": " + message), offset_(offset) {}
    /// Where in the original text.
    std::size_t offset() const { return offset_; }

private:
    std::size_t offset_;
};

/// The screened text, and the way back from its byte offsets to the original's (to report
/// a parser's error where the user's file has it).
class ScreenedJson {
public:
    const std::string& text() const { return text_; }
    /// The byte offset in the original text of byte `offset` of text(): exact outside
    /// rewritten numbers, the start of the number inside one.
    std::size_t original_offset(std::size_t offset) const {
        std::size_t lo = 0, hi = rewrites_.size();  // last rewrite starting at or before offset
        while (lo < hi) {
            const std::size_t mid = (lo + hi) / 2;
            if (rewrites_[mid].screened <= offset)
                lo = mid + 1;
            else
                hi = mid;
        }
        if (lo == 0) return offset;
        const Rewrite& r = rewrites_[lo - 1];
        if (offset < r.screened + r.screened_length) return r.original;
        return offset - (r.screened + r.screened_length) + (r.original + r.original_length);
    }

private:
    struct Rewrite {
        std::size_t screened, screened_length, original, original_length;
    };
    friend ScreenedJson screen_json(std::string_view, std::size_t);
    std::string text_;
    std::vector<Rewrite> rewrites_;
};

namespace detail {

/// The length of the JSON number at s[0] (RFC 8259: -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?),
/// or 0 if s does not start with one.
inline std::size_t json_number_length(std::string_view s, bool& integer) {
    std::size_t i = 0;
    const auto digit = [&](std::size_t k) { return k < s.size() && s[k] >= '0' && s[k] <= '9'; };
    const auto digits = [&] {
        const std::size_t start = i;
        while (digit(i)) ++i;
        return i > start;
    };
    integer = true;
    if (i < s.size() && s[i] == '-') ++i;
    if (!digit(i)) return 0;
    if (s[i] == '0')
        ++i;
    else
        digits();
    if (i < s.size() && s[i] == '.') {
        ++i;
        integer = false;
        if (!digits()) return 0;
    }
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
        ++i;
        integer = false;
        if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
        if (!digits()) return 0;
    }
    return i;
}

/// The decimal order of magnitude of a valid, non-zero JSON number token (the exponent of
/// its first significant digit), saturated to ±10⁹.
inline long json_decimal_order(std::string_view token) {
    const std::size_t e = token.find_first_of("eE");
    const std::string_view mantissa = token.substr(0, e);
    long exponent = 0;
    if (e != std::string_view::npos) {
        std::size_t k = e + 1;
        const bool negative = token[k] == '-';
        if (token[k] == '-' || token[k] == '+') ++k;
        for (; k < token.size(); ++k) exponent = std::min(exponent * 10 + (token[k] - '0'), 1000000000L);
        if (negative) exponent = -exponent;
    }
    const std::size_t point = std::min(mantissa.find('.'), mantissa.size());
    const std::size_t first = mantissa.find_first_of("123456789");
    if (first == std::string_view::npos) return 0;
    const long order = first < point ? long(point - first) - 1 : -long(first - point);
    return exponent + order;
}

/// An integer RapidJSON reads exactly as int64 or uint64 (it never rounds those).
inline bool json_exact_integer(std::string_view token) {
    if (token == "-0") return false;  // read as the integer 0: the sign would be lost
    const char* end = token.data() + token.size();
    if (token[0] == '-') {
        std::int64_t v;
        const auto r = std::from_chars(token.data(), end, v);
        return r.ec == std::errc() && r.ptr == end;
    }
    std::uint64_t v;
    const auto r = std::from_chars(token.data(), end, v);
    return r.ec == std::errc() && r.ptr == end;
}

}  // namespace detail

/// Screens untrusted JSON text for RapidJSON 1.1.0. Returns the text with
///
/// - every number token rewritten by this rule: an integer (no fraction, no exponent)
///   that fits int64 or uint64 stays as written, as RapidJSON reads those exactly as
///   integers; any other number x becomes the shortest decimal that reads back as the
///   double nearest to x, std::to_chars(std::from_chars(x)), with ".0" appended when
///   that has neither '.' nor an exponent (so a fractional or exponent token stays a
///   double, and −0 keeps its sign: "-0" becomes "-0.0"). Such forms RapidJSON parses,
///   with kParseFullPrecisionFlag, to exactly that double (tested over 1.4·10⁷ values,
///   above). The value of the token is therefore the correctly rounded double, as
///   std::from_chars gives, whatever the parser's flaws;
/// - everything else byte for byte.
///
/// Throws JsonScreenError, naming the byte offset, for
///
/// - nesting of arrays and objects deeper than max_depth (RapidJSON's parser and DOM
///   destructor recurse once per level);
/// - a number no double holds: above the largest double after rounding (±1.8e308), or
///   not zero but below half of the smallest subnormal (so that it would round to 0:
///   "1e-400"; zero itself, with any exponent, is fine);
/// - a malformed number ("01", "1.", ".5", "+1", "1e", "--1": RapidJSON would read a
///   prefix of it first);
/// - a NUL byte (RapidJSON's streams end the text there and ignore the rest).
///
/// Strings are skipped with their escapes; "NaN", "Infinity" and "-Infinity" (which
/// cereal writes for non-finite values) pass through unchanged, for the parser to accept
/// or reject. Time and memory are linear in the size of the text; the result is at most
/// twice as long.
[[nodiscard]] inline ScreenedJson screen_json(std::string_view text, std::size_t max_depth = kJsonMaxDepth) {
    ScreenedJson out;
    out.text_.reserve(text.size() + text.size() / 8 + 16);
    std::size_t depth = 0;
    std::size_t i = 0;
    const auto nul = [&](std::size_t at) { throw JsonScreenError(at, "NUL byte (not allowed in JSON)"); };
    while (i < text.size()) {
        const char c = text[i];
        if (c == '"') {  // a string, to its closing quote (or the end: the parser reports that)
            std::size_t j = i + 1;
            while (j < text.size() && text[j] != '"') {
                if (text[j] == '\0') nul(j);
                if (text[j] == '\\' && j + 1 < text.size()) {
                    if (text[j + 1] == '\0') nul(j + 1);
                    ++j;
                }
                ++j;
            }
            j = std::min(j + 1, text.size());
            out.text_.append(text.substr(i, j - i));
            i = j;
        } else if (c == '[' || c == '{') {
            if (++depth > max_depth)
                throw JsonScreenError(i, "nesting deeper than " + std::to_string(max_depth) + " levels");
            out.text_.push_back(c);
            ++i;
        } else if (c == ']' || c == '}') {
            if (depth > 0) --depth;
            out.text_.push_back(c);
            ++i;
        } else if (c == '-' || (c >= '0' && c <= '9')) {
            if (text.substr(i, 9) == "-Infinity") {
                out.text_.append("-Infinity");
                i += 9;
                continue;
            }
            bool integer = false;
            const std::size_t n = detail::json_number_length(text.substr(i), integer);
            std::size_t end = i + n;  // the whole run of number characters, for the message
            while (end < text.size() && (text[end] == '-' || text[end] == '+' || text[end] == '.' ||
                                         text[end] == 'e' || text[end] == 'E' || (text[end] >= '0' && text[end] <= '9')))
                ++end;
            const std::string_view run = text.substr(i, std::min<std::size_t>(end - i, 40));
            const std::string shown = std::string(run) + (end - i > 40 ? "..." : "");
            if (n == 0 || end != i + n) throw JsonScreenError(i, "malformed number '" + shown + "'");
            const std::string_view token = text.substr(i, n);
            if (integer && detail::json_exact_integer(token)) {
                out.text_.append(token);
            } else {
                double x = 0;
                const auto r = std::from_chars(token.data(), token.data() + token.size(), x);
                if (r.ec == std::errc::result_out_of_range)
                    throw JsonScreenError(i, "number out of range for a double ('" + shown + "'): " +
                                                 (detail::json_decimal_order(token) < 0
                                                      ? "not zero, but below half of the smallest, 4.9e-324"
                                                      : "above the largest, 1.8e308"));
                if (r.ec != std::errc() || r.ptr != token.data() + token.size())
                    throw JsonScreenError(i, "malformed number '" + shown + "'");
                char buf[32];
                const auto w = std::to_chars(buf, buf + sizeof buf, x);
                std::string_view canonical(buf, std::size_t(w.ptr - buf));
                const std::size_t at = out.text_.size();
                out.text_.append(canonical);
                if (canonical.find_first_of(".e") == std::string_view::npos) out.text_.append(".0");
                if (std::string_view(out.text_).substr(at) != token)
                    out.rewrites_.push_back({at, out.text_.size() - at, i, n});
            }
            i += n;
        } else {
            if (c == '\0') nul(i);
            out.text_.push_back(c);
            ++i;
        }
    }
    return out;
}

}  // namespace tframe
