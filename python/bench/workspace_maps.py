#!/usr/bin/env python3
"""The DCM-S-CDCR's four workspace maps of docs/workspace.md ("The maps at 10 mm"), one after the
other in this process: reachability and dexterity in free space, then in the confined scene
(scenes/paper_confined.yaml). A dexterity map reuses its reachability map (dexterity(...,
reach=...)), so its time is that of the direction solves alone.

Each map is saved (.npz and .json summary in --out) with its slices (and a point cloud) in
--figures as soon as it is done, and times.json there records per map the wall and CPU seconds,
the cells (direction solves) per second and whether it completed. Ctrl-C (SIGINT) ends the
running map with the cells done, saves it marked partial and stops. Pauses (SIGSTOP/SIGCONT)
only lengthen the wall time; the CPU time does not count them.
Usage: PYTHONPATH=build/python /usr/bin/python3 python/bench/workspace_maps.py [--spacing 10]
[--threads 2] [--out DIR] [--figures DIR] [--only free_reach free_dex confined_reach confined_dex]
[--within-free] (the confined map solved only within the free-space one, docs/workspace.md "Budgets")
"""
import argparse
import json
import os
import signal
import sys
import time

import numpy as np

from arcik import workspace as ws

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MAPS = ("free_reach", "free_dex", "confined_reach", "confined_dex")


def main():
    # A job started in the background by a non-interactive shell inherits SIGINT ignored; this
    # program is meant to be stopped by it (a partial map saved), so it restores Python's handler.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=10.0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--directions", type=int, default=26)
    ap.add_argument("--out", default="workspace_maps")
    ap.add_argument("--figures", default=None, help="figure folder (default: --out)")
    ap.add_argument("--only", nargs="+", choices=MAPS, default=list(MAPS))
    ap.add_argument("--log", help="a progress line per chunk appended here (default: stderr)")
    ap.add_argument("--within-free", action="store_true",
                    help="solve the confined map only within the free-space map (reachability(within=...))")
    a = ap.parse_args()
    figures = a.figures or a.out
    os.makedirs(a.out, exist_ok=True)
    os.makedirs(figures, exist_ok=True)
    scene = os.path.join(SOURCE_DIR, "scenes", "paper_confined.yaml")
    log = open(a.log, "a") if a.log else sys.stderr
    times_path = os.path.join(a.out, "times.json")
    times = json.load(open(times_path)) if os.path.exists(times_path) else {}

    def progress(name):
        t0 = time.monotonic()

        def report(done, total):
            dt = time.monotonic() - t0
            log.write(f"{time.strftime('%H:%M:%S')} {name}: {done}/{total} cells, {dt:.0f} s, "
                      f"{done / dt if dt else 0:.1f} cells/s\n")
            log.flush()
        return report

    kw = dict(spacing=a.spacing, seed=a.seed, threads=a.threads)
    reach = {}
    for name in MAPS:
        if name not in a.only:
            continue
        where = "free" if name.startswith("free") else "confined"
        source = "dcm_s_cdcr" if where == "free" else scene
        cpu0 = time.process_time()
        if name.endswith("reach"):
            within = None
            if where == "confined" and a.within_free:
                within = reach["free"] if "free" in reach else ws.load_map(os.path.join(a.out, "free_reach.npz"))
            m = ws.reachability(source, progress=progress(name), within=within, **kw)
            reach[where] = m
        else:
            base = reach.get(where)
            if base is None:
                path = os.path.join(a.out, f"{where}_reach.npz")
                base = ws.load_map(path)
            m = ws.dexterity(source, directions=a.directions, reach=base, progress=progress(name), **kw)
        cpu = time.process_time() - cpu0
        solves = None
        if name.endswith("dex"):
            usable = m.collision_free if m.in_scene else m.reachable
            solves = int(np.count_nonzero(usable & m.complete)) * a.directions
        s = m.summary(threshold=0.1)
        times[name] = {"spacing_mm": a.spacing, "cells": m.grid.size, "complete_cells": s["complete_cells"],
                       "partial": m.partial, "wall_s": m.meta["seconds"], "cpu_s": cpu, "threads": a.threads,
                       "cells_per_s": s["complete_cells"] / m.meta["seconds"], "direction_solves": solves,
                       "solved_cells": s.get("solved_cells"), "reachable_cells": s["reachable_cells"],
                       "within": m.meta.get("within"),
                       "reachable_volume_L": s["reachable_volume_mm3"] / 1e6,
                       "collision_free_volume_L": (s["collision_free_volume_mm3"] / 1e6 if m.in_scene else None),
                       "mean_fraction": s.get("mean_fraction"),
                       "dexterous_volume_L_0.1": (s["dexterous_volume_mm3"] / 1e6 if "dexterous_volume_mm3" in s
                                                  else None),
                       "finished": time.strftime("%Y-%m-%d %H:%M:%S")}
        if solves is not None:
            f = np.nan_to_num(m.fraction)
            times[name]["any_direction_volume_L"] = float(np.count_nonzero(f > 0)) * m.cell_volume_mm3 / 1e6
            times[name]["direction_solves_per_s"] = solves / m.meta["seconds"]
        m.save_npz(os.path.join(a.out, f"{name}.npz"))
        m.save_summary(os.path.join(a.out, f"{name}.json"), threshold=0.1)
        with open(times_path + ".tmp", "w") as f:
            json.dump(times, f, indent=2)
        os.replace(times_path + ".tmp", times_path)
        log.write(f"{time.strftime('%H:%M:%S')} {name}: {json.dumps(times[name])}\n")
        log.flush()
        stem = {"free_reach": "free", "free_dex": "dexterity", "confined_reach": "confined",
                "confined_dex": "confined_dexterity"}[name]
        m.plot_slices(os.path.join(figures, f"workspace_{stem}_slices.png"))
        if name != "confined_reach":
            m.plot_cloud(os.path.join(figures, f"workspace_{stem}_cloud.png"))
        if m.partial:
            log.write(f"{name} interrupted: {s['complete_cells']} of {m.grid.size} cells; stopping\n")
            return 130
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
