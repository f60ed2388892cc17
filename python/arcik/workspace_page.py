"""The interactive page of a workspace map (docs/workspace.md "The interactive page"): one
self-contained HTML file, made by the viewer (three.js inlined, found as the viewer's programs
find it), with the map's reachable cells as a point cloud coloured by best error, clearance or
dexterity fraction, a plane per axis to cut or slice them, the scene's obstacles, the robot at
its start and its base frame.

The page draws at most MAX_POINTS cells. A map with more reachable cells is drawn on a coarser
lattice: every s-th cell along each axis (cells whose three indices are multiples of s), s the
smallest stride that keeps the count within the cap; the page says so, and the .npz keeps every
cell.
"""
import json
import math
import os
from typing import Any, Dict, List, Optional, Union

import numpy as np

import arcik

MAX_POINTS = 200_000

Source = Union["arcik.Robot", "arcik.Scene", str, "os.PathLike[str]", None]


def display_stride(mask: np.ndarray, max_points: int = MAX_POINTS) -> int:
    """The smallest stride s >= 1 for which the true cells of the 3-D mask whose indices are all
    multiples of s number at most max_points."""
    if isinstance(max_points, bool) or int(max_points) != max_points or max_points < 1:
        raise ValueError(f"max_points must be a positive integer (got {max_points!r})")
    s = 1
    while np.count_nonzero(mask[::s, ::s, ::s]) > max_points:
        s += 1
    return s


def _rounded(values: np.ndarray, digits: int) -> List[Optional[float]]:
    """Values rounded for the page (it needs no more), NaN and infinities as null."""
    out = np.round(values.astype(np.float64), digits)
    return [float(v) if math.isfinite(v) else None for v in out.tolist()]


def page_data(m: "arcik.workspace.WorkspaceMap", robot: "arcik.Robot", max_points: int = MAX_POINTS,
              threshold: float = 0.5, command_line: str = "") -> Dict[str, Any]:
    """The page's "workspace" block of map m: the grid, the drawn cells (flat C-order indices;
    every reachable cell, or a stride's lattice of them beyond max_points), their values, the
    base pose of robot (the map's) and the summary's numbers."""
    stride = display_stride(m.reachable, max_points)
    lattice = np.zeros(m.grid.shape, bool)
    lattice[::stride, ::stride, ::stride] = True
    drawn = np.flatnonzero(m.reachable & lattice)
    summary = m.summary(threshold)
    values: Dict[str, Any] = {"error_mm": _rounded(m.error_mm.reshape(-1)[drawn], 4)}
    block: Dict[str, Any] = {
        "name": m.meta.get("name", ""), "source": m.meta.get("source", ""),
        "x": m.x.tolist(), "y": m.y.tolist(), "z": m.z.tolist(), "shape": list(m.grid.shape),
        "step": list(m.grid.step), "cells_total": m.grid.size, "cells": drawn.tolist(), "shown": int(drawn.size),
        "shown_from": int(np.count_nonzero(m.reachable)), "stride": stride, "max_points": int(max_points),
        "tolerance_mm": m.meta["tolerance_mm"], "threshold": threshold, "in_scene": m.in_scene,
        "partial": m.partial, "complete_cells": summary["complete_cells"],
        "reachable_cells": summary["reachable_cells"], "reachable_volume_mm3": summary["reachable_volume_mm3"],
        "values": values, "base": np.asarray(robot.base).tolist(), "command_line": command_line,
    }
    if m.in_scene:
        values["clearance_mm"] = _rounded(m.clearance_mm.reshape(-1)[drawn], 3)
        block["collision_free"] = [int(v) for v in m.collision_free.reshape(-1)[drawn]]
        block["collision_free_cells"] = summary["collision_free_cells"]
    if hasattr(m, "fraction"):
        values["fraction"] = _rounded(m.fraction.reshape(-1)[drawn], 4)
        block["directions"] = m.meta.get("directions")
        block["dexterous_volume_mm3"] = summary["dexterous_volume_mm3"]
    return block


def _page_source(ws: Any, m: Any, source: Source) -> Union["arcik.Robot", "arcik.Scene"]:
    """The scene (its obstacles, its robot at the start) or robot the page draws the map with:
    source when given (a Robot, Scene, scene path or preset name), else the map's own source."""
    if isinstance(source, (arcik.Robot, arcik.Scene)):
        return source
    text = os.fspath(source) if source is not None else str(m.meta.get("source", ""))
    if text in arcik.preset_names():
        return arcik.preset(text)
    if os.path.isfile(text):
        return arcik.load_scene(text)
    raise ws.GridError(f"the map's source '{text}' is neither a preset nor a scene file: pass source= "
                       "(the Robot or Scene the map was made of) to draw its page")


def save_html(m: "arcik.workspace.WorkspaceMap", path: Union[str, "os.PathLike[str]"], title: Optional[str] = None,
              max_points: int = MAX_POINTS, source: Source = None, threshold: float = 0.5,
              command_line: str = "") -> None:
    """Writes the interactive page of map m to path, completely or not at all. source: the Robot
    or Scene the map was made of when the map's own source (a preset name or a scene path) does
    not name it. Raises arcik.Error when three.js is missing (docs/errors.md E90), OSError for a
    path that exists and is not a regular file, GridError when the source is unknown."""
    from arcik import workspace as ws

    path = os.fspath(path)
    if os.path.exists(path) and not os.path.isfile(path):
        raise OSError(f"{path}: exists and is not a regular file; not written")
    arcik.check_three_js()
    what = _page_source(ws, m, source)
    robot = what.robot if isinstance(what, arcik.Scene) else what
    block = page_data(m, robot, max_points=max_points, threshold=threshold, command_line=command_line)
    if title is None:
        kind = "dexterity" if hasattr(m, "fraction") else "reachability"
        title = f"arcik: {block['name']} {kind} map ({os.path.basename(str(block['source']))})"
    arcik.write_map_page(path, json.dumps(block, allow_nan=False), what, title)
