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


MIB = 1 << 20


def xyz(n=2, dtype=np.float32):
    return {"x": np.arange(n, dtype=dtype), "y": np.ones(n, dtype), "z": np.zeros(n, dtype)}


def test_write_ply_refuses_what_read_ply_would_refuse_naming_the_argument(tmp_path):
    """One definition of a valid header (C++ tframe::ply::check_header): what write_ply
    writes, read_ply reads back; what it would not, is a PlyError naming the argument,
    before the file exists."""
    out = tmp_path / "o.ply"
    refused = [
        (dict(comments=["a\0b"]), r"tframe: write_ply: comments\[0\] 'a\\x00b' holds a NUL byte"),
        (dict(comments=["ok", "two\nlines"]), r"comments\[1\] 'two\\x0alines' holds a line break \(LF\)"),
        (dict(comments=["a\rb"]), r"comments\[0\] 'a\\x0db' holds a carriage return \(CR\)"),
        (dict(comments=["x" * (2 * MIB)]),
         r"comments\[0\] 'xxx.*\.\.\.' is 2097160 bytes long, more than a whole PLY header may hold \(1048576 bytes\)"),
        (dict(comments=["x" * (MIB - 100)]),
         r"tframe: write_ply: the header written as binary_little_endian would be 1048\d\d\d bytes, more than the "
         r"1048576 bytes \(1 MiB\) a PLY header may hold \(its comments take 1048485 of them\)"),
    ]
    for kwargs, message in refused:
        with pytest.raises(tframe.PlyError, match=message):
            tframe.write_ply(out, {"vertex": xyz()}, **kwargs)
        assert list(tmp_path.iterdir()) == [], kwargs   # no file, no temporary
    names = [
        ({"ve\x01rtex": xyz()}, r"tframe: write_ply: the element name 've\\x01rtex' holds the control byte \\x01"),
        ({"vertex": {"x\x7f": np.zeros(2, np.float32)}},
         r"tframe: write_ply: element 'vertex': the property name 'x\\x7f' holds the control byte \\x7f"),
        ({"vertex": {"x y": np.zeros(2, np.float32)}}, r"the property name 'x y' is not one word \(it holds a space\)"),
        ({"": xyz()}, r"the element name '' is empty"),
        ({"vertex": {"x": np.zeros(2, np.float32), b"x": np.zeros(2, np.float32)}},
         r"element 'vertex': the property name 'x' appears twice"),
    ]
    for elements, message in names:
        with pytest.raises(tframe.PlyError, match=message):
            tframe.write_ply(out, elements)
        assert list(tmp_path.iterdir()) == []
    assert issubclass(tframe.PlyError, ValueError)


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian", "binary_big_endian"])
def test_a_header_of_exactly_1_mib_is_written_and_read_one_byte_more_is_refused(tmp_path, fmt):
    out = tmp_path / "o.ply"
    tframe.write_ply(out, {"vertex": xyz()}, format=fmt, comments=["c"])
    base = out.read_bytes().index(b"end_header\n") + 11   # the header with a comment of one byte
    tframe.write_ply(out, {"vertex": xyz()}, format=fmt, comments=["c" * (1 + MIB - base)])
    assert out.read_bytes().index(b"end_header\n") + 11 == MIB
    np.testing.assert_array_equal(tframe.read_ply(out)["vertex"]["x"], [0, 1])
    out.unlink()
    with pytest.raises(tframe.PlyError, match=f"the header written as {fmt} would be 1048577 bytes"):
        tframe.write_ply(out, {"vertex": xyz()}, format=fmt, comments=["c" * (2 + MIB - base)])
    assert list(tmp_path.iterdir()) == []


def test_read_ply_refuses_a_name_with_a_control_byte_naming_the_line(tmp_path):
    bad = tmp_path / "bad.ply"
    bad.write_bytes(b"ply\nformat ascii 1.0\nelement ve\x01rtex 1\nproperty float x\nend_header\n1\n")
    with pytest.raises(tframe.PlyError, match=r"bad.ply: line 3: the element name 've\\x01rtex' holds the control byte"):
        tframe.read_ply(bad)


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian", "binary_big_endian"])
def test_arrays_in_either_byte_order_are_written_as_their_values(tmp_path, fmt):
    """A big-endian array ('>f4', as np.fromfile or another reader gives it) holds float32
    values like any other: write_ply writes those values in the file's byte order."""
    rng = np.random.default_rng(23)
    props = {}
    for name in ("int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"):
        values = (rng.normal(size=7) * 100).astype(name)
        for order in "<>":
            props[f"{name}{order}"] = values.astype(np.dtype(name).newbyteorder(order))
    strided = np.arange(14, dtype=">f8")[::2]                       # a stride, swapped too
    props["strided"] = strided
    items = np.array([1, 2, 3, 70000], ">u4")
    props["list"] = (items, np.array([0, 1, 1, 4, 4, 4, 4, 4], ">i8"), np.dtype(">u2"))
    out = tmp_path / "o.ply"
    tframe.write_ply(out, {"vertex": props}, format=fmt)
    back = tframe.read_ply(out)["vertex"]
    for key, a in props.items():
        if key == "list":
            got_items, got_offsets, count = back[key]
            np.testing.assert_array_equal(got_items, items)
            np.testing.assert_array_equal(got_offsets, [0, 1, 1, 4, 4, 4, 4, 4])
            assert got_items.dtype == np.uint32 and count == np.uint16
        else:
            np.testing.assert_array_equal(back[key], a)
            assert back[key].dtype == a.dtype.newbyteorder("=")
    # the file is the one written from the same values in native order, byte for byte
    native = {k: (v if isinstance(v, tuple) else v.astype(v.dtype.newbyteorder("="))) for k, v in props.items()}
    native["list"] = (items.astype(np.uint32), np.array([0, 1, 1, 4, 4, 4, 4, 4]), np.uint16)
    tframe.write_ply(tmp_path / "n.ply", {"vertex": native}, format=fmt)
    assert (tmp_path / "n.ply").read_bytes() == out.read_bytes()
    with pytest.raises(TypeError, match="has dtype int64, which PLY has no type for"):
        tframe.write_ply(out, {"vertex": {"x": np.zeros(3, ">i8")}})
