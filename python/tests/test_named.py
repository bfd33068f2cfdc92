"""tframe.Named: the C++ rules and messages of checked frames."""
import pickle

import numpy as np
import pytest
import tframe


def test_chain_and_mismatch():
    f21 = tframe.Named(tframe.Frame(pos=(1, 0, 0)), "tool", "flange")
    f10 = tframe.Named(tframe.Frame(pos=(0, 1, 0), quat_wxyz=(0, 0, 0, 1)), "flange", "world")
    f20 = f21 >> f10
    assert (f20.child, f20.parent) == ("tool", "world")
    np.testing.assert_array_equal(f20.value.pos, (f21.value >> f10.value).pos)
    inv = ~f20
    assert (inv.child, inv.parent) == ("world", "tool")
    with pytest.raises(tframe.FrameMismatch, match=r"cannot compose χ_\{flange,\(world\)\} >> χ_\{tool,\(flange\)\}: "
                                                   r"'world' is not 'tool'"):
        f10 >> f21
    assert issubclass(tframe.FrameMismatch, ValueError)
    # << needs a common parent
    a = tframe.Named(tframe.MovingFrame(pos=(1, 2, 3)), "a", "c")
    b = tframe.Named(tframe.MovingFrame(pos=(0, 2, 3)), "b", "c")
    d = a << b
    assert (d.child, d.parent) == ("a", "b")
    with pytest.raises(tframe.FrameMismatch, match="the parents"):
        a << f10


def test_points_and_batches():
    P = tframe.Named(np.zeros((4, 3), np.float32), "tool")
    f = tframe.Named(tframe.Frame(pos=(1, 0, 0)), "tool", "world")
    Q = P >> f
    assert Q.frame == "world" and Q.value.dtype == np.float32
    assert (Q << f).frame == "tool"
    with pytest.raises(tframe.FrameMismatch, match="the point is in 'world'"):
        Q >> f
    B = tframe.Named(tframe.FrameBatch(4), "tool", "world")
    assert ((P >> B).value.shape == (4, 3))
    with pytest.raises(TypeError):
        tframe.Named(tframe.Frame(), "a")
    with pytest.raises(TypeError):
        tframe.Named(np.zeros(3), "a", "b")


def test_policy_and_pickle():
    f = tframe.Named(tframe.Frame(), "a", "b")
    g = tframe.Named(tframe.Frame(), "c", "d")
    try:
        tframe.set_mismatch_policy("warn")
        h = f >> g  # warns on stderr, goes on as if they matched
        assert (h.child, h.parent) == ("a", "d")
    finally:
        tframe.set_mismatch_policy("throw")
    with pytest.raises(ValueError):
        tframe.set_mismatch_policy("never")
    back = pickle.loads(pickle.dumps(f))
    assert (back.child, back.parent) == ("a", "b") and isinstance(back.value, tframe.Frame)
    assert "tframe.Named(tframe.Frame(" in repr(f)
