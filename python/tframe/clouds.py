"""Point clouds in either format: read_cloud tells PLY from PCD by the file's content (its
first line, as the tframe commands do), write_cloud writes the format of the file name's
extension (.ply or .pcd). Both keep every field in its own dtype (read_ply and read_pcd
give the rest: a PLY file's other elements, a PCD file's DATA kind and comments)."""
import numpy as np

from . import _tframe

_IDENTITY = (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)


def _count(points):
    """The number of points: the first field's length (a PLY list property's offsets - 1)."""
    for v in points.values():
        return len(v[1]) - 1 if isinstance(v, tuple) else len(v)
    return 0


def read_cloud(path):
    """read_cloud(path: str | bytes | os.PathLike) -> dict

    Reads a PLY or a PCD file (told by its content, not its name) whole.

    Returns {'format': 'ply' | 'pcd', 'points': {name: numpy.ndarray}, 'width': int,
    'height': int, 'viewpoint': tuple}:
      points: the points' fields in their own dtypes and the file's units and frame (x, y,
        z: the cloud's frame), shape (N,) or (N, COUNT) (a PCD field with COUNT > 1); a PLY
        file's 'vertex' element (a list property as read_ply gives it); no copy.
      width, height: an organized cloud's points are height rows of width; a PLY cloud is
        N by 1.
      viewpoint: the sensor pose (tx, ty, tz, qw, qx, qy, qz), w first, in the cloud's frame
        (PCD's VIEWPOINT; the identity for PLY).
    A malformed file is a tframe.PlyError or tframe.PcdError naming the file and where; a
    PLY file without a 'vertex' element is a tframe.PlyError.
    """
    if _tframe._cloud_format(path) == "pcd":
        c = _tframe.read_pcd(path)
        return {"format": "pcd", "points": c["fields"], "width": c["width"], "height": c["height"],
                "viewpoint": c["viewpoint"]}
    elements = _tframe.read_ply(path)
    if "vertex" not in elements:
        raise _tframe.PlyError(f"tframe.read_cloud: {path}: no 'vertex' element (the elements are "
                               f"{', '.join(repr(e) for e in elements) or 'none'}): not a point cloud")
    points = elements["vertex"]
    return {"format": "ply", "points": points, "width": _count(points), "height": 1, "viewpoint": _IDENTITY}


def write_cloud(path, points, *, width=None, height=1, viewpoint=None, binary=True):
    """write_cloud(path: str | bytes | os.PathLike, points: dict[str, numpy.ndarray], *,
    width: int | None = None, height: int = 1, viewpoint: Sequence[float] | None = None,
    binary: bool = True) -> None

    Writes the points' fields, in their own dtypes and in the order given, as PLY or PCD by
    the name's extension (.ply: a 'vertex' element, binary little-endian or ascii; .pcd:
    VERSION 0.7, DATA binary or ascii).
      width, height: an organized cloud's layout (PCD only; width * height = N).
      viewpoint: the sensor pose (tx, ty, tz, qw, qx, qy, qz) in the cloud's frame (PCD only;
        default the identity).
    Another extension is a tframe.FormatError; an organized layout or a viewpoint other than
    the identity for a .ply name is a ValueError (PLY holds neither: write .pcd). The file
    appears complete or not at all.
    """
    if _tframe._format_of_name(path) == "pcd":
        _tframe.write_pcd(path, points, width=width, height=height, viewpoint=viewpoint,
                          data="binary" if binary else "ascii")
        return
    if height != 1 or (width is not None and width != _count(points)):
        raise ValueError(f"tframe.write_cloud: {path}: PLY has no organized layout (width {width}, height "
                         f"{height}): write a .pcd file, or height=1")
    if viewpoint is not None and not np.array_equal(np.asarray(viewpoint, dtype=float), _IDENTITY):
        raise ValueError(f"tframe.write_cloud: {path}: PLY has no viewpoint (given {tuple(viewpoint)}): write "
                         f"a .pcd file, or move the points into the sensor's frame first")
    _tframe.write_ply(path, {"vertex": points}, format="binary_little_endian" if binary else "ascii")
