"""The frame graph from Python: the demo's mobile manipulator (examples/data/manipulator.json)
looked up at numpy times against an independent composition (SciPy's natural CubicSpline
of the joint table, the robot's forward, the trajectory's eval and the static frames, each
per time, composed with the scalar MovingFrame algebra), poses only, pickling (what Dask
workers do) and the errors."""
import csv
import pickle

import numpy as np
import pytest
import tframe
from conftest import DATA

interpolate = pytest.importorskip("scipy.interpolate")
EXAMPLES = DATA.parent.parent / "examples" / "data"
GRAPH = str(EXAMPLES / "manipulator.json")


def joint_table():
    with open(EXAMPLES / "arm_joints.csv", newline="") as f:
        rows = list(csv.reader(f))
    names, values = rows[0][1:], np.array([[float(x) for x in r] for r in rows[1:]])
    return names, values[:, 0], values[:, 1:]


def reference(t):
    """χ_{lidar,(world)}(t) = lidar >> χ_{tool0,(base_link)}(t) >> mount >> χ_{base,(world)}(t)."""
    robot = tframe.load_urdf(str(EXAMPLES / "ur5.urdf"))
    names, times, q = joint_table()
    s = interpolate.CubicSpline(times, q, bc_type="natural")
    order = [names.index(j) for j in robot.joint_names]
    arm = robot.forward(s(t)[:, order], s(t, 1)[:, order], s(t, 2)[:, order], frame="tool0")
    base = tframe.Trajectory.read_tum(str(EXAMPLES / "mobile_base.tum"), interp="cubic").eval(t)
    lidar = tframe.MovingFrame(pos=[0, 0.04, 0.06], quat_wxyz=[np.cos(-1.5708 / 2), 0, np.sin(-1.5708 / 2), 0])
    mount = tframe.MovingFrame(pos=[0.25, 0, 0.45])
    return [lidar >> arm[i] >> mount >> base[i] for i in range(len(t))]


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_lookup_is_the_composition_of_its_edges(dtype):
    cls = tframe.FrameGraph32 if dtype == np.float32 else tframe.FrameGraph
    g = cls.load(GRAPH)
    assert g.dtype == dtype and "lidar" in g and g.default_from == "lidar" and g.default_to == "world"
    assert {"world", "base", "arm_mount", "base_link", "tool0", "lidar"} <= set(g.frames())
    assert g.parent("base_link") == "arm_mount" and g.parent("world") is None
    assert g.edge_kind("base") == "trajectory" and g.edge_kind("wrist_1_link") == "robot"
    t = np.linspace(0.05, 9.95, 37)
    m = g.lookup("lidar", "world", t)
    assert type(m) is (tframe.MovingFrameBatch32 if dtype == np.float32 else tframe.MovingFrameBatch)
    assert len(m) == len(t) and m.pos.dtype == dtype
    tol = 2e-4 if dtype == np.float32 else 1e-9
    for i, ref in enumerate(reference(t)):
        for name in ("pos", "vel", "acc", "ang_vel_local", "ang_acc_local"):
            np.testing.assert_allclose(getattr(m, name)[i], getattr(ref, name), rtol=tol, atol=tol, err_msg=name)
        assert abs(abs(np.dot(m.quat_wxyz[i], ref.quat_wxyz)) - 1) < tol
    p = g.lookup_poses("lidar", "world", t)
    np.testing.assert_allclose(p.pos, m.pos, atol=tol)
    np.testing.assert_allclose(g.at("lidar", "world", 3.0).pos, g.lookup("lidar", "world", [3.0]).pos[0], atol=tol)
    # the other way round is the inverse
    back = g.lookup("world", "lidar", t)
    for i in range(0, len(t), 5):
        np.testing.assert_allclose((back[i] >> m[i]).pos, 0, atol=10 * tol)


def test_rates_are_the_derivatives():
    g = tframe.FrameGraph.load(GRAPH)
    h = 1e-5
    for t in (0.73, 4.21, 8.9):
        m = g.lookup("lidar", "wrist_2_link", [t - h, t, t + h])
        np.testing.assert_allclose((m.pos[2] - m.pos[0]) / (2 * h), m.vel[1], rtol=1e-5, atol=1e-7)
        np.testing.assert_allclose((m.vel[2] - m.vel[0]) / (2 * h), m.acc[1], rtol=1e-4, atol=1e-6)


def test_pickles_as_its_texts(tmp_path):
    g = tframe.FrameGraph.load(GRAPH)
    back = pickle.loads(pickle.dumps(g))
    assert back.frames() == g.frames() and back.source == g.source
    t = np.linspace(0, 10, 11)
    np.testing.assert_array_equal(back.lookup("lidar", "world", t).to_array(), g.lookup("lidar", "world", t).to_array())
    g32 = pickle.loads(pickle.dumps(tframe.FrameGraph32.load(GRAPH)))
    assert g32.dtype == np.float32


def test_errors():
    g = tframe.FrameGraph.load(GRAPH)
    with pytest.raises(tframe.FrameGraphError, match="no frame 'camera' in the frame graph"):
        g.lookup("camera", "world", [1.0])
    assert issubclass(tframe.FrameGraphError, tframe.FrameTreeError)
    with pytest.raises(ValueError, match="the trajectory of frame 'base'.*outside"):
        g.lookup("base", "world", [11.0])
    with pytest.raises(TypeError, match="times must be float64"):
        g.lookup("lidar", "world", np.array([1, 2], dtype=np.int64))
    with pytest.raises(ValueError, match=r"times must have shape \(N,\)"):
        g.lookup("lidar", "world", np.zeros((2, 2)))
    with pytest.raises(tframe.FrameTreeError, match="cannot open the chain file"):
        tframe.FrameGraph.load(str(EXAMPLES / "nope.json"))
    assert g.time_range("lidar", "world") == (0.0, 10.0)
    assert g.time_range("lidar", "tool0") == (-np.inf, np.inf)
