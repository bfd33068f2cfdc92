"""tframe's error family (docs/errors.md): every class a tframe.Error and the built-in a
user would catch, raised where the C++ library raises it, 'tframe: <what>: <why>'."""
import pickle

import numpy as np
import pytest
import tframe

FAMILY = {
    "Error": (Exception,),
    "InputFileError": (tframe.Error, OSError),
    "FormatError": (tframe.Error, ValueError),
    "PlyError": (tframe.FormatError, ValueError),
    "PcdError": (tframe.PlyError, ValueError),
    "ArchiveError": (tframe.FormatError, ValueError),
    "FrameMismatch": (tframe.Error, ValueError),
    "FrameTreeError": (tframe.Error, ValueError),
    "RobotError": (tframe.FrameTreeError, ValueError),
    "FrameGraphError": (tframe.FrameTreeError, ValueError),
    "TrajectoryError": (tframe.Error, ValueError),
}


@pytest.mark.parametrize("name", sorted(FAMILY))
def test_each_class_is_a_tframe_error_and_a_builtin(name):
    cls = getattr(tframe, name)
    assert issubclass(cls, tframe.Error)
    for base in FAMILY[name]:
        assert issubclass(cls, base), (name, base)
    assert cls.__module__ == "tframe" and cls.__doc__
    e = pickle.loads(pickle.dumps(cls("tframe: x: y")))
    assert type(e) is cls and str(e) == "tframe: x: y"


def raised(fn):
    with pytest.raises(tframe.Error) as info:
        fn()
    assert str(info.value).startswith("tframe: "), str(info.value)
    assert not str(info.value).startswith("tframe: tframe"), str(info.value)
    return info.value


def test_each_is_raised_where_the_library_raises_it(tmp_path):
    missing = tmp_path / "missing.tum"
    e = raised(lambda: tframe.Trajectory.read_tum(str(missing)))
    assert type(e) is tframe.InputFileError and isinstance(e, OSError)
    assert str(e) == f"tframe: {missing}: cannot open the trajectory file"

    e = raised(lambda: tframe.Trajectory([0.0, 0.0], [tframe.Frame(), tframe.Frame()]))
    assert type(e) is tframe.TrajectoryError
    assert str(e) == "tframe: Trajectory: times are not increasing: time 1 = 0 follows 0"
    traj = tframe.Trajectory([0.0, 1.0], [tframe.Frame(), tframe.Frame()])
    e = raised(lambda: traj.eval(np.array([2.0])))
    assert type(e) is tframe.TrajectoryError and "outside the trajectory's time range [0, 1]" in str(e)
    e = raised(lambda: tframe.Trajectory.parse_tum("0 0 0 0 0 0 0 1\n0.5 0 0\n", "p.tum"))
    assert type(e) is tframe.TrajectoryError and str(e).startswith("tframe: p.tum:2: 3 values, expected 8")
    with pytest.raises(ValueError):
        tframe.Trajectory([0.0, 1.0], [tframe.Frame(), tframe.Frame()], interp="spline")

    bad = tmp_path / "bad.ply"
    bad.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty flot x\nend_header\n1\n")
    e = raised(lambda: tframe.read_ply(str(bad)))
    assert type(e) is tframe.PlyError and isinstance(e, tframe.FormatError)

    e = raised(lambda: tframe.Frame.from_json("{"))
    assert type(e) is tframe.ArchiveError

    e = raised(lambda: tframe.Named(tframe.Frame(), "a", "b") >> tframe.Named(tframe.Frame(), "c", "d"))
    assert type(e) is tframe.FrameMismatch

    e = raised(lambda: tframe.parse_urdf("<robot name='r'><link name='a'/><joint name='j' type='revolute'>"
                                         "<parent link='a'/><child link='nowhere'/></joint></robot>"))
    assert isinstance(e, tframe.RobotError) and isinstance(e, tframe.FrameTreeError)


def test_messages_quoting_bytes_that_are_not_utf8_are_shown_escaped(tmp_path):
    bad = tmp_path / "bad.ply"
    bad.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty flo\xe9t x\nend_header\n1\n")
    e = raised(lambda: tframe.read_ply(str(bad)))
    assert "flo\\xe9t" in str(e)
