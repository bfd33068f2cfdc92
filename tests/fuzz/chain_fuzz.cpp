// libFuzzer target: chain files (tframe::parse_chain, and the JSON screen under it).
// Any input must end in a FrameTreeError or a valid tree, never a crash, a hang or an
// allocation the input does not justify; a screened text must be a fixed point of the
// screen (its numbers are canonical); resolving any two frames of a valid tree must give
// a finite frame with the right names or a FrameTreeError.
//
// The first byte picks the mode: even, the rest is the file as is; odd, the rest drives
// a generator of structured JSON (objects and arrays nested to any depth, the chain
// file's keys, hostile numbers and names), so the fuzzer reaches the rules past the
// parser quickly.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "tframe/frame_tree.hpp"
#include "tframe/json_screen.hpp"

namespace {

class Generator {
public:
    Generator(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}

    std::string document() {
        std::string out;
        value(out, 0);
        return out;
    }

private:
    std::uint8_t next() { return p_ < end_ ? *p_++ : 0; }
    bool more() const { return p_ < end_; }

    void value(std::string& out, int depth) {
        if (depth > 200) return number(out);  // the generator's own recursion stays bounded
        const std::uint8_t op = next();
        switch (op % 8) {
            case 0:
            case 1: {  // an object of chain keys
                out += '{';
                for (int n = 0; more() && n < 12 && (next() % 4) != 0; ++n) {
                    if (n) out += ", ";
                    static const char* keys[] = {"frames", "name", "parent", "pos", "quat_wxyz", "rpy", "axis_angle_deg",
                                                 "from", "to", "comment", "rotation", "name"};
                    out += '"';
                    out += keys[next() % 12];
                    out += "\": ";
                    value(out, depth + 1);
                }
                out += '}';
                break;
            }
            case 2: {  // an array
                out += '[';
                for (int n = 0; more() && n < 16 && (next() % 4) != 0; ++n) {
                    if (n) out += ", ";
                    value(out, depth + 1);
                }
                out += ']';
                break;
            }
            case 3: {  // deep nesting in one go
                const std::size_t levels = std::size_t(next()) * 4;
                out.append(levels, op & 8 ? '[' : '{');
                break;
            }
            case 4:
            case 5: {  // a name
                static const char* names[] = {"a", "b", "c", "world", "", "a\\u0000b", "tool", "b"};
                out += '"';
                out += names[next() % 8];
                out += '"';
                break;
            }
            default: number(out); break;
        }
    }

    void number(std::string& out) {
        static const char* forms[] = {"0", "-0", "1", "1e308", "1.8e308", "1e-325", "2.4703282292062327e-324",
                                      "4.9406564584124654e-324", "0.1", "-1e-310", "90", "1e154", "NaN", "01",
                                      "1.", "18446744073709551616"};
        const std::uint8_t k = next();
        if (k < 200) {
            out += forms[k % 16];
        } else {  // "0." + zeros + "1", or a long mantissa with an exponent
            const std::size_t zeros = std::size_t(next()) * 2;
            if (k & 1) {
                out += "0." + std::string(zeros, '0') + "1";
            } else {
                out += "1.";
                for (std::size_t i = 0; i < zeros / 4 + 1; ++i) out += char('0' + next() % 10);
                out += "e" + std::to_string(int(next()) - 128);
            }
        }
    }

    const std::uint8_t* p_;
    const std::uint8_t* end_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::string text = (data[0] & 1) ? Generator(data + 1, size - 1).document()
                                           : std::string(reinterpret_cast<const char*>(data) + 1, size - 1);
    try {
        const tframe::ScreenedJson s = tframe::screen_json(text);
        if (tframe::screen_json(s.text()).text() != s.text()) __builtin_trap();  // canonical numbers
    } catch (const tframe::JsonScreenError&) {
    }
    try {
        const tframe::ChainFile c = tframe::parse_chain(text, "fuzz.json");
        const auto& t = c.tree;
        if (t.size() == 0) return 0;
        for (std::size_t i = 0; i + 1 < size && i < 16; i += 2) {
            const auto a = tframe::FrameId(data[i] % t.size()), b = tframe::FrameId(data[i + 1] % t.size());
            try {
                const auto f = t.resolve(a, b);
                if (f.child() != t.name(a) || f.parent() != t.name(b) || !f.value().pos().allFinite())
                    __builtin_trap();
            } catch (const tframe::FrameTreeError&) {
            }
        }
        if (c.from && c.to) {
            try {
                (void)t.resolve(*c.from, *c.to);
            } catch (const tframe::FrameTreeError&) {
            }
        }
    } catch (const tframe::FrameTreeError&) {
    }
    return 0;
}
