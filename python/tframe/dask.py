"""tframe over dask arrays: lazily, chunk by chunk, on any scheduler.

    import dask.array as da, tframe, tframe.dask
    x = da.from_zarr(...)                 # (N, 3), chunked along its first axis
    y = tframe.dask.apply(x, f)           # lazy; y.compute() equals f.apply(x.compute()) bit for bit

Each chunk goes through the same kernel as f.apply (one formula per point, so the
result does not depend on the chunking). On a distributed worker, tframe caps its
TBB threads at the worker's thread budget (the nanny caps OpenMP and MKL, not TBB).
"""
import numpy as np

from . import _tframe

__all__ = ["apply", "apply_inverse"]

_SINGLE = (_tframe.Frame, _tframe.MovingFrame, _tframe.Frame32, _tframe.MovingFrame32)
_capped = None


def _cap_threads_to_worker():
    global _capped
    try:
        from distributed import get_worker
        n = get_worker().state.nthreads if hasattr(get_worker(), "state") else get_worker().nthreads
    except (ImportError, ValueError, AttributeError):
        return
    if _capped != n:
        _tframe.set_num_threads(max(1, int(n)))
        _capped = n


def _block(block, frame, inverse):
    _cap_threads_to_worker()
    return frame.apply_inverse(block) if inverse else frame.apply(block)


def _check(x, frame, where):
    import dask.array as da
    if not isinstance(x, da.Array):
        raise TypeError(f"{where}: expected a dask array, got {type(x).__name__}")
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f"{where}: the array must have shape (N, 3), got shape {x.shape}")
    if len(x.chunks[1]) != 1:
        raise ValueError(f"{where}: the array must be chunked along its first axis only "
                         f"(chunks {x.chunks[1]} along the second; x.rechunk({{1: 3}}) merges them)")
    if x.dtype not in (np.float32, np.float64):
        raise TypeError(f"{where}: the array must be float32 or float64, got {x.dtype}")
    if not isinstance(frame, _SINGLE):
        raise TypeError(f"{where}: expected a tframe Frame or MovingFrame (either precision), "
                        f"got {type(frame).__name__}")


def apply(x, frame):
    """Points (N, 3) given in frame's child, expressed in its parent: a lazy dask array
    of the same shape, chunks and dtype."""
    _check(x, frame, "tframe.dask.apply")
    return x.map_blocks(_block, frame, False, dtype=x.dtype, meta=np.empty((0, 3), dtype=x.dtype))


def apply_inverse(x, frame):
    """Points (N, 3) given in frame's parent, expressed in the frame: lazy, as apply."""
    _check(x, frame, "tframe.dask.apply_inverse")
    return x.map_blocks(_block, frame, True, dtype=x.dtype, meta=np.empty((0, 3), dtype=x.dtype))
