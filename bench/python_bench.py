#!/usr/bin/python3
"""The Python targets of issue 14, paired as bench/paired.hpp pairs C++ rows: the two
sides alternate (base, subject, then subject, base) in rounds, and each round gives one
ratio t_base / t_subject; the report is the median and the range of those ratios, so
both sides see the same (shared, noisy) machine.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--rounds 9] [--dask]

1 TBB thread unless said (tframe.set_num_threads(1)); numpy's BLAS is capped to 1
thread too (OPENBLAS_NUM_THREADS etc. are set before numpy is imported).

Every tframe row also has its roof: a numpy copy moving the same bytes per element
(read + written, as the row's call must move them; a fresh output where the call makes
one, so both pay its first touch), paired with the call in the same run. Its ratio
t_copy / t_call is the fraction of the memory roof the call reaches ("of roof").
"""
import argparse
import os
import time

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402
import tframe  # noqa: E402


def per_call(fn, min_time=0.05):
    """Seconds per call of fn: as many calls as fill min_time (at least 1)."""
    reps, t = 0, 0.0
    t0 = time.perf_counter()
    while True:
        fn()
        reps += 1
        t = time.perf_counter() - t0
        if t >= min_time:
            return t / reps


def paired(base, subject, rounds, min_time=0.05):
    base(), subject()  # warm up (first touch, caches)
    tb, ts, r = [], [], []
    for k in range(rounds):
        if k % 2:
            s = per_call(subject, min_time)
            b = per_call(base, min_time)
        else:
            b = per_call(base, min_time)
            s = per_call(subject, min_time)
        tb.append(b), ts.append(s), r.append(b / s)
    return {"base_s": float(np.median(tb)), "subject_s": float(np.median(ts)), "ratio": float(np.median(r)),
            "min": float(min(r)), "max": float(max(r))}


def show(name, res, target=None, unit="x"):
    t = f"  (target >= {target}{unit})" if target is not None else ""
    print(f"{name:<58} ratio {res['ratio']:6.2f}  [{res['min']:.2f}, {res['max']:.2f}]  "
          f"base {res['base_s'] * 1e3:9.3f} ms  subject {res['subject_s'] * 1e3:9.3f} ms{t}", flush=True)


def roof(n, bytes_per_item, fresh, dtype=np.float32):
    """A copy moving bytes_per_item per item (half read, half written) for n items: into
    a new array when fresh (as a call that returns a new array), else into a fixed one."""
    k = max(1, bytes_per_item // (2 * np.dtype(dtype).itemsize))
    src = np.ones((n, k), dtype)
    dst = np.empty_like(src)
    return (lambda: src.copy()) if fresh else (lambda: np.copyto(dst, src))


def show_roof(name, bytes_per_item, res, roof_is=None):
    roof_is = roof_is or f"a copy of {bytes_per_item} B/item read + written"
    print(f"  roof of {name} ({roof_is}): the call at "
          f"{100 * res['ratio']:.0f} % of it [{100 * res['min']:.0f}, {100 * res['max']:.0f}] "
          f"(roof {res['base_s'] * 1e3:.3f} ms, call {res['subject_s'] * 1e3:.3f} ms)", flush=True)


def frame32():
    return tframe.Frame32(pos=(0.5, -1.0, 2.0), quat_wxyz=(0.9, 0.1, -0.3, 0.2))


def bench_apply(n, rounds):
    rng = np.random.default_rng(1)
    P = rng.normal(size=(n, 3)).astype(np.float32)
    f = frame32()
    R, t = f.rotmat, f.pos
    out = np.empty_like(P)
    show(f"numpy P @ R.T + t  vs  f.apply(P), (N, 3) float32, N={n:.0e}",
         paired(lambda: P @ R.T + t, lambda: f.apply(P), rounds), 3)
    show(f"numpy P @ R.T + t  vs  f.apply(P, out=Q), N={n:.0e}",
         paired(lambda: P @ R.T + t, lambda: f.apply(P, out=out), rounds))
    show_roof("f.apply(P) (new output)", 24, paired(roof(n, 24, True), lambda: f.apply(P), rounds))
    show_roof("f.apply(P, out=Q)", 24, paired(roof(n, 24, False), lambda: f.apply(P, out=out), rounds))


def bench_inplace(n, rounds):
    rng = np.random.default_rng(2)
    P = rng.normal(size=(n, 3)).astype(np.float32)
    A = np.ascontiguousarray(P.T)           # (3, N)
    v = tframe.Points.view(A)
    f = frame32()
    R, t = f.rotmat, f.pos

    def inplace():
        nonlocal v
        v >>= f

    show(f"numpy P @ R.T + t  vs  v >>= f on a (3, N) view, N={n:.0e}", paired(lambda: P @ R.T + t, inplace, rounds), 8)
    # The same C++ call on the same memory, timed in C++ (tframe._bench_inplace: one call
    # of view >>= f per repetition, no Python in between).
    cpp = lambda: tframe._tframe._bench_inplace(A, f, 1)  # noqa: E731
    show(f"C++ view >>= f  vs  Python v >>= f, same memory, N={n:.0e}", paired(cpp, inplace, rounds), "1/1.2 = 0.83")
    # in place: 12 B read and 12 B written per point, as numpy's in-place multiply moves them
    show_roof("v >>= f (in place)", 24, paired(lambda: np.multiply(A, np.float32(1), out=A), inplace, rounds))


def bench_rotations(m, rounds):
    from scipy.spatial.transform import Rotation
    rng = np.random.default_rng(3)
    qa, qb = rng.normal(size=(m, 4)), rng.normal(size=(m, 4))
    A = tframe.MovingFrameBatch(pos=rng.normal(size=(m, 3)), quat_wxyz=qa, vel=rng.normal(size=(m, 3)),
                                ang_vel_local=rng.normal(size=(m, 3)))
    B = tframe.MovingFrameBatch(pos=rng.normal(size=(m, 3)), quat_wxyz=qb, vel=rng.normal(size=(m, 3)),
                                ang_vel_local=rng.normal(size=(m, 3)))
    ra = [Rotation.from_quat(q[[1, 2, 3, 0]]) for q in qa]
    rb = [Rotation.from_quat(q[[1, 2, 3, 0]]) for q in qb]
    RA, RB = Rotation.from_quat(qa[:, [1, 2, 3, 0]]), Rotation.from_quat(qb[:, [1, 2, 3, 0]])
    show(f"Python loop of SciPy Rotation products  vs  A >> B (moving, float64), M={m:.0e}",
         paired(lambda: [b * a for a, b in zip(ra, rb)], lambda: A >> B, rounds), 20)
    show(f"SciPy vectorized RB * RA (rotations only)  vs  A >> B (moving), M={m:.0e}",
         paired(lambda: RB * RA, lambda: A >> B, rounds))
    # two batches of 21 float64 components read, one written (new): 504 B per element
    show_roof("A >> B (moving, float64)", 504, paired(roof(m, 504, True, np.float64), lambda: A >> B, rounds))


def bench_trajectory(knots, n, rounds):
    """Cubic trajectory eval against SciPy at the same times: CubicSpline (natural) for
    position, velocity, acceleration and RotationSpline for rotation, angular rate and
    acceleration (body frame, as tframe's ω, α local) — six SciPy evaluations against one
    eval, which returns a MovingFrameBatch (float64, 1 thread)."""
    from scipy.interpolate import CubicSpline
    from scipy.spatial.transform import Rotation, RotationSpline
    rng = np.random.default_rng(4)
    t = np.cumsum(rng.uniform(0.05, 0.15, knots))
    pos = np.cumsum(rng.normal(size=(knots, 3)) * 0.1, axis=0)
    rv = np.cumsum(rng.normal(size=(knots, 3)) * 0.05, axis=0)
    R = Rotation.from_rotvec(rv)
    xyzw = R.as_quat()
    traj = tframe.Trajectory(t, tframe.FrameBatch(pos=pos, quat_wxyz=xyzw[:, [3, 0, 1, 2]]), interp="cubic")
    times = np.sort(rng.uniform(t[0], t[-1], n))
    cs, rs = CubicSpline(t, pos, bc_type="natural"), RotationSpline(t, R)

    def scipy_all():
        return cs(times), cs(times, 1), cs(times, 2), rs(times), rs(times, 1), rs(times, 2)

    show(f"SciPy CubicSpline + RotationSpline (6 evals)  vs  traj.eval(t), {knots} knots, N={n:.0e}",
         paired(scipy_all, lambda: traj.eval(times), rounds))
    show(f"SciPy cs(t) + rs(t) (poses only)  vs  traj.eval_poses(t), N={n:.0e}",
         paired(lambda: (cs(times), rs(times)), lambda: traj.eval_poses(times), rounds))
    # a time read (8 B) and 21 float64 components written (168 B) per sample
    show_roof("traj.eval(t) (float64)", 176, paired(roof(n, 176, True, np.float64), lambda: traj.eval(times), rounds))


def bench_dask(n, rounds):
    import dask.array as da
    import distributed
    import tframe.dask
    f = frame32()
    chunk = 2_000_000
    # chunks made by the workers (no transfer of the input: a materialized fill, not
    # da.ones' zero-stride trick), reduced there: the measured time is the fill, the
    # transform and the scheduler; the second row is the fill and reduction alone
    calls = iter(range(1, 1 << 30))

    def graphs():
        # a new fill value per call gives new task keys: nothing is served from a
        # worker's memory of the previous call
        x = da.zeros((n, 3), chunks=(chunk, 3), dtype=np.float32) + np.float32(next(calls))
        return tframe.dask.apply(x, f).sum(axis=0), x.sum(axis=0)

    clusters = {}
    for k in (1, 2):
        clusters[k] = distributed.Client(distributed.LocalCluster(
            processes=True, n_workers=k, threads_per_worker=1, dashboard_address=None, host="127.0.0.1"),
            set_as_default=False)
    run = {k: (lambda c=c: c.compute(graphs()[0]).result()) for k, c in clusters.items()}
    show(f"Dask 1 worker  vs  2 workers: tframe.dask.apply, N={n:.0e}", paired(run[1], run[2], rounds, 0.0), 1.5)
    runf = {k: (lambda c=c: c.compute(graphs()[1]).result()) for k, c in clusters.items()}
    show(f"Dask 1 worker  vs  2 workers: the chunk fill alone, N={n:.0e}", paired(runf[1], runf[2], rounds, 0.0))
    # the roof of the 2-worker row: the same graph without the transform
    show_roof("tframe.dask.apply on 2 workers", 24, paired(runf[2], run[2], rounds, 0.0),
              "the same graph without the transform: fill and sum")
    for c in clusters.values():
        cluster = c.cluster
        c.close()
        cluster.close()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--n", type=float, default=1e7)
    ap.add_argument("--dask", action="store_true", help="also the Dask rows (10^8 points, two clusters)")
    ap.add_argument("--dask-n", type=float, default=1e8)
    ap.add_argument("--only-dask", action="store_true")
    a = ap.parse_args()
    tframe.set_num_threads(1)
    print(f"tframe {tframe.active_isa()}, 1 TBB thread, {a.rounds} rounds; ratio = t_base / t_subject, "
          f"median [min, max] over rounds", flush=True)
    if not a.only_dask:
        bench_apply(int(a.n), a.rounds)
        bench_inplace(int(a.n), a.rounds)
        bench_rotations(10_000, a.rounds)
        bench_trajectory(1_000, 100_000, a.rounds)
    if a.dask or a.only_dask:
        tframe.set_num_threads(None)
        bench_dask(int(a.dask_n), max(5, a.rounds // 2))


if __name__ == "__main__":
    main()
