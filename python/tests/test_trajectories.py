"""Trajectories and deskew from Python: cubic against SciPy's spline values
(tests/data/trajectories/small_at.csv), linear against SciPy's Slerp, deskew against the
scalar algebra; float32 stays float32, times are float64."""
import csv
import pickle

import numpy as np
import pytest
import tframe
from conftest import DATA

transform = pytest.importorskip("scipy.spatial.transform")
TRAJ = DATA / "trajectories"
SMALL = str(TRAJ / "small.tum")
rng = np.random.default_rng(3)


def reference(name):
    with open(TRAJ / f"{name}_at.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    col = lambda *k: np.array([[float(r[c]) for c in k] for r in rows])  # noqa: E731
    return {"t": col("t")[:, 0], "pos": col("px", "py", "pz"), "vel": col("vx", "vy", "vz"),
            "acc": col("ax", "ay", "az"), "quat_wxyz": col("qw", "qx", "qy", "qz"),
            "ang_vel_local": col("wx", "wy", "wz"), "ang_acc_local": col("alx", "aly", "alz")}


# budgets relative to max(1, |value|), as tests/trajectory_test.cpp's (double, float)
TOL = {np.float64: dict(pos=1e-14, vel=1e-13, acc=1e-12, quat_wxyz=3e-14, ang_vel_local=1e-12, ang_acc_local=2e-12),
       np.float32: dict(pos=4e-7, vel=5e-5, acc=1e-4, quat_wxyz=5e-6, ang_vel_local=1e-4, ang_acc_local=2e-4)}


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_cubic_is_scipys_spline(dtype):
    cls = tframe.Trajectory32 if dtype == np.float32 else tframe.Trajectory
    traj = cls.read_tum(SMALL, interp="cubic")
    assert traj.interp == "cubic" and traj.extrapolation == "none" and traj.dtype == dtype
    ref = reference("small")
    M = traj.eval(ref["t"])
    assert type(M) is (tframe.MovingFrameBatch32 if dtype == np.float32 else tframe.MovingFrameBatch)
    for name, tol in TOL[dtype].items():
        got = getattr(M, name).astype(np.float64)
        want = ref[name]
        if name == "quat_wxyz":  # q and -q are the same rotation
            got = got * np.sign(np.sum(got * want, axis=1))[:, None]
        err = np.abs(got - want) / np.maximum(1, np.abs(want))
        assert err.max() <= tol, (name, err.max())
    # one sample by the scalar code
    np.testing.assert_allclose(traj.at(ref["t"][5]).pos, M[5].pos, rtol=0, atol=1e-6)


def test_linear_is_slerp_and_constructor_from_poses():
    tum = np.loadtxt(SMALL)
    times, pos, xyzw = tum[:, 0], tum[:, 1:4], tum[:, 4:8]
    poses = tframe.FrameBatch(pos=pos, quat_wxyz=xyzw[:, [3, 0, 1, 2]])
    traj = tframe.Trajectory(times, poses, interp="linear")
    ts = rng.uniform(times[0], times[-1], 50)
    M = traj.eval(ts)
    np.testing.assert_allclose(M.pos, np.stack([np.interp(ts, times, pos[:, c]) for c in range(3)], 1), atol=1e-15)
    R = transform.Slerp(times, transform.Rotation.from_quat(xyzw))(ts)
    q = R.as_quat()[:, [3, 0, 1, 2]]
    np.testing.assert_allclose(np.abs(np.sum(M.quat_wxyz * q, axis=1)), 1, atol=1e-14)
    np.testing.assert_array_equal(M.acc, 0)
    # the same from a list of Frames, and from the TUM file
    same = tframe.Trajectory(times, [poses[i] for i in range(len(poses))], interp="linear")
    np.testing.assert_array_equal(same.eval(ts).to_array(), M.to_array())
    np.testing.assert_array_equal(tframe.Trajectory.read_tum(SMALL, interp="linear").eval_poses(ts).to_array(),
                                  traj.eval_poses(ts).to_array())
    # times in memory that is not aligned for float64 are copied, with the same results
    raw = np.zeros(len(ts) * 8 + 1, np.uint8)
    unaligned = np.frombuffer(raw.data, np.float64, count=len(ts), offset=1)
    raw[1:] = np.frombuffer(ts.tobytes(), np.uint8)
    assert unaligned.ctypes.data % 8 != 0
    np.testing.assert_array_equal(traj.eval(unaligned).to_array(), M.to_array())


def test_extrapolation_policies():
    traj = tframe.Trajectory.read_tum(SMALL)
    t0, t1 = traj.start_time, traj.end_time
    with pytest.raises(ValueError, match=r"is outside the trajectory's time range"):
        traj.eval([t0, t1 + 1])
    with pytest.raises(ValueError, match="NaN|nan"):
        traj.eval([np.nan])
    traj.extrapolation = "clamp"
    M = traj.eval([t1 + 5, -np.inf])
    np.testing.assert_allclose(M[0].pos, traj.eval([t1])[0].pos, rtol=0, atol=1e-15)  # the end pose, to rounding
    np.testing.assert_array_equal(M[0].vel, 0)
    ext = tframe.Trajectory.read_tum(SMALL, interp="linear", extrapolation="extend")
    a, b = ext.eval([t1, t1 + 0.5])
    np.testing.assert_allclose(b.pos, a.pos + 0.5 * a.vel, atol=1e-14)
    with pytest.raises(ValueError, match="extrapolation must be none, clamp or extend"):
        traj.extrapolation = "wrap"


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_deskew_is_the_chain_of_the_scalar_algebra(dtype):
    cls = tframe.Trajectory32 if dtype == np.float32 else tframe.Trajectory
    F = tframe.Frame32 if dtype == np.float32 else tframe.Frame
    traj = cls.read_tum(SMALL)
    sensor = F(pos=(0.1, -0.2, 0.3), quat_wxyz=(0.9, 0.1, 0.3, -0.2))
    n = 101
    P = rng.normal(size=(n, 3)).astype(dtype) * 10
    ts = rng.uniform(traj.start_time, traj.end_time, n)
    t_ref = 0.6
    out = tframe.deskew(P, ts, traj, sensor_in_body=sensor, t_ref=t_ref)
    world = tframe.deskew(P, ts, traj, sensor_in_body=sensor, to_world=True)
    assert out.dtype == dtype and out.shape == (n, 3)
    ref_frame = sensor >> traj.at(t_ref).frame
    tol = 1e-4 if dtype == np.float32 else 1e-12
    for i in range(0, n, 7):
        s = sensor >> traj.at(ts[i]).frame
        np.testing.assert_allclose(world[i], s.apply(P[i]), atol=tol)
        np.testing.assert_allclose(out[i], ref_frame.apply_inverse(s.apply(P[i])), atol=tol)
    # the default extrinsic is the identity
    np.testing.assert_array_equal(tframe.deskew(P, ts, traj, t_ref=t_ref),
                                  tframe.deskew(P, ts, traj, sensor_in_body=F(), t_ref=t_ref))


def test_pickling_rebuilds_the_same_spline():
    tum32 = tframe.Trajectory32.read_tum(SMALL)   # a float32 spline built in double from the file's text
    built = tframe.Trajectory(np.array([0.0, 1, 2.5]), [tframe.Frame(), tframe.Frame(pos=(1, 0, 0)),
                                                         tframe.Frame(quat_wxyz=(0, 0, 0, 1))],
                              extrapolation="clamp")
    for t in (tframe.Trajectory.read_tum(SMALL), tum32, built):
        back = pickle.loads(pickle.dumps(t))
        ts = np.linspace(t.start_time, t.end_time, 33)
        np.testing.assert_array_equal(back.eval(ts).to_array(), t.eval(ts).to_array())
        assert (back.interp, back.extrapolation, len(back)) == (t.interp, t.extrapolation, len(t))


def test_bad_trajectory_inputs():
    traj = tframe.Trajectory.read_tum(SMALL)
    with pytest.raises(TypeError, match="times must be float64 \\(seconds\\), got float32"):
        traj.eval(np.zeros(3, np.float32))
    with pytest.raises(ValueError, match=r"times must have shape \(N,\), got shape \(2, 2\)"):
        traj.eval(np.zeros((2, 2)))
    with pytest.raises(tframe.InputFileError, match="cannot open the trajectory file"):
        tframe.Trajectory.read_tum("/nonexistent.tum")
    with pytest.raises(ValueError, match=r"bad.tum:2: "):
        tframe.Trajectory.parse_tum("0 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 0\n", "bad.tum")   # a zero quaternion
    with pytest.raises(ValueError, match=r"bad.tum:2: "):
        tframe.Trajectory.parse_tum("1 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n", "bad.tum")  # time goes back
    with pytest.raises(ValueError, match="unknown interpolation 'spline'"):
        tframe.Trajectory.read_tum(SMALL, interp="spline")
    with pytest.raises(ValueError):
        tframe.Trajectory([0.0, 0.0], [tframe.Frame(), tframe.Frame()])
    with pytest.raises(ValueError):
        tframe.Trajectory([0.0, 1.0, 2.0], [tframe.Frame(), tframe.Frame()])
    P = np.zeros((4, 3))
    ts = np.full(4, 0.5)
    with pytest.raises(ValueError, match="4 points and 3 point_times"):
        tframe.deskew(P, ts[:3], traj, t_ref=0.5)
    with pytest.raises(TypeError, match="points must be float64, got float32"):
        tframe.deskew(P.astype(np.float32), ts, traj, t_ref=0.5)
    with pytest.raises(TypeError, match="t_ref is needed"):
        tframe.deskew(P, ts, traj)
    with pytest.raises(TypeError, match="sensor_in_body must be a Frame"):
        tframe.deskew(P, ts, traj, sensor_in_body=tframe.MovingFrame(), t_ref=0.5)
    with pytest.raises(TypeError, match="traj must be a tframe.Trajectory"):
        tframe.deskew(P, ts, "traj", t_ref=0.5)
    with pytest.raises(ValueError, match="outside the trajectory's time range"):
        tframe.deskew(P, ts + 100, traj, t_ref=0.5)


# ---- deskew of (3, N) views, directions and moving points ----

def deskew_setup(dtype, n=203):
    traj = (tframe.Trajectory32 if dtype == np.float32 else tframe.Trajectory).read_tum(SMALL)
    F = tframe.Frame32 if dtype == np.float32 else tframe.Frame
    sensor = F(pos=(0.1, -0.2, 0.3), quat_wxyz=(0.9, 0.1, 0.3, -0.2))
    P = (rng.normal(size=(n, 3)) * 10).astype(dtype)
    ts = rng.uniform(traj.start_time, traj.end_time, n)
    return traj, sensor, P, ts


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_deskew_of_a_view_is_in_place_or_a_new_3_by_n_array(dtype):
    traj, sensor, P, ts = deskew_setup(dtype)
    kw = dict(sensor_in_body=sensor, t_ref=0.6)
    rows = tframe.deskew(P, ts, traj, **kw)
    a = np.ascontiguousarray(P.T)
    v = tframe.Points.view(a)
    new = tframe.deskew(v, ts, traj, **kw)                      # a new (3, N) array; a is untouched
    assert new.shape == (3, len(P)) and new.dtype == dtype and not np.shares_memory(new, a)
    np.testing.assert_array_equal(new.T, rows)
    np.testing.assert_array_equal(a.T, P)
    other = np.empty_like(a)
    assert tframe.deskew(v, ts, traj, out=other, **kw) is other  # out= a (3, N) array
    np.testing.assert_array_equal(other, new)
    assert tframe.deskew(v, ts, traj, out=v, **kw) is v          # in place: a itself
    np.testing.assert_array_equal(a, new)
    # (N, 3) rows with out=, also in place
    out = np.empty_like(P)
    assert tframe.deskew(P, ts, traj, out=out, **kw) is out
    np.testing.assert_array_equal(out, rows)
    Q = P.copy()
    tframe.deskew(Q, ts, traj, out=Q, to_world=True, sensor_in_body=sensor)
    np.testing.assert_array_equal(Q, tframe.deskew(P, ts, traj, sensor_in_body=sensor, to_world=True))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_deskew_directions_turn_by_the_rotations_alone(dtype):
    traj, sensor, N, ts = deskew_setup(dtype)
    kw = dict(sensor_in_body=sensor, t_ref=0.6)
    D = tframe.deskew_directions(N, ts, traj, **kw)
    W = tframe.deskew_directions(N, ts, traj, sensor_in_body=sensor, to_world=True)
    ref = (sensor >> traj.at(0.6).frame)
    tol = 2e-4 if dtype == np.float32 else 1e-12
    for i in range(0, len(N), 11):
        s = sensor >> traj.at(ts[i]).frame
        np.testing.assert_allclose(W[i], s.rotmat @ N[i], atol=tol)
        np.testing.assert_allclose(D[i], ref.rotmat.T @ (s.rotmat @ N[i]), atol=tol)
    # a view, in place
    a = np.ascontiguousarray(N.T)
    tframe.deskew_directions(tframe.Points.view(a), ts, traj, out=tframe.Points.view(a), **kw)
    np.testing.assert_array_equal(a.T, D)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_deskew_moving_is_the_sensor_fixed_point_through_the_chain(dtype):
    traj, sensor, P, ts = deskew_setup(dtype, n=41)
    MP = tframe.MovingPoint32 if dtype == np.float32 else tframe.MovingPoint
    pos, vel, acc = tframe.deskew_moving(P, ts, traj, sensor_in_body=sensor, to_world=True)
    rel = tframe.deskew_moving(P, ts, traj, sensor_in_body=sensor, t_ref=0.6)
    assert pos.shape == vel.shape == acc.shape == (41, 3) and pos.dtype == dtype
    tol = 1e-3 if dtype == np.float32 else 1e-11
    # the positions are deskew's, to rounding
    np.testing.assert_allclose(pos, tframe.deskew(P, ts, traj, sensor_in_body=sensor, to_world=True), atol=tol)
    ref = sensor >> traj.at(0.6)
    for i in range(0, 41, 5):
        s = sensor >> traj.at(ts[i])                         # χ_{s,(w)}(t_i), moving
        w = MP(pos=P[i]) >> s
        np.testing.assert_allclose(vel[i], w.vel, atol=tol * 10)
        np.testing.assert_allclose(acc[i], w.acc, atol=tol * 100)
        r = w << ref
        np.testing.assert_allclose(rel[0][i], r.pos, atol=tol)
        np.testing.assert_allclose(rel[1][i], r.vel, atol=tol * 10)
        np.testing.assert_allclose(rel[2][i], r.acc, atol=tol * 100)
    # a view gives (3, N) arrays
    vp, vv, va = tframe.deskew_moving(tframe.Points.view(np.ascontiguousarray(P.T)), ts, traj,
                                      sensor_in_body=sensor, to_world=True)
    np.testing.assert_array_equal(vp.T, pos)
    np.testing.assert_array_equal(va.T, acc)


def test_bad_deskew_views_and_variants():
    traj, sensor, P, ts = deskew_setup(np.float64, n=8)
    a = np.ascontiguousarray(P.T)
    v = tframe.Points.view(a)
    with pytest.raises(ValueError, match="out holds 7 points, the input 8"):
        tframe.deskew(v, ts, traj, t_ref=0.6, out=np.zeros((3, 7)))
    with pytest.raises(TypeError, match=r"out must be a Points view or a \(3, N\) float64 array"):
        tframe.deskew(v, ts, traj, t_ref=0.6, out=np.zeros((3, 8), np.float32))
    with pytest.raises(ValueError, match="^tframe.deskew: out must be C-contiguous"):
        tframe.deskew(v, ts, traj, t_ref=0.6, out=np.zeros((3, 16))[:, ::2])
    with pytest.raises(ValueError, match=r"^tframe.deskew: out must have shape \(3, N\), got shape \(8, 3\)"):
        tframe.deskew(v, ts, traj, t_ref=0.6, out=np.zeros((8, 3)))
    flat = np.zeros(25)
    with pytest.raises(ValueError, match="out overlaps the input points without being the same array"):
        tframe.deskew(tframe.Points.view(flat[:24].reshape(3, 8)), ts, traj, t_ref=0.6,
                      out=tframe.Points.view(flat[1:].reshape(3, 8)))
    ro = a.copy()
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="out is read-only"):
        tframe.deskew(tframe.Points.view(ro), ts, traj, t_ref=0.6, out=tframe.Points.view(ro))
    with pytest.raises(TypeError, match=r"points must be float64 \(the trajectory's dtype\), got a Points32 view"):
        tframe.deskew(tframe.Points.view(a.astype(np.float32)), ts, traj, t_ref=0.6)
    with pytest.raises(ValueError, match="8 dirs and 7 point_times"):
        tframe.deskew_directions(P, ts[:7], traj, t_ref=0.6)
    with pytest.raises(TypeError, match="give t_ref or to_world=True, not both"):
        tframe.deskew_moving(P, ts, traj, t_ref=0.6, to_world=True)
    with pytest.raises(ValueError, match="outside the trajectory's time range"):
        tframe.deskew_moving(P, ts + 100, traj, t_ref=0.6)
    with pytest.raises(ValueError, match=r"out must have shape \(8, 3\), got shape \(7, 3\)"):
        tframe.deskew(P, ts, traj, t_ref=0.6, out=np.zeros((7, 3)))
    bad = ts.copy()
    bad[1] = np.nan
    for fn in (tframe.deskew, tframe.deskew_directions, tframe.deskew_moving):
        # named by the call made (not by the trajectory's eval it goes through)
        with pytest.raises(ValueError, match=rf"^tframe: {fn.__name__}: time nan \(index 1\) is not a number"):
            fn(v, bad, traj, t_ref=0.6)
        with pytest.raises(ValueError, match=rf"^tframe: {fn.__name__}_to_world: time nan \(index 1\)"):
            fn(v, bad, traj, to_world=True)
    with pytest.raises(ValueError, match="is not a number"):
        tframe.deskew(v, ts, traj, t_ref=np.nan)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_deskew_reads_rows_of_any_layout_as_they_are(dtype):
    """(N, 3) points and their times in Fortran order, strided or reversed give the bits of
    the C-contiguous call; unsorted times give the sorted call's points, permuted."""
    cls = tframe.Trajectory32 if dtype == np.float32 else tframe.Trajectory
    traj = cls.read_tum(SMALL)
    n = 5000
    P = (rng.normal(size=(n, 3)) * 10).astype(dtype)
    ts = rng.uniform(traj.start_time, traj.end_time, n)
    want = tframe.deskew(P, ts, traj, t_ref=0.6)
    wide = np.zeros((n, 6), dtype=dtype)
    wide[:, ::2] = P
    times = np.zeros(2 * n)
    times[::2] = ts
    for points, t in ((np.asfortranarray(P), ts), (wide[:, ::2], times[::2]), (P[::-1].copy()[::-1], ts[::-1].copy()[::-1])):
        np.testing.assert_array_equal(tframe.deskew(points, t, traj, t_ref=0.6), want)
    order = np.argsort(ts)
    np.testing.assert_array_equal(tframe.deskew(P[order], ts[order], traj, t_ref=0.6), want[order])
    frozen = np.empty_like(P)
    frozen.flags.writeable = False
    with pytest.raises(ValueError, match="out is read-only"):
        tframe.deskew(P, ts, traj, t_ref=0.6, out=frozen)
    with pytest.raises(TypeError, match=f"points must be {np.dtype(dtype).name}, got float16"):
        tframe.deskew(P.astype(np.float16), ts, traj, t_ref=0.6)
    assert tframe.deskew(np.zeros((0, 3), dtype=dtype), np.zeros(0), traj, t_ref=0.6).shape == (0, 3)


def test_a_bad_reference_time_is_named_and_extend_refuses_what_overflows():
    traj = tframe.Trajectory.read_tum(SMALL)
    P, ts = np.zeros((4, 3)), np.full(4, traj.start_time)
    for fn in (tframe.deskew, tframe.deskew_directions, tframe.deskew_moving):
        with pytest.raises(ValueError, match=rf"^tframe: {fn.__name__}: the reference time t_ref = nan is not a number"):
            fn(P, ts, traj, t_ref=np.nan)
        with pytest.raises(ValueError, match=rf"^tframe: {fn.__name__}: the reference time t_ref = 1000000000 is outside"):
            fn(P, ts, traj, t_ref=1e9)
    traj.extrapolation = "extend"
    assert np.isfinite(traj.eval([traj.end_time + 100]).to_array()).all()
    with pytest.raises(ValueError, match=r"time 1.0000000000000001e\+300 \(index 1\) cannot be extrapolated: the end segment continued "
                                         r"that far overflows a double"):
        traj.eval([traj.end_time, 1e300])


def test_poses_and_times_of_another_type_are_a_type_error_naming_them():
    times = [0.0, 1.0, 2.0]
    with pytest.raises(TypeError, match=r"tframe.Trajectory: poses\[1\] must be a tframe.Frame, got Frame32"):
        tframe.Trajectory(times, [tframe.Frame(), tframe.Frame32(), tframe.Frame()])
    with pytest.raises(TypeError, match=r"tframe.Trajectory32: poses\[2\] must be a tframe.Frame32, got str"):
        tframe.Trajectory32(times, [tframe.Frame32(), tframe.Frame32(), "x"])
    with pytest.raises(TypeError, match=r"poses must be a tframe.FrameBatch or a list of tframe.Frame, got int"):
        tframe.Trajectory(times, 3)
    with pytest.raises(TypeError, match=r"tframe.deskew: t_ref must be a number, got str"):
        tframe.deskew(np.zeros((1, 3)), [0.5], tframe.Trajectory.read_tum(SMALL), t_ref="0.5")


# ---- the cubic rotation spline against SciPy's RotationSpline iterated to convergence ----

class _ConvergedRotationSpline(transform.RotationSpline):
    """SciPy's spline with its fixed-point iteration run to convergence (SciPy 1.10 stops
    after 10 steps or a change of 1e-9, without a warning)."""
    MAX_ITER = 1000
    TOL = 1e-15


def _alpha_jumps(alpha_at, times):
    """The relative jump of α at each inner pose: α(t_k) against α(t_k − 1e-10 h_k−1)."""
    jumps = []
    for k in range(1, len(times) - 1):
        a = alpha_at(np.array([times[k] - 1e-10 * (times[k] - times[k - 1]), times[k]]))
        jumps.append(np.linalg.norm(a[0] - a[1]) / max(np.linalg.norm(a[0]), np.linalg.norm(a[1]), 1e-300))
    return np.array(jumps)


def test_cubic_rotations_are_scipys_converged_spline_for_steps_up_to_pi():
    """Random trajectories of 3 to 6 poses, rotations of up to π − 1e-3 between poses,
    uneven steps: tframe's spline is C² at every pose (relative jump of α ≤ 1e-6) and, where
    SciPy's iteration converges (its own spline C² to 1e-9: it does not for about 1 in 100
    of these, and raises for some), equal to SciPy's within 1e-9: the orientation (angle)
    and the body rates (relative to their largest)."""
    rng = np.random.default_rng(2323)
    compared = 0
    cases = 150
    worst = 0.0
    for case in range(cases):
        n = int(rng.integers(3, 7))
        times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.05, 2, n - 1))])
        rots = [transform.Rotation.identity()]
        for _ in range(n - 1):
            axis = rng.normal(size=3)
            rots.append(rots[-1] * transform.Rotation.from_rotvec(axis / np.linalg.norm(axis) *
                                                                  rng.uniform(0, np.pi - 1e-3)))
        R = transform.Rotation.concatenate(rots)
        xyzw = R.as_quat()
        traj = tframe.Trajectory(times, tframe.FrameBatch(pos=np.zeros((n, 3)), quat_wxyz=xyzw[:, [3, 0, 1, 2]]),
                                 interp="cubic")
        jumps = _alpha_jumps(lambda t: traj.eval(t).ang_acc_local, times)
        assert jumps.max(initial=0) <= 1e-6, (case, jumps)
        with np.errstate(all="ignore"):
            try:
                ref = _ConvergedRotationSpline(times, R)
                converged = _alpha_jumps(lambda t: ref(t, 2), times).max(initial=0) <= 1e-9
            except ValueError:   # its iteration diverged to inf
                converged = False
        if not converged:
            continue
        compared += 1
        ts = np.concatenate([times, rng.uniform(times[0], times[-1], 40)])
        M = traj.eval(ts)
        got = transform.Rotation.from_quat(M.quat_wxyz[:, [1, 2, 3, 0]])
        angle = (got.inv() * ref(ts)).magnitude().max()
        w = ref(ts, 1)
        rate = np.abs(M.ang_vel_local - w).max() / max(1.0, np.abs(w).max())
        worst = max(worst, angle, rate)
        assert angle <= 1e-9 and rate <= 1e-9, (case, angle, rate)
    assert compared >= 0.9 * cases, compared
    print(f"{compared} of {cases} compared with SciPy; largest difference {worst:.3g}")


def test_the_fixed_point_iterations_stall_is_solved():
    """Issue 23's poses: α continuous at the poses and the spline SciPy's converged one."""
    tum = np.array([[0.0, 0, 0, 0, 0, 0, 0, 1],
                    [1.872, 0, 0, 0, 0.546325906191483, -0.08164468586402858, -0.8195121101500906, 0.1525190178684772],
                    [2.682, 0, 0, 0, 0.6282358515771748, -0.0717455434321545, -0.7494069744721822, 0.19637076769004394],
                    [2.763, 0, 0, 0, 0.4012395333804597, -0.9151625480583535, 0.025661590582188414,
                     0.028737262443816407]])
    times, xyzw = tum[:, 0], tum[:, 4:8]
    traj = tframe.Trajectory(times, tframe.FrameBatch(pos=tum[:, 1:4], quat_wxyz=xyzw[:, [3, 0, 1, 2]]))
    assert _alpha_jumps(lambda t: traj.eval(t).ang_acc_local, times).max() <= 1e-6
    ref = _ConvergedRotationSpline(times, transform.Rotation.from_quat(xyzw))
    ts = np.linspace(times[0], times[-1], 500)
    M = traj.eval(ts)
    assert (transform.Rotation.from_quat(M.quat_wxyz[:, [1, 2, 3, 0]]).inv() * ref(ts)).magnitude().max() <= 1e-9
    np.testing.assert_allclose(M.ang_vel_local, ref(ts, 1), rtol=0, atol=1e-9 * np.abs(ref(ts, 1)).max())


def test_a_tum_file_with_a_byte_order_mark_reads_as_without(tmp_path):
    plain = open(SMALL, "rb").read()
    (tmp_path / "bom.tum").write_bytes(b"\xef\xbb\xbf" + plain)
    a = tframe.Trajectory.read_tum(SMALL)
    b = tframe.Trajectory.read_tum(str(tmp_path / "bom.tum"))
    ts = np.linspace(a.start_time, a.end_time, 20)
    np.testing.assert_array_equal(a.eval(ts).to_array(), b.eval(ts).to_array())
