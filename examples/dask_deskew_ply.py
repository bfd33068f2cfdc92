"""Deskews a LiDAR scan stored as a binary PLY file far larger than memory, chunk by
chunk on a Dask cluster, and writes the result as a PLY file.

    PYTHONPATH=build/python /usr/bin/python3 examples/dask_deskew_ply.py scan.ply poses.tum out.ply [t_ref]
    PYTHONPATH=build/python /usr/bin/python3 examples/dask_deskew_ply.py --demo DIR    # a synthetic scan

The scan's vertex element holds float32 x, y, z (measured in the sensor) and a float64
time t per point; poses.tum is the body's trajectory. Each task reads its range of
records (tframe.dask.read_ply: the C++ reader seeks to it), deskews it into the sensor
frame at t_ref (tframe.dask.deskew) and writes its records at their place in the output
file (tframe.dask.to_ply): no process ever holds more than a few chunks. The output is
the one tframe.write_ply would write from the single-process tframe.deskew, byte for byte.
"""
import os
import sys

import numpy as np

import tframe
import tframe.dask


def deskew_ply(src, dst, traj, t_ref, sensor_in_body=None, chunk_records=4_000_000):
    """src's vertex x, y, z deskewed by their times t into the sensor at t_ref, written to
    dst (lazily read, computed and written chunk by chunk on the current scheduler)."""
    xyz = tframe.dask.read_ply(src, ("x", "y", "z"), chunk_records=chunk_records)
    t = tframe.dask.read_ply(src, "t", chunk_records=chunk_records)
    out = tframe.dask.deskew(xyz, t, traj, sensor_in_body=sensor_in_body, t_ref=t_ref)
    return tframe.dask.to_ply(dst, out, comments=[f"deskewed by tframe into the sensor at t = {t_ref!r} s"])


def synthetic_scan(path, traj, n, seed=1):
    """A scan of n points at times spread over traj's range (for the demo and the tests)."""
    rng = np.random.default_rng(seed)
    p = (rng.normal(size=(n, 3)) * 20).astype(np.float32)
    t = np.sort(rng.uniform(traj.start_time, traj.end_time, n))
    tframe.write_ply(path, {"vertex": {"x": p[:, 0], "y": p[:, 1], "z": p[:, 2], "t": t}})


def main(argv):
    from distributed import Client, LocalCluster
    if len(argv) == 2 and argv[0] == "--demo":
        os.makedirs(argv[1], exist_ok=True)
        tum = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data", "trajectories",
                           "small.tum")
        src, dst = os.path.join(argv[1], "scan.ply"), os.path.join(argv[1], "deskewed.ply")
        traj = tframe.Trajectory32.read_tum(tum)
        synthetic_scan(src, traj, 1_000_000)
        t_ref = traj.start_time
    elif len(argv) in (3, 4):
        src, tum, dst = argv[:3]
        traj = tframe.Trajectory32.read_tum(tum)
        t_ref = float(argv[3]) if len(argv) == 4 else traj.start_time
    else:
        sys.exit(__doc__)
    with LocalCluster(processes=True, n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, \
            Client(cluster):
        deskew_ply(src, dst, traj, t_ref, chunk_records=250_000)
    print(f"{dst}: {tframe.read_ply_header(dst)['elements'][0]['count']} points in the sensor at t = {t_ref} s")


if __name__ == "__main__":   # workers re-import the main module
    main(sys.argv[1:])
