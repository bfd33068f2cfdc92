"""tframe: the kinematics of moving frames (Tasora's T algebra) over numpy arrays.

    import numpy as np, tframe
    f = tframe.Frame(pos=(1, 2, 3), quat_wxyz=(w, x, y, z))   # w first
    q = f.apply(P)            # P (N, 3) or (3,), float32 or float64 -> same shape and dtype
    q = P >> f                # the same
    c = a >> b; d = a << b; i = ~a
    v = tframe.Points.view(a) # a (3, N) C-contiguous: no copy
    v >>= f                   # transforms a in place

Names ending in 32 are the float32 variants. See docs/python.md.
"""
from ._tframe import (  # noqa: F401
    Frame, MovingFrame, MovingPoint, read_ply, write_ply, PlyError,
    Frame32, MovingFrame32, MovingPoint32,
    FrameBatch, MovingFrameBatch, FrameBatch32, MovingFrameBatch32,
    Points, Points32,
    set_num_threads, get_num_threads, active_isa,
)

__all__ = [
    "Frame", "MovingFrame", "MovingPoint", "read_ply", "write_ply", "PlyError",
    "Frame32", "MovingFrame32", "MovingPoint32",
    "FrameBatch", "MovingFrameBatch", "FrameBatch32", "MovingFrameBatch32",
    "Points", "Points32",
    "set_num_threads", "get_num_threads", "active_isa",
]
