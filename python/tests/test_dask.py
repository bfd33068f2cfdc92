"""tframe.dask on a real 2-process distributed cluster (frames are pickled to the workers)."""

import numpy as np
import pytest
import tframe

dask = pytest.importorskip("dask")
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


def test_deskew_names_a_bad_time_by_its_index_in_the_whole_array():
    traj = tframe.Trajectory.read_tum(str(DATA / "trajectories" / "small.tum"))
    ts = np.full(1000, traj.start_time)
    ts[500] = traj.end_time + 1
    x = da.zeros((1000, 3), chunks=(112, 3))   # point 500 is point 52 of the fifth chunk
    for y in (tframe.dask.deskew(x, ts, traj, t_ref=traj.start_time), tframe.dask.deskew(x, ts, traj, to_world=True)):
        with pytest.raises(ValueError, match=r"time 2\.15\d* \(index 500\) is outside"):
            y.compute(scheduler="synchronous")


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


# ---- PLY files read and written chunk by chunk ----

def _example():
    import importlib.util
    path = DATA.parents[1] / "examples" / "dask_deskew_ply.py"
    spec = importlib.util.spec_from_file_location("dask_deskew_ply", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def write_cloud(path, n, fmt="binary_little_endian", seed=11):
    """vertex: float32 x, y, z, float64 t, uint8 intensity; then a face element (lists)."""
    rng = np.random.default_rng(seed)
    p = (rng.normal(size=(n, 3)) * 20).astype(np.float32)
    t = np.sort(rng.uniform(0.05, 1.15, n))
    faces = (np.arange(6, dtype=np.int32), np.array([0, 3, 6], np.uint64))
    tframe.write_ply(str(path), {"vertex": {"x": p[:, 0], "y": p[:, 1], "z": p[:, 2], "t": t,
                                            "i": rng.integers(0, 255, n, dtype=np.uint8)},
                                 "face": {"vertex_indices": faces}}, format=fmt)
    return p, t


@pytest.mark.parametrize("fmt", ["binary_little_endian", "binary_big_endian"])
def test_read_ply_records_seeks_to_a_range(tmp_path, fmt):
    P, t = write_cloud(tmp_path / "c.ply", 1001, fmt)
    h = tframe.read_ply_header(str(tmp_path / "c.ply"))
    assert h["format"] == fmt and [e["name"] for e in h["elements"]] == ["vertex", "face"]
    assert h["elements"][0]["count"] == 1001 and h["elements"][0]["properties"][3] == ("t", "float64", False)
    r = tframe.read_ply_records(str(tmp_path / "c.ply"), "vertex", 517, 620)
    np.testing.assert_array_equal(r["y"], P[517:620, 1])
    np.testing.assert_array_equal(r["t"], t[517:620])
    assert r["x"].dtype == np.float32 and r["i"].dtype == np.uint8
    assert len(tframe.read_ply_records(str(tmp_path / "c.ply"), "vertex", 1001)["x"]) == 0
    with pytest.raises(tframe.PlyError, match="element 'face' has list properties"):
        tframe.read_ply_records(str(tmp_path / "c.ply"), "face", 0, 1)
    with pytest.raises(tframe.PlyError, match=r"records \[5, 1002\) of element 'vertex', which has 1001"):
        tframe.read_ply_records(str(tmp_path / "c.ply"), "vertex", 5, 1002)
    with pytest.raises(tframe.PlyError, match="no element 'edge'"):
        tframe.read_ply_records(str(tmp_path / "c.ply"), "edge")


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_ply_chunk_by_chunk_on_cluster_is_the_single_process_file(client, tmp_path, dtype):
    n = 20_011
    src, one, many = (str(tmp_path / f) for f in ("c.ply", "one.ply", "many.ply"))
    P, _ = write_cloud(src, n)
    if dtype == np.float64:   # a float64 cloud: rewrite x, y, z as doubles
        tframe.write_ply(src, {"vertex": {"x": P[:, 0].astype(dtype), "y": P[:, 1].astype(dtype),
                                          "z": P[:, 2].astype(dtype)}})
    d = tframe.read_ply(src)["vertex"]
    whole = np.stack([d["x"], d["y"], d["z"]], axis=1)
    x = tframe.dask.read_ply(src, chunk_records=3_001)              # odd chunks: tails of every width
    assert x.dtype == dtype and x.shape == (n, 3) and x.chunks[0][0] == 3_001 and len(x.chunks[0]) == 7
    np.testing.assert_array_equal(client.compute(x).result(), whole)
    f = tframe.MovingFrame(pos=(1, 2, 3), quat_wxyz=(0.3, -0.1, 0.5, 0.2), vel=(1, 0, 0))
    Q = f.apply(whole)
    tframe.write_ply(one, {"vertex": {"x": Q[:, 0], "y": Q[:, 1], "z": Q[:, 2]}}, comments=["moved"])
    assert tframe.dask.to_ply(many, tframe.dask.apply(x, f), comments=["moved"]) == many
    assert open(many, "rb").read() == open(one, "rb").read()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.ply", "many.ply", "one.ply"]  # no temporary left


def test_the_dask_deskew_example_writes_the_single_process_result(client, tmp_path):
    ex = _example()
    traj = tframe.Trajectory32.read_tum(str(DATA / "trajectories" / "small.tum"))
    src, one, many = (str(tmp_path / f) for f in ("scan.ply", "one.ply", "many.ply"))
    ex.synthetic_scan(src, traj, 12_345)
    sensor = tframe.Frame32(pos=(0.1, 0, 0.2), quat_wxyz=(1, 0.1, 0, 0))
    ex.deskew_ply(src, many, traj, 0.6, sensor_in_body=sensor, chunk_records=2_000)
    d = tframe.read_ply(src)["vertex"]
    Q = tframe.deskew(np.stack([d["x"], d["y"], d["z"]], axis=1), d["t"], traj, sensor_in_body=sensor, t_ref=0.6)
    tframe.write_ply(one, {"vertex": {"x": Q[:, 0], "y": Q[:, 1], "z": Q[:, 2]}},
                     comments=["deskewed by tframe into the sensor at t = 0.6 s"])
    assert open(many, "rb").read() == open(one, "rb").read()


def test_bad_ply_chunk_inputs(tmp_path):
    src = str(tmp_path / "c.ply")
    write_cloud(src, 10)
    with pytest.raises(TypeError, match=r"the properties x, t have different types \(float32, float64\)"):
        tframe.dask.read_ply(src, ("x", "t"))
    with pytest.raises(ValueError, match="element 'vertex' has no property 'w'"):
        tframe.dask.read_ply(src, ("x", "w"))
    with pytest.raises(TypeError, match="'face.vertex_indices' is a list property"):
        tframe.dask.read_ply(src, "vertex_indices", element="face")
    with pytest.raises(ValueError, match="no element 'edge'"):
        tframe.dask.read_ply(src, element="edge")
    with pytest.raises(ValueError, match="chunk_records must be at least 1"):
        tframe.dask.read_ply(src, chunk_records=0)
    write_cloud(tmp_path / "a.ply", 10, fmt="ascii")
    with pytest.raises(tframe.PlyError, match="an ascii file has no record offsets"):
        tframe.dask.read_ply(str(tmp_path / "a.ply"))
    x = tframe.dask.read_ply(src)
    with pytest.raises(ValueError, match=r"x must have shape \(N,\) for one property or \(N, 2\) for 2"):
        tframe.dask.to_ply(str(tmp_path / "o.ply"), x, properties=("x", "y"))
    with pytest.raises(TypeError, match="PLY has no type for"):
        tframe.dask.to_ply(str(tmp_path / "o.ply"), x.astype(np.int64))
    with pytest.raises(TypeError, match="expected a dask array"):
        tframe.dask.to_ply(str(tmp_path / "o.ply"), np.zeros((3, 3)))
    with pytest.raises(tframe.PlyError, match="the property name 'x y' is not one word"):
        tframe.dask.to_ply(str(tmp_path / "o.ply"), x, properties=("x y", "y", "z"))
    other = np.float64 if x.dtype == np.float32 else np.float32
    lying = x.map_blocks(lambda b: b.astype(other), dtype=x.dtype, meta=np.empty((0, 3), x.dtype))
    with pytest.raises(ValueError, match=r"a chunk computed to shape \(10, 3\) and dtype float64, the array declares"):
        tframe.dask.to_ply(str(tmp_path / "o.ply"), lying)   # never bytes of another layout
    with pytest.raises(ValueError, match=r"x has unknown chunk sizes \(call x.compute_chunk_sizes\(\) first\)"):
        tframe.dask.to_ply(str(tmp_path / "o.ply"), x[x[:, 0] > 0])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.ply", "c.ply"]   # nothing written
    cut = tmp_path / "cut.ply"
    cut.write_bytes((tmp_path / "c.ply").read_bytes()[:-40])
    with pytest.raises(tframe.PlyError, match="records of at least .* bytes each, but only"):
        tframe.dask.read_ply(str(cut))   # a truncated file: refused when the graph is made
    cut.unlink()
    t = tframe.dask.read_ply(src, "t", chunk_records=3)
    assert t.shape == (10,) and t.dtype == np.float64 and t.chunks == ((3, 3, 3, 1),)


# ---- tframe.dask.to_ply follows the C++ OutputFile's rules (docs/robustness.md §1) ----

def cloud_columns(n, dtype=np.float32):
    P = np.arange(3 * n, dtype=dtype).reshape(n, 3) / 8
    return P, da.from_array(P, chunks=(max(1, n // 3), 3))


def single_process_file(path, P, comments=None):
    """The bytes tframe.write_ply writes for the columns of P, at path."""
    tframe.write_ply(str(path), {"vertex": {n: np.ascontiguousarray(P[:, i]) for i, n in enumerate("xyz")}},
                     comments=comments)
    return open(path, "rb").read()


def cpp_message(path, **kwargs):
    with pytest.raises(RuntimeError) as e:
        tframe.write_ply(str(path), {"vertex": {"x": np.zeros(3, np.float32)}}, **kwargs)
    return str(e.value)


def never_computed(block):
    raise AssertionError("a chunk was computed for an output that is refused")


def test_to_ply_refuses_an_output_that_is_not_a_regular_file_before_computing_anything(tmp_path):
    import os
    _, x = cloud_columns(30)
    x = x.map_blocks(never_computed, dtype=x.dtype, meta=np.empty((0, 3), x.dtype))
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "dir").mkdir()
    with dask.config.set(scheduler="synchronous"):
        for out in (tmp_path / "fifo", tmp_path / "dir", "/dev/null", f"{tmp_path}/dir/"):
            message = cpp_message(out)   # the C++ writer's: ": exists and is not a regular file", ...
            with pytest.raises(RuntimeError) as e:
                tframe.dask.to_ply(out, x)
            assert str(e.value) == message, out
    assert cpp_message(tmp_path / "fifo").startswith(f"{tmp_path}/fifo: exists and is not a regular file")
    assert cpp_message(tmp_path / "dir") == f"{tmp_path}/dir: is a directory"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dir", "fifo"] and not any((tmp_path / "dir").iterdir())


def test_to_ply_keeps_an_existing_outputs_permission_bits(tmp_path):
    import os
    import stat
    P, x = cloud_columns(50)
    out = tmp_path / "out.ply"
    out.write_bytes(b"old")
    out.chmod(0o604)
    with dask.config.set(scheduler="synchronous"):
        tframe.dask.to_ply(str(out), x)
    assert stat.S_IMODE(os.stat(out).st_mode) == 0o604
    assert out.read_bytes() == single_process_file(tmp_path / "one.ply", P)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_to_ply_of_zero_rows_writes_a_ply_of_zero_records(tmp_path, dtype):
    P, _ = cloud_columns(0, dtype)
    with dask.config.set(scheduler="synchronous"):
        for x in (da.zeros((0, 3), dtype=dtype, chunks=(5, 3)), da.from_array(P, chunks=(1, 3))):
            tframe.dask.to_ply(str(tmp_path / "empty.ply"), x)
            assert (tmp_path / "empty.ply").read_bytes() == single_process_file(tmp_path / "one.ply", P)
            assert len(tframe.read_ply(str(tmp_path / "empty.ply"))["vertex"]["x"]) == 0


def test_to_ply_refuses_a_property_named_twice(tmp_path):
    _, x = cloud_columns(10)
    with pytest.raises(ValueError, match="tframe.dask.to_ply: property 'x' appears twice in element 'vertex'"):
        tframe.dask.to_ply(str(tmp_path / "o.ply"), x, properties=("x", "y", "x"))
    assert not any(tmp_path.iterdir())


def test_to_ply_writes_a_file_name_of_255_bytes(tmp_path):
    P, x = cloud_columns(40)
    name = "é" * 60 + "p" * 131 + ".ply"   # 255 bytes in UTF-8: the temporary's name must stay within NAME_MAX
    assert len(name.encode()) == 255
    with dask.config.set(scheduler="synchronous"):
        assert tframe.dask.to_ply(str(tmp_path / name), x) == str(tmp_path / name)
        assert (tmp_path / name).read_bytes() == single_process_file(tmp_path / "one.ply", P)
        too_long = str(tmp_path / ("q" * 256))
        with pytest.raises(RuntimeError) as e:
            tframe.dask.to_ply(too_long, x)
        assert str(e.value) == cpp_message(too_long)   # ": cannot inspect the output: File name too long"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([name, "one.ply"])


def test_a_write_error_names_the_output_and_leaves_no_temporary(tmp_path):
    # A file size limit (RLIMIT_FSIZE, SIGXFSZ ignored) makes write(2) fail as a full disk
    # does, in the tasks that write the records.
    import resource
    import signal
    P, x = cloud_columns(3_000)
    out = str(tmp_path / "out.ply")
    limit = 4_000
    old_limit = resource.getrlimit(resource.RLIMIT_FSIZE)
    old_handler = signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    try:
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, old_limit[1]))
        with dask.config.set(scheduler="synchronous"):
            with pytest.raises(RuntimeError) as e:
                tframe.dask.to_ply(out, x)
        with pytest.raises(RuntimeError) as cpp:
            tframe.write_ply(out, {"vertex": {n: np.ascontiguousarray(P[:, i]) for i, n in enumerate("xyz")}})
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, old_limit)
        signal.signal(signal.SIGXFSZ, old_handler)
    assert str(e.value) == f"{out}: cannot write: File too large" == str(cpp.value)   # the C++ writer's message
    assert not any(tmp_path.iterdir())


def test_dask_read_ply_reads_a_header_that_is_not_utf8(tmp_path):
    from test_ply import DEGREES, latin1_ply
    path = latin1_ply(tmp_path / "nu.ply", "binary_little_endian")
    with dask.config.set(scheduler="synchronous"):
        np.testing.assert_array_equal(tframe.dask.read_ply(path, DEGREES, chunk_records=1).compute(), [20, 21])
        np.testing.assert_array_equal(tframe.dask.read_ply(path, ("x", DEGREES)).compute(), [[1, 20], [4, 21]])
