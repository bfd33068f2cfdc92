"""tframe.dask on a real 2-process distributed cluster (frames are pickled to the workers)."""
import numpy as np
import pytest
import tframe

da = pytest.importorskip("dask.array")
distributed = pytest.importorskip("distributed")
import tframe.dask  # noqa: E402
from conftest import DATA  # noqa: E402


def worker_threads():
    import tframe as t
    return t.get_num_threads()


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_apply_on_cluster_is_bit_for_bit(client, dtype):
    rng = np.random.default_rng(8)
    P = rng.normal(size=(100_003, 3)).astype(dtype)
    m = tframe.MovingFrame(pos=(1, 2, 3), quat_wxyz=(0.3, -0.1, 0.5, 0.2), vel=(1, 0, 0), ang_vel_local=(0, 0, 1))
    x = da.from_array(P, chunks=(10_000, 3))
    y = tframe.dask.apply(x, m)
    assert y.dtype == dtype and y.shape == P.shape and y.chunks == x.chunks
    out = client.compute(y).result()
    np.testing.assert_array_equal(out, m.apply(P))
    back = client.compute(tframe.dask.apply_inverse(y, m)).result()
    np.testing.assert_array_equal(back, m.apply_inverse(m.apply(P)))
    # the workers ran it: each capped TBB at its one thread
    assert set(client.run(worker_threads).values()) == {1}


def test_bad_inputs():
    x = da.zeros((10, 3), chunks=(5, 3))
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        tframe.dask.apply(da.zeros((10, 4), chunks=(5, 4)), tframe.Frame())
    with pytest.raises(ValueError, match="first axis only"):
        tframe.dask.apply(da.zeros((10, 3), chunks=(5, 2)), tframe.Frame())
    with pytest.raises(TypeError, match="float32 or float64"):
        tframe.dask.apply(da.zeros((10, 3), chunks=(5, 3), dtype=np.int32), tframe.Frame())
    with pytest.raises(TypeError, match="Frame or MovingFrame"):
        tframe.dask.apply(x, tframe.FrameBatch(10))
    with pytest.raises(TypeError, match="dask array"):
        tframe.dask.apply(np.zeros((10, 3)), tframe.Frame())
    # the local scheduler (threads) works too
    np.testing.assert_array_equal(tframe.dask.apply(x, tframe.Frame(pos=(1, 0, 0))).compute(), np.zeros((10, 3)) + [1, 0, 0])


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_deskew_on_cluster_is_bit_for_bit(client, dtype):
    traj = (tframe.Trajectory32 if dtype == np.float32 else tframe.Trajectory).read_tum(
        str(DATA / "trajectories" / "small.tum"))
    rng = np.random.default_rng(9)
    n = 20_011
    P = (rng.normal(size=(n, 3)) * 20).astype(dtype)
    ts = np.sort(rng.uniform(traj.start_time, traj.end_time, n))
    sensor = traj.pose(0).__class__(pos=(0.1, 0, 0.2), quat_wxyz=(1, 0.1, 0, 0))
    x = da.from_array(P, chunks=(3_001, 3))                 # odd chunks: tails of every width
    y = tframe.dask.deskew(x, da.from_array(ts, chunks=5_000), traj, sensor_in_body=sensor, t_ref=0.6)
    assert y.dtype == dtype and y.chunks == x.chunks
    np.testing.assert_array_equal(client.compute(y).result(),
                                  tframe.deskew(P, ts, traj, sensor_in_body=sensor, t_ref=0.6))
    w = tframe.dask.deskew(x, ts, traj, to_world=True)      # numpy times are chunked to match
    np.testing.assert_array_equal(client.compute(w).result(), tframe.deskew(P, ts, traj, to_world=True))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_forward_on_cluster_is_bit_for_bit(client, dtype):
    robot = tframe.load_urdf(str(DATA / "robots" / "ur5.urdf"), dtype=dtype)
    rng = np.random.default_rng(10)
    m = 5_003
    q, qd = (rng.uniform(-3, 3, size=(m, 6)).astype(dtype) for _ in range(2))
    c = tframe.dask.forward(robot, da.from_array(q, chunks=(999, 6)), qd=qd, frame="tool0", base="base_link")
    assert c.shape == (m, 21) and c.dtype == dtype
    out = client.compute(c).result()
    ref = robot.forward(q, qd, frame="tool0", base="base_link")
    np.testing.assert_array_equal(out, ref.to_array())
    np.testing.assert_array_equal(type(ref).from_array(out).to_array(), ref.to_array())


def test_bad_deskew_and_forward_inputs():
    traj = tframe.Trajectory.read_tum(str(DATA / "trajectories" / "small.tum"))
    x = da.zeros((10, 3), chunks=(5, 3))
    with pytest.raises(TypeError, match="points must be float64 \\(the trajectory's dtype\\), got float32"):
        tframe.dask.deskew(x.astype(np.float32), np.zeros(10), traj, t_ref=0.5)
    with pytest.raises(ValueError, match=r"point_times must have 10 rows"):
        tframe.dask.deskew(x, np.zeros(9), traj, t_ref=0.5)
    with pytest.raises(TypeError, match="point_times must be float64"):
        tframe.dask.deskew(x, np.zeros(10, np.float32), traj, t_ref=0.5)
    with pytest.raises(TypeError, match="t_ref is needed"):
        tframe.dask.deskew(x, np.zeros(10), traj)
    with pytest.raises(TypeError, match="traj must be"):
        tframe.dask.deskew(x, np.zeros(10), tframe.Frame(), t_ref=0.5)
    robot = tframe.load_urdf(str(DATA / "robots" / "ur5.urdf"))
    q = da.zeros((10, 6), chunks=(5, 6))
    with pytest.raises(ValueError, match=r"q must have shape \(N, 6\)"):
        tframe.dask.forward(robot, da.zeros((10, 5), chunks=(5, 5)), frame="tool0")
    with pytest.raises(TypeError, match="q must be float64"):
        tframe.dask.forward(robot, q.astype(np.float32), frame="tool0")
    with pytest.raises(tframe.RobotError, match="no link 'hand'"):
        tframe.dask.forward(robot, q, frame="hand")
    with pytest.raises(TypeError, match="Robot or Robot32"):
        tframe.dask.forward(traj, q, frame="tool0")
