"""arcik_workspace: a reachability or dexterity map of a scene or a robot preset from the command
line (docs/workspace.md), on this machine's threads, a local Dask cluster (--workers N) or a
running Dask scheduler (--scheduler tcp://host:port). Bad arguments exit with status 2 and one
line before any work; Ctrl-C writes the cells done, marked partial, and exits with 130. With
--compare / --compare-bending it maps two designs on one grid and reports what only one of them
reaches."""
import argparse
import math
import os
import sys
from typing import Any, List, Optional, Sequence, Tuple

import numpy as np

PROG = "arcik_workspace"


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    p.add_argument("source", metavar="SCENE_OR_PRESET", help="a scene file (YAML) or a robot preset name")
    grid = p.add_mutually_exclusive_group(required=True)
    grid.add_argument("--spacing", type=float, nargs="+", metavar="MM", help="cell spacing: one or three (x y z)")
    grid.add_argument("--counts", type=int, nargs="+", metavar="N", help="cells per axis: one or three")
    p.add_argument("--bounds", type=float, nargs=6, metavar=("XMIN", "YMIN", "ZMIN", "XMAX", "YMAX", "ZMAX"),
                   help="the grid's box (default: the robot's reach box around its base)")
    p.add_argument("--tolerance", type=float, default=1.0, metavar="MM", help="position tolerance (default 1)")
    p.add_argument("--dexterity", type=int, metavar="N",
                   help="also the dexterity map over N tip directions (26: the cube's; else a Fibonacci sphere)")
    p.add_argument("--angle-tolerance", type=float, default=0.05, metavar="RAD",
                   help="direction tolerance of the dexterity map (default 0.05)")
    p.add_argument("--direction-max-evaluations", type=int, metavar="E",
                   help="cap of each direction solve (default 2000; 0: the solver's whole budget), "
                        "docs/workspace.md 'Budgets'")
    p.add_argument("--no-skip", action="store_true",
                   help="solve the cells beyond the robot's reach too (by default they are marked unreachable "
                        "with their distance bound, unsolved)")
    p.add_argument("--threshold", type=float, default=0.5, help="dexterous volume: fraction at least this")
    p.add_argument("--solver", default="pso_lm")
    p.add_argument("--population", type=int)
    p.add_argument("--iterations", type=int)
    p.add_argument("--max-evaluations", type=int)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--chunk-size", type=int, default=1024, help="cells per task (whole blocks of 64)")
    p.add_argument("--threads", type=int, default=0, help="threads in this process (0: every core)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, metavar="N", help="a local Dask cluster of N worker processes")
    where.add_argument("--scheduler", metavar="ADDR", help="a running Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--max-cells", type=float, default=1e8, help="refuse larger grids (default 1e8)")
    p.add_argument("--out", metavar="MAP.npz", help="the map (numpy .npz)")
    p.add_argument("--summary", metavar="MAP.json", help="the JSON summary (default: --out with .json)")
    p.add_argument("--figure", metavar="SLICES.png", help="slice heat maps (x-z, y-z, x-y)")
    p.add_argument("--cloud", metavar="CLOUD.png", help="the reachable cells as a 3-D point cloud")
    p.add_argument("--planes", type=float, nargs=3, metavar=("X", "Y", "Z"),
                   help="the slices' planes (default: middle)")
    p.add_argument("--html", metavar="MAP.html", help="the interactive page (three.js inlined; Debian's libjs-three)")
    p.add_argument("--max-points", type=int, default=200000,
                   help="the page draws at most this many cells (a coarser lattice beyond; default 200000)")
    cmp = p.add_argument_group("comparing two designs on one grid (reachability)")
    cmp.add_argument("--compare", metavar="SCENE_OR_PRESET", help="design b: another scene or preset")
    cmp.add_argument("--bending", type=float, nargs="+", metavar="RAD",
                     help="the map's (design a's) bending bounds for every section: B (-B..B) or MIN MAX (a preset only)")
    cmp.add_argument("--compare-bending", type=float, nargs="+", metavar="RAD",
                     help="design b: design a (or --compare's) with these bending bounds: B (-B..B) or MIN MAX")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def fail(message: str) -> int:
    sys.stderr.write(f"{PROG}: error: {message}\n")
    return 2


def check_output(path: Optional[str], what: str) -> None:
    """An output path that can be written: its folder exists and it is not a non-regular file."""
    if path is None:
        return
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise OSError(f"{what} {path}: folder {folder} does not exist")
    if os.path.exists(path) and not os.path.isfile(path):
        raise OSError(f"{what} {path}: exists and is not a regular file")


def bending_bounds(values: Optional[Sequence[float]], option: str) -> Optional[Tuple[float, float]]:
    """--bending / --compare-bending: B gives (-B, B), MIN MAX themselves; finite, MIN < MAX."""
    from arcik import workspace as ws

    if values is None:
        return None
    if len(values) not in (1, 2):
        raise ws.GridError(f"{option} takes B (for -B..B) or MIN MAX (got {len(values)} values)")
    lo, hi = (-abs(values[0]), abs(values[0])) if len(values) == 1 else (values[0], values[1])
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise ws.GridError(f"{option}: the bounds must be finite with MIN < MAX (got {lo:g} {hi:g})")
    return lo, hi


def design(name: str, bend: Optional[Tuple[float, float]], option: str) -> Tuple[Any, str]:
    """The source `name` (a preset or scene), with every section's bending bounds set to `bend`
    when given (a preset only: the robot then carries the label as its name), and its label."""
    from arcik import workspace as ws

    source = ws.source_of(name)
    if bend is None:
        return source, str(source.get("preset", os.path.basename(source.get("path", name))))
    if source["kind"] != "robot":
        raise ws.GridError(f"{option} changes a robot's bounds, and {name} is a scene: give the scene's robot "
                           "as a preset, or write the variant as a second scene and use --compare")
    label = f"{source.get('preset', name)} bending {bend[0]:.4g}..{bend[1]:.4g}"
    return ws.with_bending_bounds(ws.robot_from_spec(source["robot"]), bend[0], bend[1], name=label), label


def designs(args: argparse.Namespace) -> Tuple[Any, Any, List[str]]:
    """The sources of a compare run: (design a, design b, their labels); raises GridError for a
    combination that cannot be compared."""
    from arcik import workspace as ws

    a_bend = bending_bounds(args.bending, "--bending")
    b_bend = bending_bounds(args.compare_bending, "--compare-bending")
    if args.dexterity is not None:
        raise ws.GridError("--compare / --compare-bending compare reachability maps: drop --dexterity")
    if args.html or args.cloud:
        raise ws.GridError("--html and --cloud show one map: in a comparison, --figure draws the difference")
    b_name = args.compare or args.source
    if ws.source_of(args.source) == ws.source_of(b_name) and a_bend == b_bend:
        raise ws.GridError("design b is design a (same source and bending bounds): nothing to compare")
    a, a_label = design(args.source, a_bend, "--bending")
    b, b_label = design(b_name, b_bend, "--compare-bending")
    if a_label == b_label:
        b_label += " (b)"
    return a, b, [a_label, b_label]


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = parser().parse_args(argv)
    import arcik
    from arcik import workspace as ws

    comparing = args.compare is not None or args.compare_bending is not None
    summary = args.summary or (os.path.splitext(args.out)[0] + ".json" if args.out else None)
    stem = os.path.splitext(args.out)[0] if args.out else None
    outs = [(stem + "_a.npz", "--out"), (stem + "_b.npz", "--out")] if comparing and stem else [(args.out, "--out")]
    try:
        for path, what in outs + [(summary, "--summary"), (args.figure, "--figure"), (args.cloud, "--cloud"),
                                  (args.html, "--html")]:
            check_output(path, what)
        if args.workers is not None and args.workers < 1:
            raise ws.GridError(f"--workers must be at least 1 (got {args.workers})")
        for name in ("spacing", "counts"):
            v = getattr(args, name)
            if v is not None and len(v) not in (1, 3):
                raise ws.GridError(f"--{name} takes one or three values (got {len(v)})")
        if args.max_points < 1:
            raise ws.GridError(f"--max-points must be at least 1 (got {args.max_points})")
        if args.direction_max_evaluations is not None:
            if args.direction_max_evaluations < 0:
                raise ws.GridError(f"--direction-max-evaluations must be at least 0 (got {args.direction_max_evaluations})")
            if args.dexterity is None:
                raise ws.GridError("--direction-max-evaluations caps the direction solves: it needs --dexterity N")
        spacing = None if args.spacing is None else (args.spacing[0] if len(args.spacing) == 1 else args.spacing)
        counts = None if args.counts is None else (args.counts[0] if len(args.counts) == 1 else args.counts)
        bounds = None if args.bounds is None else [args.bounds[:3], args.bounds[3:]]
        design_a, _ = design(args.source, bending_bounds(args.bending, "--bending"), "--bending")
        source = ws.source_of(design_a)
        robot, _ = ws._build(source)
        if comparing:
            design_a, design_b, labels = designs(args)
            rb, _ = ws._build(ws.source_of(design_b))
            if bounds is None:  # as compare() makes it: the box around both reach boxes
                ba, bb = ws.reach_bounds(robot), ws.reach_bounds(rb)
                bounds = [np.minimum(ba[0], bb[0]).tolist(), np.maximum(ba[1], bb[1]).tolist()]
        ws.make_grid(robot, spacing=spacing, counts=counts, bounds=bounds, max_cells=args.max_cells)
        if args.html:
            arcik.check_three_js()
    except (ws.GridError, arcik.Error, OSError) as e:
        return fail(str(e))

    kwargs = dict(spacing=spacing, counts=counts, bounds=bounds, tolerance_mm=args.tolerance, solver=args.solver,
                  seed=args.seed, chunk_size=args.chunk_size, threads=args.threads, population=args.population,
                  iterations=args.iterations, max_evaluations=args.max_evaluations, max_cells=args.max_cells,
                  progress=not args.no_progress, skip_out_of_reach=not args.no_skip)
    cluster = client = None
    try:
        if args.workers is not None or args.scheduler is not None:
            from dask.distributed import Client, LocalCluster
            if args.workers is not None:
                cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                                       dashboard_address=":0", silence_logs=40)
                client = Client(cluster)
            else:
                client = Client(args.scheduler, timeout=30)
        if comparing:  # as arcik.workspace.compare, but a Ctrl-C during design a stops the comparison
            ma = ws.reachability(design_a, client=client, **kwargs)
            mb = None if ma.partial else ws.reachability(design_b, client=client, **kwargs)
        elif args.dexterity is not None:
            cap = ws.DIRECTION_MAX_EVALUATIONS if args.direction_max_evaluations is None else args.direction_max_evaluations
            m = ws.dexterity(source, directions=args.dexterity, angle_tolerance_rad=args.angle_tolerance,
                             direction_max_evaluations=cap, client=client, **kwargs)
        else:
            m = ws.reachability(source, client=client, **kwargs)
    except (ws.GridError, arcik.Error, OSError, ValueError) as e:
        return fail(str(e))
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    if comparing:
        return write_comparison(args, ma, mb, labels, stem, summary)

    try:
        if args.out:
            m.save_npz(args.out)
        if summary:
            m.save_summary(summary, threshold=args.threshold)
        if args.figure:
            m.plot_slices(args.figure, planes=args.planes)
        if args.cloud:
            m.plot_cloud(args.cloud)
        if args.html:
            m.save_html(args.html, max_points=args.max_points, threshold=args.threshold,
                        source=design_a if args.bending is not None else None)
    except (OSError, arcik.Error, ws.GridError) as e:
        return fail(str(e))
    s = m.summary(args.threshold)
    line = (f"{PROG}: {s['cells']} cells ({'x'.join(map(str, s['shape']))}), {s['reachable_cells']} reachable, "
            f"{s['reachable_volume_mm3'] / 1e6:.3g} L")
    if m.in_scene:
        line += f", {s['collision_free_cells']} collision-free"
    if args.dexterity is not None:
        line += f", dexterous (>= {args.threshold:g}) {s['dexterous_volume_mm3'] / 1e6:.3g} L"
    line += f", {s['seconds']:.1f} s" + (" (PARTIAL: interrupted)" if m.partial else "")
    print(line)
    return 130 if m.partial else 0


def write_comparison(args: argparse.Namespace, ma: Any, mb: Any, labels: List[str], stem: Optional[str],
                     summary: Optional[str]) -> int:
    """A comparison's files (both maps, the JSON summary, the difference figure) and its line;
    interrupted during design a (mb None), the complete cells of a alone."""
    from arcik import workspace_compare as wc

    if mb is None:
        try:
            if stem:
                ma.save_npz(stem + "_a.npz")
        except OSError as e:
            return fail(str(e))
        kept = f"; {stem}_a.npz holds its complete cells" if stem else ""
        print(f"{PROG}: interrupted while mapping {labels[0]} (PARTIAL: {int(ma.complete.sum())} of {ma.grid.size} "
              f"cells): nothing compared{kept}")
        return 130
    c = wc.from_maps(ma, mb)
    try:
        if stem:
            c["a"].save_npz(stem + "_a.npz")
            c["b"].save_npz(stem + "_b.npz")
        if summary:
            wc.save_summary(c, summary, labels)
        if args.figure:
            wc.plot_difference(c, args.figure, planes=args.planes, labels=labels)
    except OSError as e:
        return fail(str(e))
    s = wc.summary(c, labels)
    partial = s["partial"]
    print(f"{PROG}: {labels[0]} against {labels[1]}, {s['cells']} cells ({'x'.join(map(str, s['shape']))}): "
          f"only a {s['only_a_mm3'] / 1e6:.3g} L, only b {s['only_b_mm3'] / 1e6:.3g} L, both {s['both_mm3'] / 1e6:.3g} L "
          f"(a {s['a_volume_mm3'] / 1e6:.3g} L, b {s['b_volume_mm3'] / 1e6:.3g} L), {s['seconds']:.1f} s"
          + (" (PARTIAL: interrupted)" if partial else ""))
    return 130 if partial else 0


if __name__ == "__main__":
    sys.exit(main())
