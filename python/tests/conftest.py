"""Shared helpers: the Chrono reference vectors (tests/data/chrono) by column name."""
import csv
import os
import pathlib

import numpy as np
import pytest

CHRONO = pathlib.Path(os.environ.get(
    "TFRAME_CHRONO_DIR", pathlib.Path(__file__).resolve().parents[2] / "tests" / "data" / "chrono"))


class Table:
    """One CSV file: t["A_pos"] is an (rows, 3) float64 array, t["A_rot"] (rows, 4) w-first."""

    def __init__(self, name):
        with open(CHRONO / name, newline="") as f:
            reader = csv.reader(f)
            self.names = next(reader)
            self.rows = [r for r in reader if r]
        self.index = {n: i for i, n in enumerate(self.names)}

    def __len__(self):
        return len(self.rows)

    def col(self, name):
        i = self.index[name]
        return np.array([float(r[i]) for r in self.rows])

    def __getitem__(self, prefix):
        for suffixes in (("_w", "_x", "_y", "_z"), ("_x", "_y", "_z")):
            if prefix + suffixes[0] in self.index and prefix + suffixes[-1] in self.index:
                return np.stack([self.col(prefix + s) for s in suffixes], axis=1)
        raise KeyError(prefix)

    def has(self, prefix):
        return prefix + "_x" in self.index


@pytest.fixture(scope="session")
def chrono():
    cache = {}

    def load(name):
        if name not in cache:
            cache[name] = Table(name)
        return cache[name]
    return load


def close(actual, expected, tol=1e-12):
    """|actual - expected| <= tol * max(1, |expected|), element by element."""
    actual = np.asarray(actual, dtype=np.float64)
    expected = np.asarray(expected, dtype=np.float64)
    assert actual.shape == expected.shape, (actual.shape, expected.shape)
    err = np.abs(actual - expected) / np.maximum(1.0, np.abs(expected))
    assert np.all(err <= tol), f"largest relative error {err.max():.3g} > {tol:g}"


DATA = CHRONO.parent  # tests/data: archives, robots, trajectories


@pytest.fixture(scope="session")
def client():
    """One real 2-process Dask cluster for the whole session (frames, robots and
    trajectories are pickled to the workers)."""
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(processes=True, n_workers=2, threads_per_worker=1,
                                       dashboard_address=None, host="127.0.0.1")
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()
