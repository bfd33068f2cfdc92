"""Robots from Python: forward kinematics against an independent chain built here from
the URDF text with the scalar algebra (joint origin, then the joint's motion), velocities
and accelerations against finite differences, the Jacobian against the velocities."""
import pickle
import threading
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
    # the names from any iterable, in its order: the same batches bit for bit
    for names in (("tool0", "forearm_link"), np.array(["tool0", "forearm_link"]),
                  dict.fromkeys(["tool0", "forearm_link"]).keys(), (n for n in ["tool0", "forearm_link"])):
        got = robot.forward(q, qd, frame=names)
        assert len(got) == 2
        for g, w in zip(got, both):
            np.testing.assert_array_equal(g.to_array(), w.to_array())
    assert robot.forward(q, qd, frame=iter([])) == []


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
    with pytest.raises(ValueError, match="joint type must be revolute, continuous, prismatic, fixed, floating or planar"):
        tframe.Robot.from_dh([(0, 0, 0, 0, "ball")])
    with pytest.raises(tframe.RobotError, match="not finite"):
        tframe.Robot.from_dh([(np.nan, 0, 0, 0)])
    with pytest.raises(ValueError, match=r"row 0 must be \(a, alpha, d, theta\)"):
        tframe.Robot.from_dh([(0, 0, 0)])
    with pytest.raises(TypeError, match=r"robot_from_dh: row 1 value 2 must be a number, got str"):
        tframe.Robot.from_dh([(0, 0, 0, 0), (0, 0, "0.3", 0)])


def _on_thread_of_512_kib(f):
    """f() on a Python thread under threading.stack_size(512 KiB): its result or exception
    (a stack overflow would kill the interpreter, not fail the test)."""
    out = {}

    def run():
        try:
            out["value"] = f()
        except BaseException as e:  # carried to the test's thread
            out["error"] = e

    before = threading.stack_size(512 * 1024)
    try:
        t = threading.Thread(target=run)
        t.start()
        t.join()
    finally:
        threading.stack_size(before)
    if "error" in out:
        raise out["error"]
    return out["value"]


def _fixed_chain(n, ws=" ", extra=""):
    parts = ["<robot name='r'><link name='l0'/>", extra]
    for i in range(n):
        parts.append("<link name='l%d'/><joint%sname='j%d'%stype='fixed'><parent link='l%d'/><child link='l%d'/>"
                     "</joint>" % (i + 1, ws, i, ws, i, i + 1))
    return "".join(parts) + "</robot>"


def test_urdf_bounds_hold_on_a_thread_of_512_kib():
    """At most 16384 '<' and 32768 '=' bytes and 16 MiB, counted, not read as XML, and
    urdfdom's work on a thread of its own stack (src/robot/urdf.cpp): issue 23's
    reproducers end in a RobotError on a small Python thread, never a crash."""
    x1 = "<?xml version=\">\" <!-- ?><robot name=\"r\">" + "<a>" * 100000
    for prolog in ("<?xml", "<?XML"):
        with pytest.raises(tframe.RobotError, match="x1: the URDF has 100003 '<' bytes, more than tframe's limit of 16384"):
            _on_thread_of_512_kib(lambda: tframe.parse_urdf(x1.replace("<?xml", prolog), source="x1"))
    ff = "<robot name='r'><link name='l0'/>" + "".join(
        "<joint\fname='%d' type='fixed'><parent link='l0'/><child link='%d'/></joint>" % (i, i + 1)
        for i in range(200000)) + "</robot>"
    with pytest.raises(tframe.RobotError, match="the URDF has 800003 '<' bytes"):
        _on_thread_of_512_kib(lambda: tframe.parse_urdf(ff))
    deep = "<robot name='r'><link name='a'/>" + "<a>" * 16382  # 16384 '<': 16383 levels
    with pytest.raises(tframe.RobotError, match="deep: the URDF does not parse"):
        _on_thread_of_512_kib(lambda: tframe.parse_urdf(deep, source="deep"))
    two_roots = _fixed_chain(3276, extra="<link name='other'/>")
    assert two_roots.count("<") == 16384
    with pytest.raises(tframe.RobotError, match="Two root links found"):
        _on_thread_of_512_kib(lambda: tframe.parse_urdf(two_roots))
    for ws in (" ", "\t", "\n", "\r", "\f", "\v"):
        robot = _on_thread_of_512_kib(lambda: tframe.parse_urdf(_fixed_chain(3000, ws), dtype=np.float32))
        assert len(robot.frame_names) == 3001, repr(ws)
    with pytest.raises(tframe.RobotError, match="the URDF has 16777217 bytes, more than tframe's limit of 16 MiB"):
        tframe.parse_urdf("<robot name='r'><link name='a'/></robot>".ljust((16 << 20) + 1))


# ---- JointStates, forward_all, several frames, Named results ----

@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_joint_states_are_views_of_their_storage_and_zero_by_default(dtype):
    robot = tframe.load_urdf(str(UR5), dtype=dtype)
    cls = tframe.JointStates32 if dtype == np.float32 else tframe.JointStates
    m, n = 9, len(robot.joint_names)
    s = cls(robot, m)
    assert type(robot.joint_states(m)) is cls and len(s) == s.samples == m and s.joint_names == robot.joint_names
    for k in ("q", "qd", "qdd"):
        assert getattr(s, k)().shape == (m, n) and getattr(s, k)().dtype == dtype
        np.testing.assert_array_equal(getattr(s, k)(), 0)
    # by name, by column, from the end: writeable views of one storage
    s.q("elbow_joint")[:] = 0.5
    assert np.shares_memory(s.q("elbow_joint"), s.q()) and np.shares_memory(s.q(-1), s.q())
    np.testing.assert_array_equal(s.q()[:, s.index("elbow_joint")], 0.5)
    q, qd, qdd = (rng.uniform(-2, 2, size=(m, n)).astype(dtype) for _ in range(3))
    s.q()[:], s.qd()[:], s.qdd()[:] = q, qd, qdd
    np.testing.assert_array_equal(s.qd(2), qd[:, 2])
    np.testing.assert_array_equal(s.qdd(robot.joint_names[-1]), qdd[:, -1])
    # forward and jacobian read the states as the arrays give them
    np.testing.assert_array_equal(robot.forward(s, frame="tool0").to_array(),
                                  robot.forward(q, qd, qdd, frame="tool0").to_array())
    np.testing.assert_array_equal(robot.jacobian(s, frame="tool0"), robot.jacobian(q, frame="tool0"))
    # a view outlives its JointStates; the states pickle with their robot
    col = s.q(0)
    back = pickle.loads(pickle.dumps(s))
    del s
    np.testing.assert_array_equal(col, q[:, 0])
    np.testing.assert_array_equal(back.qdd(), qdd)
    assert back.robot.joint_names == robot.joint_names


@pytest.mark.parametrize("path", [UR5, DATA / "robots" / "branched.urdf"], ids=["ur5", "branched"])
def test_forward_all_is_every_link_of_one_sweep(path):
    robot = tframe.load_urdf(str(path))
    m, n = 11, len(robot.joint_names)
    q, qd, qdd = (rng.uniform(-2, 2, size=(m, n)) for _ in range(3))
    every = robot.forward_all(q, qd, qdd)
    assert list(every) == robot.frame_names
    np.testing.assert_array_equal(every[robot.root_name].to_array(), tframe.MovingFrameBatch(m).to_array())
    listed = robot.forward(q, qd, qdd, frame=robot.frame_names)
    for name, b in zip(robot.frame_names, listed):
        # one sweep shares the parents' results: equal to a path's own evaluation to rounding (a few ε)
        np.testing.assert_allclose(every[name].to_array(), b.to_array(), rtol=0, atol=1e-13)
        np.testing.assert_allclose(every[name].to_array(), robot.forward(q, qd, qdd, frame=name).to_array(),
                                   rtol=0, atol=1e-13)
        if path == UR5:  # (the oracle knows revolute joints only)
            ref = oracle(UR5, name, q[3], qd[3], qdd[3])
            np.testing.assert_allclose(every[name][3].pos, ref.pos, atol=1e-12)
            np.testing.assert_allclose(every[name][3].acc, ref.acc, atol=1e-11)
            np.testing.assert_allclose(every[name][3].ang_vel_local, ref.ang_vel_local, atol=1e-12)


def test_named_results_carry_frame_and_base_and_refuse_mismatches():
    robot = tframe.load_urdf(str(UR5))
    s = robot.joint_states(4)
    s.q()[:] = rng.uniform(-2, 2, size=(4, 6))
    tool = robot.forward_named(s, frame="tool0")
    assert isinstance(tool, tframe.Named) and (tool.child, tool.parent) == ("tool0", robot.root_name)
    np.testing.assert_array_equal(tool.value.to_array(), robot.forward(s, frame="tool0").to_array())
    fore = robot.forward(s, frame="forearm_link", named=True)
    assert (fore.child, fore.parent) == ("forearm_link", robot.root_name)
    rel = robot.forward(s, frame="tool0", base="forearm_link", named=True)
    assert (rel.child, rel.parent) == ("tool0", "forearm_link")
    both = robot.forward(s, frame=["tool0", "forearm_link"], base="shoulder_link", named=True)
    assert [(x.child, x.parent) for x in both] == [("tool0", "shoulder_link"), ("forearm_link", "shoulder_link")]
    # χ_{tool0,(forearm)} >> χ_{forearm,(root)} is χ_{tool0,(root)}; the other order is refused
    chained = rel >> fore
    assert (chained.child, chained.parent) == ("tool0", robot.root_name)
    np.testing.assert_allclose(chained.value.to_array(), tool.value.to_array(), atol=1e-12)
    with pytest.raises(tframe.FrameMismatch, match=r"χ_\{forearm_link,\(base_link\)\} >> χ_\{tool0,\(forearm_link\)\}"):
        fore >> rel


def test_bad_joint_states():
    robot = tframe.load_urdf(str(UR5))
    s = robot.joint_states(3)
    with pytest.raises(tframe.RobotError, match="no moving joint 'wrist_9' in the robot"):
        s.q("wrist_9")
    with pytest.raises(tframe.RobotError, match="no moving joint 'wrist_9'"):
        s.index("wrist_9")
    with pytest.raises(IndexError, match="joint index 6 out of range for 6 joints"):
        s.qd(6)
    with pytest.raises(IndexError, match="joint index -7 out of range for 6 joints"):
        s.qdd(-7)
    with pytest.raises(TypeError, match=r"a joint is a name \(str\) or a column \(int\), got float"):
        s.q(1.0)
    with pytest.raises(ValueError, match="samples must be at least 0, got -1"):
        tframe.JointStates(robot, -1)
    with pytest.raises(tframe.RobotError, match="878416384462359601 samples of 6 joints are more values than"):
        tframe.JointStates(robot, 878416384462359601)   # 3·6·8·M bytes overflow: refused, not wrapped
    with pytest.raises(MemoryError):
        robot.joint_states(2**58 // 18)                  # countable, not allocatable
    with pytest.raises(TypeError, match=r"robot must be a tframe.Robot32 \(float32\), got Robot"):
        tframe.JointStates32(robot, 3)
    with pytest.raises(TypeError, match="q is a JointStates, which holds qd and qdd"):
        robot.forward(s, s.qd(), frame="tool0")
    with pytest.raises(TypeError, match=r"q is a JointStates32 \(float32\); this robot needs JointStates"):
        robot.forward(tframe.load_urdf(str(UR5), dtype=np.float32).joint_states(3), frame="tool0")
    with pytest.raises(tframe.RobotError, match="joint states of another robot"):
        robot.forward(tframe.Robot.from_dh([(1, 0, 0, 0)]).joint_states(3), frame="tool0")
    with pytest.raises(TypeError, match="frame must be a link name or an iterable of link names, got int"):
        robot.forward(s, frame=3)
    with pytest.raises(tframe.RobotError, match="no link 'hand'"):
        robot.forward_named(s, frame="hand")


def test_arrays_of_any_layout_are_read_as_they_are_and_bad_names_are_type_errors():
    """q in Fortran order, strided, reversed or read-only gives the bits of the
    C-contiguous call; other dtypes are refused; names must be str."""
    robot = tframe.load_urdf(str(UR5))
    q, qd = rng.uniform(-2, 2, size=(2, 40, 6))
    want = robot.forward(q, qd, frame="tool0", base="upper_arm_link").to_array()
    wide = np.zeros((80, 12))
    wide[::2, ::2] = q
    backwards = q[::-1].copy()[::-1]
    frozen = q.copy()
    frozen.flags.writeable = False
    for layout in (np.asfortranarray(q), wide[::2, ::2], backwards, frozen):
        got = robot.forward(layout, np.asfortranarray(qd), frame="tool0", base="upper_arm_link").to_array()
        np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(robot.jacobian(np.asfortranarray(q), frame="tool0"), robot.jacobian(q, frame="tool0"))
    for dtype in (np.float16, np.int64, np.complex128):
        with pytest.raises(TypeError, match=f"q must be float64, got {np.dtype(dtype).name}"):
            robot.forward(q.astype(dtype), frame="tool0")
    assert len(robot.forward(np.zeros((0, 6)), frame="tool0")) == 0
    with pytest.raises(TypeError, match=r"forward: frame must be a link name or an iterable of link names, got bytes"):
        robot.forward(q, frame=b"tool0")
    with pytest.raises(TypeError, match=r"forward: frame must be a link name or an iterable of link names, got NoneType"):
        robot.forward(q, frame=None)
    with pytest.raises(TypeError, match=r"forward: frame\[1\] must be a link name \(str\), got int"):
        robot.forward(q, frame=["tool0", 3])
    with pytest.raises(TypeError, match=r"forward: base must be a link name \(str\), got bytes"):
        robot.forward(q, frame="tool0", base=b"base_link")
    with pytest.raises(TypeError, match=r"jacobian: frame must be a link name \(str\), got int"):
        robot.jacobian(q, frame=7)


# ---- floating and planar joints ----

def mobile_ur5():
    """ur5.urdf on a planar joint "deck" (normal z, a turned origin) on a floating joint
    "base_joint" from a new root "world" (a general origin)."""
    text = UR5.read_text()
    return text[:text.rindex("</robot>")] + """
  <link name="world"/><link name="cart"/>
  <joint name="base_joint" type="floating"><parent link="world"/><child link="cart"/>
    <origin xyz="0.3 -0.1 0.2" rpy="-0.2 0.4 0.1"/></joint>
  <joint name="deck" type="planar"><parent link="cart"/><child link="base_link"/>
    <origin xyz="0.1 0.2 0" rpy="0 0 0.5"/><axis xyz="0 0 1"/></joint>
</robot>"""


def unit_rows(m):
    q = rng.normal(size=(m, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_floating_and_planar_joints_from_arrays_and_joint_states(dtype):
    """A floating joint's state is its frame F (q columns px … qz, qd ṙ and ω, qdd r̈ and
    α, in the joint frame's axes); a planar joint's x, y, theta. forward from arrays equals
    forward from JointStates written through the views and set_frame, and the hand
    composition tool0-in-base_link >> deck >> F >> origin of the scalar algebra; J q̇ is
    forward's velocity; the states pickle bit for bit."""
    robot = tframe.parse_urdf(mobile_ur5(), dtype=dtype)
    m = 13
    assert robot.dof == 15 and robot.joint_names[:2] == ["base_joint", "deck"]
    assert robot.joints[0] == ("base_joint", "floating", tuple("base_joint." + c for c in
                                                               ("px", "py", "pz", "qw", "qx", "qy", "qz")), 0)
    assert robot.joints[1] == ("deck", "planar", ("deck.x", "deck.y", "deck.theta"), 6)
    assert robot.joints[2] == ("shoulder_pan_joint", "revolute", ("shoulder_pan_joint",), 9)
    assert robot.q_names[7:10] == ["deck.x", "deck.y", "deck.theta"] and len(robot.q_names) == 16
    assert robot.qd_names[:6] == ["base_joint." + c for c in ("vx", "vy", "vz", "wx", "wy", "wz")]
    assert robot.qd_names[6] == "deck.x.vel" and robot.qdd_names[5] == "base_joint.alphaz"
    assert robot.qdd_names[-1] == "wrist_3_joint.acc" and len(robot.qd_names) == len(robot.qdd_names) == 15
    quat = unit_rows(m)
    q = np.hstack([rng.uniform(-1, 1, (m, 3)), quat, rng.uniform(-3, 3, (m, 9))]).astype(dtype)
    qd, qdd = (rng.uniform(-2, 2, (m, 15)).astype(dtype) for _ in range(2))
    from_arrays = robot.forward(q, qd, qdd, frame="tool0")

    s = robot.joint_states(m)
    with pytest.raises(tframe.RobotError, match="joint 'base_joint' is floating: its state is a frame"):
        s.q()
    with pytest.raises(tframe.RobotError, match="'base_joint' is floating"):
        s.q("base_joint")
    with pytest.raises(tframe.RobotError, match="only a floating joint's state is a frame"):
        s.frame_array("deck")
    assert s.q("deck").shape == (m, 3) and s.frame_array(0).shape == (m, 21)
    np.testing.assert_array_equal(s.frame(0).to_array(), tframe.MovingFrameBatch(m).to_array().astype(dtype))
    R = Rotation.from_quat(quat[:, [1, 2, 3, 0]])
    F = (tframe.MovingFrameBatch32 if dtype == np.float32 else tframe.MovingFrameBatch)(
        pos=q[:, 0:3], quat_wxyz=q[:, 3:7], vel=qd[:, 0:3], ang_vel_local=R.inv().apply(qd[:, 3:6]).astype(dtype),
        acc=qdd[:, 0:3], ang_acc_local=R.inv().apply(qdd[:, 3:6]).astype(dtype))
    s.set_frame("base_joint", F)
    view = s.frame_array("base_joint")
    np.testing.assert_array_equal(view, F.to_array())
    for k, a in ((0, q[:, 7:10]), (1, qd[:, 6:9]), (2, qdd[:, 6:9])):
        getattr(s, ("q", "qd", "qdd")[k])("deck")[:] = a
    for j, name in enumerate(robot.joint_names[2:]):
        s.q(name)[:], s.qd(name)[:], s.qdd(name)[:] = q[:, 10 + j], qd[:, 9 + j], qdd[:, 9 + j]
    tol = dict(rtol=0, atol=2e-4) if dtype == np.float32 else dict(rtol=0, atol=1e-12)
    np.testing.assert_allclose(robot.forward(s, frame="tool0").to_array(), from_arrays.to_array(), **tol)

    # the hand composition: χ_{tool0,(base_link)} of the arm >> deck (Tr(x, y, 0) Rz(θ) >> origin) >> F >> origin
    # (in float64, from the same values)
    q64, qd64, qdd64 = (a.astype(np.float64) for a in (q, qd, qdd))
    tool_arm = tframe.load_urdf(str(UR5)).forward(q64[:, 10:], qd64[:, 9:], qdd64[:, 9:], frame="tool0")
    F64 = tframe.MovingFrameBatch(pos=q64[:, 0:3], quat_wxyz=q64[:, 3:7], vel=qd64[:, 0:3],
                                  ang_vel_local=R.inv().apply(qd64[:, 3:6]), acc=qdd64[:, 0:3],
                                  ang_acc_local=R.inv().apply(qdd64[:, 3:6]))
    cart_origin = tframe.Frame(pos=[0.3, -0.1, 0.2], quat_wxyz=wxyz(Rotation.from_euler("xyz", [-0.2, 0.4, 0.1])))
    deck_origin = tframe.MovingFrame(pos=[0.1, 0.2, 0], quat_wxyz=wxyz(Rotation.from_euler("xyz", [0, 0, 0.5])))
    for i in range(m):
        x, y, th = q64[i, 7:10]
        deck = tframe.MovingFrame(pos=[x, y, 0], quat_wxyz=wxyz(Rotation.from_rotvec([0, 0, th])),
                                  vel=[qd64[i, 6], qd64[i, 7], 0], ang_vel_local=[0, 0, qd64[i, 8]],
                                  acc=[qdd64[i, 6], qdd64[i, 7], 0], ang_acc_local=[0, 0, qdd64[i, 8]]) >> deck_origin
        want = tool_arm[i] >> deck >> (F64[i] >> cart_origin)
        got = from_arrays[i]
        for a in ("pos", "vel", "acc", "ang_vel_parent", "ang_acc_parent"):
            np.testing.assert_allclose(getattr(got, a), getattr(want, a), rtol=0,
                                       atol=5e-4 if dtype == np.float32 else 1e-11, err_msg=f"{a} sample {i}")

    # J q̇ is the velocity; the Jacobian's columns are qd_names
    J = robot.jacobian(s, frame="tool0")
    assert J.shape == (m, 6, 15)
    tw = np.einsum("mrc,mc->mr", J.astype(np.float64), qd.astype(np.float64))
    np.testing.assert_allclose(tw[:, :3], from_arrays.vel, rtol=0, atol=1e-3 if dtype == np.float32 else 1e-12)
    np.testing.assert_allclose(tw[:, 3:], from_arrays.ang_vel_parent, rtol=0,
                               atol=1e-3 if dtype == np.float32 else 1e-12)

    back = pickle.loads(pickle.dumps(s))
    np.testing.assert_array_equal(back.frame_array("base_joint"), view)
    np.testing.assert_array_equal(back.qdd("deck"), s.qdd("deck"))
    np.testing.assert_array_equal(robot.forward(back, frame="tool0").to_array(),
                                  robot.forward(s, frame="tool0").to_array())
    with pytest.raises(ValueError, match="the batch has 3 frames, the states 13 samples"):
        s.set_frame("base_joint", tframe.MovingFrameBatch32(3) if dtype == np.float32 else tframe.MovingFrameBatch(3))
    bad = q.copy()
    bad[4, 3:7] = 0
    with pytest.raises(ValueError, match="row 4: the quaternion of floating joint 'base_joint'"):
        robot.forward(bad, frame="tool0")
    with pytest.raises(ValueError, match=r"q must have shape \(M, 16\)"):
        robot.forward(q[:, :15], frame="tool0")
