"""Workspace and dexterity maps (docs/workspace.md): IK over a 3-D grid of targets, on one machine
(C++ threads, arcik.solve_batch) or on a Dask cluster, with identical results either way.

A map is computed in chunks of whole seed blocks of BLOCK cells. Cell j of the flat (C-order)
grid is solved with the seed batch_seed(derive_seed(seed, STREAM_REACH, j // BLOCK), j % BLOCK),
and the directions of cell j with batch_seed(derive_seed(seed, STREAM_DEX, j), d): a pure
function of the base seed and the cell index, so the map does not depend on the chunk size, the
worker count, the thread count or on a task being rerun. Budgets are iteration and evaluation
counts, never time limits, for the same reason.
"""
import hashlib
import json
import math
import os
import sys
import tempfile
import time

import numpy as np

import arcik

BLOCK = 64
STREAM_REACH = 0x57535245  # arcik's seed streams of the workspace maps (arcik/seed.hpp)
STREAM_DEX = 0x57534458
MAX_CELLS = 10 ** 8
DEFAULT_CHUNK = 1024
DIRECTION_MAX_EVALUATIONS = 2000  # the direction solves' default cap (docs/workspace.md, "Budgets")


class GridError(ValueError):
    """A grid that cannot be computed (bad spacing, counts or bounds, too many cells)."""


# Sources: what a task rebuilds the robot (and scene) from. Robots travel as plain dicts, scenes
# as absolute paths (workers of a real cluster need the same file system or a copy).

_SECTION_FIELDS = ("length", "phi", "theta_min", "theta_max", "phi_free", "phi_min", "phi_max",
                   "length_free", "length_min", "length_max", "radius")
_TENDON_FIELDS = ("section", "radius", "angle", "displacement_limit")


def robot_spec(robot):
    """A robot as a JSON-able dict (robot_from_spec rebuilds it)."""
    return {
        "name": robot.name,
        "rotation": robot.rotation,
        "base": np.asarray(robot.base).tolist(),
        "sections": [{f: getattr(s, f) for f in _SECTION_FIELDS} for s in robot.sections],
        "tendons": [{f: getattr(t, f) for f in _TENDON_FIELDS} for t in robot.tendons],
    }


def robot_from_spec(spec):
    """The robot of a robot_spec dict."""
    return arcik.Robot([arcik.Section(**s) for s in spec["sections"]], name=spec["name"],
                       rotation=spec["rotation"], base=np.asarray(spec["base"]),
                       tendons=[arcik.Tendon(**t) for t in spec["tendons"]])


def with_bending_bounds(robot, theta_min, theta_max, name=None):
    """The robot with every section's bending bounds set to [theta_min, theta_max] (a design
    variant for compare, e.g. +-pi/2 against +-2pi/3)."""
    spec = robot_spec(robot)
    for s in spec["sections"]:
        s["theta_min"], s["theta_max"] = float(theta_min), float(theta_max)
    if name is not None:
        spec["name"] = name
    return robot_from_spec(spec)


def source_of(robot_or_scene):
    """The task source of a Robot, a Scene, a scene file path or a preset name."""
    if isinstance(robot_or_scene, dict):
        return robot_or_scene
    if isinstance(robot_or_scene, arcik.Robot):
        return {"kind": "robot", "robot": robot_spec(robot_or_scene)}
    if isinstance(robot_or_scene, arcik.Scene):
        if not os.path.isfile(robot_or_scene.path):
            raise GridError(f"scene '{robot_or_scene.path}' has no file (parse_scene): save it and pass the path")
        return {"kind": "scene", "path": os.path.abspath(robot_or_scene.path)}
    if isinstance(robot_or_scene, (str, os.PathLike)):
        text = os.fspath(robot_or_scene)
        if text in arcik.preset_names():
            return {"kind": "robot", "robot": robot_spec(arcik.preset(text)), "preset": text}
        if os.path.isfile(text):
            return {"kind": "scene", "path": os.path.abspath(text)}
        raise GridError(f"'{text}' is neither a preset ({', '.join(arcik.preset_names())}) nor a scene file")
    raise TypeError(f"expected a Robot, Scene, scene path or preset name, got {type(robot_or_scene).__name__}")


_CACHE = {}


def _build(source):
    """(robot, checker or None) of a source, cached per process (a worker reuses them)."""
    key = json.dumps(source, sort_keys=True)
    if key not in _CACHE:
        if source["kind"] == "scene":
            scene = arcik.load_scene(source["path"])
            checker = arcik.CollisionChecker(scene.robot, arcik.CollisionWorld(scene.obstacles), scene.collision)
            _CACHE[key] = (scene.robot, checker)
        else:
            _CACHE[key] = (robot_from_spec(source["robot"]), None)
    return _CACHE[key]


# Grids

class Grid:
    """Cell centres x, y, z (mm) of a box grid; cell j = (i * ny + k) * nz + l (C order)."""

    def __init__(self, x, y, z, step):
        self.x, self.y, self.z = (np.asarray(a, dtype=np.float64) for a in (x, y, z))
        self.step = tuple(float(v) for v in step)

    @property
    def shape(self):
        return (len(self.x), len(self.y), len(self.z))

    @property
    def size(self):
        return int(np.prod(self.shape))

    @property
    def cell_volume(self):
        """The volume of a cell, dx * dy * dz (mm^3)."""
        return float(np.prod(self.step))

    def points(self, start=0, stop=None):
        """The (stop - start, 3) centres of cells start..stop."""
        stop = self.size if stop is None else stop
        i, k, l = np.unravel_index(np.arange(start, stop), self.shape)
        return np.column_stack([self.x[i], self.y[k], self.z[l]])

    def spec(self):
        return {"x": self.x.tolist(), "y": self.y.tolist(), "z": self.z.tolist(), "step": list(self.step)}


def reach_bounds(robot):
    """The bounding box of the robot's reach ball: the base position +- its total length."""
    centre = np.asarray(robot.base)[:3, 3]
    r = robot.total_length
    return np.stack([centre - r, centre + r])


def _finite_number(value, what):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise GridError(f"{what} must be a number (got {value!r})") from None
    if not math.isfinite(v):
        raise GridError(f"{what} must be finite (got {value!r})")
    return v


def make_grid(robot, spacing=None, counts=None, bounds=None, max_cells=MAX_CELLS):
    """The grid of spacing (mm, one number or three) or counts (cells per axis) over bounds
    ((3, 2) or (2, 3): min and max per axis; default reach_bounds). Raises GridError before any
    work for a bad grid."""
    if (spacing is None) == (counts is None):
        raise GridError("give exactly one of spacing and counts")
    if bounds is None:
        lo, hi = reach_bounds(robot)
    else:
        b = np.asarray(bounds, dtype=np.float64)
        if b.shape == (3, 2):
            b = b.T
        if b.shape != (2, 3):
            raise GridError(f"bounds must be (2, 3) (min row, max row) or (3, 2), got shape {b.shape}")
        if not np.all(np.isfinite(b)):
            raise GridError("bounds must be finite")
        lo, hi = b
        for axis, a, c in zip("xyz", lo, hi):
            if not a < c:
                raise GridError(f"bounds inverted or empty on {axis}: min {a:g} >= max {c:g}")
    if spacing is not None:
        s = np.broadcast_to(np.asarray(spacing, dtype=object), (3,))
        s = np.array([_finite_number(v, "spacing") for v in s])
        if np.any(s <= 0):
            raise GridError(f"spacing must be positive (got {', '.join(f'{v:g}' for v in s)})")
        n = np.maximum(1, np.ceil((hi - lo) / s - 1e-9))
    else:
        c = np.broadcast_to(np.asarray(counts, dtype=object), (3,))
        if any(isinstance(v, bool) or not float(v).is_integer() or v < 1 for v in c):
            raise GridError(f"counts must be positive integers (got {list(c)})")
        n = np.array([float(v) for v in c])
        s = (hi - lo) / n
    total = float(np.prod(n))
    if total > max_cells:
        raise GridError(f"grid of {int(n[0])} x {int(n[1])} x {int(n[2])} = {total:.3g} cells exceeds the cap of "
                        f"{max_cells:.3g} (coarser spacing or smaller bounds)")
    mid = (lo + hi) / 2
    axes = [mid[a] + (np.arange(int(n[a])) - (n[a] - 1) / 2) * s[a] for a in range(3)]
    return Grid(*axes, step=s)


def directions(n=26):
    """Unit tip directions: 26 (the cube's face, edge and corner directions) or a Fibonacci
    sphere of n points."""
    if isinstance(n, bool) or int(n) != n or n < 1:
        raise GridError(f"directions must be a positive integer (got {n!r})")
    n = int(n)
    if n == 26:
        d = np.array([(a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1) if (a, b, c) != (0, 0, 0)],
                     dtype=np.float64)
        return d / np.linalg.norm(d, axis=1, keepdims=True)
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    r = np.sqrt(1 - z * z)
    phi = math.pi * (3 - math.sqrt(5)) * i
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


# Tasks

def reach_lower_bound(robot, points):
    """A lower bound on the position error of any configuration at each point: its distance from
    the base position minus the robot's longest total length (extensible sections at
    length_max). A section's chord is at most its arc length, so the tip is never farther from
    the base than the sum of the lengths; points whose bound exceeds the tolerance are out of
    reach and need no solve."""
    centre = np.asarray(robot.base)[:3, 3]
    return np.linalg.norm(np.asarray(points, dtype=np.float64) - centre, axis=1) - robot.total_length


# A skipped cell's bound must exceed the tolerance by this much (mm), far above the rounding of
# forward kinematics, so that no cell a solve could reach is ever skipped.
SKIP_MARGIN_MM = 1e-6


_BUDGET_KEYS = ("population", "iterations", "max_evaluations")


def _budget(options):
    return {k: options[k] for k in _BUDGET_KEYS if options.get(k) is not None}


def _direction_budget(options):
    """The direction solves' budget: direction_population and direction_iterations, or the reach
    solves' when None; direction_max_evaluations, or max_evaluations when None (0: no cap)."""
    budget = _budget(options)
    budget.update({k: options["direction_" + k] for k in _BUDGET_KEYS if options.get("direction_" + k) is not None})
    return budget


def run_chunk(source, grid_spec, start, stop, options, reach=None, within=None):
    """Cells start..stop (start a multiple of BLOCK) of a map: a pure function of its arguments,
    the unit of work of a Dask task. Returns a dict of arrays. reach: the chunk's arrays of a
    reachability map computed with the same options (a dexterity map then only adds the
    direction solves). within: the chunk's cells to solve (bool), the others are not solved."""
    robot, checker = _build(source)
    grid = Grid(grid_spec["x"], grid_spec["y"], grid_spec["z"], grid_spec["step"])
    solver = arcik.make_solver(options["solver"], **options.get("params", {}))
    problem = arcik.IkProblem(robot, [0.0, 0.0, 0.0])
    if checker is not None and options.get("penalize", True):
        problem = problem.with_term(arcik.CollisionPenalty(checker))
    tol = options["tolerance_mm"]
    threads = options.get("threads", 1)
    points = grid.points(start, stop)
    count = stop - start
    if reach is not None:
        out = {k: np.asarray(v).copy() for k, v in reach.items()}
    else:
        out = _reach_chunk(robot, checker, solver, problem, points, start, stop, options, within)
    dirs = options.get("directions")
    if dirs is not None:
        dirs = np.asarray(dirs)
        angle_tol = options["angle_tolerance_rad"]
        budget = _direction_budget(options)
        fraction = np.full(count, np.nan)
        usable = out["collision_free"] if checker is not None else out["reachable"]
        cells = np.flatnonzero(usable)
        if cells.size:
            # Direction i of cell j = start + c has the seed batch_seed(derive_seed(seed, STREAM_DEX, j), i), the
            # seed a batch of that cell alone would give it; all cells are one batch, so that no
            # thread waits for the slowest direction of a cell.
            goals, seeds = [], []
            for c in cells:
                cell_seed = arcik.derive_seed(options["seed"], STREAM_DEX, start + int(c))
                goals.extend(arcik.TipGoal.with_direction(points[c], d) for d in dirs)
                seeds.extend(arcik.batch_seed(cell_seed, i) for i in range(len(dirs)))
            r = arcik.solve_batch(solver, problem, goals, threads=threads, seeds=seeds,
                                  tolerance_mm=tol, angle_tolerance_rad=angle_tol, stop_at_tolerance=True, **budget)
            if r.interrupted:
                raise KeyboardInterrupt
            ok = (r.error_mm <= tol) & (r.angle_error_rad <= angle_tol)
            if checker is not None:
                ok &= checker.clearances(r.q) > 0
            fraction[cells] = np.count_nonzero(ok.reshape(cells.size, len(dirs)), axis=1) / len(dirs)
        out["fraction"] = fraction
    return out


def _reach_chunk(robot, checker, solver, problem, points, start, stop, options, within=None):
    """The reachability arrays of cells start..stop. The solved cells of seed block b (all of them,
    or those not provably out of reach, and of those the ones within) are one solve_batch with
    the seed derive_seed(seed, STREAM_REACH, b)."""
    tol = options["tolerance_mm"]
    count = stop - start
    bound = reach_lower_bound(robot, points)
    solved = ~(bound > tol + SKIP_MARGIN_MM) if options.get("skip_out_of_reach", True) else np.ones(count, bool)
    error = np.where(solved, np.nan, bound)  # a skipped cell's error: the lower bound
    if within is not None:
        solved &= np.asarray(within, dtype=bool)  # and NaN outside within (no bound known)
    q = np.full((count, robot.num_variables), np.nan)
    budget = _budget(options)
    for b in range(start, stop, BLOCK):
        e = min(b + BLOCK, stop)
        rows = np.flatnonzero(solved[b - start:e - start]) + (b - start)
        if rows.size == 0:
            continue
        r = arcik.solve_batch(solver, problem, points[rows], threads=options.get("threads", 1),
                              seed=arcik.derive_seed(options["seed"], STREAM_REACH, b // BLOCK),
                              tolerance_mm=tol, stop_at_tolerance=True, **budget)
        if r.interrupted:  # Ctrl-C: the chunk is dropped whole
            raise KeyboardInterrupt
        error[rows] = r.error_mm
        q[rows] = r.q
    out = {"error_mm": error, "reachable": solved & (error <= tol), "q": q, "solved": solved}
    if checker is not None:
        clearance = np.full(count, np.nan)
        if np.any(solved):
            clearance[solved] = checker.clearances(q[solved])
        out["clearance_mm"] = clearance
        out["collision_free"] = out["reachable"] & (clearance > 0)
    return out


# Results

class WorkspaceMap:
    """A computed map: the grid axes x, y, z (mm) and per-cell arrays of shape (nx, ny, nz):
    reachable, error_mm, q (nx, ny, nz, n), solved (false where the cell was not solved: provably
    out of reach, error_mm then that lower bound, or outside within, error_mm NaN; q NaN); in a
    scene collision_free and clearance_mm (NaN where not solved); in a dexterity map fraction
    (NaN where not reached). complete marks the cells computed (all of them unless partial,
    after Ctrl-C)."""

    def __init__(self, grid, arrays, complete, meta):
        self.grid = grid
        self.x, self.y, self.z = grid.x, grid.y, grid.z
        shape = grid.shape
        for name, value in arrays.items():
            setattr(self, name, value.reshape(shape + value.shape[1:]))
        self._names = sorted(arrays)
        self.complete = complete.reshape(shape)
        self.partial = not bool(np.all(complete))
        self.meta = meta

    @property
    def in_scene(self):
        return hasattr(self, "collision_free")

    @property
    def cell_volume_mm3(self):
        return self.grid.cell_volume

    def arrays(self):
        """The per-cell arrays by name."""
        return {n: getattr(self, n) for n in self._names}

    def reachable_volume_mm3(self):
        return float(np.count_nonzero(self.reachable)) * self.cell_volume_mm3

    def collision_free_volume_mm3(self):
        return float(np.count_nonzero(self.collision_free)) * self.cell_volume_mm3 if self.in_scene else None

    def dexterous_volume_mm3(self, threshold=0.5):
        """The volume of the cells whose fraction of directions reached is at least threshold."""
        if not hasattr(self, "fraction"):
            return None
        return float(np.count_nonzero(np.nan_to_num(self.fraction, nan=-1.0) >= threshold)) * self.cell_volume_mm3

    def slice_stats(self, axis="z"):
        """Per slice normal to axis: its coordinate, reachable cells, and the mean fraction."""
        a = "xyz".index(axis)
        coords = (self.x, self.y, self.z)[a]
        other = tuple(i for i in range(3) if i != a)
        reach = np.count_nonzero(self.reachable, axis=other)
        rows = []
        for i, c in enumerate(coords):
            row = {axis: float(c), "reachable_cells": int(reach[i])}
            if self.in_scene:
                row["collision_free_cells"] = int(np.count_nonzero(np.take(self.collision_free, i, axis=a)))
            if hasattr(self, "fraction"):
                f = np.take(self.fraction, i, axis=a)
                row["mean_fraction"] = float(np.nanmean(f)) if np.any(np.isfinite(f)) else None
            rows.append(row)
        return rows

    def summary(self, threshold=0.5):
        s = dict(self.meta)
        s.update({
            "shape": list(self.grid.shape),
            "cells": self.grid.size,
            "cell_mm": list(self.grid.step),
            "partial": self.partial,
            "complete_cells": int(np.count_nonzero(self.complete)),
            "reachable_cells": int(np.count_nonzero(self.reachable)),
            "reachable_volume_mm3": self.reachable_volume_mm3(),
        })
        if hasattr(self, "solved"):
            s["solved_cells"] = int(np.count_nonzero(self.solved))
        if self.in_scene:
            s["collision_free_cells"] = int(np.count_nonzero(self.collision_free))
            s["collision_free_volume_mm3"] = self.collision_free_volume_mm3()
        if hasattr(self, "fraction"):
            s["dexterity_threshold"] = threshold
            s["dexterous_volume_mm3"] = self.dexterous_volume_mm3(threshold)
            f = self.fraction[np.isfinite(self.fraction)]
            s["mean_fraction"] = float(f.mean()) if f.size else None
        s["slices_z"] = self.slice_stats("z")
        return s

    def equals(self, other):
        """Bit-identical maps: the same grid and the same bytes in every array."""
        if self.grid.shape != other.grid.shape or self._names != other._names:
            return False
        same = all(np.array_equal(a, b) for a, b in zip((self.x, self.y, self.z), (other.x, other.y, other.z)))
        return same and all(getattr(self, n).tobytes() == getattr(other, n).tobytes() for n in self._names)

    def save_npz(self, path):
        """The grid and every array in a .npz, written completely or not at all."""
        def write(f):
            np.savez_compressed(f, x=self.x, y=self.y, z=self.z, step=np.array(self.grid.step), complete=self.complete,
                                meta=np.array(json.dumps(self.meta)), **self.arrays())
        _atomic_write(path, write, binary=True)

    def save_summary(self, path, threshold=0.5):
        """summary() as JSON, written completely or not at all."""
        _atomic_write(path, lambda f: f.write(json.dumps(self.summary(threshold), indent=2) + "\n"))

    def plot_slices(self, path, planes=None, value=None):
        """Heat maps of x-z, y-z and x-y slices through planes (x, y, z; default the grid's middle):
        the dexterity fraction in a dexterity map, else the best error (mm, capped) with the
        reachable boundary."""
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        value = value or ("fraction" if hasattr(self, "fraction") else "error_mm")
        data = getattr(self, value).astype(np.float64)
        cap = 10 * self.meta["tolerance_mm"]
        if value == "error_mm":
            data = np.minimum(data, cap)
            if hasattr(self, "solved"):
                data[~self.solved & self.complete] = cap  # not solved: out of reach (or outside within)
        centre = [float(a[len(a) // 2]) for a in (self.x, self.y, self.z)]
        planes = centre if planes is None else [centre[i] if p is None else p for i, p in enumerate(planes)]
        idx = [int(np.argmin(np.abs(a - p))) for a, p in zip((self.x, self.y, self.z), planes)]
        views = [("x", "z", 1, data[:, idx[1], :], self.reachable[:, idx[1], :], f"y = {self.y[idx[1]]:.0f} mm"),
                 ("y", "z", 0, data[idx[0], :, :], self.reachable[idx[0], :, :], f"x = {self.x[idx[0]]:.0f} mm"),
                 ("x", "y", 2, data[:, :, idx[2]], self.reachable[:, :, idx[2]], f"z = {self.z[idx[2]]:.0f} mm")]
        top = float(np.nanmax(data)) if value == "fraction" and np.any(data > 0) else 1.0  # small fractions visible
        fig, axes = plt.subplots(1, 3, figsize=(13, 4.4), constrained_layout=True)
        axis = {"x": self.x, "y": self.y, "z": self.z}
        for ax, (h, v, _, d, reach, title) in zip(axes, views):
            extent = [axis[h][0], axis[h][-1], axis[v][0], axis[v][-1]]
            im = ax.imshow(d.T, origin="lower", extent=extent, aspect="equal",
                           cmap="viridis" if value == "fraction" else "magma_r",
                           vmin=0 if value == "fraction" else None, vmax=top if value == "fraction" else None)
            if reach.any() and min(reach.shape) > 1:
                ax.contour(axis[h], axis[v], reach.T.astype(float), levels=[0.5], colors="w", linewidths=0.8)
            ax.set_xlabel(f"{h} (mm)")
            ax.set_ylabel(f"{v} (mm)")
            ax.set_title(title)
        fig.colorbar(im, ax=axes, shrink=0.85, label="fraction of directions" if value == "fraction" else
                     f"best position error (mm, capped at {cap:g})")
        fig.suptitle(self._title())
        _atomic_figure(fig, path)
        plt.close(fig)

    def plot_cloud(self, path):
        """The reachable cells as a 3-D point cloud (coloured by fraction in a dexterity map)."""
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        mask = self.collision_free if self.in_scene else self.reachable
        p = self.grid.points()[mask.reshape(-1)]
        fig = plt.figure(figsize=(6.5, 6))
        ax = fig.add_subplot(projection="3d")
        colour = self.fraction.reshape(-1)[mask.reshape(-1)] if hasattr(self, "fraction") else p[:, 2]
        sc = ax.scatter(p[:, 0], p[:, 1], p[:, 2], c=colour, s=3, cmap="viridis", alpha=0.6, depthshade=False)
        if hasattr(self, "fraction"):
            fig.colorbar(sc, ax=ax, shrink=0.6, label="fraction of directions")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.set_zlabel("z (mm)")
        ax.set_title(self._title())
        _atomic_figure(fig, path)
        plt.close(fig)

    def save_html(self, path, title=None, max_points=None, source=None, threshold=0.5):
        """The interactive page of the map (arcik.workspace_page.save_html: docs/workspace.md
        "The interactive page"), written completely or not at all."""
        from arcik import workspace_page
        workspace_page.save_html(self, path, title=title, source=source, threshold=threshold,
                                 max_points=workspace_page.MAX_POINTS if max_points is None else max_points)

    def _title(self):
        what = "dexterity" if hasattr(self, "fraction") else "reachability"
        kind = "collision-free " if self.in_scene else ""
        partial = " (partial)" if self.partial else ""
        return f"{self.meta.get('name', '')}: {kind}{what}, {self.grid.size} cells{partial}"

    def __repr__(self):
        return (f"<arcik.workspace.WorkspaceMap {'x'.join(map(str, self.grid.shape))}, "
                f"{int(np.count_nonzero(self.reachable))} reachable{', partial' if self.partial else ''}>")


def load_map(path):
    """A WorkspaceMap saved by save_npz."""
    with np.load(path, allow_pickle=False) as f:
        grid = Grid(f["x"], f["y"], f["z"], f["step"])
        skip = {"x", "y", "z", "step", "complete", "meta"}
        arrays = {k: f[k].reshape((grid.size,) + f[k].shape[3:]) for k in f.files if k not in skip}
        return WorkspaceMap(grid, arrays, f["complete"].reshape(-1), json.loads(str(f["meta"])))


def _atomic_write(path, write, binary=False):
    """Writes path through a temporary file in its folder and os.replace; refuses a path that
    exists and is not a regular file (a device or a folder)."""
    path = os.fspath(path)
    if os.path.exists(path) and not os.path.isfile(path):
        raise OSError(f"{path}: exists and is not a regular file; not written")
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".arcik_ws_", dir=folder)
    try:
        with os.fdopen(fd, "wb" if binary else "w") as f:
            write(f)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # a plain file's mode, not mkstemp's 0600
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _atomic_figure(fig, path):
    fmt = os.path.splitext(os.fspath(path))[1].lstrip(".") or "png"
    _atomic_write(path, lambda f: fig.savefig(f, format=fmt, dpi=110), binary=True)


# Running maps

def _options(robot, solver, params, seed, tolerance_mm, population, iterations, max_evaluations, threads,
             skip_out_of_reach=True):
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or not 0 <= int(seed) < 2 ** 64:
        raise GridError(f"seed must be an integer in 0..2^64-1 (got {seed!r})")
    tol = _finite_number(tolerance_mm, "tolerance_mm")
    if tol <= 0:
        raise GridError(f"tolerance_mm must be positive (got {tolerance_mm!r})")
    arcik.make_solver(solver, **(params or {}))  # a bad solver or parameter fails here, before any work
    return {"solver": solver, "params": dict(params or {}), "seed": int(seed), "tolerance_mm": tol,
            "population": population, "iterations": iterations, "max_evaluations": max_evaluations,
            "threads": threads, "skip_out_of_reach": bool(skip_out_of_reach)}


# The options a reachability map depends on (a dexterity map may reuse a map computed with the same).
_REACH_KEYS = ("solver", "params", "seed", "tolerance_mm", "population", "iterations", "max_evaluations",
               "skip_out_of_reach", "within")


def _reach_key(source, grid, options):
    text = json.dumps([source, grid.spec(), {k: options.get(k) for k in _REACH_KEYS}], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _chunks(size, chunk_size):
    if isinstance(chunk_size, bool) or int(chunk_size) != chunk_size or chunk_size < 1:
        raise GridError(f"chunk_size must be a positive integer (got {chunk_size!r})")
    step = max(BLOCK, -(-int(chunk_size) // BLOCK) * BLOCK)  # whole seed blocks
    return [(a, min(a + step, size)) for a in range(0, size, step)]


class _Progress:
    """tqdm when it is installed, else a progress line on stderr; nothing when disabled; a
    callable is called with (cells done, cells in all) after every chunk."""

    def __init__(self, total, enabled, unit):
        self.callback = enabled if callable(enabled) else None
        enabled = bool(enabled) and self.callback is None
        self.bar, self.done, self.total, self.enabled, self.t0 = None, 0, total, enabled, time.monotonic()
        if enabled:
            try:
                from tqdm import tqdm
                self.bar = tqdm(total=total, unit=unit, unit_scale=True, file=sys.stderr, dynamic_ncols=True)
            except ImportError:
                pass

    def update(self, n):
        self.done += n
        if self.callback is not None:
            self.callback(self.done, self.total)
        elif self.bar is not None:
            self.bar.update(n)
        elif self.enabled:
            dt = time.monotonic() - self.t0
            rate = self.done / dt if dt > 0 else 0.0
            eta = (self.total - self.done) / rate if rate > 0 else float("nan")
            sys.stderr.write(f"\r{self.done}/{self.total} cells, {rate:.0f}/s, ETA {eta:.0f} s")
            sys.stderr.flush()

    def close(self):
        if self.bar is not None:
            self.bar.close()
        elif self.enabled:
            sys.stderr.write("\n")


def _compute(robot_or_scene, spacing, counts, bounds, options, chunk_size, client, progress, dirs, max_cells,
             reach=None, within=None):
    source = source_of(robot_or_scene)
    robot, checker = _build(source)
    grid = make_grid(robot, spacing=spacing, counts=counts, bounds=bounds, max_cells=max_cells)
    if within is not None:
        if within.partial or within.grid.shape != grid.shape or not all(
                np.array_equal(u, v) for u, v in zip((within.x, within.y, within.z), (grid.x, grid.y, grid.z))):
            raise GridError("within: a complete map on the same grid is needed")
        inside = np.asarray(within.reachable, dtype=bool).reshape(-1)
        options = dict(options, within=hashlib.sha256(inside.tobytes()).hexdigest()[:32])
    if reach is not None and within is None and reach.meta.get("within") is not None:
        options = dict(options, within=reach.meta["within"])  # a dexterity map of a map solved within another
    key = _reach_key(source, grid, options)
    if reach is not None:
        if reach.partial or reach.meta.get("reach_key") != key:
            raise GridError("reach: a complete reachability map of the same source, grid and options is needed "
                            "(solver, params, seed, tolerance_mm, budget, skip_out_of_reach)")
    if dirs is not None:
        options = dict(options, directions=dirs.tolist())
    chunks = _chunks(grid.size, chunk_size)
    spec = grid.spec()
    reach_names = ["error_mm", "reachable", "q", "solved"] + \
        (["clearance_mm", "collision_free"] if checker is not None else [])
    names = reach_names + (["fraction"] if dirs is not None else [])
    n = robot.num_variables
    arrays = {"error_mm": np.full(grid.size, np.nan), "reachable": np.zeros(grid.size, bool),
              "q": np.full((grid.size, n), np.nan), "solved": np.zeros(grid.size, bool)}
    if checker is not None:
        arrays["clearance_mm"] = np.full(grid.size, np.nan)
        arrays["collision_free"] = np.zeros(grid.size, bool)
    if dirs is not None:
        arrays["fraction"] = np.full(grid.size, np.nan)
    complete = np.zeros(grid.size, bool)
    flat = None if reach is None else {k: getattr(reach, k).reshape((grid.size,) + getattr(reach, k).shape[3:])
                                       for k in reach_names}

    def given(a, b):
        return None if flat is None else {k: v[a:b] for k, v in flat.items()}

    def mask(a, b):
        return None if within is None else inside[a:b]

    def store(a, b, out):
        for k in names:
            arrays[k][a:b] = out[k]
        complete[a:b] = True
        bar.update(b - a)

    bar = _Progress(grid.size, progress, "cell")
    t0, cpu0 = time.monotonic(), time.process_time()
    futures = []
    try:
        if client is None:
            for a, b in chunks:
                store(a, b, run_chunk(source, spec, a, b, options, given(a, b), mask(a, b)))
        else:
            from dask.distributed import as_completed
            from dask.base import tokenize
            token = tokenize(source, spec, options, reach is not None)
            futures = [client.submit(run_chunk, source, spec, a, b, options, given(a, b), mask(a, b),
                                     key=f"arcik-ws-{token}-{a}", retries=3) for a, b in chunks]
            where = {f.key: ab for f, ab in zip(futures, chunks)}
            for f in as_completed(futures):
                a, b = where[f.key]
                store(a, b, f.result())
                f.release()
    except KeyboardInterrupt:
        if futures:
            client.cancel(futures)
    finally:
        bar.close()
    meta = {"name": robot.name, "source": source.get("path", source.get("preset", robot.name)),
            "solver": options["solver"], "params": options["params"], "seed": options["seed"],
            "tolerance_mm": options["tolerance_mm"], "population": options["population"],
            "iterations": options["iterations"], "max_evaluations": options["max_evaluations"],
            "skip_out_of_reach": options["skip_out_of_reach"], "within": options.get("within"), "reach_key": key,
            "chunk_size": chunks[0][1] - chunks[0][0] if chunks else 0, "seconds": time.monotonic() - t0,
            "cpu_seconds": time.process_time() - cpu0,
            "workers": len(client.scheduler_info()["workers"]) if client is not None else 0}
    if dirs is not None:
        meta["directions"] = len(dirs)
        meta["angle_tolerance_rad"] = options["angle_tolerance_rad"]
        for k in ("population", "iterations", "max_evaluations"):
            meta["direction_" + k] = options["direction_" + k]
        meta["reused_reach"] = reach is not None
        if reach is not None:
            meta["reach_seconds"] = reach.meta["seconds"]
    return WorkspaceMap(grid, arrays, complete, meta)


def reachability(robot_or_scene, spacing=None, counts=None, bounds=None, tolerance_mm=1.0, solver="pso_lm",
                 params=None, seed=1, chunk_size=DEFAULT_CHUNK, client=None, progress=True, threads=0,
                 population=None, iterations=None, max_evaluations=None, max_cells=MAX_CELLS,
                 skip_out_of_reach=True, within=None):
    """The reachability map of a robot (Robot, preset name) or a scene (Scene, path): position IK
    at every grid cell; reachable where the best error is within tolerance_mm; in a scene with
    the scene's collision penalty, collision_free where also clearance_mm > 0. client: a
    dask.distributed.Client to run the chunks on (else this process, on `threads` threads).
    progress: a tqdm bar (or a line) on stderr, False for none, or a callable(done, total).
    skip_out_of_reach: cells farther from the base than the robot's total length plus the
    tolerance are not solved (solved false, error_mm the lower bound reach_lower_bound, q NaN).
    within: a complete map on the same grid (e.g. the free-space map of a scene's robot); only
    its reachable cells are solved (the others: solved false, error_mm and q NaN). Not a proof:
    a cell the within map missed is not tried (docs/workspace.md gives the measured difference).
    Ctrl-C returns the cells done so far, marked partial (complete says which)."""
    robot, _ = _build(source_of(robot_or_scene))
    options = _options(robot, solver, params, seed, tolerance_mm, population, iterations, max_evaluations,
                       1 if client is not None and threads == 0 else threads, skip_out_of_reach)
    return _compute(robot_or_scene, spacing, counts, bounds, options, chunk_size, client, progress, None, max_cells,
                    within=within)


def _count_or_none(value, what, least):
    if value is not None and (isinstance(value, bool) or int(value) != value or value < least):
        raise GridError(f"{what} must be an integer >= {least} or None (got {value!r})")
    return None if value is None else int(value)


def dexterity(robot_or_scene, spacing=None, counts=None, bounds=None, directions=26, angle_tolerance_rad=0.05,
              tolerance_mm=1.0, solver="pso_lm", params=None, seed=1, chunk_size=DEFAULT_CHUNK, client=None,
              progress=True, threads=0, population=None, iterations=None, max_evaluations=None, max_cells=MAX_CELLS,
              skip_out_of_reach=True, direction_population=None, direction_iterations=None,
              direction_max_evaluations=DIRECTION_MAX_EVALUATIONS, reach=None):
    """The reachability map plus, for every reachable (in a scene collision-free) cell, the
    fraction of tip directions (26, or an int N: a Fibonacci sphere of N) reached by 5-DoF IK
    (position within tolerance_mm, direction within angle_tolerance_rad, collision-free in a
    scene): the array fraction, NaN elsewhere. The direction solves have their own budget:
    direction_population and direction_iterations (the reach solves' when None) and
    direction_max_evaluations (DIRECTION_MAX_EVALUATIONS by default; None: the reach solves'
    max_evaluations; 0: no cap); docs/workspace.md gives its validation. reach: a
    complete reachability map of the same source, grid and options, reused instead of solving
    the cells again (the result is the same)."""
    robot, _ = _build(source_of(robot_or_scene))
    dirs = globals()["directions"](directions)
    options = _options(robot, solver, params, seed, tolerance_mm, population, iterations, max_evaluations,
                       1 if client is not None and threads == 0 else threads, skip_out_of_reach)
    atol = _finite_number(angle_tolerance_rad, "angle_tolerance_rad")
    if atol <= 0:
        raise GridError(f"angle_tolerance_rad must be positive (got {angle_tolerance_rad!r})")
    options["angle_tolerance_rad"] = atol
    for k, v, least in (("population", direction_population, 1), ("iterations", direction_iterations, 1),
                        ("max_evaluations", direction_max_evaluations, 0)):
        options["direction_" + k] = _count_or_none(v, "direction_" + k, least)
    return _compute(robot_or_scene, spacing, counts, bounds, options, chunk_size, client, progress, dirs, max_cells,
                    reach)


def compare(design_a, design_b, spacing=None, counts=None, bounds=None, **kwargs):
    """Reachability maps of two designs (robots, presets or scenes) on one grid (default bounds:
    the box around both reach boxes), and their difference: volumes reachable by a only, b only
    and both."""
    ra, _ = _build(source_of(design_a))
    rb, _ = _build(source_of(design_b))
    if bounds is None:
        a, b = reach_bounds(ra), reach_bounds(rb)
        bounds = np.stack([np.minimum(a[0], b[0]), np.maximum(a[1], b[1])])
    make_grid(ra, spacing=spacing, counts=counts, bounds=bounds, max_cells=kwargs.get("max_cells", MAX_CELLS))
    ma = reachability(design_a, spacing=spacing, counts=counts, bounds=bounds, **kwargs)
    mb = reachability(design_b, spacing=spacing, counts=counts, bounds=bounds, **kwargs)
    v = ma.cell_volume_mm3
    return {
        "a": ma, "b": mb,
        "a_volume_mm3": ma.reachable_volume_mm3(), "b_volume_mm3": mb.reachable_volume_mm3(),
        "only_a_mm3": float(np.count_nonzero(ma.reachable & ~mb.reachable)) * v,
        "only_b_mm3": float(np.count_nonzero(mb.reachable & ~ma.reachable)) * v,
        "both_mm3": float(np.count_nonzero(ma.reachable & mb.reachable)) * v,
    }
