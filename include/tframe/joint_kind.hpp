// tframe/joint_kind.hpp - the one home of a robot joint's identity: for each kind its
// name, its URDF spelling, and how many position and velocity coordinates it has. The
// motion of each kind, χ_{child,(parent)}(q, q̇, q̈), is one lane-generic formula beside
// it (tframe/detail/joint_motion.hpp), and so are its Jacobian columns. No Eigen here:
// the per-ISA sweep (src/robot/sweep.hpp) includes it too.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

namespace tframe {

/// The kinds of joints (docs/robots.md, "The model").
enum class JointType : unsigned char { revolute, continuous, prismatic, fixed, floating, planar };

/// One kind of joint.
struct JointKind {
    JointType type;
    /// The name in messages, Python and DH rows; also the URDF `type` attribute.
    std::string_view name;
    /// Coordinates in JointStates: q values (a floating joint's pose, r and q, is 7).
    unsigned positions;
    /// Velocity coordinates: q̇ values, Jacobian columns, degrees of freedom.
    unsigned velocities;
    /// The names of the coordinates, in the order JointStates holds them ("" for the one
    /// coordinate of a single-coordinate joint; a floating joint's state is a frame).
    std::string_view coordinates[3];
    /// The Jacobian columns, one per velocity coordinate: the joint moves its child by a
    /// translation along, or a rotation about (through the moved joint frame's origin),
    /// an axis of the joint frame: 'n' the joint's axis (a planar joint's normal), 'u' and
    /// 'v' the plane's axes (docs/robots.md, "Planar joints"), 'x', 'y', 'z' the joint
    /// frame's own.
    struct Column {
        bool rotation;
        char axis;
    };
    Column columns[6];
};

/// Every kind, in JointType order.
inline constexpr JointKind kJointKinds[] = {
    {JointType::revolute, "revolute", 1, 1, {""}, {{true, 'n'}}},
    {JointType::continuous, "continuous", 1, 1, {""}, {{true, 'n'}}},
    {JointType::prismatic, "prismatic", 1, 1, {""}, {{false, 'n'}}},
    {JointType::fixed, "fixed", 0, 0, {}, {}},
    {JointType::floating, "floating", 7, 6, {}, {{false, 'x'}, {false, 'y'}, {false, 'z'}, {true, 'x'}, {true, 'y'}, {true, 'z'}}},
    {JointType::planar, "planar", 3, 3, {"x", "y", "theta"}, {{false, 'u'}, {false, 'v'}, {true, 'n'}}},
};

constexpr const JointKind& joint_kind(JointType type) { return kJointKinds[static_cast<std::size_t>(type)]; }

/// The kind named `name` (the URDF spelling), if any.
constexpr std::optional<JointType> joint_type_named(std::string_view name) {
    for (const JointKind& k : kJointKinds)
        if (k.name == name) return k.type;
    return std::nullopt;
}

/// The state of one joint in JointStates, by the number of its arrays of M values: a
/// single-coordinate joint q, q̇, q̈ (3); a planar one x, ẋ, ẍ, y, ẏ, ÿ, θ, θ̇, θ̈ (9); a
/// floating one the 21 arrays of a MovingFrameBatch (χ_{moved joint frame,(joint frame)}).
constexpr std::size_t joint_state_arrays(JointType type) {
    return type == JointType::floating ? 21 : 3 * std::size_t(joint_kind(type).positions);
}

}  // namespace tframe
