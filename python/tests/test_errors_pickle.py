"""Bad inputs (ValueError/TypeError with the C++ message, never a crash) and pickling."""
import pathlib
import pickle

import numpy as np
import pytest
import tframe


def test_bad_scalar_inputs():
    with pytest.raises(ValueError, match=r"is zero: a rotation needs a non-zero quaternion"):
        tframe.Frame(quat_wxyz=(0, 0, 0, 0))
    with pytest.raises(ValueError, match=r"tframe::Frame: position .* is not finite"):
        tframe.Frame(pos=(np.nan, 0, 0))
    with pytest.raises(ValueError, match=r"tframe::MovingFrame: .*angular velocity.* is not finite"):
        tframe.MovingFrame(ang_vel_local=(np.inf, 0, 0))
    with pytest.raises(ValueError, match=r"pos must have shape \(3,\), got shape \(2,\)"):
        tframe.Frame(pos=(1, 2))
    with pytest.raises(ValueError, match=r"quat_wxyz must have shape \(4,\), got shape \(3,\)"):
        tframe.MovingFrame(quat_wxyz=(1, 0, 0))
    with pytest.raises(ValueError, match="not finite"):
        tframe.MovingPoint(vel=(0, np.nan, 0))
    f = tframe.Frame()
    with pytest.raises(ValueError, match="not finite"):
        f.pos = (1, np.inf, 0)
    m = tframe.MovingFrame()
    with pytest.raises(ValueError, match="is zero"):
        m.quat_wxyz = (0, 0, 0, 0)
    # a non-unit quaternion is normalized, as in C++
    assert np.allclose(tframe.Frame(quat_wxyz=(2, 0, 0, 0)).quat_wxyz, [1, 0, 0, 0])


def test_bad_bulk_inputs():
    with pytest.raises(TypeError, match="pos must be float64, got float32"):
        tframe.FrameBatch(pos=np.zeros((3, 3), np.float32))
    with pytest.raises(TypeError, match="pos must be float32, got float64"):
        tframe.FrameBatch32(pos=np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"quat_wxyz must have shape \(M, 4\), got shape \(3, 3\)"):
        tframe.FrameBatch(quat_wxyz=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="pos has 3 rows and quat_wxyz 4"):
        tframe.FrameBatch(pos=np.zeros((3, 3)), quat_wxyz=np.tile([1.0, 0, 0, 0], (4, 1)))
    with pytest.raises(ValueError, match="every array needs M rows"):
        tframe.MovingFrameBatch(pos=np.zeros((3, 3)), vel=np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"row 1: tframe::Frame: rotation quaternion .* is zero"):
        tframe.FrameBatch(quat_wxyz=np.array([[1.0, 0, 0, 0], [0, 0, 0, 0]]))
    with pytest.raises(ValueError, match=r"row 0: tframe::MovingFrame: .*not finite"):
        tframe.MovingFrameBatch(acc=np.array([[np.nan, 0, 0]]))
    with pytest.raises(ValueError, match=r"batch sizes differ \(3 and 4\)"):
        tframe.FrameBatch(3) >> tframe.FrameBatch(4)
    with pytest.raises(ValueError, match=r"batch sizes differ \(5 and 3\)"):
        tframe.FrameBatch(3).apply(np.zeros((5, 3)))
    f = tframe.Frame()
    with pytest.raises(ValueError, match=r"\(N, 3\) or \(3,\), got shape \(4, 2\)"):
        f.apply(np.zeros((4, 2)))
    with pytest.raises(ValueError, match=r"got shape \(2, 3, 3\)"):
        f.apply(np.zeros((2, 3, 3)))
    with pytest.raises(TypeError, match="float32 or float64, got int64"):
        f.apply(np.zeros((4, 3), np.int64))
    with pytest.raises(TypeError, match="out must be a float32 array"):
        f.apply(np.zeros((4, 3), np.float32), out=np.zeros((4, 3)))
    with pytest.raises(ValueError, match=r"out must have shape \(4, 3\), got shape \(5, 3\)"):
        f.apply(np.zeros((4, 3)), out=np.zeros((5, 3)))
    ro = np.zeros((4, 3))
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        f.apply(np.zeros((4, 3)), out=ro)
    P = np.zeros((5, 3))
    with pytest.raises(ValueError, match="overlaps"):
        f.apply(P[:4], out=P[1:])
    with pytest.raises(TypeError):
        tframe.Frame() >> tframe.Frame32()
    with pytest.raises(TypeError):
        tframe.FrameBatch(2) >> tframe.FrameBatch32(2)
    with pytest.raises(TypeError):
        tframe.Frame(pos="abc")


def test_properties_are_read_only_copies():
    f = tframe.Frame(pos=(1, 2, 3))
    with pytest.raises(ValueError):
        f.pos[0] = 5
    f.pos = (4, 5, 6)
    assert f.pos.tolist() == [4, 5, 6]
    m = tframe.MovingFrame(quat_wxyz=(0, 0, 0, 1))
    m.ang_vel_parent = (0, 0, 1)
    assert np.allclose(m.ang_vel_local, [0, 0, 1])
    m.ang_vel_local = (1, 0, 0)
    assert np.allclose(m.ang_vel_parent, [-1, 0, 0])


def objects():
    rng = np.random.default_rng(6)
    q = rng.normal(size=4)
    mf = dict(pos=rng.normal(size=3), quat_wxyz=q, vel=rng.normal(size=3), ang_vel_local=rng.normal(size=3),
              acc=rng.normal(size=3), ang_acc_local=rng.normal(size=3))
    m = 20
    bq = rng.normal(size=(m, 4))
    return [
        tframe.Frame(pos=(1, 2, 3), quat_wxyz=q), tframe.Frame32(pos=(1, 2, 3), quat_wxyz=q),
        tframe.MovingFrame(**mf), tframe.MovingFrame32(**mf),
        tframe.MovingPoint(pos=(1, 2, 3), vel=(4, 5, 6), acc=(7, 8, 9)), tframe.MovingPoint32(pos=(1, 2, 3)),
        tframe.FrameBatch(pos=rng.normal(size=(m, 3)), quat_wxyz=bq),
        tframe.FrameBatch32(pos=rng.normal(size=(m, 3)).astype(np.float32), quat_wxyz=bq.astype(np.float32)),
        tframe.MovingFrameBatch(pos=rng.normal(size=(m, 3)), quat_wxyz=bq, ang_vel_local=rng.normal(size=(m, 3)),
                                ang_acc_local=rng.normal(size=(m, 3)), vel=rng.normal(size=(m, 3))),
        tframe.MovingFrameBatch32(quat_wxyz=bq.astype(np.float32),
                                  ang_vel_local=rng.normal(size=(m, 3)).astype(np.float32)),
    ]


STATE = ("pos", "quat_wxyz", "vel", "rot_dt", "acc", "rot_dtdt")


@pytest.mark.parametrize("obj", objects(), ids=lambda o: type(o).__name__)
def test_pickle_round_trips_bit_for_bit(obj):
    back = pickle.loads(pickle.dumps(obj))
    assert type(back) is type(obj)
    assert repr(back) == repr(obj)
    for name in STATE:
        if hasattr(obj, name):
            a, b = getattr(obj, name), getattr(back, name)
            assert a.dtype == b.dtype
            np.testing.assert_array_equal(a, b)


def test_pickle_views():
    a = np.arange(12, dtype=np.float32).reshape(3, 4)
    v = pickle.loads(pickle.dumps(tframe.Points.view(a)))
    assert isinstance(v, tframe.Points32)
    np.testing.assert_array_equal(v.array, a)
    assert not np.shares_memory(v.array, a)


def test_repr_evaluates_back():
    f = tframe.Frame(pos=(0.1, 2, 3), quat_wxyz=(0, 0, 0, 1))
    g = eval(repr(f), {"tframe": tframe})
    np.testing.assert_array_equal(g.pos, f.pos)
    assert repr(f) == "tframe.Frame(pos=(0.1, 2.0, 3.0), quat_wxyz=(0.0, 0.0, 0.0, 1.0))"
    assert "MovingFrameBatch of 3" in repr(tframe.MovingFrameBatch(3))


# ---- every pickle protocol, 0 to 5 ----

def picklable_values():
    """One value of every picklable tframe type (both precisions; a trajectory of each
    kind of state), by name."""
    from conftest import DATA
    values = {type(o).__name__: o for o in objects()}
    values["Points"] = tframe.Points.view(np.arange(12, dtype=np.float64).reshape(3, 4))
    values["Points32"] = tframe.Points.view(np.arange(12, dtype=np.float32).reshape(3, 4))
    urdf = str(DATA / "robots" / "ur5.urdf")
    for robot in (tframe.load_urdf(urdf), tframe.load_urdf(urdf, dtype=np.float32)):
        values[type(robot).__name__] = robot
        s = robot.joint_states(3)
        s.q()[:] = np.arange(3 * len(robot.joint_names)).reshape(3, -1) / 7
        values[type(s).__name__] = s
    tum = str(DATA / "trajectories" / "small.tum")
    values["Trajectory32"] = tframe.Trajectory32.read_tum(tum, interp="cubic")
    values["Trajectory"] = tframe.Trajectory([0.0, 0.5, 2.0], [tframe.Frame(pos=(0, 0, 0)),
                                             tframe.Frame(pos=(1, 0, 0), quat_wxyz=(0.9, 0.1, 0, 0)),
                                             tframe.Frame(pos=(1, 2, 0))], interp="linear", extrapolation="clamp")
    graph = str(pathlib.Path(__file__).resolve().parents[2] / "examples" / "data" / "manipulator.json")
    values["FrameGraph"] = tframe.FrameGraph.load(graph)
    values["FrameGraph32"] = tframe.FrameGraph32.load(graph)
    values["Named frame"] = tframe.Named(values["MovingFrame"], "tool", "flange")
    values["Named points"] = tframe.Named(np.arange(6.0).reshape(2, 3), "camera")
    return values


PICKLABLE = picklable_values()


def same_state(a, b):
    """a and b are the same value: their types, and their pickled states bit for bit."""
    assert type(a) is type(b)
    if isinstance(a, tframe.Named):
        same_state(a.value, b.value)
        assert (a.child, a.parent) == (b.child, b.parent)
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            same_state(x, y)
    elif hasattr(type(a), "__getstate__") and type(a).__module__ == "tframe":
        same_state(a.__getstate__(), b.__getstate__())
    else:
        assert a == b


def test_the_protocol_test_covers_every_picklable_type():
    pickled = {name for name, t in vars(tframe._tframe).items()
               if isinstance(t, type) and "__setstate__" in vars(t)}
    assert pickled == {type(v).__name__ for v in PICKLABLE.values()} - {"Named"}


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
@pytest.mark.parametrize("name", sorted(PICKLABLE))
def test_every_type_pickles_with_every_protocol(name, protocol):
    # protocols 0 and 1 once aborted the interpreter (pybind11's base class cannot be
    # made by copyreg); every protocol gives the same value back
    obj = PICKLABLE[name]
    back = pickle.loads(pickle.dumps(obj, protocol=protocol))
    same_state(back, obj)
    assert repr(back) == repr(obj)
