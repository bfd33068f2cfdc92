"""tframe over dask arrays: lazily, chunk by chunk, on any scheduler.

    import dask.array as da, tframe, tframe.dask
    x = da.from_zarr(...)                 # (N, 3), chunked along its first axis
    y = tframe.dask.apply(x, f)           # lazy; y.compute() equals f.apply(x.compute()) bit for bit
    z = tframe.dask.deskew(x, t, traj, t_ref=t0)            # = tframe.deskew(...) bit for bit
    c = tframe.dask.forward(robot, q, frame="tool0")        # (M, 21) = robot.forward(...).to_array()
    m = tframe.dask.lookup(graph, t, "lidar", "world")      # (N, 21) = graph.lookup(...).to_array()
    x = tframe.dask.read_ply("big.ply", ("x", "y", "z"))   # a binary PLY, one range of records per task
    tframe.dask.to_ply("out.ply", tframe.dask.apply(x, f))  # each task writes its records in place

Each chunk goes through the same kernel as f.apply (one formula per point, so the
result does not depend on the chunking). On a distributed worker, tframe caps its
TBB threads at the worker's thread budget (the nanny caps OpenMP and MKL, not TBB).
"""
import errno
import os
import pickle
import re
import secrets
import stat

import numpy as np

from . import _tframe

__all__ = ["apply", "apply_inverse", "deskew", "forward", "lookup", "read_ply", "to_ply"]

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


def _check_rows(x, where, cols=3, name="the array"):
    import dask.array as da
    if not isinstance(x, da.Array):
        raise TypeError(f"{where}: expected a dask array, got {type(x).__name__}")
    if x.ndim != 2 or (cols is not None and x.shape[1] != cols):
        want = f"(N, {cols})" if cols is not None else "(N, n)"
        raise ValueError(f"{where}: {name} must have shape {want}, got shape {x.shape}")
    if len(x.chunks[1]) != 1:
        raise ValueError(f"{where}: {name} must be chunked along its first axis only "
                         f"(chunks {x.chunks[1]} along the second; x.rechunk({{1: -1}}) merges them)")
    if x.dtype not in (np.float32, np.float64):
        raise TypeError(f"{where}: {name} must be float32 or float64, got {x.dtype}")


def _check(x, frame, where):
    _check_rows(x, where)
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


def _aligned(a, chunks, where, name, ndim):
    """a (a dask or numpy array) as a dask array chunked as `chunks` along its first axis."""
    import dask.array as da
    if not isinstance(a, da.Array):
        a = np.asarray(a)
    if a.ndim != ndim or a.shape[0] != sum(chunks):
        raise ValueError(f"{where}: {name} must have {sum(chunks)} rows (one per row of the first array), "
                         f"got shape {a.shape}")
    if not isinstance(a, da.Array):
        a = da.from_array(a, chunks=(chunks,) + (-1,) * (ndim - 1))
    if a.chunks[0] != chunks or (ndim == 2 and len(a.chunks[1]) != 1):
        a = a.rechunk((chunks,) + (-1,) * (ndim - 1))
    return a


_INDEX = re.compile(r"\(index (\d+)\)")


def _deskew_block(points, times, traj, sensor_in_body, t_ref, to_world, block_info=None):
    _cap_threads_to_worker()
    try:
        return _tframe.deskew(points, times.reshape(-1), traj, sensor_in_body=sensor_in_body, t_ref=t_ref,
                              to_world=to_world)
    except ValueError as e:
        # The C++ message names the point by its index in this chunk: name it in the array.
        start = block_info[0]["array-location"][0][0] if block_info else 0
        message = _INDEX.sub(lambda m: f"(index {int(m.group(1)) + start})", str(e), count=1)
        if message == str(e):
            raise
        raise type(e)(message) from None


def deskew(points, point_times, traj, sensor_in_body=None, t_ref=None, to_world=False):
    """tframe.deskew chunk by chunk: points (N, 3) a dask array chunked along its first
    axis, point_times (N,) float64 (dask or numpy; rechunked to the points' chunks). A
    lazy (N, 3) array of the points' chunks, equal bit for bit to tframe.deskew on the
    whole (each point's result depends on its own time only)."""
    import dask.array as da
    where = "tframe.dask.deskew"
    _check_rows(points, where, name="points")
    if not isinstance(traj, (_tframe.Trajectory, _tframe.Trajectory32)):
        raise TypeError(f"{where}: traj must be a tframe.Trajectory or Trajectory32, got {type(traj).__name__}")
    if points.dtype != traj.dtype:
        raise TypeError(f"{where}: points must be {traj.dtype} (the trajectory's dtype), got {points.dtype}")
    if not to_world and t_ref is None:
        raise TypeError(f"{where}: t_ref is needed (or to_world=True)")
    times = _aligned(point_times, points.chunks[0], where, "point_times", 1)
    if times.dtype != np.float64:
        raise TypeError(f"{where}: point_times must be float64 (seconds), got {times.dtype}")
    # map_blocks, for block_info (the chunk's place: errors name a point by its index in
    # the whole array); the times as (N, 1), broadcast against the points' columns.
    return da.map_blocks(_deskew_block, points, times[:, None], traj=traj, sensor_in_body=sensor_in_body,
                         t_ref=t_ref, to_world=to_world, dtype=points.dtype,
                         meta=np.empty((0, 3), dtype=points.dtype))


def _forward_block(q, qd, qdd, robot, frame, base):
    _cap_threads_to_worker()
    return robot.forward(q, qd, qdd, frame=frame, base=base).to_array()


def forward(robot, q, qd=None, qdd=None, frame=None, base=None):
    """Robot forward kinematics chunk by chunk: q (M, n) a dask array chunked along its
    first axis (qd, qdd likewise, or None). A lazy (M, 21) array of the stored components
    of χ_{frame,(base)} (MovingFrameBatch.to_array() columns: pos, quat_wxyz, vel, rot_dt,
    acc, rot_dtdt), equal bit for bit to robot.forward(q, qd, qdd, frame=frame,
    base=base).to_array(); MovingFrameBatch.from_array(result) is the batch."""
    import dask.array as da
    where = "tframe.dask.forward"
    if not isinstance(robot, (_tframe.Robot, _tframe.Robot32)):
        raise TypeError(f"{where}: expected a tframe.Robot or Robot32, got {type(robot).__name__}")
    if not isinstance(frame, str):
        raise TypeError(f"{where}: frame must be the name of a link")
    n, nv = len(robot.q_names), robot.dof  # q's columns; qd's and qdd's (a floating joint: 7 and 6)
    _check_rows(q, where, cols=n, name="q")
    if q.dtype != robot.dtype:
        raise TypeError(f"{where}: q must be {robot.dtype} (the robot's dtype), got {q.dtype}")
    robot.forward(np.zeros((0, n), robot.dtype), frame=frame, base=base)  # an unknown link: RobotError now
    args = [q, "ij"]
    for name, a in (("qd", qd), ("qdd", qdd)):
        if a is None:
            args += [None, None]
        else:
            a = _aligned(a, q.chunks[0], where, name, 2)
            if a.shape[1] != nv or a.dtype != q.dtype:
                raise ValueError(f"{where}: {name} must be ({q.shape[0]}, {nv}) {q.dtype}, got {a.shape} {a.dtype}")
            args += [a, "il"]
    return da.blockwise(_forward_block, "ik", *args, robot=robot, frame=frame, base=base,
                        new_axes={"k": 21}, concatenate=True, dtype=q.dtype,
                        meta=np.empty((0, 21), dtype=q.dtype))


_graphs_received = 0   # on a worker: the graphs it has rebuilt (tests)


def _rebuild_graph(state):
    global _graphs_received
    _graphs_received += 1
    return _Shipped(pickle.loads(state), state)


class _Shipped:
    """A graph as one value of a task graph: pickles as its pickled texts, rebuilt once
    where it is received (a worker keeps the value for every task that needs it)."""

    def __init__(self, graph, state):
        self.graph, self.state = graph, state

    def __reduce__(self):
        return _rebuild_graph, (self.state,)


def _lookup_block(shipped, times, frame, base, poses, start):
    _cap_threads_to_worker()
    graph = shipped.graph
    try:
        b = graph.lookup_poses(frame, base, times) if poses else graph.lookup(frame, base, times)
    except ValueError as e:
        # The C++ message names the time by its index in this chunk: name it in the array.
        message = _INDEX.sub(lambda m: f"(index {int(m.group(1)) + start})", str(e), count=1)
        if message == str(e):
            raise
        raise type(e)(message) from None
    return b.to_array()


def lookup(graph, times, frame=None, base=None, poses=False):
    """FrameGraph.lookup chunk by chunk: times (N,) float64 seconds, a dask array (any
    chunks along its one axis) or a numpy array (one chunk). A lazy (N, 21) array of the
    stored components of χ_{frame,(base)}(t_i) (MovingFrameBatch.to_array() columns),
    or with poses=True (N, 7) (FrameBatch.to_array(): pos, quat_wxyz), in the graph's
    dtype, equal bit for bit to graph.lookup(frame, base, times).to_array() on the whole
    (each time's result depends on that time alone). frame and base default to the
    graph file's "from" and "to". The graph (a FrameGraph or FrameGraph32, or the path
    of a graph file, loaded here) is one value of the task graph that every chunk's task
    depends on: a distributed worker receives and rebuilds it once (it pickles as the
    texts it was loaded from), however many chunks it computes."""
    import dask.array as da
    from dask.base import tokenize
    from dask.highlevelgraph import HighLevelGraph
    where = "tframe.dask.lookup"
    if isinstance(graph, (str, bytes, os.PathLike)):
        graph = _tframe.FrameGraph.load(os.fsdecode(graph))
    if not isinstance(graph, (_tframe.FrameGraph, _tframe.FrameGraph32)):
        raise TypeError(f"{where}: expected a tframe.FrameGraph or FrameGraph32 (or a graph file's path), "
                        f"got {type(graph).__name__}")
    frame = graph.default_from if frame is None else frame
    base = graph.default_to if base is None else base
    if not isinstance(frame, str) or not isinstance(base, str):
        raise TypeError(f"{where}: frame and base must be frame names (the graph file gives no \"from\"/\"to\")")
    if not isinstance(times, da.Array):
        times = np.asarray(times)
        if times.ndim == 1:
            times = da.from_array(times, chunks=(max(1, times.shape[0]),))
    if times.ndim != 1:
        raise ValueError(f"{where}: times must have shape (N,), got shape {times.shape}")
    if times.dtype != np.float64:
        raise TypeError(f"{where}: times must be float64 (seconds), got {times.dtype}")
    if any(np.isnan(c) for c in times.chunks[0]):
        raise ValueError(f"{where}: times has unknown chunk sizes (call times.compute_chunk_sizes() first)")
    graph.lookup_poses(frame, base, np.zeros(0))  # an unknown frame, two trees: FrameGraphError now
    k = 7 if poses else 21
    state = pickle.dumps(graph)  # (what a worker receives: once, as the graph's own key)
    graph_key = "tframe-graph-" + tokenize(state)
    name = "tframe-lookup-" + tokenize(graph_key, times.name, frame, base, bool(poses))
    dsk = {graph_key: _Shipped(graph, state)}
    start = 0
    for i, n in enumerate(times.chunks[0]):
        dsk[(name, i, 0)] = (_lookup_block, graph_key, (times.name, i), frame, base, bool(poses), start)
        start += n
    layer = HighLevelGraph.from_collections(name, dsk, dependencies=(times,))
    return da.Array(layer, name, (times.chunks[0], (k,)), dtype=graph.dtype, meta=np.empty((0, k), dtype=graph.dtype))


# ---- PLY files far larger than memory: a range of records per task ----

def _ply_columns(header, path, element, names, where):
    """The element's record count and the common dtype of the named scalar properties."""
    elements = {e["name"]: e for e in header["elements"]}
    if element not in elements:
        raise ValueError(f"{where}: {path}: no element '{element}' (the file has {', '.join(elements) or 'none'})")
    props = {name: (dtype, is_list) for name, dtype, is_list in elements[element]["properties"]}
    dtypes = []
    for n in names:
        if n not in props:
            raise ValueError(f"{where}: {path}: element '{element}' has no property '{n}' "
                             f"(it has {', '.join(props) or 'none'})")
        if props[n][1]:
            raise TypeError(f"{where}: {path}: '{element}.{n}' is a list property: only scalar properties make "
                            "an array")
        dtypes.append(props[n][0])
    if len(set(dtypes)) > 1:
        raise TypeError(f"{where}: {path}: the properties {', '.join(names)} have different types "
                        f"({', '.join(dtypes)}): read them as separate arrays")
    return elements[element]["count"], np.dtype(dtypes[0])


def _read_block(path, element, names, start, stop, single):
    records = _tframe.read_ply_records(path, element, start, stop)
    return records[names[0]] if single else np.stack([records[n] for n in names], axis=1)


def read_ply(path, properties=("x", "y", "z"), element="vertex", chunk_records=4_000_000):
    """Scalar properties of one element of a binary PLY file as a lazy dask array: (N, k)
    for k names (one dtype), (N,) for one name given as a string. One task per chunk of
    chunk_records records, each reading only its range (tframe.read_ply_records, the C++
    PlyReader::seek): the file may be far larger than memory. The element and those
    before it must have no list properties; an ascii file is a PlyError. The values are
    tframe.read_ply's, bit for bit."""
    import dask.array as da
    from dask.base import tokenize
    from dask.highlevelgraph import HighLevelGraph
    where = "tframe.dask.read_ply"
    path = os.fsdecode(path)   # a str, bytes or os.PathLike
    single = isinstance(properties, str)
    names = (properties,) if single else tuple(properties)
    if not names:
        raise ValueError(f"{where}: give at least one property")
    if int(chunk_records) < 1:
        raise ValueError(f"{where}: chunk_records must be at least 1, got {chunk_records}")
    chunk_records = int(chunk_records)
    header = _tframe.read_ply_header(path)
    count, dtype = _ply_columns(header, path, element, names, where)
    _tframe.read_ply_records(path, element, 0, 0)   # ascii, or lists before the element: PlyError now
    starts = list(range(0, count, chunk_records)) or [0]
    sizes = tuple(min(chunk_records, count - s) for s in starts)
    st = os.stat(path)
    name = "tframe-read-ply-" + tokenize(path, st.st_size, st.st_mtime_ns, element, names, chunk_records)
    dsk = {}
    for i, (s, n) in enumerate(zip(starts, sizes)):
        key = (name, i) if single else (name, i, 0)
        dsk[key] = (_read_block, path, element, names, s, s + n, single)
    chunks = (sizes,) if single else (sizes, (len(names),))
    meta = np.empty((0,) if single else (0, len(names)), dtype=dtype)
    return da.Array(HighLevelGraph.from_collections(name, dsk, dependencies=()), name, chunks, dtype=dtype, meta=meta)


# ---- the output file: the rules of the C++ OutputFile (docs/robustness.md §1) ----

def _inspect_output(path, changed=""):
    """The output path's lstat now (None: no file): a regular file or a symbolic link is
    replaced, anything else is the C++ OutputFile's RuntimeError."""
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return None
    except OSError as e:
        raise RuntimeError(f"{path}: cannot inspect the output: {e.strerror}{changed}") from e
    if stat.S_ISDIR(st.st_mode):
        raise RuntimeError(f"{path}: is a directory{changed}")
    if not stat.S_ISREG(st.st_mode) and not stat.S_ISLNK(st.st_mode):
        raise RuntimeError(f"{path}: exists and is not a regular file (a FIFO, socket or device); tframe "
                           f"replaces only regular files{changed}")
    return st


def _check_output(path):
    if not path:
        raise RuntimeError("output path is empty")
    if path.endswith("/"):
        raise RuntimeError(f"{path}: is a directory name, not a file name")
    _inspect_output(path)


def _create_temporary(path):
    """A new hidden file next to the output, as the C++ OutputFile makes it: the output's
    name cut to 200 bytes (so a name up to NAME_MAX works), 16 random hex digits,
    O_EXCL and O_NOFOLLOW (never an existing file or a link), mode 0666 (the umask
    applies). Returns (its name as bytes, an fd open for writing)."""
    raw = os.fsencode(path)
    slash = raw.rfind(b"/")
    directory = raw[:slash] if slash > 0 else (b"/" if slash == 0 else b".")
    stem = directory + b"/." + raw[slash + 1:][:200] + b".tframe-"
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC
    for _ in range(100):
        name = stem + secrets.token_hex(8).encode()
        try:
            return name, os.open(name, flags, 0o666)
        except FileExistsError:
            continue
        except OSError as e:
            raise RuntimeError(f"{path}: cannot create a temporary file in its directory: {e.strerror}") from e
    raise RuntimeError(f"{path}: cannot create a temporary file in its directory: {os.strerror(errno.EEXIST)}")


def _write_all(fd, data, offset, path):
    """data at offset of fd; an OSError is the C++ writer's message, naming the output."""
    view = memoryview(data).cast("B") if data.nbytes else b""
    try:
        while len(view):
            n = os.pwrite(fd, view, offset)
            if n == 0:
                raise OSError(errno.EIO, os.strerror(errno.EIO))
            view, offset = view[n:], offset + n
    except OSError as e:
        raise RuntimeError(f"{path}: cannot write: {e.strerror}") from e


def _commit(fd, tmp, path, size):
    """The temporary, of size bytes, in place of the output: the replaced file's mode,
    owner and group carried over (set-user/group-ID bits dropped if the owner cannot
    be kept), flushed to its device, renamed over the output."""
    old = _inspect_output(path, " (it changed while the output was written)")
    try:
        os.ftruncate(fd, size)
        if old is not None and stat.S_ISREG(old.st_mode):
            mode = stat.S_IMODE(old.st_mode)
            try:
                os.fchown(fd, old.st_uid, old.st_gid)
            except OSError:
                mode &= ~(stat.S_ISUID | stat.S_ISGID)
            os.fchmod(fd, mode)
        os.fsync(fd)
    except OSError as e:
        raise RuntimeError(f"{path}: cannot write: {e.strerror}") from e
    try:
        os.replace(tmp, path)
    except OSError as e:
        raise RuntimeError(f"{path}: cannot put the file in place: {e.strerror}") from e


def _write_block(block, tmp, path, offset, dtype, shape):
    # The header promised dtype and this chunk's shape: a block that computes to anything
    # else (a map_blocks with a wrong meta) is an error, never bytes of another layout.
    if tuple(block.shape) != tuple(shape) or block.dtype != dtype:
        raise ValueError(f"tframe.dask.to_ply: a chunk computed to shape {tuple(block.shape)} and dtype "
                         f"{block.dtype}, the array declares {tuple(shape)} and {dtype}")
    data = np.ascontiguousarray(block, dtype=np.dtype(dtype).newbyteorder("<"))
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_NOFOLLOW | os.O_CLOEXEC)
    except OSError as e:
        raise RuntimeError(f"{path}: cannot write: {e.strerror}") from e
    try:
        _write_all(fd, data, offset, path)
    finally:
        os.close(fd)
    return data.nbytes


def to_ply(path, x, properties=("x", "y", "z"), element="vertex", comments=None):
    """Writes a dask array, (N, k) with one property name per column or (N,) with one
    name, as a binary_little_endian PLY file of one element, computing it chunk by chunk:
    each task writes its records at their offset in the file (no chunk is gathered), on
    any scheduler whose workers see the same file system. The file is
    tframe.write_ply(path, {element: {name: column}}, comments=comments) byte for byte,
    and follows the C++ OutputFile's rules: it appears complete or not at all (written
    under a temporary name, then renamed), an existing output keeps its mode, and an
    output that is not a regular file is refused before anything is computed.
    Returns the path."""
    import dask
    import dask.array as da
    where = "tframe.dask.to_ply"
    path = os.fsdecode(path)   # a str, bytes or os.PathLike
    if not isinstance(x, da.Array):
        raise TypeError(f"{where}: expected a dask array, got {type(x).__name__}")
    names = (properties,) if isinstance(properties, str) else tuple(properties)
    k = 1 if x.ndim == 1 else (x.shape[1] if x.ndim == 2 else None)
    if k is None or len(names) != k:
        raise ValueError(f"{where}: x must have shape (N,) for one property or (N, {len(names)}) for "
                         f"{len(names)}, got shape {x.shape}")
    for i, n in enumerate(names):
        if n in names[:i]:
            raise ValueError(f"{where}: property '{n}' appears twice in element '{element}'")
    if any(np.isnan(c) for c in x.chunks[0]):
        raise ValueError(f"{where}: x has unknown chunk sizes (call x.compute_chunk_sizes() first)")
    if x.ndim == 2 and len(x.chunks[1]) != 1:
        x = x.rechunk({1: -1})
    header = {"format": "binary_little_endian", "comments": list(comments or []),
              "elements": [{"name": element, "count": int(x.shape[0]),
                            "properties": [(n, x.dtype.name) for n in names]}]}
    head = _tframe._ply_header_text(header, path)   # the C++ writer's header; a dtype PLY lacks: TypeError
    _check_output(path)                             # before anything is computed or written
    record = x.dtype.itemsize * k
    size = len(head) + record * int(x.shape[0])
    tmp, fd = _create_temporary(path)
    try:
        try:
            _write_all(fd, np.frombuffer(head, np.uint8), 0, path)
            offsets = np.concatenate([[0], np.cumsum(x.chunks[0])])[:-1]
            blocks = x.to_delayed().ravel()
            shapes = [(n,) if x.ndim == 1 else (n, k) for n in x.chunks[0]]
            dask.compute(*[dask.delayed(_write_block)(b, tmp, path, len(head) + record * int(o), x.dtype, sh)
                           for b, o, sh in zip(blocks, offsets, shapes)])
            _commit(fd, tmp, path, size)
        finally:
            os.close(fd)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path
