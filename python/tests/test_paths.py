"""Every function that takes a file's path takes a str, bytes or any os.PathLike
(pathlib.Path), as open() does; anything else is a TypeError naming the argument."""
import pathlib

import numpy as np
import pytest
import tframe
from conftest import DATA

URDF = DATA / "robots" / "ur5.urdf"
TUM = DATA / "trajectories" / "small.tum"


class FsPath:
    """An os.PathLike that is not a pathlib.Path."""

    def __init__(self, p):
        self.p = str(p)

    def __fspath__(self):
        return self.p


def kinds(p):
    return [str(p), pathlib.Path(p), FsPath(p), str(p).encode()]


def test_the_ply_functions_take_any_path(tmp_path):
    cloud = {"vertex": {"x": np.arange(4, dtype=np.float32), "t": np.arange(4.0)}}
    tframe.write_ply(str(tmp_path / "ref.ply"), cloud)
    for i, p in enumerate(kinds(tmp_path / "c.ply")):
        tframe.write_ply(p, cloud)
        assert (tmp_path / "c.ply").read_bytes() == (tmp_path / "ref.ply").read_bytes(), type(p)
        np.testing.assert_array_equal(tframe.read_ply(p)["vertex"]["t"], np.arange(4.0))
        assert tframe.read_ply_header(p)["elements"][0]["count"] == 4
        np.testing.assert_array_equal(tframe.read_ply_records(p, "vertex", 1, 3)["x"], [1, 2])


def test_robots_and_trajectories_load_from_any_path():
    ref = tframe.load_urdf(str(URDF))
    for p in kinds(URDF):
        assert tframe.load_urdf(p).joint_names == ref.joint_names
        assert tframe.load_urdf(p, dtype=np.float32).joint_names == ref.joint_names
    for cls in (tframe.Trajectory, tframe.Trajectory32):
        ref = cls.read_tum(str(TUM))
        for p in kinds(TUM):
            t = cls.read_tum(p, interp="linear")
            assert t.start_time == ref.start_time and t.end_time == ref.end_time


def test_dask_ply_files_take_any_path(tmp_path):
    dask = pytest.importorskip("dask")
    pytest.importorskip("tframe.dask")
    import tframe.dask
    P = np.arange(30, dtype=np.float32).reshape(10, 3)
    tframe.write_ply(str(tmp_path / "ref.ply"), {"vertex": {n: P[:, i].copy() for i, n in enumerate("xyz")}})
    with dask.config.set(scheduler="synchronous"):
        for p in kinds(tmp_path / "c.ply"):
            x = tframe.dask.read_ply(pathlib.Path(tmp_path / "ref.ply"), chunk_records=4)
            tframe.dask.to_ply(p, x)
            assert (tmp_path / "c.ply").read_bytes() == (tmp_path / "ref.ply").read_bytes()


@pytest.mark.parametrize("call", [
    lambda: tframe.read_ply(3), lambda: tframe.read_ply_header(None), lambda: tframe.read_ply_records(3.5, "v"),
    lambda: tframe.write_ply(["a"], {}), lambda: tframe.load_urdf(7), lambda: tframe.Trajectory.read_tum(1),
], ids=["read_ply", "read_ply_header", "read_ply_records", "write_ply", "load_urdf", "read_tum"])
def test_a_path_that_is_not_a_path_is_a_type_error_naming_the_argument(call):
    with pytest.raises(TypeError, match=r"^tframe\.[A-Za-z_.]+: path must be a str, bytes or os.PathLike, got "):
        call()


def test_a_file_name_that_is_not_utf8_works_as_os_fsdecode_gives_it(tmp_path):
    import os
    dask = pytest.importorskip("dask")
    import dask.array as da
    import tframe.dask
    name = os.path.join(str(tmp_path), os.fsdecode(b"caf\xe9.ply"))   # 'caf\udce9.ply'
    P = np.arange(12, dtype=np.float32).reshape(4, 3)
    tframe.write_ply(name, {"vertex": {n: P[:, i].copy() for i, n in enumerate("xyz")}})
    one = open(name, "rb").read()
    assert os.listdir(os.fsencode(str(tmp_path))) == [b"caf\xe9.ply"]
    with dask.config.set(scheduler="synchronous"):
        tframe.dask.to_ply(name, da.from_array(P, chunks=(3, 3)))
        np.testing.assert_array_equal(tframe.dask.read_ply(name).compute(), P)
    assert open(name, "rb").read() == one and os.listdir(os.fsencode(str(tmp_path))) == [b"caf\xe9.ply"]
