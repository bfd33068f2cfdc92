// tframe/detail/read_number.hpp - private to the library and its tools: how a text reads
// as a double, the one rule of the numeric inputs of the files (TUM poses, times, joint
// tables) and the command line's options.
#pragma once

#include <charconv>
#include <string_view>
#include <system_error>

namespace tframe::detail {

enum class NumberText { number, out_of_range, not_a_number };

/// std::from_chars's decimal syntax (inf and nan included: whether a value may be
/// infinite is the caller's to say), the whole text, with one optional leading '+'
/// ("+1"; "+-1", "++1" and "+" are not numbers).
inline NumberText read_number(std::string_view text, double& value) {
    if (text.size() > 1 && text[0] == '+' && text[1] != '+' && text[1] != '-') text.remove_prefix(1);
    const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
    if (r.ptr != text.data() + text.size() || text.empty()) return NumberText::not_a_number;
    if (r.ec == std::errc::result_out_of_range) return NumberText::out_of_range;
    return r.ec == std::errc() ? NumberText::number : NumberText::not_a_number;
}

/// What a text that is not a number is not: "within the range of a double" or "a number".
inline const char* number_problem(NumberText r) {
    return r == NumberText::out_of_range ? "within the range of a double" : "a number";
}

}  // namespace tframe::detail
