"""read_cloud / write_cloud: either format, told by the content when read and by the name's
extension when written; the fields in their own dtypes; what a format cannot hold refused."""
import pathlib

import numpy as np
import pytest
import tframe

PCD = pathlib.Path(__file__).resolve().parents[2] / "tests" / "data" / "pcd"
BUNNY = pathlib.Path(__file__).resolve().parents[2] / "examples" / "data" / "bunny.ply"


def points(n=7):
    rng = np.random.default_rng(5)
    return {"x": rng.normal(size=n).astype(np.float32), "y": rng.normal(size=n).astype(np.float32),
            "z": rng.normal(size=n).astype(np.float32), "intensity": rng.integers(0, 255, n).astype(np.uint8)}


@pytest.mark.parametrize("binary", [True, False])
@pytest.mark.parametrize("name", ["c.ply", "c.pcd", "C.PCD"])
def test_round_trip_in_either_format(tmp_path, name, binary):
    p = points()
    tframe.write_cloud(tmp_path / name, p, binary=binary)
    c = tframe.read_cloud(tmp_path / name)
    assert c["format"] == ("ply" if name.endswith("ply") else "pcd")
    assert list(c["points"]) == list(p)
    for k in p:
        assert c["points"][k].dtype == p[k].dtype
        np.testing.assert_array_equal(c["points"][k], p[k])
    assert (c["width"], c["height"], c["viewpoint"]) == (7, 1, (0, 0, 0, 1, 0, 0, 0))


def test_the_format_is_told_by_the_content_not_the_name(tmp_path):
    p = points()
    tframe.write_pcd(tmp_path / "really_pcd.ply", p)      # write_pcd writes PCD whatever the name
    tframe.write_ply(tmp_path / "really_ply.pcd", {"vertex": p})
    assert tframe.read_cloud(tmp_path / "really_pcd.ply")["format"] == "pcd"
    assert tframe.read_cloud(tmp_path / "really_ply.pcd")["format"] == "ply"


def test_reads_the_bunny_and_pcl_written_files():
    bunny = tframe.read_cloud(BUNNY)
    assert bunny["format"] == "ply" and bunny["width"] == len(bunny["points"]["x"]) > 1000
    for f in sorted(PCD.glob("*.pcd")):
        c = tframe.read_cloud(f)
        expected = tframe.read_pcd(f)
        assert c["format"] == "pcd" and c["height"] == expected["height"], f
        assert list(c["points"]) == list(expected["fields"]), f


def test_an_organized_cloud_with_its_viewpoint_round_trips_as_pcd(tmp_path):
    p = points(6)
    p["x"][2] = np.nan                                     # a point without a return
    vp = (1.0, 2.0, 3.0, 0.0, 1.0, 0.0, 0.0)
    tframe.write_cloud(tmp_path / "o.pcd", p, height=2, viewpoint=vp)
    c = tframe.read_cloud(tmp_path / "o.pcd")
    assert (c["width"], c["height"], c["viewpoint"]) == (3, 2, vp)
    np.testing.assert_array_equal(c["points"]["x"], p["x"])


def test_what_ply_cannot_hold_is_refused_before_the_file_exists(tmp_path):
    with pytest.raises(ValueError, match="organized"):
        tframe.write_cloud(tmp_path / "o.ply", points(6), height=2)
    with pytest.raises(ValueError, match="viewpoint"):
        tframe.write_cloud(tmp_path / "v.ply", points(), viewpoint=(1, 0, 0, 1, 0, 0, 0))
    tframe.write_cloud(tmp_path / "i.ply", points(), viewpoint=(0, 0, 0, 1, 0, 0, 0))  # the identity: fine
    assert sorted(x.name for x in tmp_path.iterdir()) == ["i.ply"]


def test_an_extension_that_names_no_format_is_a_format_error(tmp_path):
    with pytest.raises(tframe.FormatError, match="extension"):
        tframe.write_cloud(tmp_path / "c.xyz", points())
    assert list(tmp_path.iterdir()) == []


def test_files_that_are_not_clouds(tmp_path):
    (tmp_path / "mesh.ply").write_bytes(b"ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int i\n"
                                        b"end_header\n")
    with pytest.raises(tframe.PlyError, match="no 'vertex' element"):
        tframe.read_cloud(tmp_path / "mesh.ply")
    (tmp_path / "text.txt").write_text("hello\n")
    with pytest.raises(tframe.FormatError, match="text.txt"):
        tframe.read_cloud(tmp_path / "text.txt")
    with pytest.raises(tframe.Error):
        tframe.read_cloud(tmp_path / "missing.pcd")
