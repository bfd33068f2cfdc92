// src/robot/urdf.cpp - URDF text to a RobotDescription, through urdfdom.
//
// urdfdom reports what it rejects through console_bridge's log; the messages are
// collected here (under a lock: the log handler is process-wide) and become the
// RobotError's text. The structure rules (one parent per link, no cycle, one root) are
// checked again by Robot's constructor, which names the links involved.
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <console_bridge/console.h>

#include <algorithm>
#include <fstream>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "src/input_file.hpp"
#include "src/stack_thread.hpp"
#include "tframe/detail/messages.hpp"
#include "tframe/robot.hpp"

namespace tframe {
namespace {

class Collect : public console_bridge::OutputHandler {
public:
    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
    }
    std::vector<std::string> messages;
};

std::mutex& log_lock() {
    static std::mutex m;
    return m;
}

Frame<double> to_frame(const urdf::Pose& p) {
    double x, y, z, w;
    p.rotation.getQuaternion(x, y, z, w);
    const Vec3<double> r(p.position.x, p.position.y, p.position.z);
    const Quat<double> q(w, x, y, z);
    if (!r.allFinite() || !q.coeffs().allFinite() || q.coeffs().isZero(0))
        throw std::invalid_argument("origin is not finite");
    return Frame<double>(r, q);
}

/// urdfdom's links hold their children by shared_ptr, so releasing a model frees a chain
/// of links recursively, one level of the stack per link: a 1.5·10⁵-link chain overflowed
/// the main thread's 8 MiB (and far fewer links a thread's smaller stack). Cutting every
/// child list first leaves each link owned by the model's map alone, freed in a loop.
struct ReleaseFlat {
    urdf::ModelInterfaceSharedPtr& model;
    ~ReleaseFlat() {
        if (!model) return;
        for (auto& [name, link] : model->links_) {
            link->child_links.clear();
            link->child_joints.clear();
        }
        model.reset();
    }
};

/// What urdfdom is given is bounded by counting bytes, not by reading XML: TinyXML (under
/// urdfdom) starts every element, comment, declaration or end tag at a '<' byte and every
/// attribute at an '=', so the counts bound what it builds, whatever it makes of the text;
/// there is no second reading of the XML to disagree with it. Measured with TinyXML 2.6.2
/// and urdfdom 3.0.1 (Debian 12, x86-64, g++ -O2 builds):
/// - stack: TinyXML parses and frees an element by recursion, 224 bytes a level of
///   nesting; urdfdom frees the links of a model it refuses (two roots, say) by recursion,
///   64 bytes a link of a chain. At the limit of '<' bytes, 16384 levels: 3.7 MB. The parse
///   runs on a thread of its own with kParseStack (4x that) whatever the caller's stack.
/// - time: TinyXML walks from every element up to the document as it parses it, and
///   searches an element's attributes for a duplicate one by one, so its time grows with
///   the square of the nesting depth and of one element's attributes: 16384 levels take
///   3 s, 32768 attributes of one element 4 s; 16 MiB of text, comments or attribute
///   values 0.3 s at most.
/// A large real URDF has a few thousand of each (PR2's 138 kB, about 3000 '<').
constexpr std::size_t kMaxUrdfBytes = std::size_t(16) << 20;
constexpr std::size_t kMaxTags = std::size_t(1) << 14;        // '<' bytes
constexpr std::size_t kMaxAttributes = std::size_t(1) << 15;  // '=' bytes
constexpr std::size_t kParseStack = std::size_t(16) << 20;

void check_bounds(const std::string& xml, const std::string& source) {
    if (xml.size() > kMaxUrdfBytes)
        throw RobotError(source + ": the URDF has " + std::to_string(xml.size()) + " bytes, more than tframe's limit of " +
                         std::to_string(kMaxUrdfBytes >> 20) + " MiB");
    const auto count = [&](char c) { return std::size_t(std::count(xml.begin(), xml.end(), c)); };
    if (const std::size_t n = count('<'); n > kMaxTags)
        throw RobotError(source + ": the URDF has " + std::to_string(n) + " '<' bytes, more than tframe's limit of " +
                         std::to_string(kMaxTags) + " (XML tags: TinyXML's time and stack grow with their nesting)");
    if (const std::size_t n = count('='); n > kMaxAttributes)
        throw RobotError(source + ": the URDF has " + std::to_string(n) + " '=' bytes, more than tframe's limit of " +
                         std::to_string(kMaxAttributes) +
                         " (XML attributes: TinyXML's time grows with the square of an element's attributes)");
}

/// The parse proper: on the thread of kParseStack bytes, with what the bounds allow.
RobotDescription parse_on_this_thread(const std::string& xml, const std::string& source) {
    urdf::ModelInterfaceSharedPtr model;
    const ReleaseFlat release{model};
    std::vector<std::string> messages;
    {
        const std::lock_guard<std::mutex> lock(log_lock());
        Collect collect;
        console_bridge::useOutputHandler(&collect);
        try {
            model = urdf::parseURDF(xml);
        } catch (...) {
            console_bridge::restorePreviousOutputHandler();
            throw;
        }
        console_bridge::restorePreviousOutputHandler();
        messages = std::move(collect.messages);
    }
    if (!model) {
        std::string why;
        for (const std::string& m : messages) why += (why.empty() ? "" : "; ") + detail::excerpt(m, 300);
        throw RobotError(source + ": the URDF does not parse" + (why.empty() ? std::string() : ": " + why));
    }
    RobotDescription d;
    d.name = model->getName();
    d.source = source;
    for (const auto& [name, link] : model->links_) d.links.push_back(name);
    for (const auto& [name, j] : model->joints_) {
        JointDescription jd;
        jd.name = name;
        jd.parent = j->parent_link_name;
        jd.child = j->child_link_name;
        // urdfdom's enum to the URDF spelling, the spelling to the kind (joint_kind.hpp).
        const char* spelling = j->type == urdf::Joint::REVOLUTE     ? "revolute"
                               : j->type == urdf::Joint::CONTINUOUS ? "continuous"
                               : j->type == urdf::Joint::PRISMATIC  ? "prismatic"
                               : j->type == urdf::Joint::FIXED      ? "fixed"
                               : j->type == urdf::Joint::FLOATING   ? "floating"
                               : j->type == urdf::Joint::PLANAR     ? "planar"
                                                                    : "";
        const std::optional<JointType> type = joint_type_named(spelling);
        if (!type) throw RobotError(source + ": joint '" + name + "' has an unknown type");
        jd.type = *type;
        try {
            jd.origin = to_frame(j->parent_to_joint_origin_transform);
        } catch (const std::invalid_argument&) {
            throw RobotError(source + ": joint '" + name + "': its origin is not finite");
        }
        jd.axis = Vec3<double>(j->axis.x, j->axis.y, j->axis.z);
        // The axis: a planar joint's normal; none for fixed and floating joints.
        if (jd.type == JointType::fixed || jd.type == JointType::floating) jd.axis = Vec3<double>::UnitZ();
        if (j->mimic) {
            jd.mimic = j->mimic->joint_name;
            jd.multiplier = j->mimic->multiplier;
            jd.offset = j->mimic->offset;
        }
        d.joints.push_back(std::move(jd));
    }
    return d;
}

}  // namespace

RobotDescription parse_urdf_description(const std::string& xml, const std::string& source) {
    check_bounds(xml, source);
    try {
        return detail::run_with_stack(kParseStack, [&] { return parse_on_this_thread(xml, source); });
    } catch (const detail::StackThreadError& e) {
        throw RobotError(source + ": " + e.what() + " to parse the URDF");
    }
}

RobotDescription load_urdf_description(const std::string& path) {
    if (const std::string why = detail::not_a_regular_file(path); !why.empty())
        throw RobotError(path + ": " + why + ", not a URDF file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw RobotError(path + ": cannot open the URDF file");
    std::string text;
    char buffer[1 << 16];
    while (in) {
        in.read(buffer, sizeof buffer);
        text.append(buffer, std::size_t(in.gcount()));
        if (text.size() > kMaxUrdfBytes)
            throw RobotError(path + ": the URDF file is larger than tframe's limit of " +
                             std::to_string(kMaxUrdfBytes >> 20) + " MiB");
    }
    if (in.bad()) throw RobotError(path + ": cannot read the URDF file");
    return parse_urdf_description(text, path);
}

}  // namespace tframe
