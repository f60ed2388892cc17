#!/usr/bin/python3
"""The figure of docs/performance.md: arcik_bench's results at a glance.

Reads the JSON that `arcik_bench --json FILE` writes and draws one PNG with three panels:
  1. tip FK: time per tip of each FK variant (log scale), speed-up over the first (the plain vector FK);
  2. the paper's five solvers at the paper's budget: time per evaluation split into the batched
     FK's cost and the algorithm's own work, against the issue's 1.5 x FK target;
  3. side by side with pagmo2 (when the run had it): median time per solve, speed-up labels.

Usage: plot_bench.py RESULTS.json OUT.png [--quiet]
Needs only Debian's python3-matplotlib; run it with /usr/bin/python3.
Exit codes: 0 figure written, 1 unreadable or incomplete data, 2 usage, 3 matplotlib missing,
130 SIGINT, 143 SIGTERM (figure_output.py: the temporary is removed, one line on stderr, the
file that was at OUT.png kept; a calling program treats 130/143 as interrupted).
The PNG is written to a temporary file beside it and renamed, so no half-written figure is left.
"""

import figure_output  # first: Ctrl-C during the slow imports below is handled too

PROG = "plot_bench"
figure_output.install(PROG)

fail = figure_output.fail
figure_output.require_matplotlib()
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    data = figure_output.load_json(path)
    for key in ("fk", "solvers", "fk_batched_ns"):
        if key not in data:
            fail(f"{path}: no '{key}' (run arcik_bench with its fk and solvers sections)")
    return data


def label_time(ns):
    if ns >= 1e6:
        return f"{ns / 1e6:.3g} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.3g} us"
    return f"{ns:.3g} ns"


def panel_fk(ax, fk):
    names = [row["name"] for row in fk]
    times = [row["ns_per_tip"] for row in fk]
    base = times[0]
    y = list(range(len(names)))[::-1]
    ax.barh(y, times, color=["#999999"] + ["#1f77b4"] * (len(times) - 1))
    ax.set_xscale("log")
    ax.set_yticks(y)
    ax.set_yticklabels(names)
    for yi, t in zip(y, times):
        ax.text(t * 1.08, yi, f"{label_time(t)}  ({base / t:.1f}x)", va="center", fontsize=8)
    ax.set_xlim(min(times) / 2, base * 8)
    ax.set_xlabel("time per tip (log scale)")
    ax.set_title("Tip forward kinematics")


def panel_solvers(ax, solvers, fk_ns):
    paper = [row for row in solvers if row.get("paper")]
    if not paper:
        fail("no paper solver in the results")
    names = [row["name"] for row in paper]
    per_eval = [row["median_time_ns"] / row["evaluations"] for row in paper]
    own = [max(t - fk_ns, 0.0) for t in per_eval]
    x = range(len(names))
    ax.bar(x, [fk_ns] * len(names), color="#999999", label=f"batched FK ({fk_ns:.3g} ns)")
    ax.bar(x, own, bottom=[fk_ns] * len(names), color="#ff7f0e", label="the algorithm's own work")
    ax.axhline(1.5 * fk_ns, color="k", linestyle="--", linewidth=1, label="target: 1.5 x FK")
    for xi, t, row in zip(x, per_eval, paper):
        ax.text(xi, t * 1.02, f"{row['overhead']:.1f}x", ha="center", va="bottom", fontsize=8)
    ax.set_xticks(list(x))
    ax.set_xticklabels(names)
    ax.set_ylabel("time per evaluation (ns)")
    ax.set_ylim(0, max(per_eval) * 1.4)  # room for the legend above the bars
    ax.set_title("Paper's solvers, 20 x 80 budget (label: overhead)")
    ax.legend(fontsize=7, loc="upper center", ncol=2)


def panel_pagmo(ax, pagmo):
    names = [f"{row['arcik']}\nvs {row['pagmo']}" for row in pagmo]
    arcik = [row["arcik_median_time_ns"] / 1e3 for row in pagmo]
    theirs = [row["pagmo_median_time_ns"] / 1e3 for row in pagmo]
    x = range(len(names))
    width = 0.38
    ax.bar([xi - width / 2 for xi in x], arcik, width, color="#1f77b4", label="arcik")
    ax.bar([xi + width / 2 for xi in x], theirs, width, color="#999999", label="pagmo2")
    ax.set_yscale("log")
    for xi, row, a in zip(x, pagmo, arcik):
        met = row["speedup"] >= row["speedup_target"]
        ax.text(xi - width / 2, a * 1.15, f"{row['speedup']:.1f}x", ha="center", va="bottom", fontsize=8,
                color="k" if met else "#d62728")
    ax.set_xticks(list(x))
    ax.set_xticklabels(names, fontsize=8)
    ax.set_ylabel("median time per solve (us, log scale)")
    ax.set_ylim(min(arcik) / 3, max(theirs) * 4)
    ax.set_title("Side by side with pagmo2 (red: < target)")
    ax.legend(fontsize=8, loc="upper left")


def main():
    args = figure_output.bench_figure_args("Draw arcik_bench's JSON results.")
    data = load(args.results)
    pagmo = data.get("pagmo", [])
    panels = 3 if pagmo else 2
    fig, axes = plt.subplots(1, panels, figsize=(5.2 * panels, 4.2))
    panel_fk(axes[0], data["fk"])
    panel_solvers(axes[1], data["solvers"], data["fk_batched_ns"])
    if pagmo:
        panel_pagmo(axes[2], pagmo)
    figure_output.finish_bench_figure(fig, data, args)


if __name__ == "__main__":
    main()
