"""Robots from Python: forward kinematics against an independent chain built here from
the URDF text with the scalar algebra (joint origin, then the joint's motion), velocities
and accelerations against finite differences, the Jacobian against the velocities."""
import pickle
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import tframe
from conftest import DATA

Rotation = pytest.importorskip("scipy.spatial.transform").Rotation
UR5 = DATA / "robots" / "ur5.urdf"
rng = np.random.default_rng(5)


def wxyz(r):
    x, y, z, w = r.as_quat()  # SciPy is scalar-last
    return (w, x, y, z)


def oracle(path, frame, q, qd, qdd):
    """χ_{frame,(root)} for one sample by the scalar algebra, from the URDF text: for a
    joint from p to c, χ_{c,(p)} = motion(axis, θ) >> origin, origin from xyz and rpy
    (R = Rz(yaw) Ry(pitch) Rx(roll): SciPy's extrinsic 'xyz')."""
    root = ET.parse(path).getroot()
    joints = {j.find("child").get("link"): j for j in root.findall("joint")}
    names = tframe.load_urdf(str(path)).joint_names
    chain = []
    link = frame
    while link in joints:
        chain.append(joints[link])
        link = joints[link].find("parent").get("link")
    out = tframe.MovingFrame()
    for j in reversed(chain):
        o = j.find("origin")
        xyz = [float(v) for v in o.get("xyz", "0 0 0").split()]
        rpy = [float(v) for v in o.get("rpy", "0 0 0").split()]
        origin = tframe.MovingFrame(pos=xyz, quat_wxyz=wxyz(Rotation.from_euler("xyz", rpy)))
        if j.get("type") == "fixed":
            edge = origin
        else:
            k = names.index(j.get("name"))
            n = np.array([float(v) for v in j.find("axis").get("xyz").split()])
            motion = tframe.MovingFrame(quat_wxyz=wxyz(Rotation.from_rotvec(q[k] * n)),
                                        ang_vel_local=qd[k] * n, ang_acc_local=qdd[k] * n)
            edge = motion >> origin
        out = edge >> out
    return out


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_forward_is_the_chain_of_joint_frames(dtype):
    robot = tframe.load_urdf(str(UR5), dtype=dtype)
    assert type(robot) is (tframe.Robot32 if dtype == np.float32 else tframe.Robot)
    assert robot.joint_names[0] == "shoulder_pan_joint" and "tool0" in robot.frame_names
    m, n = 17, len(robot.joint_names)
    q, qd, qdd = (rng.uniform(-2, 2, size=(m, n)) for _ in range(3))
    B = robot.forward(q.astype(dtype), qd.astype(dtype), qdd.astype(dtype), frame="tool0")
    assert type(B) is (tframe.MovingFrameBatch32 if dtype == np.float32 else tframe.MovingFrameBatch)
    assert len(B) == m and B.pos.dtype == dtype
    tol = 2e-5 if dtype == np.float32 else 1e-12
    for i in range(m):
        ref = oracle(UR5, "tool0", q[i], qd[i], qdd[i])
        for name in ("pos", "vel", "acc", "ang_vel_local", "ang_acc_local"):
            np.testing.assert_allclose(getattr(B[i], name), getattr(ref, name), rtol=tol, atol=tol * 10, err_msg=name)
        assert abs(abs(np.dot(B[i].quat_wxyz, ref.quat_wxyz)) - 1) < tol


def test_velocity_and_acceleration_are_the_derivatives():
    robot = tframe.load_urdf(str(UR5))
    n = len(robot.joint_names)
    q0, qd, qdd = (rng.uniform(-1, 1, size=n) for _ in range(3))
    h = 1e-4
    ts = np.array([-h, 0, h])
    q = q0 + np.outer(ts, qd) + 0.5 * np.outer(ts ** 2, qdd)
    B = robot.forward(q, qd + np.outer(ts, qdd), np.tile(qdd, (3, 1)), frame="tool0")
    p = B.pos
    np.testing.assert_allclose((p[2] - p[0]) / (2 * h), B[1].vel, atol=1e-7)
    np.testing.assert_allclose((p[2] - 2 * p[1] + p[0]) / h ** 2, B[1].acc, atol=1e-4)
    v = B.vel
    np.testing.assert_allclose((v[2] - v[0]) / (2 * h), B[1].acc, atol=1e-7)


def test_jacobian_maps_rates_to_velocities_and_base_works():
    robot = tframe.load_urdf(str(UR5))
    m, n = 6, len(robot.joint_names)
    q, qd = rng.uniform(-2, 2, size=(m, n)), rng.uniform(-2, 2, size=(m, n))
    J = robot.jacobian(q, frame="tool0")
    assert J.shape == (m, 6, n)
    B = robot.forward(q, qd, frame="tool0")
    twist = np.einsum("mij,mj->mi", J, qd)
    np.testing.assert_allclose(twist[:, :3], B.vel, atol=1e-12)
    np.testing.assert_allclose(twist[:, 3:], B.ang_vel_parent, atol=1e-12)
    # relative to another link: χ_{tool0,(base)} = χ_{tool0,(root)} << χ_{base,(root)}
    rel = robot.forward(q, qd, frame="tool0", base="forearm_link")
    ref = B << robot.forward(q, qd, frame="forearm_link")
    np.testing.assert_allclose(rel.to_array(), ref.to_array(), atol=1e-12)
    # several frames in one sweep (the sweep groups the chain differently: equal to
    # rounding, not bit for bit)
    both = robot.forward(q, qd, frame=["tool0", "forearm_link"])
    np.testing.assert_allclose(both[0].to_array(), B.to_array(), rtol=0, atol=1e-14)


def test_urdf_text_dh_and_pickling():
    text = UR5.read_text()
    a = tframe.parse_urdf(text, source="ur5 text")
    b = tframe.load_urdf(str(UR5))
    q = rng.normal(size=(5, 6))
    np.testing.assert_array_equal(a.forward(q, frame="tool0").to_array(), b.forward(q, frame="tool0").to_array())
    for r in (a, tframe.load_urdf(str(DATA / "robots" / "branched.urdf"), dtype=np.float32)):
        back = pickle.loads(pickle.dumps(r))
        assert back.joint_names == r.joint_names and back.frame_names == r.frame_names
        qq = rng.normal(size=(9, len(r.joint_names))).astype(r.dtype)
        for f in r.frame_names:
            np.testing.assert_array_equal(back.forward(qq, qq, qq, frame=f).to_array(),
                                          r.forward(qq, qq, qq, frame=f).to_array())
    # a planar 2R arm: x = l1 cos θ1 + l2 cos(θ1 + θ2)
    arm = tframe.Robot.from_dh([(0.4, 0, 0, 0), (0.3, 0, 0, 0)])
    assert arm.joint_names == ["joint1", "joint2"] and arm.frame_names[0] == "link0"
    th = rng.uniform(-3, 3, size=(8, 2))
    tip = arm.forward(th, frame="link2").pos
    np.testing.assert_allclose(tip[:, 0], 0.4 * np.cos(th[:, 0]) + 0.3 * np.cos(th.sum(1)), atol=1e-14)
    np.testing.assert_allclose(tip[:, 1], 0.4 * np.sin(th[:, 0]) + 0.3 * np.sin(th.sum(1)), atol=1e-14)
    assert type(tframe.Robot32.from_dh([(0.4, 0, 0, 0, "prismatic")], convention="modified")) is tframe.Robot32


def test_bad_robot_inputs():
    r = tframe.load_urdf(str(UR5))
    q = np.zeros((3, 6))
    with pytest.raises(ValueError, match=r"q must have shape \(M, 6\), got shape \(3, 5\)"):
        r.forward(q[:, :5], frame="tool0")
    with pytest.raises(TypeError, match="q must be float64, got float32"):
        r.forward(q.astype(np.float32), frame="tool0")
    with pytest.raises(ValueError, match="q has 3 rows and qd 2"):
        r.forward(q, q[:2], frame="tool0")
    with pytest.raises(TypeError, match=r"q is required, an \(M, 6\) array"):
        r.forward(None, q, frame="tool0")
    with pytest.raises(TypeError, match="q is required"):
        r.jacobian(None, frame="tool0")
    with pytest.raises(tframe.RobotError, match="no link 'nope' in the robot 'ur5'"):
        r.forward(q, frame="nope")
    assert issubclass(tframe.RobotError, tframe.FrameTreeError) and issubclass(tframe.RobotError, ValueError)
    with pytest.raises(tframe.RobotError, match="missing.urdf"):
        tframe.load_urdf("missing.urdf")
    with pytest.raises(tframe.RobotError):
        tframe.parse_urdf("<robot name='x'><joint name='j' type='planar'/></robot>")
    with pytest.raises(TypeError, match="dtype must be float32 or float64, got int32"):
        tframe.load_urdf(str(UR5), dtype=np.int32)
    with pytest.raises(ValueError, match="convention must be standard or modified"):
        tframe.Robot.from_dh([(0, 0, 0, 0)], convention="craig")
    with pytest.raises(ValueError, match="joint type must be revolute, continuous, prismatic or fixed"):
        tframe.Robot.from_dh([(0, 0, 0, 0, "ball")])
    with pytest.raises(tframe.RobotError, match="not finite"):
        tframe.Robot.from_dh([(np.nan, 0, 0, 0)])
    with pytest.raises(ValueError, match=r"row 0 must be \(a, alpha, d, theta\)"):
        tframe.Robot.from_dh([(0, 0, 0)])
