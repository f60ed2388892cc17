#!/usr/bin/env python3
"""A scene's reachability map solved only within the free-space map of its robot
(reachability(scene, within=free)), validated against the map that solves every cell in reach
(docs/workspace.md, "Budgets"): the cells that differ, the volumes and the seconds of each.

A configuration that reaches a target among obstacles reaches it without them, so the
collision-free reachable cells lie within the free-space reachable ones; but a map is a
search, and a cell the free-space search missed is not tried again in the scene. This counts
how many cells that costs. Usage: PYTHONPATH=build/python /usr/bin/python3
python/bench/validate_workspace_within.py [SCENE] [--spacing 40] [--threads 2]
"""
import argparse
import os
import time

import numpy as np

import arcik
from arcik import workspace as ws

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", nargs="?", default=os.path.join(SOURCE_DIR, "scenes", "paper_confined.yaml"))
    ap.add_argument("--spacing", type=float, default=40.0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    kw = dict(spacing=a.spacing, seed=a.seed, threads=a.threads, progress=False)
    robot = arcik.load_scene(a.scene).robot
    t = time.monotonic()
    free = ws.reachability(robot, **kw)
    t_free = time.monotonic() - t
    t = time.monotonic()
    full = ws.reachability(a.scene, **kw)
    t_full = time.monotonic() - t
    t = time.monotonic()
    within = ws.reachability(a.scene, within=free, **kw)
    t_within = time.monotonic() - t
    v = full.cell_volume_mm3 / 1e6
    print(f"{a.scene} at {a.spacing:g} mm: {full.grid.size} cells; free-space map {t_free:.1f} s, "
          f"{np.count_nonzero(free.reachable)} reachable ({np.count_nonzero(free.reachable) * v:.2f} L)")
    print(f"{'scene map':28} {'s':>7} {'solved':>7} {'reachable':>10} {'collision-free':>15} {'L':>8}")
    for name, m, s in (("every cell in reach", full, t_full), ("within the free-space map", within, t_within)):
        print(f"{name:28} {s:7.1f} {np.count_nonzero(m.solved):7d} {np.count_nonzero(m.reachable):10d} "
              f"{np.count_nonzero(m.collision_free):15d} {np.count_nonzero(m.collision_free) * v:8.2f}")
    lost = full.collision_free & ~within.collision_free
    gained = within.collision_free & ~full.collision_free
    missed = full.collision_free & ~free.reachable
    print(f"collision-free cells that differ: {np.count_nonzero(lost ^ gained)} ({np.count_nonzero(lost)} only in the "
          f"full map, {np.count_nonzero(gained)} only in the within map); collision-free in the scene but missed by "
          f"the free-space map: {np.count_nonzero(missed)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
