"""to_bytes/from_bytes and to_json/from_json for every type: the C++ archives
(tframe/serialize.hpp), bit for bit, and the sample archives C++ wrote load in Python."""
import pickle

import numpy as np
import pytest
import tframe
from conftest import DATA

ARCHIVES = DATA / "archives"
rng = np.random.default_rng(14)


def quats(m):
    q = rng.normal(size=(m, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def samples(dtype):
    """One value of every archivable type, in dtype."""
    s = "32" if dtype == np.float32 else ""
    T = lambda name: getattr(tframe, name + s)  # noqa: E731
    m = 5
    return [
        T("Frame")(pos=(1, -2, 3.5), quat_wxyz=(1, 2, 3, 4)),
        T("MovingFrame")(pos=(0.5, 1, -1), quat_wxyz=(0.5, -0.5, 0.5, 0.5), vel=(1, 2, 3),
                         ang_vel_local=(0.25, -3, 2), acc=(-1, 0.125, 4), ang_acc_local=(7, -0.5, 1)),
        T("MovingPoint")(pos=(1e-30, -0.0, 1e30), vel=(1, 2, 3), acc=(-4, 5, -6)),
        T("FrameBatch")(pos=rng.normal(size=(m, 3)).astype(dtype), quat_wxyz=quats(m).astype(dtype)),
        T("MovingFrameBatch")(pos=rng.normal(size=(m, 3)).astype(dtype), quat_wxyz=quats(m).astype(dtype),
                              vel=rng.normal(size=(m, 3)).astype(dtype),
                              ang_vel_local=rng.normal(size=(m, 3)).astype(dtype),
                              acc=rng.normal(size=(m, 3)).astype(dtype),
                              ang_acc_local=rng.normal(size=(m, 3)).astype(dtype)),
    ]


def state(x):
    """Every stored value of x, for bit-for-bit comparison."""
    if hasattr(x, "to_array"):
        return x.to_array()
    names = [n for n in ("pos", "quat_wxyz", "vel", "rot_dt", "acc", "rot_dtdt") if hasattr(x, n)]
    return np.concatenate([getattr(x, n) for n in names])


def same_bits(a, b):
    assert type(a) is type(b)
    sa, sb = state(a), state(b)
    assert sa.dtype == sb.dtype and sa.shape == sb.shape
    np.testing.assert_array_equal(sa.view(np.uint8), sb.view(np.uint8))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_every_type_round_trips_bit_for_bit(dtype):
    for x in samples(dtype):
        cls = type(x)
        same_bits(cls.from_bytes(x.to_bytes()), x)
        same_bits(cls.from_bytes(x.to_bytes(big_endian=True)), x)
        same_bits(cls.from_json(x.to_json()), x)
        same_bits(pickle.loads(pickle.dumps(x)), x)
        assert x.to_bytes() != x.to_bytes(big_endian=True)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_named_round_trips(dtype):
    for x in samples(dtype):
        n = tframe.Named(x, "tool") if isinstance(x, (tframe.MovingPoint, tframe.MovingPoint32)) \
            else tframe.Named(x, "tool", "flange")
        for back in (tframe.Named.from_bytes(n.to_bytes(), type(x)),
                     tframe.Named.from_bytes(n.to_bytes(big_endian=True), type(x)),
                     tframe.Named.from_json(n.to_json(), type(x)),
                     pickle.loads(pickle.dumps(n))):
            assert (back.child, back.parent) == (n.child, n.parent)
            same_bits(back.value, x)


# The values of tests/data/archives/samples.hpp, built the same way here.
def cpp_samples():
    f = tframe.Frame(pos=(1, -2, 3.5), quat_wxyz=(1, 2, 3, 4))
    md = tframe.MovingFrame(pos=(0.5, 1, -1), quat_wxyz=(0.5, -0.5, 0.5, 0.5), vel=(1, 2, 3),
                            ang_vel_local=(0.25, -3, 2), acc=(-1, 0.125, 4), ang_acc_local=(7, -0.5, 1))
    mf = tframe.MovingFrame32(pos=(2, 0, -1), quat_wxyz=(3, 0, -4, 0), vel=(0, 1, 0),
                              ang_vel_local=(1.5, 0, -2), acc=(0, 0, 9.75), ang_acc_local=(-3, 1, 0.5))
    mp = tframe.MovingPoint(pos=(1e-300, -0.0, 1e300), vel=(1, 2, 3), acc=(-4, 5, -6))
    frames = tframe.FrameBatch32(2)
    frames[0] = f.cast(np.float32)
    frames[1] = mf.frame
    moving = tframe.MovingFrameBatch(2)
    moving[0] = md
    moving[1] = mf.cast(np.float64) >> md
    return {"frame": f, "moving_frame_double": md, "moving_frame_float": mf, "moving_point": mp,
            "frames": frames, "moving_frames": moving}


@pytest.mark.parametrize("version", ["v1", "v2", "v3"])
def test_the_sample_archives_written_by_cpp_load(version):
    for name, value in cpp_samples().items():
        cls = type(value)
        # what save writes for it (a composed frame whose q drifted by 1e-8 is
        # normalized by the archive rule), as C++'s serialize_test compares
        x = cls.from_bytes(value.to_bytes())
        np.testing.assert_allclose(state(x), state(value), rtol=1e-7, atol=1e-7)
        for ext in ("le", "be"):
            same_bits(cls.from_bytes((ARCHIVES / f"{name}.{version}.{ext}").read_bytes()), x)
        same_bits(cls.from_json((ARCHIVES / f"{name}.{version}.json").read_text()), x)
    n = tframe.Named.from_bytes((ARCHIVES / f"named_frame.{version}.le").read_bytes(), tframe.Frame)
    assert (n.child, n.parent) == ("scanner", "tripod")
    same_bits(n.value, cpp_samples()["frame"])  # already unit: the archive keeps it as it is
    n = tframe.Named.from_json((ARCHIVES / f"named.{version}.json").read_text(), tframe.MovingFrame)
    assert (n.child, n.parent) == ("tool", "flange")
    same_bits(n.value, cpp_samples()["moving_frame_double"])


def test_python_writes_the_bytes_cpp_writes():
    for name, x in cpp_samples().items():
        assert x.to_bytes() == (ARCHIVES / f"{name}.v3.le").read_bytes(), name
        assert x.to_bytes(big_endian=True) == (ARCHIVES / f"{name}.v3.be").read_bytes(), name


def test_bad_archives_are_archive_errors():
    f = tframe.Frame(pos=(1, 2, 3))
    b = f.to_bytes()
    assert issubclass(tframe.ArchiveError, ValueError)
    with pytest.raises(tframe.ArchiveError):
        tframe.Frame.from_bytes(b[:-3])                       # truncated
    corrupt = bytearray(b)
    corrupt[12] ^= 0x10
    with pytest.raises(tframe.ArchiveError, match="checksum"):
        tframe.Frame.from_bytes(bytes(corrupt))
    with pytest.raises(tframe.ArchiveError, match="empty archive"):
        tframe.Frame.from_bytes(b"")
    with pytest.raises(tframe.ArchiveError, match="first byte"):
        tframe.Frame.from_bytes(b"\x07" + b[1:])
    with pytest.raises(tframe.ArchiveError, match="nesting deeper"):
        tframe.Frame.from_json("[" * 100_000)
    with pytest.raises(tframe.ArchiveError):
        tframe.Frame.from_json('{"tframe": {"tframe_version": 2}}')
    with pytest.raises(tframe.ArchiveError):
        tframe.Frame.from_json(f.to_json().replace("1.0", "1e-400", 1))
    # an archive of another type
    with pytest.raises(tframe.ArchiveError):
        tframe.FrameBatch.from_bytes(tframe.MovingPoint().to_bytes())
    with pytest.raises(TypeError, match="a Named value to archive must be"):
        tframe.Named(np.zeros(3), "a").to_bytes()
    with pytest.raises(TypeError, match="bytes"):
        tframe.Frame.from_bytes("not bytes")



def test_another_class_a_truncated_input_and_trailing_bytes_say_so():
    m = tframe.MovingFrame(pos=(1, 2, 3), vel=(0, 1, 0), ang_vel_local=(0, 0, 1))
    for to, load in (("to_bytes", "from_bytes"), ("to_json", "from_json")):
        with pytest.raises(tframe.ArchiveError,
                           match=r"^tframe: wrong class: the archive holds MovingFrame<double>, not Frame<double>$"):
            getattr(tframe.Frame, load)(getattr(m, to)())
        with pytest.raises(tframe.ArchiveError, match=r"holds MovingFrame<double>, not MovingFrame<float>"):
            getattr(tframe.MovingFrame32, load)(getattr(m, to)())
    # an old JSON archive (no class) of a moving frame is not a frame without its motion
    old = (ARCHIVES / "moving_frame_double.v2.json").read_text()
    with pytest.raises(tframe.ArchiveError, match=r"the Frame<double> archive has a field 'vel' after its values"):
        tframe.Frame.from_json(old)
    b = m.to_bytes()
    for n in (1, 5, len(b) // 2, len(b) - 1):
        with pytest.raises(tframe.ArchiveError,
                           match=r"^tframe: truncated archive: the input ends inside the MovingFrame<double> archive"):
            tframe.MovingFrame.from_bytes(b[:n])
    with pytest.raises(tframe.ArchiveError, match=r"^tframe: trailing bytes: 2 bytes after the end of the "
                                                  r"MovingFrame<double> archive"):
        tframe.MovingFrame.from_bytes(b + b"\0\0")
    corrupt = bytearray(b)
    corrupt[len(b) // 2] ^= 0x01
    with pytest.raises(tframe.ArchiveError, match=r"checksum mismatch .*: the archive is corrupted$"):
        tframe.MovingFrame.from_bytes(bytes(corrupt))
    # Named: its value's class too
    n = tframe.Named(m, "tool", "flange")
    with pytest.raises(tframe.ArchiveError, match=r"holds MovingFrame<double>, not Frame<double>"):
        tframe.Named.from_bytes(n.to_bytes(), tframe.Frame)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_computed_frames_pickle_bit_for_bit(dtype):
    """Values the library computes meet the invariants to a few ε, not exactly: pickling
    and to_array/from_array keep their bits (a constructor would renormalize them)."""
    chain = samples(dtype)[4]
    for _ in range(6):  # 64 compositions deep
        chain = chain >> chain[::-1]
    for x in (chain, chain[3], chain[2].frame, tframe.FrameBatch32(3) >> chain[:3] if dtype == np.float32
              else tframe.FrameBatch(3) >> chain[:3]):
        same_bits(pickle.loads(pickle.dumps(x)), x)
        if hasattr(x, "to_array"):
            same_bits(type(x).from_array(x.to_array()), x)
