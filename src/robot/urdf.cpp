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
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "src/input_file.hpp"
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

}  // namespace

namespace {

/// What the checks before the XML parser need of a text: how deep its elements nest, and
/// how many `<joint>` elements the root element holds (a URDF's joints; a `<joint>` inside
/// a `<transmission>` or a `<gazebo>` block is not one). Comments and CDATA sections are
/// skipped to their ends, declarations (`<?…`, `<!…`) to their first `>`, as the parser
/// ends them, and a `>` inside a quoted attribute value does not end its tag. The XML parser under urdfdom recurses once per
/// level, so a hostile file nested 10⁵ deep would overflow the stack; URDF nests 4 deep.
struct XmlShape {
    std::size_t deepest = 0, joints = 0;
};
XmlShape xml_shape(std::string_view text) {
    XmlShape shape;
    std::size_t depth = 0;
    const auto skip_past = [&](std::size_t from, std::string_view end) {
        const std::size_t e = text.find(end, from);
        return e == std::string_view::npos ? text.size() : e + end.size();
    };
    for (std::size_t i = text.find('<'); i != std::string_view::npos && i + 1 < text.size(); i = text.find('<', i)) {
        const std::string_view rest = text.substr(i);
        if (rest.starts_with("<!--")) {
            i = skip_past(i + 4, "-->");
        } else if (rest.starts_with("<![CDATA[")) {
            i = skip_past(i + 9, "]]>");
        } else if (rest.starts_with("<?") || rest.starts_with("<!")) {
            // A declaration, a DOCTYPE or anything else unknown: to the first '>', where
            // the parser (TinyXML) ends it too; ending later would hide what follows.
            i = skip_past(i + 2, ">");
        } else if (rest.starts_with("</")) {
            depth -= depth > 0;
            i = skip_past(i + 2, ">");
        } else {
            std::size_t k = i + 1;
            while (k < text.size() && text[k] != '>' && text[k] != '/' && text[k] != ' ' && text[k] != '\t' &&
                   text[k] != '\n' && text[k] != '\r')
                ++k;
            const std::string_view name = text.substr(i + 1, k - i - 1);
            for (char quote = 0; k < text.size() && (quote != 0 || text[k] != '>'); ++k)
                if (quote == 0 && (text[k] == '"' || text[k] == '\'')) quote = text[k];
                else if (text[k] == quote) quote = 0;
            if (k >= text.size()) break;  // an unclosed tag: the parser says so
            if (depth == 1 && name == "joint") ++shape.joints;
            if (text[k - 1] != '/') shape.deepest = std::max(shape.deepest, ++depth);
            i = k + 1;
        }
    }
    return shape;
}

}  // namespace

RobotDescription parse_urdf_description(const std::string& xml, const std::string& source) {
    constexpr std::size_t kMaxDepth = 256;
    const XmlShape shape = xml_shape(xml);
    if (shape.deepest > kMaxDepth)
        throw RobotError(source + ": the URDF does not parse: its XML elements nest more than " +
                         std::to_string(kMaxDepth) + " deep");
    // When urdfdom refuses a model whose tree it has built (two roots, say), it frees the
    // links recursively itself, 64 bytes of stack per link of a chain: bounded here (2 MiB
    // at most), since no robot has this many joints.
    constexpr std::size_t kMaxJoints = std::size_t(1) << 15;
    if (shape.joints > kMaxJoints)
        throw RobotError(source + ": the URDF has more than " + std::to_string(kMaxJoints) +
                         " joints (tframe's limit: urdfdom releases a chain of links recursively)");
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

RobotDescription load_urdf_description(const std::string& path) {
    if (const std::string why = detail::not_a_regular_file(path); !why.empty())
        throw RobotError(path + ": " + why + ", not a URDF file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw RobotError(path + ": cannot open the URDF file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw RobotError(path + ": cannot read the URDF file");
    return parse_urdf_description(text.str(), path);
}

}  // namespace tframe
