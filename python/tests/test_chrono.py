"""The shared Chrono reference vectors through the Python API, scalar and batch (1e-12)."""
import numpy as np
import tframe
from conftest import close

IN = ("pos", "rot", "posdt", "angvel_loc", "posdt2", "angacc_loc")
KW = ("pos", "quat_wxyz", "vel", "ang_vel_local", "acc", "ang_acc_local")
# Chrono OUT columns -> tframe attributes
OUT = {"pos": "pos", "rot": "quat_wxyz", "posdt": "vel", "angvel_loc": "ang_vel_local",
       "angvel_par": "ang_vel_parent", "posdt2": "acc", "angacc_loc": "ang_acc_local",
       "angacc_par": "ang_acc_parent", "rotdt": "rot_dt", "rotdt2": "rot_dtdt"}


def inputs(t, p):
    return {kw: t[f"{p}_{c}"] for kw, c in zip(KW, IN)}


def moving(t, p, i):
    return tframe.MovingFrame(**{kw: a[i] for kw, a in inputs(t, p).items()})


def batch(t, p):
    return tframe.MovingFrameBatch(**inputs(t, p))


def check_scalar(t, results, p):
    for c, attr in OUT.items():
        close(np.array([getattr(r, attr) for r in results]), t[f"{p}_{c}"])


def check_batch(t, b, p):
    assert len(b) == len(t)
    for c, attr in OUT.items():
        close(getattr(b, attr), t[f"{p}_{c}"])


def test_compose(chrono):
    t = chrono("frames_compose.csv")
    check_scalar(t, [moving(t, "A", i) >> moving(t, "B", i) for i in range(len(t))], "C")
    check_batch(t, batch(t, "A") >> batch(t, "B"), "C")


def test_inverse(chrono):
    t = chrono("frame_inverse.csv")
    check_scalar(t, [~moving(t, "A", i) for i in range(len(t))], "Ainv")
    check_batch(t, ~batch(t, "A"), "Ainv")
    check_batch(t, batch(t, "A").inverse(), "Ainv")


def test_lshift(chrono):
    t = chrono("frames_lshift.csv")
    check_scalar(t, [moving(t, "A", i) << moving(t, "B", i) for i in range(len(t))], "D")
    check_scalar(t, [moving(t, "A", i) >> ~moving(t, "B", i) for i in range(len(t))], "Dvi")
    check_batch(t, batch(t, "A") << batch(t, "B"), "D")


def test_quaternion_derivatives(chrono):
    t = chrono("frame_quat_derivs.csv")
    fs = [moving(t, "A", i) for i in range(len(t))]
    close([f.rot_dt for f in fs], t["A_rotdt"])
    close([f.rot_dtdt for f in fs], t["A_rotdt2"])
    close([f.ang_vel_parent for f in fs], t["A_angvel_par"])
    close([f.ang_acc_parent for f in fs], t["A_angacc_par"])
    R = np.stack([t.col(f"A_R_{i}{j}") for i in range(3) for j in range(3)], axis=1).reshape(-1, 3, 3)
    close([f.rotmat for f in fs], R)


def test_point_transform(chrono):
    t = chrono("point_transform.csv")
    pos, rot, p = t["B_pos"], t["B_rot"], t["p"]
    for dtype in (np.float64,):
        P = p.astype(dtype)
        frames = [tframe.Frame(pos=pos[i], quat_wxyz=rot[i]) for i in range(len(t))]
        close([f.apply(P[i]) for i, f in enumerate(frames)], t["pt_l2p"])
        close([P[i] >> f for i, f in enumerate(frames)], t["pt_l2p"])
        close([P[i] << f for i, f in enumerate(frames)], t["pt_p2l"])
        B = tframe.FrameBatch(pos=pos, quat_wxyz=rot)
        close(B.apply(P), t["pt_l2p"])
        close(P >> B, t["pt_l2p"])
        close(P << B, t["pt_p2l"])
        close(B.apply_inverse(P), t["pt_p2l"])
        # the points as a zero-copy (3, N) view, transformed in place by the batch
        a = np.ascontiguousarray(P.T)
        v = tframe.Points.view(a)
        v >>= B
        close(a.T, t["pt_l2p"])


def test_point_kinematics(chrono):
    t = chrono("point_kinematics.csv")
    p, pdt, pdt2 = t["p"], t["pdt"], t["pdt2"]
    for i in range(len(t)):
        B = moving(t, "B", i)
        fixed = tframe.MovingPoint(pos=p[i]) >> B
        close(fixed.vel, t["spd_fixed_l2p"][i])
        close(fixed.acc, t["acc_fixed_l2p"][i])
        mov = tframe.MovingPoint(pos=p[i], vel=pdt[i], acc=pdt2[i])
        out = mov >> B
        close(out.vel, t["spd_moving_l2p"][i])
        close(out.acc, t["acc_moving_l2p"][i])
        assert np.array_equal(B.apply(mov).acc, out.acc)
        back = mov << B
        close(back.vel, t["spd_p2l"][i])
        close(back.acc, t["acc_p2l"][i])


def test_chain(chrono):
    frames = chrono("chain_frames.csv")
    result = chrono("chain_result.csv")
    cases = frames.col("case").astype(int)
    slots = frames.col("slot").astype(int)
    inverted = frames.col("inverted").astype(int)
    n = len(result)
    # as batches: one MovingFrameBatch per slot, 64 cases each
    X = inputs(frames, "X")
    per_slot = []
    for s in range(8):
        rows = np.flatnonzero(slots == s)
        rows = rows[np.argsort(cases[rows])]
        per_slot.append((tframe.MovingFrameBatch(**{k: a[rows] for k, a in X.items()}), inverted[rows[0]]))
    acc = per_slot[0][0]
    for b, inv in per_slot[1:]:
        acc = acc << b if inv else acc >> b
    check_batch(result, acc, "R")
    # scalar, case by case
    for c in range(0, n, 7):
        rows = np.flatnonzero(cases == c)
        rows = rows[np.argsort(slots[rows])]
        cum = None
        for r in rows:
            f = tframe.MovingFrame(**{k: a[r] for k, a in X.items()})
            g = ~f if inverted[r] else f
            cum = g if cum is None else cum >> g
        close(cum.pos, result["R_pos"][c], 1e-11)
        close(cum.vel, result["R_posdt"][c], 1e-11)
        close(result["p8"][c] >> cum, result["p8_in6"][c], 1e-11)
        mp = tframe.MovingPoint(pos=result["p8"][c]) >> cum
        close(mp.vel, result["p8_spd_in6"][c], 1e-11)
        close(mp.acc, result["p8_acc_in6"][c], 1e-11)
