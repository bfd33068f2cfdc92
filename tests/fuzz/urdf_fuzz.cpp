// libFuzzer target: URDF text (tframe::parse_urdf_description, then Robot<double> from
// the description), on a thread of 512 KiB of stack as a Python thread or a small
// pthread would call it. Any input must end in a robot or a RobotError, never a crash,
// a stack overflow, a hang or an allocation the input does not justify.
//
// The bounds on what urdfdom is given are counts of bytes ('<', '=', the size; see
// src/robot/urdf.cpp), so nothing around a tag can hide it from them. The generator
// builds what XML readers disagree on, around URDF's own elements: declarations with
// quotes holding '>' and '?', <?XML, comments and CDATA holding tags, DOCTYPEs with
// internal subsets, quoted values holding '<' and '>', every white-space byte (and
// NUL, 0x85, 0xA0) around tag and attribute names, deep nesting, long chains of joints,
// many attributes, and pieces past the bounds.
//
// The first byte picks the mode: even, the rest is the file as is; odd, the rest drives
// the generator.
#include <pthread.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "tframe/robot.hpp"

namespace {

class Generator {
public:
    Generator(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}

    std::string document() {
        std::string out;
        for (int n = next() % 4; n > 0; --n) prolog(out);
        const std::uint8_t robot = next();
        if (robot % 8 == 0) {
            out += "<robot>";
        } else {
            out += robot % 8 == 1 ? "<ROBOT" : "<robot";
            out += ws();
            out += "name=" + quoted("r");
            if (robot & 8) out += ws() + "xmlns:xacro=" + quoted(value());
            out += ws() + ">";
        }
        for (int n = 0; more() && n < 64; ++n) item(out, 0);
        const std::uint8_t end = next();
        if (end % 4 == 1) out += "</robot" + ws() + ">";
        else if (end % 4 != 0) out += "</robot>";
        if (end & 4) prolog(out);  // something after the root element
        return out;
    }

private:
    std::uint8_t next() { return p_ < end_ ? *p_++ : 0; }
    bool more() const { return p_ < end_; }

    /// Zero to three bytes of white space, as C's isspace knows it, or bytes that some
    /// readers take for it.
    std::string ws() {
        static const char* const bytes[] = {" ", "\t", "\n", "\r", "\f", "\v", "\r\n", "\xA0", "\x85", " "};
        std::string s;
        const std::uint8_t k = next();
        for (int i = 0; i < k % 4; ++i) s += bytes[(k / 4 + i) % 10];
        if (k == 255) s += std::string(1, '\0');  // (TinyXML stops at a NUL)
        return s;
    }

    std::string value() {
        static const char* const values[] = {"1.0", ">", "?>", "<a>", "a'b", "a\"b", "-->", "]]>", "&lt;joint&gt;",
                                             "&#x3C;a&#62;", "0 0 1", "", "<joint name='j'>", "/>", "UTF-8", "&"};
        return values[next() % 16];
    }
    std::string quoted(const std::string& v) {
        const std::uint8_t k = next();
        if (k % 8 == 7) return v;  // unquoted (TinyXML reads it to the next white space)
        const char q = k & 1 ? '\'' : '"';
        return q + v + q;
    }
    std::string name(const char* prefix) {
        const std::uint8_t k = next();
        if (k >= 250) return k == 250 ? "" : "a&amp;b";
        return prefix + std::to_string(k % 8);
    }

    /// Text that a comment, CDATA or declaration holds: tags that must not count as ones.
    std::string inner() {
        static const char* const pieces[] = {"<a>", "<joint name='x' type='fixed'>", "</robot>", "<!--", "-", "?>",
                                             ">", "<![CDATA[", "]]", "<link name='l9'/>"};
        std::string s;
        for (int n = next() % 6; n > 0; --n) s += pieces[next() % 10];
        return s;
    }

    void prolog(std::string& out) {
        switch (next() % 10) {
            case 0: out += "<?xml" + ws() + "version=" + quoted(value()) + ws() + "?>"; break;
            case 1: out += "<?XML version=\">\" <!-- ?>"; break;  // issue 23's declaration
            case 2: out += "<?xml version=\"1.0\" encoding=" + quoted(value()) + " standalone='yes'?>"; break;
            case 3: out += "<?xml-stylesheet href=\"a>b\"?>"; break;
            case 4: out += "<!--" + inner() + "-->"; break;
            case 5: out += "<![CDATA[" + inner() + "]]>"; break;
            case 6:
                out += "<!DOCTYPE robot [<!ELEMENT robot ANY><!ATTLIST link name CDATA #REQUIRED><!ENTITY e \"<a>\">" +
                       inner() + "]>";
                break;
            case 7: out += "<!x [>"; break;
            case 8: out += "\xEF\xBB\xBF"; break;  // a byte-order mark
            default: out += "<?" + inner() + "?>"; break;
        }
    }

    void joint(std::string& out, const std::string& n, const std::string& parent, const std::string& child,
               const std::string& w) {
        static const char* const types[] = {"fixed", "revolute", "continuous", "prismatic", "floating", "planar",
                                            "ball", ""};
        out += "<joint" + w + "name=" + quoted(n) + w + "type=" + quoted(types[next() % 8]) + w + ">";
        out += "<parent" + w + "link=" + quoted(parent) + w + "/><child" + w + "link=" + quoted(child) + "/>";
        const std::uint8_t extra = next();
        if (extra & 1) out += "<axis xyz=" + quoted(extra & 2 ? "0 0 0" : "0 0 1") + "/>";
        if (extra & 4) out += "<origin xyz='0 0 1e39' rpy=" + quoted(value()) + "/>";
        if (extra & 8) out += "<mimic joint=" + quoted(name("j")) + " multiplier='1e200'/>";
        if (extra & 16) out += "<limit lower='-1' upper='1' effort='1' velocity='1'/>";
        out += "</joint" + w + ">";
    }

    void item(std::string& out, int depth) {
        const std::uint8_t op = next();
        switch (op % 12) {
            case 0:
            case 1: {
                out += "<link" + ws() + "name=" + quoted(name("l")) + ws();
                if (op & 16) {
                    out += "/>";
                } else {
                    out += ">";
                    if (depth < 8) item(out, depth + 1);
                    out += "</link>";
                }
                break;
            }
            case 2:
            case 3: joint(out, name("j"), name("l"), name("l"), ws()); break;
            case 4: {  // a chain of joints, one white space throughout
                const std::size_t n = std::size_t(next()) * 8;
                const std::string w = ws();
                out += "<link name='c0'/>";
                for (std::size_t i = 0; i < n; ++i) {
                    out += "<link name='c" + std::to_string(i + 1) + "'/>";
                    joint(out, "cj" + std::to_string(i), "c" + std::to_string(i), "c" + std::to_string(i + 1), w);
                }
                break;
            }
            case 5: {  // deep nesting, closed or left open
                const std::size_t n = std::size_t(next()) * 8;
                const std::string tag = op & 16 ? "a" : "link";
                for (std::size_t i = 0; i < n; ++i) out += "<" + tag + ws() + ">";
                if (op & 32)
                    for (std::size_t i = 0; i < n; ++i) out += "</" + tag + ">";
                break;
            }
            case 6: {  // past the bounds: '<' (nesting or joints after a form feed) or '='
                const std::uint8_t k = next();
                if (k % 3 == 0) {
                    for (int i = 0; i < 16400; ++i) out += "<a>";
                } else if (k % 3 == 1) {
                    for (int i = 0; i < 4100; ++i)
                        out += "<joint\fname='" + std::to_string(i) + "' type='fixed'><parent link='l0'/>"
                               "<child link='x" + std::to_string(i) + "'/></joint>";
                } else {
                    out += "<gazebo";
                    for (int i = 0; i < 32800; ++i) out += " a" + std::to_string(i) + "=''";
                    out += "/>";
                }
                break;
            }
            case 7: {  // many attributes on one element
                out += "<gazebo";
                const std::size_t n = std::size_t(next()) * 16;
                for (std::size_t i = 0; i < n; ++i) out += ws() + "a" + std::to_string(i % (op & 16 ? 8 : n)) + "=''";
                out += "/>";
                break;
            }
            case 8: prolog(out); break;
            case 9: {  // a quoted value holding tags
                out += "<gazebo note=" + quoted(inner()) + ws() + "other=" + quoted(value()) + "/>";
                break;
            }
            case 10: {  // joints inside other blocks, which are not the robot's
                out += op & 16 ? "<transmission name='t'>" : "<gazebo>";
                joint(out, name("j"), name("l"), name("l"), ws());
                out += op & 16 ? "</transmission>" : "</gazebo>";
                break;
            }
            default: {  // a few bytes of the input as they are
                for (int n = next() % 16; n > 0 && more(); --n) out += char(next());
                break;
            }
        }
    }

    const std::uint8_t* p_;
    const std::uint8_t* end_;
};

void parse(const std::string& text) {
    try {
        const tframe::RobotDescription d = tframe::parse_urdf_description(text, "fuzz.urdf");
        try {
            (void)tframe::Robot<double>(d);
        } catch (const tframe::RobotError&) {
        }
    } catch (const tframe::RobotError&) {
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    std::string text = (data[0] & 1) ? Generator(data + 1, size - 1).document()
                                     : std::string(reinterpret_cast<const char*>(data) + 1, size - 1);
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstacksize(&attr, std::size_t(512) << 10);
    pthread_t thread;
    void* (*const body)(void*) = [](void* t) -> void* {
        parse(*static_cast<std::string*>(t));
        return nullptr;
    };
    if (pthread_create(&thread, &attr, body, &text) != 0) __builtin_trap();
    pthread_join(thread, nullptr);
    pthread_attr_destroy(&attr);
    return 0;
}
