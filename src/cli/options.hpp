// src/cli/options.hpp - option parsing shared by every command (main.cpp: info and
// transform; fk.cpp, trajectory.cpp, deskew.cpp): `--name value` options, `--flag` flags,
// positionals, the number formats of option values, and the first line of a CSV table.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "tframe/detail/read_number.hpp"

namespace tframe::cli {

/// A usage error: exit code 2 with the command's usage text.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct ParsedArgs {
    std::vector<std::string> positional;
    std::map<std::string, std::vector<std::string>> values;  ///< every value given, in order
    std::set<std::string> flags;

    bool has(const std::string& k) const { return values.count(k) != 0; }
    /// The one value of k (a second one is a usage error unless repeatable).
    const std::string& one(const std::string& k) const {
        const auto& v = values.at(k);
        if (v.size() != 1) throw UsageError(k + " is given twice");
        return v.front();
    }
};

/// argv[2..]: options from `with_value`, flags from `flags`; `repeatable` options may
/// be given more than once.
inline ParsedArgs parse_args(int argc, char** argv, const std::set<std::string>& with_value,
                             const std::set<std::string>& flags, const std::set<std::string>& repeatable = {}) {
    ParsedArgs p;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (flags.count(a)) {
            if (!p.flags.insert(a).second) throw UsageError(a + " is given twice");
        } else if (a.size() > 1 && a[0] == '-') {
            if (!with_value.count(a)) throw UsageError("unknown option '" + a + "'");
            if (i + 1 >= argc) throw UsageError(a + " needs a value");
            auto& v = p.values[a];
            if (!v.empty() && !repeatable.count(a)) throw UsageError(a + " is given twice");
            v.push_back(argv[++i]);
        } else {
            p.positional.push_back(a);
        }
    }
    return p;
}

/// Drops a UTF-8 byte-order mark from the first line of a CSV table (spreadsheets write
/// one): the header's first name is then read as written.
inline void drop_utf8_bom(std::string& first_line) {
    if (first_line.rfind("\xEF\xBB\xBF", 0) == 0) first_line.erase(0, 3);
}

/// `count` comma-separated finite numbers, each optionally with one leading '+' (a usage
/// error otherwise).
inline std::vector<double> parse_numbers(const std::string& what, const std::string& text, std::size_t count) {
    const std::string expected =
        count == 1 ? std::string("a finite number") : std::to_string(count) + " comma-separated numbers";
    std::vector<double> v;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = std::min(text.find(',', start), text.size());
        double x = 0;
        if (detail::read_number(std::string_view(text).substr(start, end - start), x) != detail::NumberText::number ||
            !std::isfinite(x))
            throw UsageError(what + ": expected " + expected + ", got '" + text + "'");
        v.push_back(x);
        start = end + 1;
    }
    if (v.size() != count) throw UsageError(what + ": expected " + expected + ", got '" + text + "'");
    return v;
}

/// A whole number from lo to hi, in decimal digits (a usage error otherwise).
inline std::size_t parse_whole(const std::string& what, const std::string& text, std::size_t lo, std::size_t hi) {
    std::size_t v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v < lo || v > hi)
        throw UsageError(what + ": expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                         ", got '" + text + "'");
    return v;
}

/// --threads N: a whole number from 1 to 1024.
inline std::size_t parse_threads(const std::string& text) { return parse_whole("--threads", text, 1, 1024); }

}  // namespace tframe::cli
