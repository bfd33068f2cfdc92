"""tframe.dask on a real 2-process distributed cluster (frames are pickled to the workers)."""
import numpy as np
import pytest
import tframe

da = pytest.importorskip("dask.array")
distributed = pytest.importorskip("distributed")
import tframe.dask  # noqa: E402


def worker_threads():
    import tframe as t
    return t.get_num_threads()


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(processes=True, n_workers=2, threads_per_worker=1,
                                       dashboard_address=None, host="127.0.0.1")
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_apply_on_cluster_is_bit_for_bit(client, dtype):
    rng = np.random.default_rng(8)
    P = rng.normal(size=(100_003, 3)).astype(dtype)
    m = tframe.MovingFrame(pos=(1, 2, 3), quat_wxyz=(0.3, -0.1, 0.5, 0.2), vel=(1, 0, 0), ang_vel_local=(0, 0, 1))
    x = da.from_array(P, chunks=(10_000, 3))
    y = tframe.dask.apply(x, m)
    assert y.dtype == dtype and y.shape == P.shape and y.chunks == x.chunks
    out = client.compute(y).result()
    np.testing.assert_array_equal(out, m.apply(P))
    back = client.compute(tframe.dask.apply_inverse(y, m)).result()
    np.testing.assert_array_equal(back, m.apply_inverse(m.apply(P)))
    # the workers ran it: each capped TBB at its one thread
    assert set(client.run(worker_threads).values()) == {1}


def test_bad_inputs():
    x = da.zeros((10, 3), chunks=(5, 3))
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        tframe.dask.apply(da.zeros((10, 4), chunks=(5, 4)), tframe.Frame())
    with pytest.raises(ValueError, match="first axis only"):
        tframe.dask.apply(da.zeros((10, 3), chunks=(5, 2)), tframe.Frame())
    with pytest.raises(TypeError, match="float32 or float64"):
        tframe.dask.apply(da.zeros((10, 3), chunks=(5, 3), dtype=np.int32), tframe.Frame())
    with pytest.raises(TypeError, match="Frame or MovingFrame"):
        tframe.dask.apply(x, tframe.FrameBatch(10))
    with pytest.raises(TypeError, match="dask array"):
        tframe.dask.apply(np.zeros((10, 3)), tframe.Frame())
    # the local scheduler (threads) works too
    np.testing.assert_array_equal(tframe.dask.apply(x, tframe.Frame(pos=(1, 0, 0))).compute(), np.zeros((10, 3)) + [1, 0, 0])
