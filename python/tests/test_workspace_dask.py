"""Workspace maps on Dask (arcik.workspace with a dask.distributed.Client): a 2-worker local
cluster gives the single-process map bit for bit, for any chunk size, and still does after one
of its worker processes is killed mid-run; Ctrl-C (KeyboardInterrupt) gives a partial map."""
import os
import signal

import numpy as np
import pytest

from arcik import workspace as ws

distributed = pytest.importorskip("distributed")

KW = dict(counts=(8, 8, 8), population=10, iterations=40, tolerance_mm=0.5, seed=11)


def cluster():
    return distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                    silence_logs=50)


@pytest.fixture(scope="module")
def reference(robot_module):
    return ws.reachability(robot_module, progress=False, **KW)


@pytest.fixture(scope="module")
def robot_module():
    import arcik

    return arcik.dcm_s_cdcr()


@pytest.fixture(scope="module")
def client():
    with cluster() as c, distributed.Client(c, timeout=60) as cl:
        yield cl


def test_two_workers_equal_one_process(client, robot_module, reference):
    assert len(client.scheduler_info()["workers"]) == 2
    for chunk in (64, 200):
        m = ws.reachability(robot_module, client=client, chunk_size=chunk, progress=False, **KW)
        assert m.equals(reference), chunk
        assert m.meta["workers"] == 2 and not m.partial
    assert reference.reachable.any()


def test_dexterity_on_two_workers(client, robot_module):
    kw = dict(counts=(4, 4, 5), directions=6, angle_tolerance_rad=0.2, population=8, iterations=10, seed=3)
    local = ws.dexterity(robot_module, progress=False, **kw)
    assert ws.dexterity(robot_module, client=client, chunk_size=64, progress=False, **kw).equals(local)
    reach = ws.reachability(robot_module, progress=False, **{k: v for k, v in kw.items()
                                                              if k not in ("directions", "angle_tolerance_rad")})
    again = ws.dexterity(robot_module, client=client, chunk_size=64, progress=False, reach=reach, **kw)
    assert again.equals(local) and again.meta["reused_reach"]  # the chunks of reach travel with the tasks


def test_a_killed_worker_loses_nothing(robot_module, reference):
    with cluster() as c, distributed.Client(c, timeout=60) as cl:
        pids = list(cl.run(os.getpid).values())
        assert len(pids) == 2
        killed = []

        def kill_after_the_first_chunk(done, total):
            if not killed:
                os.kill(pids[0], signal.SIGKILL)  # the rest of the chunks are queued or running
                killed.append(done)

        m = ws.reachability(robot_module, client=cl, chunk_size=64, progress=kill_after_the_first_chunk, **KW)
        assert killed and killed[0] < m.grid.size
        assert m.equals(reference) and not m.partial
        cl.wait_for_workers(2, timeout=60)  # the nanny restarted it
        assert pids[0] not in cl.run(os.getpid).values()


def test_interrupt_gives_a_partial_map(client, robot_module, reference, tmp_path):
    for c in (None, client):
        def interrupt(done, total):
            raise KeyboardInterrupt

        m = ws.reachability(robot_module, client=c, chunk_size=64, progress=interrupt, **KW)
        assert m.partial and np.count_nonzero(m.complete) == 64
        done = m.complete
        assert np.array_equal(m.error_mm[done], reference.error_mm[done])
        assert np.all(np.isnan(m.error_mm[~done])) and not m.reachable[~done].any()
        m.save_summary(tmp_path / "p.json")
        assert '"partial": true' in (tmp_path / "p.json").read_text()
