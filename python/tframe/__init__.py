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
    Frame, MovingFrame, MovingPoint, read_ply, write_ply, PlyError, read_ply_header, read_ply_records,
    read_pcd, write_pcd, PcdError,
    Frame32, MovingFrame32, MovingPoint32,
    FrameBatch, MovingFrameBatch, FrameBatch32, MovingFrameBatch32,
    Points, Points32,
    set_num_threads, get_num_threads, active_isa,
    outer, ArchiveError,
    Robot, Robot32, RobotError, FrameTreeError, load_urdf, parse_urdf, robot_from_dh,
    JointStates, JointStates32,
    Trajectory, Trajectory32, deskew, deskew_directions, deskew_moving,
    FrameGraph, FrameGraph32, FrameGraphError,
    Error, InputFileError, FormatError, TrajectoryError,
)
from .clouds import read_cloud, write_cloud  # noqa: F401

__all__ = [
    "Frame", "MovingFrame", "MovingPoint", "read_ply", "write_ply", "PlyError", "read_ply_header", "read_ply_records",
    "read_pcd", "write_pcd", "PcdError", "read_cloud", "write_cloud",
    "Frame32", "MovingFrame32", "MovingPoint32",
    "FrameBatch", "MovingFrameBatch", "FrameBatch32", "MovingFrameBatch32",
    "Points", "Points32",
    "set_num_threads", "get_num_threads", "active_isa",
    "outer", "ArchiveError",
    "Robot", "Robot32", "RobotError", "FrameTreeError", "load_urdf", "parse_urdf", "robot_from_dh",
    "JointStates", "JointStates32",
    "Trajectory", "Trajectory32", "deskew", "deskew_directions", "deskew_moving",
    "FrameGraph", "FrameGraph32", "FrameGraphError",
    "Error", "InputFileError", "FormatError", "TrajectoryError",
]



def _reduce_ex(self, protocol):
    # Protocols 0 and 1 reduce through copyreg._reduce_ex, which makes an instance of
    # pybind11's base class: a C++ exception that aborts the interpreter. Protocol 2's
    # reduction (copyreg.__newobj__ and the py::pickle state) pickles in every protocol.
    return object.__reduce_ex__(self, max(protocol, 2))


from . import _tframe

for _cls in vars(_tframe).values():
    if isinstance(_cls, type) and "__getstate__" in vars(_cls):   # the py::pickle classes
        _cls.__reduce_ex__ = _reduce_ex
del _cls


def _from_dh(dtype):
    def from_dh(rows, convention="standard", name="dh"):
        return robot_from_dh(rows, convention=convention, name=name, dtype=dtype)
    from_dh.__doc__ = (f"from_dh(rows, convention='standard', name='dh'): a {'Robot32' if dtype == 'float32' else 'Robot'} "
                       "(serial chain) from DH rows (a, alpha, d, theta[, 'revolute'|'prismatic'|'fixed']), lengths in "
                       "metres, angles in radians; convention 'standard' or 'modified' (Craig). As robot_from_dh.")
    return staticmethod(from_dh)


# Robot.from_dh(rows, convention="standard", name="dh"), as in C++ (Robot32 for float32).
Robot.from_dh = _from_dh("float64")
Robot32.from_dh = _from_dh("float32")

from ._tframe import FrameMismatch, set_mismatch_policy  # noqa: F401

__all__ += ["Named", "FrameMismatch", "set_mismatch_policy"]

_FRAME_TYPES = (Frame, MovingFrame, Frame32, MovingFrame32,
                FrameBatch, MovingFrameBatch, FrameBatch32, MovingFrameBatch32)


class Named:
    """A value with the names of its frames, checked as tframe::Named checks them.

    Named(frame_or_batch, child, parent) is χ_{child,(parent)}; Named(points, frame) is
    points (an (N, 3) or (3,) array, a MovingPoint, a Points view) expressed in frame.

        f21 = tframe.Named(frame21, "tool", "flange")
        f10 = tframe.Named(frame10, "flange", "world")
        f20 = f21 >> f10                 # χ_{tool,(world)}
        f10 >> f21                       # raises tframe.FrameMismatch (a ValueError)

    The rules, the messages and the mismatch policy (tframe.set_mismatch_policy) are the
    C++ library's own.
    """

    __array_ufunc__ = None
    __slots__ = {"value": "The frame, batch or points that carry the names.",
                 "child": "A frame's child name (χ_{child,(parent)}); for points, the frame they are expressed in.",
                 "parent": "A frame's parent name; for points, the same as child."}

    def __init__(self, value, child, parent=None):
        """Named(frame_or_batch, child, parent): χ_{child,(parent)}; Named(points, frame): points expressed
        in frame."""
        is_frame = isinstance(value, _FRAME_TYPES)
        if is_frame and parent is None:
            raise TypeError("tframe.Named: a frame needs a child and a parent name")
        if not is_frame and parent is not None:
            raise TypeError("tframe.Named: points take one name, the frame they are expressed in")
        self.value = value
        self.child = str(child)
        self.parent = str(child if parent is None else parent)

    @property
    def is_point(self):
        """Whether the value is points (one name: their frame) rather than a frame (child and parent)."""
        return not isinstance(self.value, _FRAME_TYPES)

    @property
    def frame(self):
        """The frame a point is expressed in."""
        if not self.is_point:
            raise TypeError("tframe.Named.frame: a frame has a child and a parent, not one frame")
        return self.child

    def _frame_operand(self, other, op):
        if not isinstance(other, Named) or other.is_point:
            raise TypeError(f"tframe.Named: the right operand of {op} is a Named frame")
        return other

    def __rshift__(self, other):
        other = self._frame_operand(other, ">>")
        if self.is_point:
            frame = _tframe._named_point(self.child, other.child, other.parent, False)
            return Named(self.value >> other.value, frame)
        child, parent = _tframe._named_compose(self.child, self.parent, other.child, other.parent)
        return Named(self.value >> other.value, child, parent)

    def __lshift__(self, other):
        other = self._frame_operand(other, "<<")
        if self.is_point:
            frame = _tframe._named_point(self.child, other.child, other.parent, True)
            return Named(self.value << other.value, frame)
        child, parent = _tframe._named_lshift(self.child, self.parent, other.child, other.parent)
        return Named(self.value << other.value, child, parent)

    def __invert__(self):
        if self.is_point:
            raise TypeError("tframe.Named: a point has no inverse")
        child, parent = _tframe._named_invert(self.child, self.parent)
        return Named(~self.value, child, parent)

    def to_bytes(self, big_endian=False):
        """The C++ archive of tframe::Named (names, then the value): frames, moving frames,
        moving points and their batches. Named.from_bytes(data, type(value)) reads it."""
        return _tframe._named_save(self.value, self.child, self.parent, False, big_endian)

    def to_json(self):
        """The JSON archive of tframe::Named; Named.from_json(text, type(value)) reads it."""
        return _tframe._named_save(self.value, self.child, self.parent, True, False)

    @staticmethod
    def _from_archive(data, value_type, json):
        value, child, parent = _tframe._named_load(data, value_type, json)
        return Named(value, child) if not isinstance(value, _FRAME_TYPES) else Named(value, child, parent)

    @staticmethod
    def from_bytes(data, value_type):
        """A Named read from to_bytes()'s archive; value_type is the class of its value
        (e.g. tframe.Frame): the archive does not say it."""
        return Named._from_archive(data, value_type, False)

    @staticmethod
    def from_json(text, value_type):
        """A Named read from to_json()'s text (screened first: safe on untrusted text)."""
        return Named._from_archive(text, value_type, True)

    def __reduce__(self):
        return (Named, (self.value, self.child) if self.is_point else (self.value, self.child, self.parent))

    def __repr__(self):
        names = repr(self.child) if self.is_point else f"{self.child!r}, {self.parent!r}"
        return f"tframe.Named({self.value!r}, {names})"


# ---- the other quaternion order, and SciPy rotations ----
#
# tframe stores quaternions w first (quat_wxyz); SciPy, ROS and Eigen's coeffs() put w
# last. Both orders are spelled out wherever a quaternion enters or leaves, and a SciPy
# Rotation is accepted wherever a rotation is (rotation=, or as either quat_ keyword).

def _scipy_rotation():
    try:
        from scipy.spatial.transform import Rotation
    except ImportError as e:   # pragma: no cover - SciPy is a test dependency
        raise ImportError("tframe: as_scipy / from_scipy need SciPy (Debian: python3-scipy)") from e
    return Rotation


def _xyzw(self):
    """The rotation quaternion x, y, z, w (w last: SciPy's as_quat() order), a new array."""
    import numpy as _np
    return _np.roll(self.quat_wxyz, -1, axis=-1)


def _as_scipy(self):
    """The rotation as a scipy.spatial.transform.Rotation (of M rotations for a batch)."""
    return _scipy_rotation().from_quat(_xyzw(self))


def _from_scipy(cls, rotation, pos=None):
    """from_scipy(rotation, pos=None): the frame(s) of a scipy.spatial.transform.Rotation (one, or M for a
    batch) and positions (3,) or (M, 3)."""
    return cls(pos=pos, rotation=rotation)


for _cls in (Frame, MovingFrame, Frame32, MovingFrame32,
             FrameBatch, MovingFrameBatch, FrameBatch32, MovingFrameBatch32):
    _cls.quat_xyzw = property(_xyzw, doc=_xyzw.__doc__)
    _cls.as_scipy = _as_scipy
for _cls in (Frame, Frame32, FrameBatch, FrameBatch32):
    _cls.from_scipy = classmethod(_from_scipy)
del _cls
