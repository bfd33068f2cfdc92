#!/usr/bin/python3
"""Reference values for tests/frame_graph_test.cpp: a joint table (joints.csv, 3 joints,
one with a .vel column) and SciPy's CubicSpline(bc_type="natural") of each column, with
its first and second derivatives, at the times of joints_at.csv (joints_ref.csv: t, then
per joint q, qd, qdd). For the joint with a .vel column, qd is the spline of that column
and qdd its derivative. Run: /usr/bin/python3 make_reference.py"""
import numpy as np
from scipy.interpolate import CubicSpline

rng = np.random.default_rng(20261223)
t = np.cumsum(rng.uniform(0.05, 0.3, 12))
a = np.sin(2 * t) + rng.normal(0, 0.05, t.size)
b = 0.5 * np.cos(3 * t) + 0.1 * t
c = rng.uniform(-1, 1, t.size)
cv = rng.uniform(-2, 2, t.size)
with open("joints.csv", "w") as f:
    f.write("# three joints; c has a velocity column\nt,a,b,c,c.vel\n")
    for row in zip(t, a, b, c, cv):
        f.write(",".join(repr(float(x)) for x in row) + "\n")
at = np.concatenate([t, rng.uniform(t[0], t[-1], 40)])
at.sort()
cols = []
for y, v in ((a, None), (b, None), (c, cv)):
    s = CubicSpline(t, y, bc_type="natural")
    if v is None:
        cols += [s(at), s(at, 1), s(at, 2)]
    else:
        sv = CubicSpline(t, v, bc_type="natural")
        cols += [s(at), sv(at), sv(at, 1)]
with open("joints_ref.csv", "w") as f:
    f.write("t,a,a.vel,a.acc,b,b.vel,b.acc,c,c.vel,c.acc\n")
    for i in range(at.size):
        f.write(",".join(repr(float(x)) for x in [at[i]] + [col[i] for col in cols]) + "\n")
