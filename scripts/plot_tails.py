#!/usr/bin/python3
"""The tail figure of docs/performance.md: how long the slowest queries take, per method.

Reads the JSON that `arcik_bench --only pose --json FILE` writes (its records pose_position,
pose_5dof and pose_6dof, each method's 1000 quantiles of time per query) and draws one PNG with
a panel per goal set: the fraction of queries slower than t against t, both on log scales (a
survival function: the median is where a curve crosses 0.5, the p99 where it crosses 0.01, the
maximum where it ends).

Usage: plot_tails.py RESULTS.json OUT.png [--quiet]
Needs only Debian's python3-matplotlib; run it with /usr/bin/python3.
Exit codes as plot_bench.py's: 0 figure written, 1 unreadable or incomplete data, 2 usage,
3 matplotlib missing, 130 SIGINT, 143 SIGTERM (figure_output.py). The PNG is written completely
or not at all.
"""


import figure_output  # first: Ctrl-C during the slow imports below is handled too

PROG = "plot_tails"
figure_output.install(PROG)

fail = figure_output.fail
figure_output.require_matplotlib()
import matplotlib.pyplot as plt  # noqa: E402

SETS = [("pose_position", "position goals (DCM-S-CDCR, 4 variables)"),
        ("pose_5dof", "5-DoF goals (CIDGIKc-like, 9 variables)"),
        ("pose_6dof", "6-DoF goals (free planes, 8 variables)")]
STYLE = {"arcik pso_lm": dict(color="tab:blue", lw=2.2),
         "arcik lm": dict(color="tab:green", lw=1.4),
         "arcik pso_lm, uniform restarts": dict(color="tab:blue", lw=1.4, ls="--"),
         "NLopt LD_LBFGS": dict(color="tab:red", lw=1.6),
         "Ceres LM": dict(color="tab:orange", lw=1.4)}


def load(path):
    data = figure_output.load_json(path)
    present = [key for key, _ in SETS if key in data]
    if not present:
        fail(f"{path}: no pose_position, pose_5dof or pose_6dof (run arcik_bench with its pose section)")
    for key in present:
        for m in data[key]:
            if len(m.get("quantiles_ns", [])) < 2:
                fail(f"{path}: {key}: '{m.get('method', '?')}' has no quantiles_ns (an older arcik_bench?)")
    return data


def panel(ax, title, methods):
    for m in methods:
        q = m["quantiles_ns"]
        k = len(q) - 1  # k quantiles (i + 1/2) / k, then the maximum
        t = [v / 1e3 for v in q]
        slower = [1.0 - (i + 0.5) / k for i in range(k)] + [0.5 / k]
        ax.step(t, slower, where="post", label=m["method"], **STYLE.get(m["method"], {}))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(0.5 / (len(methods[0]["quantiles_ns"]) - 1) / 1.5, 1.0)
    ax.axhline(0.01, color="grey", lw=0.6, ls=":")
    ax.text(ax.get_xlim()[0], 0.011, " p99", fontsize=7, color="grey", va="bottom")
    ax.axhline(0.5, color="grey", lw=0.6, ls=":")
    ax.text(ax.get_xlim()[0], 0.55, " median", fontsize=7, color="grey", va="bottom")
    ax.set_xlabel("time per query (us, log scale)")
    ax.set_ylabel("fraction of queries slower")
    ax.set_title(f"{title}, {methods[0]['queries']} queries", fontsize=9)
    ax.grid(True, which="major", lw=0.3)
    ax.legend(fontsize=7, loc="upper right")


def main():
    args = figure_output.bench_figure_args("Draw the time-per-query tails of arcik_bench's pose section.")
    data = load(args.results)
    sets = [(key, title) for key, title in SETS if key in data]
    fig, axes = plt.subplots(1, len(sets), figsize=(5.0 * len(sets), 4.2), squeeze=False)
    for ax, (key, title) in zip(axes[0], sets):
        panel(ax, title, data[key])
    figure_output.finish_bench_figure(fig, data, args)


if __name__ == "__main__":
    main()
