"""PCD files as numpy arrays: every field in its own dtype, COUNT > 1 as (N, COUNT),
padding kept, organized clouds with their NaN points, round trips in every DATA kind."""
import pathlib

import numpy as np
import pytest
import tframe

PCD = pathlib.Path(__file__).resolve().parents[2] / "tests" / "data" / "pcd"
BUNNY = pathlib.Path(__file__).resolve().parents[2] / "examples" / "data" / "bunny.ply"
DATA = ["ascii", "binary", "binary_compressed"]


def fields_of_every_type(n, rng):
    f = {name: (rng.normal(size=n) * 100).astype(name) for name in
         ("int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64", "int64", "uint64")}
    f["uint64"][0] = np.iinfo(np.uint64).max         # (no double holds these: kept exactly)
    f["int64"][0] = np.iinfo(np.int64).min + 1
    f["x"] = rng.normal(size=n).astype(np.float32)
    f["x"][1] = np.nan                              # a point without a return
    f["desc"] = rng.integers(-500, 500, size=(n, 5)).astype(np.int16)   # COUNT 5
    f["_0"] = rng.integers(0, 256, size=(n, 3)).astype(np.uint8)        # padding, 3 bytes
    return f


@pytest.mark.parametrize("data", DATA)
def test_round_trip_every_type(tmp_path, data):
    f = fields_of_every_type(12, np.random.default_rng(3))
    path = tmp_path / "all.pcd"
    tframe.write_pcd(path, f, height=3, data=data, viewpoint=(1, 2, 3, 0, 1, 0, 0), comments=["made by a test"])
    text = path.read_bytes()
    assert text.startswith(b"# made by a test\nVERSION 0.7\n")
    assert b"FIELDS int8 uint8 int16 uint16 int32 uint32 float32 float64 int64 uint64 x desc _\n" in text
    assert b"TYPE I U I U I U F F I U F I U\n" in text and b"SIZE 1 1 2 2 4 4 4 8 8 8 4 2 1\n" in text
    assert b"COUNT 1 1 1 1 1 1 1 1 1 1 1 5 3\n" in text and b"WIDTH 4\nHEIGHT 3\n" in text
    d = tframe.read_pcd(path)
    assert (d["width"], d["height"], d["data"]) == (4, 3, data)
    assert d["viewpoint"] == (1, 2, 3, 0, 1, 0, 0) and d["comments"] == ["# made by a test"]
    assert list(d["fields"]) == list(f)
    for name, a in f.items():
        b = d["fields"][name]
        assert b.dtype == a.dtype and b.shape == a.shape, name
        assert a.tobytes() == b.tobytes(), name      # bit for bit: NaN, padding bytes included


def test_read_then_write_is_the_same_file(tmp_path):
    # the comments as read (the magic line included) and the defaults give back the bytes
    f = {"x": np.arange(6, dtype=np.float32), "y": np.ones(6, np.float32), "z": np.zeros(6, np.float64)}
    a, b = tmp_path / "a.pcd", tmp_path / "b.pcd"
    tframe.write_pcd(a, f)
    d = tframe.read_pcd(a)
    assert d["comments"] == ["# .PCD v0.7 - Point Cloud Data file format"]
    tframe.write_pcd(b, d["fields"], width=d["width"], height=d["height"], viewpoint=d["viewpoint"],
                     data=d["data"], comments=d["comments"])
    assert a.read_bytes() == b.read_bytes()


def test_arrays_own_the_values_read_without_a_copy(tmp_path):
    path = tmp_path / "c.pcd"
    tframe.write_pcd(path, {"x": np.zeros(4, np.float32), "d": np.zeros((4, 2), np.uint16)})
    d = tframe.read_pcd(path)
    x, desc = d["fields"]["x"], d["fields"]["d"]
    assert not x.flags.owndata and x.base is not None      # the reader's memory, held by a capsule
    assert desc.shape == (4, 2) and desc.flags.c_contiguous and not desc.flags.owndata
    x[0] = 1                                                # writeable, as read_ply's arrays


@pytest.mark.parametrize("kind", ["ascii", "binary", "compressed"])
def test_pcl_written_organized_cloud(kind):
    d = tframe.read_pcd(PCD / f"organized_{kind}.pcd")
    assert (d["width"], d["height"]) == (4, 3)
    f = d["fields"]
    x = f["x"].reshape(d["height"], d["width"])
    assert x.dtype == np.float32 and np.isnan(x[0, 2]) and x[1, 0] == 0
    assert np.isnan(f["x"][[2, 5, 8, 11]]).all() and np.isfinite(f["x"][[0, 1, 3]]).all()
    assert f["desc"].dtype == np.int16 and f["desc"].shape == (12, 3)
    np.testing.assert_array_equal(f["desc"][6], [-32768, 32767, 0])
    assert f["label"].dtype == np.uint8 and f["label"][6] == 255
    assert ("_0" in f) == (kind == "binary")   # PCL keeps the padding in binary only (tests/data/pcd/README.md)
    np.testing.assert_allclose(d["viewpoint"], (0.5, -1, 2, 0.70710678, 0, 0, 0.70710678), rtol=1e-6)


def test_pcl_written_64_bit_fields():
    for kind in ("binary", "compressed", "ascii"):
        f = tframe.read_pcd(PCD / f"int64_{kind}.pcd")["fields"]
        assert f["stamp"].dtype == np.uint64 and f["stamp"][0] == 1700000000123456768
        assert f["id"].dtype == np.int64 and f["id"].shape == (3, 2) and f["id"][0, 0] == np.iinfo(np.int64).min


def test_ply_has_no_64_bit_integers(tmp_path):
    with pytest.raises(TypeError, match="int64, which PLY has no type for"):
        tframe.write_ply(tmp_path / "o.ply", {"vertex": {"t": np.zeros(3, np.int64)}})


def test_pcl_ascii_rgb_is_its_bits():
    a = tframe.read_pcd(PCD / "xyzrgb_ascii.pcd")["fields"]
    b = tframe.read_pcd(PCD / "xyzrgb_binary.pcd")["fields"]
    assert a["rgb"].dtype == np.uint32 and b["rgb"].dtype == np.float32   # as PCL wrote them
    assert a["rgb"].tobytes() == b["rgb"].tobytes()


def test_errors(tmp_path):
    assert issubclass(tframe.PcdError, tframe.PlyError) and issubclass(tframe.PcdError, tframe.FormatError)
    assert issubclass(tframe.PcdError, ValueError) and issubclass(tframe.PcdError, tframe.Error)
    bad = tmp_path / "bad.pcd"
    bad.write_bytes(b"VERSION 0.7\nFIELDS x\nSIZE 4\nTYPE F\nWIDTH 2\nPOINTS 2\nDATA ascii\n1\n")
    with pytest.raises(tframe.PcdError, match="bad.pcd"):
        tframe.read_pcd(bad)
    with pytest.raises(tframe.PcdError):
        tframe.read_pcd(BUNNY)                     # a PLY file: read_pcd reads PCD only
    with pytest.raises(tframe.PcdError, match="missing.pcd: cannot open"):
        tframe.read_pcd(tmp_path / "missing.pcd")
    out = tmp_path / "o.pcd"
    with pytest.raises(TypeError, match="field x has dtype complex64, which PCD has no type for"):
        tframe.write_pcd(out, {"x": np.zeros(3, np.complex64)})
    with pytest.raises(TypeError, match="field x must be a numpy array"):
        tframe.write_pcd(out, {"x": [1.0, 2.0]})
    with pytest.raises(ValueError, match=r"field y has 4 points, the fields before it 3"):
        tframe.write_pcd(out, {"x": np.zeros(3, np.float32), "y": np.zeros(4, np.float32)})
    with pytest.raises(ValueError, match=r"shape \(N,\) or \(N, COUNT\), got shape \(1, 2, 3\)"):
        tframe.write_pcd(out, {"x": np.zeros((1, 2, 3), np.float32)})
    with pytest.raises(tframe.PcdError, match="WIDTH 2 x HEIGHT 2 is not the 3 points"):
        tframe.write_pcd(out, {"x": np.zeros(3, np.float32)}, width=2, height=2)
    with pytest.raises(tframe.PcdError, match="'lzf' is not a PCD encoding"):
        tframe.write_pcd(out, {"x": np.zeros(3, np.float32)}, data="lzf")
    with pytest.raises(tframe.PcdError, match="appears twice"):
        tframe.write_pcd(out, {"x": np.zeros(3, np.float32), b"x": np.zeros(3, np.float32)})
    with pytest.raises(TypeError):
        tframe.write_pcd(out, {"x": np.zeros(3, np.float32)}, 3)   # width is keyword-only
    assert not out.exists()                                         # nothing was written


def test_signatures_are_python_typed():
    assert tframe.read_pcd.__doc__.startswith("read_pcd(path: str | bytes | os.PathLike) -> dict\n")
    assert tframe.write_pcd.__doc__.startswith("write_pcd(path: str | bytes | os.PathLike, fields: dict[str, numpy")


def test_a_field_named_as_padding_comes_is_an_error_not_a_lost_field(tmp_path):
    # read_pcd gives the n-th padding field '_' as '_n': a real field '_0' beside one
    # would take its key (one of the two silently lost); it is refused, naming it.
    (tmp_path / "clash.pcd").write_text(
        "VERSION 0.7\nFIELDS x _0 _\nSIZE 4 4 1\nTYPE F F U\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
        "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n")
    with pytest.raises(tframe.PcdError, match="'_0'"):
        tframe.read_pcd(tmp_path / "clash.pcd")


@pytest.mark.parametrize("size,dtype", [(4, np.uint32), (8, np.uint64)])
def test_minus_zero_is_zero_in_an_unsigned_ascii_field_of_every_size(tmp_path, size, dtype):
    (tmp_path / "z.pcd").write_text(
        f"VERSION 0.7\nFIELDS x t\nSIZE 4 {size}\nTYPE F U\nCOUNT 1 1\nWIDTH 2\nHEIGHT 1\n"
        "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 -0\n2 7\n")
    t = tframe.read_pcd(tmp_path / "z.pcd")["fields"]["t"]
    assert t.dtype == dtype and t.tolist() == [0, 7]
