"""Against plain numpy (R p + t) in both dtypes; shapes, dtypes, out=, broadcasting."""
import numpy as np
import pytest
import tframe


def random_frames(rng, m):
    q = rng.normal(size=(m, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return rng.uniform(-2, 2, size=(m, 3)), q


def rotmat(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


TOL = {np.float64: 1e-12, np.float32: 1e-5}


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("cls", [tframe.Frame, tframe.Frame32])
def test_apply_matches_numpy(dtype, cls):
    rng = np.random.default_rng(1)
    pos, q = random_frames(rng, 1)
    f = cls(pos=pos[0], quat_wxyz=q[0])
    P = rng.uniform(-5, 5, size=(1000, 3)).astype(dtype)
    R = rotmat(q[0])
    expected = P.astype(np.float64) @ R.T + pos[0]
    tol = 1e-5 if (dtype == np.float32 or cls is tframe.Frame32) else 1e-12
    for out in (f.apply(P), P >> f):
        assert out.dtype == dtype and out.shape == P.shape
        np.testing.assert_allclose(out, expected, atol=tol * 10, rtol=tol)
    back = f.apply_inverse(f.apply(P))
    assert back.dtype == dtype
    np.testing.assert_allclose(back, P, atol=tol * 10)
    np.testing.assert_allclose((P >> f) << f, P, atol=tol * 10)
    one = f.apply(P[0])
    assert one.shape == (3,) and one.dtype == dtype
    np.testing.assert_array_equal(one, f.apply(P)[0])
    assert np.allclose(f.rotmat, R, atol=1e-6)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_strided_input_is_read_in_place_and_out(dtype):
    rng = np.random.default_rng(2)
    f = tframe.Frame(pos=(1, 2, 3), quat_wxyz=(0.5, 0.5, 0.5, 0.5))
    big = rng.normal(size=(200, 6)).astype(dtype)
    P = big[::2, 1:4]  # neither contiguous nor aligned to rows
    expected = f.apply(np.ascontiguousarray(P))
    np.testing.assert_array_equal(f.apply(P), expected)
    out = np.empty_like(expected)
    r = f.apply(P, out=out)
    assert r is out
    np.testing.assert_array_equal(out, expected)
    Q = np.ascontiguousarray(P)
    f.apply(Q, out=Q)  # in place, element for element
    np.testing.assert_array_equal(Q, expected)


def test_lists_are_float64():
    f = tframe.Frame(pos=(1, 0, 0))
    out = f.apply([[0, 0, 0], [1, 1, 1]])
    assert out.dtype == np.float64
    np.testing.assert_array_equal(out, [[1, 0, 0], [2, 1, 1]])
    np.testing.assert_array_equal([1.0, 2.0, 3.0] >> f, [2, 2, 3])


def test_moving_frame_moves_positions_by_its_pose():
    m = tframe.MovingFrame(pos=(1, 2, 3), quat_wxyz=(0, 0, 0, 1), vel=(1, 1, 1), ang_vel_local=(0, 0, 3))
    P = np.eye(3)
    np.testing.assert_array_equal(P >> m, P >> m.frame)
    assert isinstance(m >> m.frame, tframe.MovingFrame)
    assert isinstance(m.frame >> m, tframe.MovingFrame)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_batches_elementwise_and_broadcast(dtype):
    rng = np.random.default_rng(3)
    m = 300
    B = tframe.FrameBatch if dtype == np.float64 else tframe.FrameBatch32
    MB = tframe.MovingFrameBatch if dtype == np.float64 else tframe.MovingFrameBatch32
    F = tframe.Frame if dtype == np.float64 else tframe.Frame32
    pa, qa = random_frames(rng, m)
    pb, qb = random_frames(rng, m)
    a = B(pos=pa.astype(dtype), quat_wxyz=qa.astype(dtype))
    b = B(pos=pb.astype(dtype), quat_wxyz=qb.astype(dtype))
    assert len(a) == m and a.pos.shape == (m, 3) and a.quat_wxyz.shape == (m, 4)
    assert a.pos.dtype == dtype
    c = a >> b
    assert isinstance(c, B)
    for i in (0, 17, m - 1):
        e = a[i] >> b[i]
        np.testing.assert_allclose(c[i].pos, e.pos, atol=TOL[dtype] * 10)
        np.testing.assert_allclose(c[i].quat_wxyz, e.quat_wxyz, atol=TOL[dtype] * 10)
    f = b[5]
    for x, y in ((a >> f, [a[i] >> f for i in range(m)]), (f >> a, [f >> a[i] for i in range(m)]),
                 (a << f, [a[i] << f for i in range(m)]), (~a, [~a[i] for i in range(m)])):
        np.testing.assert_allclose(x.pos, np.array([e.pos for e in y]), atol=TOL[dtype] * 10)
    assert a[-1].pos.tolist() == a[m - 1].pos.tolist()
    with pytest.raises(IndexError):
        a[m]
    # a moving side makes the result moving
    mb = MB(pos=pa.astype(dtype), ang_vel_local=np.ones((m, 3), dtype))
    assert isinstance(a >> mb, MB) and isinstance(mb >> a, MB) and isinstance(mb >> f, MB)
    assert isinstance(a >> tframe.MovingFrame(), MB) if dtype == np.float64 else True
    # points through a batch: row i through frame i; one point broadcast
    P = rng.normal(size=(m, 3)).astype(dtype)
    out = a.apply(P)
    assert out.dtype == dtype and out.shape == (m, 3)
    np.testing.assert_allclose(out[7], a[7].apply(P[7]), atol=TOL[dtype] * 10)
    one = P[0] >> a
    assert one.shape == (m, 3)
    np.testing.assert_allclose(one[9], a[9].apply(P[0]), atol=TOL[dtype] * 10)
    assert F is not None


def test_batch_from_frames_and_setitem():
    fs = [tframe.Frame(pos=(i, 0, 0)) for i in range(4)]
    b = tframe.FrameBatch.from_frames(fs)
    assert b.pos[:, 0].tolist() == [0, 1, 2, 3]
    b[1] = tframe.Frame(pos=(9, 9, 9))
    assert b[1].pos.tolist() == [9, 9, 9]
    assert [f.pos[0] for f in b] == [0, 9, 2, 3]
    assert len(tframe.MovingFrameBatch(5)) == 5


def test_threads_give_identical_results():
    rng = np.random.default_rng(4)
    P = rng.normal(size=(300000, 3)).astype(np.float32)
    f = tframe.Frame(pos=(1, 2, 3), quat_wxyz=(0.1, 0.2, 0.3, 0.4))
    a = np.ascontiguousarray(P.T)
    try:
        tframe.set_num_threads(1)
        assert tframe.get_num_threads() == 1
        one = f.apply(P)
        v1 = a.copy()
        v = tframe.Points.view(v1)
        v >>= f
        tframe.set_num_threads(2)
        two = f.apply(P)
        v2 = a.copy()
        v = tframe.Points.view(v2)
        v >>= f
    finally:
        tframe.set_num_threads(None)
    np.testing.assert_array_equal(one, two)
    np.testing.assert_array_equal(v1, v2)
    np.testing.assert_allclose(v1.T, one, atol=1e-5)
    with pytest.raises(ValueError, match="n must be from 1 to 1024, got 0"):
        tframe.set_num_threads(0)
    with pytest.raises(ValueError, match="n must be from 1 to 1024, got 1000000"):
        tframe.set_num_threads(10**6)
    with pytest.raises(ValueError, match="got 1000000000000000000000000000000"):
        tframe.set_num_threads(10**30)
    for bad, name in (("2", "str"), (2.5, "float"), (True, "bool")):
        with pytest.raises(TypeError, match=f"n must be an int or None, got {name}"):
            tframe.set_num_threads(bad)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_a_points_result_does_not_depend_on_layout_or_position(dtype):
    """One kernel for every layout (packed, strided, single point) and every offset: the
    property the Dask results rest on (a chunk is a slice at any offset)."""
    rng = np.random.default_rng(12)
    P = rng.normal(size=(5_003, 3)).astype(dtype)
    f = tframe.MovingFrame(pos=(1, 2, 3), quat_wxyz=(0.3, -0.1, 0.5, 0.2))
    ref = f.apply(P)
    for k in (1, 3, 15, 17, 1023, 1025):
        np.testing.assert_array_equal(f.apply(P[k:]), ref[k:])
    np.testing.assert_array_equal(f.apply(np.asfortranarray(P)), ref)
    np.testing.assert_array_equal(f.apply(P[::2]), ref[::2])
    for i in (0, 17, 5_002):
        np.testing.assert_array_equal(f.apply(P[i]), ref[i])
    np.testing.assert_array_equal(f.apply_inverse(ref[7:]), f.apply_inverse(ref)[7:])
