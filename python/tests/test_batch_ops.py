"""Batch indexing and slicing, to_array/from_array, moving points through batches, outer:
each against the scalar algebra element by element, in both dtypes."""
import numpy as np
import pytest
import tframe

rng = np.random.default_rng(21)


def types(dtype):
    s = "32" if dtype == np.float32 else ""
    return (getattr(tframe, "MovingFrameBatch" + s), getattr(tframe, "FrameBatch" + s),
            getattr(tframe, "MovingPoint" + s))


def moving_batch(dtype, m):
    MFB = types(dtype)[0]
    q = rng.normal(size=(m, 4))
    return MFB(pos=rng.normal(size=(m, 3)).astype(dtype), quat_wxyz=q.astype(dtype),
               vel=rng.normal(size=(m, 3)).astype(dtype), ang_vel_local=rng.normal(size=(m, 3)).astype(dtype),
               acc=rng.normal(size=(m, 3)).astype(dtype), ang_acc_local=rng.normal(size=(m, 3)).astype(dtype))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_indexing_and_slicing(dtype):
    B = moving_batch(dtype, 7)
    A = B.to_array()
    assert A.shape == (7, 21) and A.dtype == dtype
    np.testing.assert_array_equal(B[-1].pos, B[6].pos)
    np.testing.assert_array_equal(B[-7].quat_wxyz, B[0].quat_wxyz)
    for key in (slice(2, 5), slice(None, None, -1), slice(1, None, 3), slice(-3, None), slice(5, 2), slice(-100, 100)):
        S = B[key]
        assert type(S) is type(B) and len(S) == len(range(7)[key])
        np.testing.assert_array_equal(S.to_array(), A[key])
    for bad in (7, -8, 10**6):
        with pytest.raises(IndexError, match=f"index {bad} out of range for a batch of size 7"):
            B[bad]
    with pytest.raises(IndexError, match="out of range"):
        B[7] = B[0]
    # to_array / from_array round trip bit for bit, for frames too
    np.testing.assert_array_equal(type(B).from_array(A).to_array(), A)
    FB = types(dtype)[1]
    F = FB(pos=A[:, :3], quat_wxyz=A[:, 3:7])
    np.testing.assert_array_equal(FB.from_array(F.to_array()).to_array(), F.to_array())
    with pytest.raises(ValueError, match=r"must have shape \(M, 7\), got shape \(7, 21\)"):
        FB.from_array(A)
    bad = A.copy()
    bad[3, 3:7] = 0
    with pytest.raises(ValueError, match=r"row 3: .*is not a unit quaternion"):
        type(B).from_array(bad)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_moving_points_through_a_batch_are_the_scalar_algebra(dtype):
    B = moving_batch(dtype, 9)
    MP = types(dtype)[2]
    p, v, a = (rng.normal(size=(9, 3)).astype(dtype) for _ in range(3))
    for inverse in (False, True):
        fn = B.apply_moving_inverse if inverse else B.apply_moving
        out = fn(p, vel=v, acc=a)
        assert all(o.dtype == dtype and o.shape == (9, 3) for o in out)
        for i in range(9):
            pt = MP(pos=p[i], vel=v[i], acc=a[i])
            ref = (pt << B[i]) if inverse else (pt >> B[i])
            tol = 1e-5 if dtype == np.float32 else 1e-12
            for got, want in zip(out, (ref.pos, ref.vel, ref.acc)):
                np.testing.assert_allclose(got[i], want, rtol=tol, atol=tol)
    # one frame, many points; vel and acc default to zero
    f = B[2]
    pos, vel, acc = f.apply_moving(p)
    for i in range(9):
        ref = MP(pos=p[i]) >> f
        np.testing.assert_allclose(vel[i], ref.vel, rtol=1e-5, atol=1e-5)
    with pytest.raises(ValueError, match=r"batch sizes differ \(4 and 9\)"):
        B.apply_moving(p[:4])
    with pytest.raises(ValueError, match="pos has 9 rows and vel 2"):
        B.apply_moving(p, vel=v[:2])
    with pytest.raises(ValueError, match="row 1: acc is not finite"):
        bad = a.copy()
        bad[1, 0] = np.nan
        B.apply_moving(p, acc=bad)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_outer_is_every_frame_on_every_point(dtype):
    B = moving_batch(dtype, 4)
    P = rng.normal(size=(6, 3)).astype(dtype)
    O = tframe.outer(B, P)
    assert O.shape == (4, 6, 3) and O.dtype == dtype
    for m in range(4):
        np.testing.assert_allclose(O[m], B[m].apply(P), rtol=0, atol=1e-5 if dtype == np.float32 else 1e-13)
    assert tframe.outer(B, np.zeros((0, 3), dtype)).shape == (4, 0, 3)
    with pytest.raises(TypeError, match="FrameBatch or MovingFrameBatch"):
        tframe.outer(B[0], P)
    with pytest.raises(ValueError, match=r"points must have shape \(M, 3\), got shape \(6, 2\)"):
        tframe.outer(B, P[:, :2])
    with pytest.raises(TypeError, match="float32 or float64, got int64"):
        tframe.outer(B, np.zeros((2, 3), np.int64))
