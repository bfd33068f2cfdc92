"""Speaking the users' conventions: 4x4 matrices, both quaternion orders, SciPy rotations.

SciPy is the reference: its Rotation.as_matrix / as_quat (x, y, z, w) and the homogeneous
matrix [R t; 0 0 0 1] that Open3D's transform and PCL's Affine3f use (v_b = R v_a + t).
"""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import tframe

SCALARS = [(tframe.Frame, np.float64, 1e-12), (tframe.Frame32, np.float32, 2e-6)]
BATCHES = [(tframe.FrameBatch, np.float64, 1e-12), (tframe.FrameBatch32, np.float32, 2e-6)]
rng = np.random.default_rng(7)


def homogeneous(R, t):
    T = np.eye(4)
    T[:3, :3] = R.as_matrix()
    T[:3, 3] = t
    return T


@pytest.mark.parametrize("F,dtype,tol", SCALARS)
def test_as_matrix_is_scipys_homogeneous_matrix(F, dtype, tol):
    for _ in range(50):
        R, t = Rotation.random(random_state=rng), rng.normal(size=3)
        f = F(t, quat_xyzw=R.as_quat())
        M = f.as_matrix()
        assert M.shape == (4, 4) and M.dtype == dtype
        np.testing.assert_allclose(M, homogeneous(R, t), atol=tol)
        p = rng.normal(size=3)
        np.testing.assert_allclose(f.apply(p), (M @ np.append(p, 1))[:3], atol=10 * tol)


@pytest.mark.parametrize("F,dtype,tol", SCALARS)
def test_from_matrix_round_trips_and_matches_scipy(F, dtype, tol):
    for _ in range(50):
        R, t = Rotation.random(random_state=rng), rng.normal(size=3)
        f = F.from_matrix(homogeneous(R, t))
        np.testing.assert_allclose(f.pos, t, atol=tol * 10)
        np.testing.assert_allclose(f.rotmat, R.as_matrix(), atol=tol * 10)
        np.testing.assert_allclose(F.from_matrix(f.as_matrix()).as_matrix(), f.as_matrix(), atol=tol * 10)


@pytest.mark.parametrize("F,dtype,tol", SCALARS)
def test_a_matrix_that_is_not_rigid_is_refused_with_its_error(F, dtype, tol):
    scaled = np.diag([1.1, 1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match=r"not orthonormal, max \|RᵀR − I\| = 0\.21"):
        F.from_matrix(scaled)
    with pytest.raises(ValueError, match=r"reflection \(det R = -1\)"):
        F.from_matrix(np.diag([1.0, 1.0, -1.0, 1.0]))
    bad_row = np.eye(4)
    bad_row[3, 0] = 0.5
    with pytest.raises(ValueError, match=r"last row is \(0\.5, 0, 0, 1\)"):
        F.from_matrix(bad_row)
    with pytest.raises(ValueError, match=r"shape \(4, 4\), got shape \(3, 3\)"):
        F.from_matrix(np.eye(3))


@pytest.mark.parametrize("B,dtype,tol", BATCHES)
def test_batches_from_and_to_matrices(B, dtype, tol):
    R, t = Rotation.random(9, random_state=rng), rng.normal(size=(9, 3))
    A = np.stack([homogeneous(R[i], t[i]) for i in range(9)]).astype(dtype)
    b = B.from_matrices(A)
    assert len(b) == 9
    np.testing.assert_allclose(b.pos, t, atol=10 * tol)
    back = b.as_matrices()
    assert back.shape == (9, 4, 4) and back.dtype == dtype
    np.testing.assert_allclose(back, A, atol=10 * tol)
    A[4, 0, 0] = 2.0
    with pytest.raises(ValueError, match=r"matrix 4: .*not a rigid transform"):
        B.from_matrices(A)
    with pytest.raises(ValueError, match=r"\(M, 4, 4\)"):
        B.from_matrices(np.zeros((3, 4), dtype))


def test_moving_frames_give_the_matrix_of_their_pose():
    R = Rotation.random(random_state=rng)
    m = tframe.MovingFrame((1, 2, 3), rotation=R, vel=(1, 0, 0), ang_vel_local=(0, 0, 1))
    np.testing.assert_allclose(m.as_matrix(), homogeneous(R, (1, 2, 3)), atol=1e-12)
    mb = tframe.MovingFrameBatch(pos=np.zeros((2, 3)), rotation=Rotation.random(2, random_state=rng))
    assert mb.as_matrices().shape == (2, 4, 4)


@pytest.mark.parametrize("F", [tframe.Frame, tframe.Frame32, tframe.MovingFrame, tframe.MovingFrame32])
def test_a_positional_quaternion_is_a_type_error_naming_both_orders(F):
    q = Rotation.random(random_state=rng).as_quat()
    with pytest.raises(TypeError, match=r"keyword-only.*quat_wxyz=\(w, x, y, z\).*quat_xyzw=\(x, y, z, w\)"):
        F((1, 2, 3), q)


@pytest.mark.parametrize("F", [tframe.Frame, tframe.Frame32, tframe.MovingFrame])
def test_both_orders_and_rotations_give_the_same_frame(F):
    R = Rotation.random(random_state=rng)
    x, y, z, w = R.as_quat()
    frames = [F((1, 2, 3), quat_wxyz=(w, x, y, z)), F((1, 2, 3), quat_xyzw=(x, y, z, w)),
              F((1, 2, 3), rotation=R), F((1, 2, 3), quat_wxyz=R), F((1, 2, 3), quat_xyzw=R)]
    for f in frames:
        np.testing.assert_allclose(f.rotmat, R.as_matrix(), atol=1e-6)
        np.testing.assert_allclose(f.quat_xyzw, f.quat_wxyz[[1, 2, 3, 0]])
    with pytest.raises(TypeError, match=r"give the rotation once"):
        F(quat_wxyz=(1, 0, 0, 0), quat_xyzw=(0, 0, 0, 1))
    with pytest.raises(TypeError, match=r"rotation must be a scipy.spatial.transform.Rotation, got tuple"):
        F(rotation=(1, 0, 0, 0))


def test_scipy_round_trip():
    R = Rotation.random(random_state=rng)
    f = tframe.Frame.from_scipy(R, pos=(1, 2, 3))
    np.testing.assert_allclose(f.pos, (1, 2, 3))
    assert (f.as_scipy() * R.inv()).magnitude() < 1e-12
    Rs = Rotation.random(5, random_state=rng)
    b = tframe.FrameBatch.from_scipy(Rs, pos=np.ones((5, 3)))
    assert np.all((b.as_scipy() * Rs.inv()).magnitude() < 1e-12)
    b32 = tframe.FrameBatch32.from_scipy(Rs)
    assert b32.pos.dtype == np.float32 and np.all((b32.as_scipy() * Rs.inv()).magnitude() < 1e-6)
    np.testing.assert_allclose(tframe.FrameBatch(quat_xyzw=Rs.as_quat()).quat_xyzw, b.quat_xyzw, atol=1e-15)
    with pytest.raises(ValueError, match=r"single Rotation"):
        tframe.FrameBatch(rotation=R)


@pytest.mark.parametrize("F", [tframe.Frame, tframe.Frame32])
def test_frames_compare_exactly_with_eq_and_within_a_tolerance_with_approx_equal(F):
    a = F((1, 2, 3), quat_wxyz=(0, 1, 0, 0))
    assert a == F((1, 2, 3), quat_wxyz=(0, 1, 0, 0)) and not (a != F((1, 2, 3), quat_wxyz=(0, 1, 0, 0)))
    assert a != F((1, 2, 3.00001), quat_wxyz=(0, 1, 0, 0))
    assert a.approx_equal(F((1, 2, 3.00001), quat_wxyz=(0, 1, 0, 0)), tol=1e-5)
    assert not a.approx_equal(F((1, 2, 3.1), quat_wxyz=(0, 1, 0, 0)))
    minus = F((1, 2, 3), quat_wxyz=(0, -1, 0, 0))     # the same rotation, other stored values
    assert a != minus and a.approx_equal(minus)
    assert a != "a frame" and (a == 3) is False
    with pytest.raises(TypeError):
        hash(a)
    m = tframe.MovingFrame((1, 2, 3), vel=(1, 0, 0))
    assert m == tframe.MovingFrame((1, 2, 3), vel=(1, 0, 0)) and m != tframe.MovingFrame((1, 2, 3))
    assert tframe.MovingPoint((1, 2, 3)) == tframe.MovingPoint((1, 2, 3))


def test_signatures_name_python_types():
    import pydoc
    text = pydoc.render_doc(tframe._tframe, renderer=pydoc.plaintext)
    leaks = [line for line in text.splitlines() if "->" in line and ("tframe::" in line or "std::" in line)]
    assert not leaks, leaks[:5]
