#!/usr/bin/python3
"""Draws arcik_bench's obstacle-scaling figure (docs/performance.md, "Obstacle scaling and meshes").

Usage: plot_obstacle_scaling.py RESULTS.json OUT.png

RESULTS.json is `arcik_bench --only collision --json RESULTS.json`. Left: each world's median
and p99 solve time over the 2-sphere world's median (log scale), with the 3x / 6x targets.
Right: the same median ratio split into its two factors, evaluations per solve and time per
evaluation, each over the 2-sphere world's.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: plot_obstacle_scaling.py RESULTS.json OUT.png\n")
        return 2
    with open(argv[1]) as f:
        doc = json.load(f)
    worlds = doc.get("collision_worlds")
    if not worlds:
        sys.stderr.write(f"plot_obstacle_scaling: {argv[1]}: no 'collision_worlds' (run arcik_bench --only collision)\n")
        return 1
    base = worlds[0]
    names = [w["world"].replace("1000 spheres, world ", "1000 #").replace(" spheres", "") for w in worlds]
    x = list(range(len(worlds)))
    med = [w["median_ns"] / base["median_ns"] for w in worlds]
    p99 = [w["p99_ns"] / base["median_ns"] for w in worlds]
    evals = [w["evaluations"] / base["evaluations"] for w in worlds]
    per_eval = [w["ns_per_evaluation"] / base["ns_per_evaluation"] for w in worlds]
    query = [w["query_ns"] / base["query_ns"] for w in worlds]

    fig, (a, b) = plt.subplots(1, 2, figsize=(13, 4.8))
    a.bar([i - 0.2 for i in x], med, 0.4, label="median", color="#1f77b4")
    a.bar([i + 0.2 for i in x], p99, 0.4, label="p99", color="#ff7f0e")
    a.axhline(3.0, color="k", ls="--", lw=1, label="3x target (1000 spheres)")
    a.axhline(6.0, color="r", ls=":", lw=1, label="6x target (10,000)")
    a.set_yscale("log")
    a.set_xticks(x)
    a.set_xticklabels(names, rotation=60, ha="right", fontsize=8)
    a.set_ylabel("solve time / 2-sphere median (log)")
    a.set_title("Collision-aware IK per world (pso_lm, penalty)")
    for i, w in enumerate(worlds):
        rate = 100 * w["success"]
        label = f"{rate:.0f}%" if rate in (0, 100) else f"{rate:.1f}%"  # 99.5 %, not a rounded 100 %
        a.text(i, med[i] * 1.1, label, ha="center", fontsize=6, rotation=90)
    a.legend(fontsize=7)

    b.bar([i - 0.27 for i in x], evals, 0.27, label="evaluations per solve", color="#2ca02c")
    b.bar(x, per_eval, 0.27, label="time per evaluation (in the solves)", color="#9467bd")
    b.bar([i + 0.27 for i in x], query, 0.27, label="penalty query alone", color="#8c564b")
    b.set_yscale("log")
    b.set_xticks(x)
    b.set_xticklabels(names, rotation=60, ha="right", fontsize=8)
    b.set_ylabel("over the 2-sphere world (log)")
    b.set_title("Where the ratio comes from")
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
