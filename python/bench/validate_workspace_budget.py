#!/usr/bin/env python3
"""The direction solves' budget of a dexterity map, validated (docs/workspace.md, "Budgets"): the
dexterity map with the default solver budget (direction_max_evaluations=0: no cap) against the
same map with capped direction solves, on one coarse grid, and the time of each.

Prints, per cap: the cells whose fraction differs, the directions lost, the volume reaching at
least one direction and at least `--threshold`, and the seconds. The reachability part is
computed once and reused (dexterity(..., reach=...)), so only the direction solves differ.
Usage: PYTHONPATH=build/python /usr/bin/python3 python/bench/validate_workspace_budget.py
SCENE_OR_PRESET --spacing 30 [--caps 1000 2000] [--threads 2] [--json out.json]
"""
import argparse
import json
import time

import numpy as np

from arcik import workspace as ws


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("source", help="a scene file or a robot preset")
    ap.add_argument("--spacing", type=float, default=30.0)
    ap.add_argument("--caps", type=int, nargs="+", default=[1000, 2000])
    ap.add_argument("--directions", type=int, default=26)
    ap.add_argument("--threshold", type=float, default=0.1, help="the dexterous volume's fraction")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", help="the numbers as JSON")
    a = ap.parse_args()

    kw = dict(spacing=a.spacing, seed=a.seed, threads=a.threads, progress=False)
    t = time.monotonic()
    reach = ws.reachability(a.source, **kw)
    rows = [{"what": "reachability", "seconds": time.monotonic() - t,
             "usable_cells": int(np.count_nonzero(reach.collision_free if reach.in_scene else reach.reachable))}]
    print(f"{a.source} at {a.spacing:g} mm: {reach.grid.size} cells, {rows[0]['usable_cells']} to map, "
          f"reachability {rows[0]['seconds']:.1f} s")
    maps = {}
    for cap in [0] + a.caps:
        t = time.monotonic()
        maps[cap] = ws.dexterity(a.source, directions=a.directions, direction_max_evaluations=cap, reach=reach, **kw)
        rows.append({"what": f"directions, cap {cap or 'none'}", "cap": cap, "seconds": time.monotonic() - t})
    ref = maps[0]
    v = ref.cell_volume_mm3
    n = a.directions
    ref_hits = np.nan_to_num(ref.fraction) * n
    print(f"{'direction budget':24} {'s':>8} {'hits':>7} {'cells differ':>13} {'dirs lost':>10} "
          f"{'>0 dirs L':>10} {f'>={a.threshold:g} L':>10}")
    for row, (cap, m) in zip(rows[1:], maps.items()):
        hits = np.nan_to_num(m.fraction) * n
        row.update({"hits": int(round(hits.sum())),
                    "cells_differ": int(np.count_nonzero(hits != ref_hits)),
                    "directions_lost": int(round((ref_hits - hits).sum())),
                    "directions_gained": int(round(np.maximum(hits - ref_hits, 0).sum())),
                    "any_direction_L": float(np.count_nonzero(hits > 0)) * v / 1e6,
                    "dexterous_L": m.dexterous_volume_mm3(a.threshold) / 1e6})
        print(f"{row['what']:24} {row['seconds']:8.1f} {row['hits']:7d} {row['cells_differ']:13d} "
              f"{row['directions_lost']:10d} {row['any_direction_L']:10.4f} {row['dexterous_L']:10.4f}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"source": a.source, "spacing": a.spacing, "cells": reach.grid.size, "rows": rows}, f, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
