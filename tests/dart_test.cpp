// tests/dart_test.cpp - floating and planar joints against a second library, DART 6.12
// (Debian libdart-dev, libdart-utils-urdf-dev): a mobile manipulator read from one URDF
// text by both (a floating joint from "world", two planar joints, the UR5), on random
// states; every link's pose, velocity and classical acceleration, and the Jacobian of the
// tool relative to the world and to moving links. Built only when DART is found.
//
// DART's coordinates differ from tframe's, so the states are converted here: a FreeJoint's
// positions are the log of its rotation and its translation, its velocities the spatial
// velocity of the child in the child's axes (angular first), its accelerations their time
// derivative; its Jacobian columns and rows (angular first) are mapped to tframe's (ṙ, ω
// of F in the joint frame's axes; linear rows first).
//
// The planar convention. The URDF spec: "planar - This joint allows motion in a plane
// perpendicular to the axis"; it names no axes in the plane. DART's URDF loader ignores
// the <axis> of a planar joint (every plane is the joint frame's xy plane), as does
// Pinocchio's. tframe follows the spec (docs/robots.md, "Planar joints": the plane's axes
// are x and y turned by the shortest rotation that takes z to the axis), which for the
// default axis z is DART's xy plane; for another axis the test gives DART's joint
// tframe's plane (PlanarJoint::setArbitraryPlane(u, v), DART's T = Tr(x u + y v) ·
// Rot(u × v, θ)), and checks that DART's loader had taken xy.
#include <gtest/gtest.h>

#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/FreeJoint.hpp>
#include <dart/dynamics/PlanarJoint.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/utils/urdf/DartLoader.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tframe/robot.hpp"

namespace tframe::test {
namespace {

const std::string kData = TFRAME_ROBOT_DATA_DIR;

/// ur5.urdf under two planar joints (normal z, and normal (0, 1, 1) after a turned
/// origin) under a floating joint from "world" (which DART takes as its world frame).
std::string mobile_manipulator() {
    std::ifstream in(kData + "/ur5.urdf");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    return s.substr(0, s.rfind("</robot>")) + R"(
  <link name="world"/><link name="cart"/><link name="plate"/>
  <joint name="base_joint" type="floating"><parent link="world"/><child link="cart"/>
    <origin xyz="0.3 -0.1 0.2" rpy="-0.2 0.4 0.1"/></joint>
  <joint name="deck" type="planar"><parent link="cart"/><child link="plate"/>
    <origin xyz="0.1 0.2 0.05" rpy="0 0 0.7"/><axis xyz="0 0 1"/></joint>
  <joint name="tilt" type="planar"><parent link="plate"/><child link="base_link"/>
    <origin xyz="0 0.1 0.3" rpy="0.3 -0.5 0.2"/><axis xyz="0 1 1"/></joint>
</robot>)";
}

Eigen::Vector3d col3(const MovingFrame<double>& f, int which) {
    switch (which) {
        case 0: return f.pos();
        case 1: return f.vel();
        case 2: return f.ang_vel_parent();
        case 3: return f.acc();
        default: return f.ang_acc_parent();
    }
}

struct Models {
    Robot<double> robot;
    dart::dynamics::SkeletonPtr skeleton;
};

Models load() {
    const std::string xml = mobile_manipulator();
    Models m{parse_urdf<double>(xml, "mobile_manipulator.urdf"), nullptr};
    dart::utils::DartLoader loader;
    m.skeleton = loader.parseSkeletonString(xml, dart::common::Uri());
    return m;
}

/// Gives DART's joints the states of sample i of s.
void set_dart_state(const Robot<double>& r, const JointStates<double>& s, std::size_t i,
                    dart::dynamics::Skeleton& skel) {
    for (std::size_t j = 0; j < r.joint_count(); ++j) {
        dart::dynamics::Joint* joint = skel.getJoint(r.joint_names()[j]);
        ASSERT_NE(joint, nullptr) << r.joint_names()[j];
        if (r.joint_type(j) == JointType::floating) {
            ASSERT_EQ(joint->getType(), dart::dynamics::FreeJoint::getStaticType());
            const MovingFrame<double> f = s.frame(j).get(i);
            const Eigen::Matrix3d Rt = f.rotmat().transpose();
            Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
            x.linear() = f.rotmat();
            x.translation() = f.pos();
            const Eigen::Vector3d w = Rt * f.ang_vel_parent(), v = Rt * f.vel();
            Eigen::Vector6d dq, ddq;
            dq << w, v;
            ddq << Rt * f.ang_acc_parent(), Rt * f.acc() - w.cross(v);
            joint->setPositions(dart::dynamics::FreeJoint::convertToPositions(x));
            joint->setVelocities(dq);
            joint->setAccelerations(ddq);
            continue;
        }
        const std::size_t n = joint_kind(r.joint_type(j)).positions;
        ASSERT_EQ(joint->getNumDofs(), n) << r.joint_names()[j];
        for (std::size_t k = 0; k < n; ++k) {
            joint->setPosition(k, s.q(j, k)[i]);
            joint->setVelocity(k, s.qd(j, k)[i]);
            joint->setAcceleration(k, s.qdd(j, k)[i]);
        }
    }
}

/// DART's 6 × n Jacobian (angular rows first, its own velocity coordinates) as tframe's
/// (linear rows first, a floating joint's columns ṙ, ω of F in the joint frame's axes).
Eigen::MatrixXd as_tframe_jacobian(const Robot<double>& r, const JointStates<double>& s, std::size_t i,
                                   const dart::dynamics::Skeleton& skel, const Eigen::MatrixXd& Jd) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, Eigen::Index(r.dof()));
    for (std::size_t j = 0; j < r.joint_count(); ++j) {
        const dart::dynamics::Joint* joint = skel.getJoint(r.joint_names()[j]);
        const auto c0 = Eigen::Index(r.velocity_index(j));
        const auto dart_col = [&](std::size_t k) {
            Eigen::Matrix<double, 6, 1> c;
            const Eigen::VectorXd d = Jd.col(Eigen::Index(joint->getIndexInSkeleton(k)));
            c << d.tail<3>(), d.head<3>();
            return c;
        };
        if (r.joint_type(j) == JointType::floating) {
            // DART's q̇ = (Rᵀω, Rᵀṙ): tframe's column k of ṙ is Σ_m DART's linear column m · R(k, m).
            const Eigen::Matrix3d R = s.frame(j).get(i).rotmat();
            for (Eigen::Index k = 0; k < 3; ++k)
                for (Eigen::Index m = 0; m < 3; ++m) {
                    J.col(c0 + k) += dart_col(std::size_t(3 + m)) * R(k, m);
                    J.col(c0 + 3 + k) += dart_col(std::size_t(m)) * R(k, m);
                }
            continue;
        }
        for (std::size_t k = 0; k < joint->getNumDofs(); ++k) J.col(c0 + Eigen::Index(k)) = dart_col(k);
    }
    return J;
}

/// Random states (fixed seed): coordinates in ±π, rates in ±2 and ±5; a floating joint's
/// frame within a metre, any rotation.
void randomize(JointStates<double>& s, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    const auto v = [&](double scale) { return Vec3<double>(scale * u(rng), scale * u(rng), scale * u(rng)); };
    for (std::size_t j = 0; j < s.joint_count(); ++j)
        for (std::size_t i = 0; i < s.samples(); ++i) {
            if (s.type(j) == JointType::floating) {
                const Quat<double> q = Quat<double>(u(rng), u(rng), u(rng), u(rng)).normalized();
                s.frame(j).set(i, MovingFrame<double>(v(1), q, v(2), v(2), v(5), v(5)));
                continue;
            }
            for (std::size_t k = 0; k < joint_kind(s.type(j)).positions; ++k) {
                s.q(j, k)[i] = std::numbers::pi * u(rng);
                s.qd(j, k)[i] = 2 * u(rng);
                s.qdd(j, k)[i] = 5 * u(rng);
            }
        }
}

double worst = 0;
void note(double e) { worst = std::max(worst, e); }

/// Both read the model alike: the same links, one DART body per link below "world", and
/// DART's own plane for the planar joints (xy: it ignores <axis>), which for "tilt" the
/// test replaces by tframe's.
TEST(Dart, BothLibrariesReadTheMobileManipulatorAlike) {
    Models m = load();
    ASSERT_NE(m.skeleton, nullptr);
    EXPECT_EQ(m.skeleton->getNumBodyNodes() + 1, m.robot.frame_count());
    EXPECT_EQ(m.skeleton->getNumDofs(), m.robot.dof());
    for (const char* name : {"deck", "tilt"}) {
        const auto* p = dynamic_cast<const dart::dynamics::PlanarJoint*>(m.skeleton->getJoint(name));
        ASSERT_NE(p, nullptr) << name;
        EXPECT_EQ(p->getRotationalAxis(), Eigen::Vector3d::UnitZ()) << name << ": DART's loader takes xy";
    }
    // tframe's plane for the normal z is DART's xy (u = x, v = y).
    const auto& deck = m.robot.edge(m.robot.frame_id("plate"));
    EXPECT_EQ(deck.u, Vec3<double>::UnitX());
    EXPECT_EQ(deck.v, Vec3<double>::UnitY());
}

/// Every link (χ_{link,(world)}: pose, velocity, angular velocity, classical acceleration
/// and angular acceleration) and the Jacobians of tool0 relative to the world, to the
/// planar plate and to the forearm, for 25 random states.
TEST(Dart, FloatingAndPlanarJointsMatchDart) {
    Models m = load();
    ASSERT_NE(m.skeleton, nullptr);
    const Robot<double>& r = m.robot;
    auto* tilt = dynamic_cast<dart::dynamics::PlanarJoint*>(m.skeleton->getJoint("tilt"));
    ASSERT_NE(tilt, nullptr);
    const auto& e = r.edge(r.frame_id("base_link"));
    tilt->setArbitraryPlane(e.u, e.v);
    ASSERT_LE((tilt->getRotationalAxis() - e.axis).norm(), 1e-15);
    const std::size_t n = 25;
    JointStates<double> s(r, n);
    randomize(s, 5);
    const auto all = r.forward_all(s);
    const std::vector<std::string> bases = {"world", "plate", "forearm_link"};
    std::vector<JacobianBatch<double>> J;
    std::vector<MovingFrameBatch<double>> rel;
    for (const std::string& b : bases) J.push_back(r.jacobian(s, "tool0", b)), rel.push_back(r.forward(s, "tool0", b));
    for (std::size_t i = 0; i < n; ++i) {
        set_dart_state(r, s, i, *m.skeleton);
        for (std::size_t b = 0; b < m.skeleton->getNumBodyNodes(); ++b) {
            const dart::dynamics::BodyNode* body = m.skeleton->getBodyNode(b);
            const MovingFrame<double> g = all[r.frame_id(body->getName())].get(i);
            const Eigen::Isometry3d x = body->getWorldTransform();
            const Eigen::Vector3d want[] = {x.translation(), body->getLinearVelocity(), body->getAngularVelocity(),
                                            body->getLinearAcceleration(), body->getAngularAcceleration()};
            const double e_rot = (g.rotmat() - x.linear()).cwiseAbs().maxCoeff();
            note(e_rot);
            EXPECT_LE(e_rot, 1e-13) << body->getName() << " sample " << i;
            for (int k = 0; k < 5; ++k) {
                const double err = (col3(g, k) - want[k]).cwiseAbs().maxCoeff() / std::max(1.0, want[k].norm());
                note(err);
                EXPECT_LE(err, 1e-12) << body->getName() << " quantity " << k << " sample " << i;
            }
        }
        const dart::dynamics::BodyNode* tool = m.skeleton->getBodyNode("tool0");
        for (std::size_t b = 0; b < bases.size(); ++b) {
            const Eigen::MatrixXd Jd = b == 0 ? m.skeleton->getWorldJacobian(tool)
                                              : m.skeleton->getJacobian(tool, m.skeleton->getBodyNode(bases[b]),
                                                                        m.skeleton->getBodyNode(bases[b]));
            const double err = (J[b].get(i) - as_tframe_jacobian(r, s, i, *m.skeleton, Jd)).cwiseAbs().maxCoeff();
            note(err);
            EXPECT_LE(err, 1e-12) << "tool0 in " << bases[b] << " sample " << i;
            if (b == 0) continue;
            // Relative velocity, seen from the moving base, in its axes.
            const dart::dynamics::BodyNode* base = m.skeleton->getBodyNode(bases[b]);
            const MovingFrame<double> g = rel[b].get(i);
            const double ev = std::max((g.vel() - tool->getLinearVelocity(base, base)).cwiseAbs().maxCoeff(),
                                       (g.ang_vel_parent() - tool->getAngularVelocity(base, base)).cwiseAbs().maxCoeff());
            note(ev);
            EXPECT_LE(ev, 1e-12) << "velocity of tool0 in " << bases[b] << " sample " << i;
        }
    }
    std::printf("observed max error against DART %.3g\n", worst);
}

}  // namespace
}  // namespace tframe::test
