// src/frame_tree.cpp - chain files: JSON text to a FrameTree<double> (the format and its
// rules are in include/tframe/frame_tree.hpp).
//
// RapidJSON is used in a namespace of its own here, so that its templates, instantiated
// with this file's settings, never mix with another translation unit's copy (cereal's
// defines other assertion and parse macros).
#define RAPIDJSON_NAMESPACE tframe_chain_rapidjson
#define RAPIDJSON_NAMESPACE_BEGIN namespace tframe_chain_rapidjson {
#define RAPIDJSON_NAMESPACE_END }
#include <rapidjson/document.h>
#include <rapidjson/error/en.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "src/input_file.hpp"
#include "tframe/frame_graph.hpp"
#include "tframe/frame_tree.hpp"
#include "tframe/json_screen.hpp"
#include "tframe/rotations.hpp"

namespace tframe {
namespace {

namespace rj = tframe_chain_rapidjson;

using Vec3d = Vec3<double>;
using Quatd = Quat<double>;

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw FrameTreeError(where + ": " + what); }

std::string shown(std::string_view s) {
    std::string out = "'";
    for (const char c : s.substr(0, 64)) out += c == '\0' ? std::string("\\0") : std::string(1, c);
    return out + (s.size() > 64 ? "...'" : "'");
}

/// Every key of the object is one of `allowed`, and none appears twice.
void check_keys(const rj::Value& object, std::initializer_list<std::string_view> allowed, const std::string& where) {
    std::set<std::string, std::less<>> seen;
    for (auto m = object.MemberBegin(); m != object.MemberEnd(); ++m) {
        const std::string_view key(m->name.GetString(), m->name.GetStringLength());
        if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
            std::string list;
            for (const std::string_view a : allowed) list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
            fail(where, "unknown key " + shown(key) + " (expected " + list + ")");
        }
        if (!seen.emplace(key).second) fail(where, "key " + shown(key) + " appears twice");
    }
}

const rj::Value* member(const rj::Value& object, const char* key) {
    const auto it = object.FindMember(key);
    return it == object.MemberEnd() ? nullptr : &it->value;
}

std::string string_of(const rj::Value& v, const std::string& where, const char* key) {
    if (!v.IsString()) fail(where, std::string("\"") + key + "\" must be a string");
    return std::string(v.GetString(), v.GetStringLength());  // keeps a NUL, for the name check to see
}

std::vector<double> numbers_of(const rj::Value& v, std::size_t n, const std::string& where, const char* key,
                               const char* meaning) {
    if (!v.IsArray() || v.Size() != n)
        fail(where, std::string("\"") + key + "\" must be an array of " + std::to_string(n) + " numbers " + meaning);
    std::vector<double> out;
    for (const auto& x : v.GetArray()) {
        if (!x.IsNumber())
            fail(where, std::string("\"") + key + "\" must be an array of " + std::to_string(n) + " numbers " + meaning);
        const double d = x.GetDouble();
        if (!std::isfinite(d)) fail(where, std::string("\"") + key + "\" holds a value that is not finite");
        out.push_back(d);
    }
    return out;
}

/// The keys of a frame's rotation: the quaternion's order and the angle's unit in the name.
constexpr std::string_view kRotationKeys[] = {"quat_wxyz", "quat_xyzw", "rpy", "axis_angle_rad",
                                              "axis_angle_deg"};

/// The spellings chain files no longer take, refused with the key that replaced them
/// (before the unknown-key check, whose message would not say).
void refuse_renamed_keys(const rj::Value& object, const std::string& where) {
    if (member(object, "rot") || member(object, "quat"))
        fail(where, std::string("the key \"") + (member(object, "rot") ? "rot" : "quat") +
                        "\" is no longer read: the quaternion's order is in its name: \"quat_wxyz\": [w, x, y, z] or "
                        "\"quat_xyzw\": [x, y, z, w]");
    if (member(object, "axis_angle"))
        fail(where, "the key \"axis_angle\" is no longer read: the angle's unit is in its name: \"axis_angle_deg\": "
                    "[x, y, z, degrees] or \"axis_angle_rad\": [x, y, z, radians]");
}

Frame<double> frame_of(const rj::Value& f, const std::string& where) {
    Vec3d pos = Vec3d::Zero();
    if (const auto* p = member(f, "pos")) {
        const auto v = numbers_of(*p, 3, where, "pos", "[x, y, z]");
        pos = Vec3d(v[0], v[1], v[2]);
    }
    const rj::Value* given = nullptr;
    std::string_view key;
    for (const std::string_view k : kRotationKeys)
        if (const rj::Value* v = member(f, std::string(k).c_str())) {
            if (given)
                fail(where, "give at most one of \"quat_wxyz\", \"quat_xyzw\", \"rpy\", \"axis_angle_rad\" and "
                            "\"axis_angle_deg\"");
            given = v, key = k;
        }
    try {
        Quatd q = Quatd::Identity();
        if (key == "quat_wxyz") {
            const auto v = numbers_of(*given, 4, where, "quat_wxyz", "[w, x, y, z]");
            q = Quatd(v[0], v[1], v[2], v[3]);
        } else if (key == "quat_xyzw") {
            const auto v = numbers_of(*given, 4, where, "quat_xyzw", "[x, y, z, w]");
            q = Quatd(v[3], v[0], v[1], v[2]);
        } else if (key == "rpy") {
            const auto v = numbers_of(*given, 3, where, "rpy", "[roll, pitch, yaw] (radians)");
            q = quat_from_rpy(v[0], v[1], v[2]);
        } else if (key == "axis_angle_rad") {
            const auto v = numbers_of(*given, 4, where, "axis_angle_rad", "[x, y, z, radians]");
            q = quat_from_axis_angle(Vec3d(v[0], v[1], v[2]), v[3]);
        } else if (key == "axis_angle_deg") {
            const auto v = numbers_of(*given, 4, where, "axis_angle_deg", "[x, y, z, degrees]");
            q = quat_from_axis_angle_degrees(Vec3d(v[0], v[1], v[2]), v[3]);
        }
        return Frame<double>(pos, q);
    } catch (const std::invalid_argument& e) {
        fail(where, e.what());
    }
}

}  // namespace

namespace {

Interp interp_of(const rj::Value& entry, const std::string& where) {
    const rj::Value* v = member(entry, "interp");
    if (!v) return Interp::cubic;
    const std::string s = string_of(*v, where, "interp");
    if (s == "linear") return Interp::linear;
    if (s == "cubic") return Interp::cubic;
    fail(where, "\"interp\" is " + shown(s) + " (expected \"linear\" or \"cubic\")");
}

Extrapolation extrapolation_of(const rj::Value& entry, const std::string& where) {
    const rj::Value* v = member(entry, "extrapolation");
    if (!v) return Extrapolation::none;
    const std::string s = string_of(*v, where, "extrapolation");
    if (s == "none") return Extrapolation::none;
    if (s == "clamp") return Extrapolation::clamp;
    if (s == "extend") return Extrapolation::extend;
    fail(where, "\"extrapolation\" is " + shown(s) + " (expected \"none\", \"clamp\" or \"extend\")");
}

/// A required (or optional) string of an entry: a path or a frame name, 1 to 4096 bytes, no NUL.
std::string text_of(const rj::Value& entry, const char* key, const std::string& where, bool required = true) {
    const rj::Value* v = member(entry, key);
    if (!v) {
        if (required) fail(where, std::string("expected \"") + key + "\" (a string)");
        return {};
    }
    std::string s = string_of(*v, where, key);
    if ((required && s.empty()) || s.size() > 4096 || s.find('\0') != std::string::npos)
        fail(where, std::string("\"") + key + "\" " + shown(s) + " must be 1 to 4096 bytes without NUL");
    return s;
}

const rj::Value* entries_of(const rj::Value& doc, const char* key, const std::string& source) {
    const rj::Value* v = member(doc, key);
    if (!v) return nullptr;
    if (!v->IsArray()) fail(source, std::string("\"") + key + "\" must be an array of objects");
    if (v->Size() > kMaxGraphEntries)
        fail(source, std::string("\"") + key + "\" has " + std::to_string(v->Size()) + " entries (at most " +
                         std::to_string(kMaxGraphEntries) + ")");
    return v;
}

GraphFile parse_file(std::string_view text, const std::string& source, bool graph) {
    if (text.size() > kMaxChainFileBytes)
        fail(source, "the chain file has " + std::to_string(text.size()) + " bytes (at most " +
                         std::to_string(kMaxChainFileBytes) + ")");
    std::optional<ScreenedJson> screened;
    try {
        screened = screen_json(text);
    } catch (const JsonScreenError& e) {
        fail(source, e.message());
    }
    rj::Document doc;
    doc.Parse<rj::kParseFullPrecisionFlag>(screened->text().data(), screened->text().size());
    if (doc.HasParseError())
        fail(source, "byte offset " + std::to_string(screened->original_offset(doc.GetErrorOffset())) + ": " +
                         rj::GetParseError_En(doc.GetParseError()));
    if (!doc.IsObject()) fail(source, "expected an object with a \"frames\" array");
    if (graph)
        check_keys(doc, {"frames", "robots", "trajectories", "from", "to", "comment"}, source);
    else
        check_keys(doc, {"frames", "from", "to", "comment"}, source);
    const rj::Value* frames = member(doc, "frames");
    // (a graph file may have robots or trajectories and no frames)
    if (frames ? !frames->IsArray() : !(graph && (member(doc, "robots") || member(doc, "trajectories"))))
        fail(source, "expected an object with a \"frames\" array");

    GraphFile file;
    ChainFile& chain = file.chain;
    std::size_t index = 0;
    const rj::Value no_frames(rj::kArrayType);
    for (const auto& f : (frames ? *frames : no_frames).GetArray()) {
        // Messages read "rig.json: frames[3]: <what> (frame 'scanner')".
        const std::string where = source + ": frames[" + std::to_string(index++) + "]";
        std::string label;
        try {
            if (!f.IsObject()) fail(where, "expected an object {\"name\": ..., \"parent\": ..., ...}");
            const rj::Value* name = member(f, "name");
            if (name && name->IsString())
                label = " (frame " + shown(std::string_view(name->GetString(), name->GetStringLength())) + ")";
            refuse_renamed_keys(f, where);
            check_keys(f, {"name", "parent", "pos", "quat_wxyz", "quat_xyzw", "rpy", "axis_angle_rad", "axis_angle_deg",
                           "comment"},
                       where);
            const rj::Value* parent = member(f, "parent");
            if (!name || !parent) fail(where, "expected \"name\" and \"parent\" strings");
            const std::string child_name = string_of(*name, where, "name");
            const std::string parent_name = string_of(*parent, where, "parent");
            const Frame<double> frame = frame_of(f, where);
            try {
                chain.tree.add(child_name, parent_name, frame);
            } catch (const FrameTreeError& e) {
                fail(where, e.message());
            }
        } catch (const FrameTreeError& e) {
            throw FrameTreeError(e.what() + label);
        }
    }
    for (const char* key : {"from", "to"})
        if (const rj::Value* v = member(doc, key)) {
            std::string s = string_of(*v, source, key);
            if (s.empty() || s.size() > kMaxFrameNameBytes || s.find('\0') != std::string::npos)
                fail(source, std::string("\"") + key + "\" " + shown(s) + " is not a frame name (1 to " +
                                 std::to_string(kMaxFrameNameBytes) + " bytes, no NUL)");
            (key[0] == 'f' ? chain.from : chain.to) = std::move(s);
        }
    if (graph) {
        index = 0;
        if (const rj::Value* robots = entries_of(doc, "robots", source))
            for (const auto& r : robots->GetArray()) {
                const std::string where = source + ": robots[" + std::to_string(index++) + "]";
                if (!r.IsObject()) fail(where, "expected an object {\"urdf\": ..., \"parent\": ..., \"joints\": ...}");
                refuse_renamed_keys(r, where);
                check_keys(r, {"urdf", "parent", "joints", "interp", "extrapolation", "prefix", "pos", "quat_wxyz",
                               "quat_xyzw", "rpy", "axis_angle_rad", "axis_angle_deg", "comment"},
                           where);
                GraphRobotEntry e;
                e.where = where;
                e.urdf = text_of(r, "urdf", where);
                e.parent = text_of(r, "parent", where);
                e.joints = text_of(r, "joints", where);
                e.prefix = text_of(r, "prefix", where, false);
                e.interp = interp_of(r, where);
                e.extrapolation = extrapolation_of(r, where);
                e.mount = frame_of(r, where);
                file.robots.push_back(std::move(e));
            }
        index = 0;
        if (const rj::Value* trajs = entries_of(doc, "trajectories", source))
            for (const auto& r : trajs->GetArray()) {
                const std::string where = source + ": trajectories[" + std::to_string(index++) + "]";
                if (!r.IsObject()) fail(where, "expected an object {\"tum\": ..., \"frame\": ..., \"parent\": ...}");
                check_keys(r, {"tum", "frame", "parent", "interp", "extrapolation", "comment"}, where);
                GraphTrajectoryEntry e;
                e.where = where;
                e.tum = text_of(r, "tum", where);
                e.frame = text_of(r, "frame", where);
                e.parent = text_of(r, "parent", where);
                e.interp = interp_of(r, where);
                e.extrapolation = extrapolation_of(r, where);
                file.trajectories.push_back(std::move(e));
            }
    }
    chain.tree.set_source(source);
    return file;
}

}  // namespace

ChainFile parse_chain(std::string_view text, const std::string& source) {
    return std::move(parse_file(text, source, false).chain);
}

GraphFile parse_graph_file(std::string_view text, const std::string& source) { return parse_file(text, source, true); }



std::string read_graph_text(const std::string& path) {
    if (const std::string why = detail::not_a_regular_file(path); !why.empty()) fail(path, why + ", not a chain file");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, std::string("cannot open the chain file: ") + std::strerror(errno));
    std::string text;
    char buffer[1 << 16];
    while (in) {
        in.read(buffer, sizeof buffer);
        text.append(buffer, std::size_t(in.gcount()));
        if (text.size() > kMaxChainFileBytes)
            fail(path, "the chain file is larger than " + std::to_string(kMaxChainFileBytes >> 20) + " MiB");
    }
    if (in.bad()) fail(path, "cannot read the chain file");
    return text;
}

ChainFile load_chain(const std::string& path) { return parse_chain(read_graph_text(path), path); }

}  // namespace tframe
