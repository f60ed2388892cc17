#!/usr/bin/env python3
"""Workspace map throughput (docs/workspace.md, "Throughput"): IK queries per second per core of
arcik.workspace.reachability on one fixed grid, on local threads (1 and 2) and on local Dask
clusters (1 and 2 worker processes of one thread each).

An IK query is one position solve of a grid cell (the cells out of reach are not solved and not
counted); the grid is the DCM-S-CDCR's reach box in free space, default budget. Rounds alternate
the configurations so that all see the same machine load; each row gives the median and the
range over the rounds. Every configuration's map must equal the first one bit for bit (exit
status 1 otherwise). Usage: PYTHONPATH=build/python /usr/bin/python3
python/bench/bench_workspace.py [--counts 20] [--rounds 5] [--chunk-size 256] [--no-dask]
"""
import argparse
import os
import statistics
import sys
import time

import numpy as np

from arcik import workspace as ws


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--counts", type=int, default=20, help="cells per axis of the grid")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--chunk-size", type=int, default=256)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-dask", action="store_true", help="local threads only")
    a = ap.parse_args()

    kw = dict(counts=a.counts, seed=a.seed, chunk_size=a.chunk_size, progress=False)
    configs = [("local, 1 thread", 1, None), ("local, 2 threads", 2, None)]
    clusters = []
    if not a.no_dask:
        from dask.distributed import Client, LocalCluster
        for n in (1, 2):
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                                   silence_logs=50)
            client = Client(cluster)
            clusters.append((client, cluster))
            ws.reachability("dcm_s_cdcr", counts=2, progress=False, client=client)  # workers import arcik
            configs.append((f"Dask, {n} worker{'s' if n > 1 else ''}", n, client))

    times = {name: [] for name, _, _ in configs}
    reference = None
    ok = True
    try:
        for _ in range(a.rounds):
            for name, cores, client in configs:
                t = time.perf_counter()
                m = ws.reachability("dcm_s_cdcr", threads=cores if client is None else 1, client=client, **kw)
                times[name].append(time.perf_counter() - t)
                if reference is None:
                    reference = m
                elif not m.equals(reference):
                    print(f"{name}: the map differs from {configs[0][0]}'s", file=sys.stderr)
                    ok = False
    finally:
        for client, cluster in clusters:
            client.close()
            cluster.close()

    queries = int(np.count_nonzero(reference.solved))
    load = os.getloadavg()
    print(f"arcik workspace throughput: dcm_s_cdcr free space, {reference.grid.size} cells "
          f"({'x'.join(map(str, reference.grid.shape))}, {reference.grid.step[0]:.0f} mm), {queries} IK queries "
          f"(solved cells), pso_lm default budget, chunk {a.chunk_size}, {a.rounds} rounds; "
          f"{os.cpu_count()} cores, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    print(f"| run | cores | time (s), median [min, max] | queries / s | queries / s / core, median [min, max] |")
    print("|---|---|---|---|---|")
    for name, cores, _ in configs:
        t = times[name]
        per_core = sorted(queries / x / cores for x in t)
        print(f"| {name} | {cores} | {statistics.median(t):.2f} [{min(t):.2f}, {max(t):.2f}] | "
              f"{queries / statistics.median(t):.0f} | {statistics.median(per_core):.0f} "
              f"[{per_core[0]:.0f}, {per_core[-1]:.0f}] |")
    print("every map equal bit for bit" if ok else "MAPS DIFFER")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
