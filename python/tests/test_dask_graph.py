"""tframe.dask.lookup: a FrameGraph looked up over a dask array of times, chunk by chunk,
on a real 2-process cluster (the graph pickled to each worker once), bit for bit the
single-process lookup."""
import numpy as np
import pytest
import tframe

da = pytest.importorskip("dask.array")
pytest.importorskip("distributed")
import tframe.dask  # noqa: E402
from conftest import DATA  # noqa: E402

GRAPH = str(DATA.parent.parent / "examples" / "data" / "manipulator.json")


def times(n, seed=3):
    rng = np.random.default_rng(seed)
    return np.sort(rng.uniform(0.0, 10.0, n))




@pytest.mark.parametrize("cls", [tframe.FrameGraph, tframe.FrameGraph32])
def test_lookup_on_cluster_is_bit_for_bit(client, cls):
    g = cls.load(GRAPH)
    t = times(20_011)
    x = da.from_array(t, chunks=3_001)                 # odd chunks: tails of every width
    y = tframe.dask.lookup(g, x, "lidar", "world")
    assert y.shape == (t.size, 21) and y.dtype == g.dtype and y.chunks[0] == x.chunks[0]
    np.testing.assert_array_equal(client.compute(y).result(), g.lookup("lidar", "world", t).to_array())
    p = tframe.dask.lookup(g, x, "world", "lidar", poses=True)
    assert p.shape == (t.size, 7)
    np.testing.assert_array_equal(client.compute(p).result(), g.lookup_poses("world", "lidar", t).to_array())
    # the file's "from" and "to" by default; a path loads the graph (float64)
    d = tframe.dask.lookup(GRAPH, x)
    np.testing.assert_array_equal(client.compute(d).result(), tframe.FrameGraph.load(GRAPH).lookup("lidar", "world", t).to_array())


def test_the_graph_is_one_value_of_the_task_graph(client):
    g = tframe.FrameGraph.load(GRAPH)
    y = tframe.dask.lookup(g, da.from_array(times(4_000), chunks=250), "lidar", "world")
    graph_keys = [k for k in dict(y.__dask_graph__()) if isinstance(k, str) and k.startswith("tframe-graph-")]
    assert len(graph_keys) == 1                         # one key, every chunk's task depends on it
    assert sum(1 for k in dict(y.__dask_graph__()) if isinstance(k, tuple) and k[0] == y.name) == 16

    def received():  # on each worker: the graphs it has rebuilt from their texts
        import tframe.dask as td
        return td._graphs_received
    before = client.run(received)
    client.compute(y).result()
    after = client.run(received)
    assert all(after[w] - before[w] <= 1 for w in after), (before, after)  # not one per chunk (16)
    assert sum(after[w] - before[w] for w in after) >= 1


def test_a_time_outside_names_its_index_in_the_whole_array():
    g = tframe.FrameGraph.load(GRAPH)
    t = times(1_000)
    t[777] = 50.0
    y = tframe.dask.lookup(g, da.from_array(t, chunks=100), "lidar", "world")
    with pytest.raises(ValueError, match=r"\(index 777\)"):
        y.compute(scheduler="sync")


def test_bad_inputs():
    g = tframe.FrameGraph.load(GRAPH)
    x = da.from_array(times(10), chunks=5)
    with pytest.raises(TypeError, match="FrameGraph or FrameGraph32"):
        tframe.dask.lookup(object(), x, "lidar", "world")
    with pytest.raises(TypeError, match="float64"):
        tframe.dask.lookup(g, x.astype(np.float32), "lidar", "world")
    with pytest.raises(ValueError, match=r"shape \(N,\)"):
        tframe.dask.lookup(g, da.zeros((10, 2), chunks=5), "lidar", "world")
    with pytest.raises(tframe.FrameGraphError, match="no frame 'nope'"):
        tframe.dask.lookup(g, x, "nope", "world")
    # numpy times: one chunk, the local scheduler
    t = times(10)
    np.testing.assert_array_equal(tframe.dask.lookup(g, t, "lidar", "world").compute(),
                                  g.lookup("lidar", "world", t).to_array())
