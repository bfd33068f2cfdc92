"""Zero-copy views: no copies, in place, owners kept alive, refusals instead of copies."""
import gc

import numpy as np
import pytest
import tframe


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_view_shares_memory_and_transforms_in_place(dtype):
    a = np.arange(30, dtype=dtype).reshape(3, 10)
    expected = (a.T >> tframe.Frame(pos=(1, 2, 3), quat_wxyz=(0, 0, 0, 1))).T
    v = tframe.Points.view(a)
    assert len(v) == 10 and v.dtype == dtype
    assert np.shares_memory(v.x, a) and np.shares_memory(v.y, a) and np.shares_memory(v.z, a)
    assert v.array is a
    ident = id(v)
    v >>= tframe.Frame(pos=(1, 2, 3), quat_wxyz=(0, 0, 0, 1))
    assert id(v) == ident  # still the view, not a new array
    np.testing.assert_allclose(a, expected, rtol=1e-6)
    v <<= tframe.Frame(pos=(1, 2, 3), quat_wxyz=(0, 0, 0, 1))
    np.testing.assert_allclose(a, np.arange(30, dtype=dtype).reshape(3, 10), atol=1e-5)
    # out of place: a new (3, N) array of the same dtype, the view unchanged
    before = a.copy()
    out = v >> tframe.Frame(pos=(1, 0, 0))
    assert out.dtype == dtype and out.shape == (3, 10) and not np.shares_memory(out, a)
    np.testing.assert_array_equal(a, before)
    np.testing.assert_array_equal(out[0], a[0] + 1)


def test_view_keeps_its_owner_alive():
    v = tframe.Points.view(np.ones((3, 1000)))
    gc.collect()
    v >>= tframe.Frame(pos=(1, 1, 1))
    assert np.all(v.x == 2) and np.all(np.asarray(v) == 2)
    x = v.x
    del v
    gc.collect()
    assert np.all(x == 2)


def test_view_with_batches_and_moving_frames():
    n = 50
    a = np.random.default_rng(5).normal(size=(3, n))
    b = tframe.FrameBatch(pos=np.tile([1.0, 0, 0], (n, 1)))
    v = tframe.Points.view(a)
    before = a.copy()
    v >>= b
    np.testing.assert_allclose(a, before + [[1], [0], [0]])
    v >>= tframe.MovingFrame(pos=(0, 1, 0), vel=(5, 5, 5))
    np.testing.assert_allclose(a, before + [[1], [1], [0]])
    with pytest.raises(ValueError, match="batch sizes differ"):
        v >>= tframe.FrameBatch(n + 1)
    # a float32 view takes a float64 frame (the frame is cast, the points stay float32)
    a32 = before.astype(np.float32)
    v32 = tframe.Points.view(a32)
    v32 >>= tframe.Frame(pos=(1, 0, 0))
    assert a32.dtype == np.float32
    np.testing.assert_allclose(a32[0], before[0] + 1, rtol=1e-6)


def test_refusals_never_copy():
    ro = np.ones((3, 4))
    ro.flags.writeable = False
    v = tframe.Points.view(ro)  # reading is fine
    assert (v >> tframe.Frame(pos=(1, 0, 0)))[0].tolist() == [2, 2, 2, 2]
    with pytest.raises(ValueError, match="read-only"):
        v >>= tframe.Frame()
    with pytest.raises(ValueError, match="C-contiguous"):
        tframe.Points.view(np.ones((4, 3)).T)
    with pytest.raises(ValueError, match=r"shape \(3, N\), got shape \(4, 3\)"):
        tframe.Points.view(np.ones((4, 3)))
    with pytest.raises(ValueError, match=r"got shape \(3,\)"):
        tframe.Points.view(np.ones(3))
    with pytest.raises(TypeError, match="float32 or float64, got int64"):
        tframe.Points.view(np.ones((3, 4), dtype=np.int64))
    with pytest.raises(TypeError, match="numpy array"):
        tframe.Points.view([[1, 2], [3, 4], [5, 6]])
    with pytest.raises(ValueError, match="aligned"):
        raw = np.zeros(3 * 4 * 8 + 1, dtype=np.uint8)[1:].view(np.float64).reshape(3, 4)
        tframe.Points.view(raw)
    with pytest.raises(TypeError):
        v = tframe.Points.view(np.ones((3, 4)))
        v >>= "not a frame"
