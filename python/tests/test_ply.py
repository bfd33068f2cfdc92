"""PLY files as numpy arrays: every element and property, in its own type, round trips."""
import pathlib

import numpy as np
import pytest
import tframe

BUNNY = pathlib.Path(__file__).resolve().parents[2] / "examples" / "data" / "bunny.ply"


def test_read_bunny_and_transform():
    d = tframe.read_ply(str(BUNNY))
    v = d["vertex"]
    assert list(d) == ["vertex", "face"] and list(v) == ["x", "y", "z"]
    assert v["x"].dtype == np.float32 and v["x"].shape == (1839,)
    items, offsets, count_dtype = d["face"]["vertex_indices"]
    assert items.dtype == np.int32 and offsets.shape == (3675,) and count_dtype == np.uint8
    assert offsets[0] == 0 and offsets[-1] == items.size
    P = np.stack([v["x"], v["y"], v["z"]])  # (3, N) float32
    view = tframe.Points.view(P)
    view >>= tframe.Frame(pos=(1, 0, 0))
    np.testing.assert_allclose(P[0], v["x"] + 1, rtol=1e-6)


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian", "binary_big_endian"])
def test_round_trip_every_type(tmp_path, fmt):
    rng = np.random.default_rng(7)
    n = 17
    props = {name: (rng.normal(size=n) * 100).astype(name) for name in
             ("int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64")}
    lengths = rng.integers(0, 5, size=n)
    offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.uint64)
    props["faces"] = (rng.integers(0, 100, size=int(offsets[-1])).astype(np.uint32), offsets, np.uint16)
    path = tmp_path / "all.ply"
    tframe.write_ply(str(path), {"vertex": props, "empty": {}}, format=fmt, comments=["made by a test"])
    assert b"comment made by a test" in path.read_bytes()[:400]
    back = tframe.read_ply(str(path))
    for name, a in props.items():
        if isinstance(a, tuple):
            items, offs, count = back["vertex"][name]
            np.testing.assert_array_equal(items, a[0])
            np.testing.assert_array_equal(offs, a[1])
            assert items.dtype == a[0].dtype and count == np.uint16
        else:
            assert back["vertex"][name].dtype == a.dtype
            np.testing.assert_array_equal(back["vertex"][name], a)


def test_errors(tmp_path):
    bad = tmp_path / "bad.ply"
    bad.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n")
    with pytest.raises(tframe.PlyError, match="bad.ply"):
        tframe.read_ply(str(bad))
    assert issubclass(tframe.PlyError, ValueError)
    with pytest.raises(tframe.PlyError, match="cannot open"):
        tframe.read_ply(str(tmp_path / "missing.ply"))
    with pytest.raises(TypeError, match="int64, which PLY has no type for"):
        tframe.write_ply(str(tmp_path / "o.ply"), {"v": {"x": np.zeros(3, np.int64)}})
    with pytest.raises(ValueError, match="has 4 records, v's other properties 3"):
        tframe.write_ply(str(tmp_path / "o.ply"), {"v": {"x": np.zeros(3, np.float32), "y": np.zeros(4, np.float32)}})
    with pytest.raises(ValueError, match="format must be"):
        tframe.write_ply(str(tmp_path / "o.ply"), {}, format="binary")
    assert not (tmp_path / "o.ply").exists()


def test_a_list_property_needs_integer_offsets_and_an_integer_count_type(tmp_path):
    out = tmp_path / "o.ply"
    items = np.arange(5, dtype=np.int32)
    with pytest.raises(TypeError, match=r"tframe.write_ply: face.vi offsets must be integers, got float64"):
        tframe.write_ply(str(out), {"face": {"vi": (items, np.array([0.0, 2.5, 5.0]))}})   # never truncated to 2
    with pytest.raises(TypeError, match=r"tframe.write_ply: face.vi count_dtype must be an integer type "
                                        r"\(int8 to uint32\), got float32"):
        tframe.write_ply(str(out), {"face": {"vi": (items, np.array([0, 2, 5]), np.float32)}})   # unreadable
    assert not out.exists()
    # integer offsets of any integer dtype, and every integer count type, write what read_ply reads back
    for offsets in (np.array([0, 2, 5]), np.array([0, 2, 5], np.uint32), np.array([0, 2, 5], np.int8)):
        for count in ("int8", "uint8", "int16", "uint16", "int32", "uint32"):
            tframe.write_ply(str(out), {"face": {"vi": (items, offsets, count)}})
            back_items, back_offsets, back_count = tframe.read_ply(str(out))["face"]["vi"]
            np.testing.assert_array_equal(back_items, items)
            np.testing.assert_array_equal(back_offsets, [0, 2, 5])
            assert back_count == np.dtype(count)


def latin1_ply(path, fmt="ascii"):
    """A header that is not UTF-8, as old scanners write it: Latin-1 in a comment
    ('café') and in a property name ('°t', a degree sign)."""
    head = (b"ply\nformat " + fmt.encode() + b" 1.0\ncomment caf\xe9\nelement vertex 2\nproperty float x\n"
            b"property float y\nproperty float z\nproperty float \xb0t\nend_header\n")
    body = b"1 2 3 20\n4 5 6 21\n" if fmt == "ascii" else np.array([1, 2, 3, 20, 4, 5, 6, 21], "<f4").tobytes()
    path.write_bytes(head + body)
    return str(path)


DEGREES = b"\xb0t".decode("utf-8", "surrogateescape")   # '\udcb0t'


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian"])
def test_a_header_that_is_not_utf8_reads_with_its_bytes_surrogate_escaped(tmp_path, fmt):
    path = latin1_ply(tmp_path / "nu.ply", fmt)
    h = tframe.read_ply_header(path)
    assert h["comments"] == ["comment caf\udce9"]      # 'surrogateescape': the byte 0xe9 as U+DCE9
    assert h["comments"][0].encode("utf-8", "surrogateescape") == b"comment caf\xe9"
    assert [p[0] for p in h["elements"][0]["properties"]] == ["x", "y", "z", DEGREES]
    d = tframe.read_ply(path)
    np.testing.assert_array_equal(d["vertex"][DEGREES], [20, 21])   # a name is a dict key
    np.testing.assert_array_equal(d["vertex"]["y"], [2, 5])
    # write_ply writes the names and comments back as the bytes they were
    out = tmp_path / "back.ply"
    tframe.write_ply(str(out), d, format=fmt, comments=h["comments"])
    assert tframe.read_ply_header(str(out)) == h
    assert b"comment caf\xe9\n" in out.read_bytes() and b"property float \xb0t\n" in out.read_bytes()
    if fmt != "ascii":
        assert out.read_bytes() == (tmp_path / "nu.ply").read_bytes()
        np.testing.assert_array_equal(tframe.read_ply_records(path, "vertex", 1)[DEGREES], [21])


def test_an_error_in_a_header_that_is_not_utf8_names_the_file_and_line(tmp_path):
    bad = tmp_path / "bad.ply"
    bad.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty flo\xe9t x\nend_header\n1\n")
    with pytest.raises(tframe.PlyError, match=r"bad.ply: line 4: unknown property type 'flo\\xe9t'"):
        tframe.read_ply(str(bad))
