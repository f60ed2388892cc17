"""Two designs' reachability maps on one grid (arcik.workspace.compare) as a designer reads them
(docs/workspace.md "Comparing two designs"): the volumes reachable by a only, b only and both,
per z slice, and slice figures coloured by those three classes."""
import json
import os
from typing import Any, Dict, Optional, Sequence, Union

import numpy as np

CLASSES = ("neither", "only a", "only b", "both")
# White, orange, blue, grey: told apart in print and by most colour-blind readers.
CLASS_COLOURS = ("#ffffff", "#e8731a", "#1f5fd4", "#9a9a9a")


def from_maps(a: Any, b: Any) -> Dict[str, Any]:
    """What arcik.workspace.compare returns, of two reachability maps a and b on one grid."""
    if a.grid.shape != b.grid.shape or not all(np.array_equal(u, v) for u, v in zip((a.x, a.y, a.z), (b.x, b.y, b.z))):
        raise ValueError("the two maps are not on one grid")
    cell = a.cell_volume_mm3
    return {"a": a, "b": b, "a_volume_mm3": a.reachable_volume_mm3(), "b_volume_mm3": b.reachable_volume_mm3(),
            **{name: float(np.count_nonzero(mask)) * cell for name, mask in
               (("only_a_mm3", a.reachable & ~b.reachable), ("only_b_mm3", b.reachable & ~a.reachable),
                ("both_mm3", a.reachable & b.reachable))}}


def classes(c: Dict[str, Any]) -> np.ndarray:
    """Per cell of the common grid: 0 neither, 1 only a, 2 only b, 3 both."""
    a, b = c["a"].reachable, c["b"].reachable
    return (a & ~b) * 1 + (b & ~a) * 2 + (a & b) * 3


def summary(c: Dict[str, Any], labels: Sequence[str] = ("a", "b")) -> Dict[str, Any]:
    """A compare() result as JSON-able numbers: both designs' map summaries (without their
    per-slice rows), the volumes only-a / only-b / both (mm^3), their cell counts, per z slice."""
    ma, mb = c["a"], c["b"]
    k = classes(c)
    slices = [{"z": float(z), "only_a_cells": int(np.count_nonzero(k[:, :, i] == 1)),
               "only_b_cells": int(np.count_nonzero(k[:, :, i] == 2)),
               "both_cells": int(np.count_nonzero(k[:, :, i] == 3))} for i, z in enumerate(ma.z)]

    def design(m: Any, label: str) -> Dict[str, Any]:
        s = m.summary()
        s.pop("slices_z")
        s["label"] = label
        return s

    return {
        "a": design(ma, labels[0]), "b": design(mb, labels[1]),
        "shape": list(ma.grid.shape), "cell_mm": list(ma.grid.step), "cells": ma.grid.size,
        "a_volume_mm3": c["a_volume_mm3"], "b_volume_mm3": c["b_volume_mm3"],
        "only_a_mm3": c["only_a_mm3"], "only_b_mm3": c["only_b_mm3"], "both_mm3": c["both_mm3"],
        "only_a_cells": int(np.count_nonzero(k == 1)), "only_b_cells": int(np.count_nonzero(k == 2)),
        "both_cells": int(np.count_nonzero(k == 3)),
        "partial": bool(ma.partial or mb.partial),
        "seconds": float(ma.meta["seconds"] + mb.meta["seconds"]),
        "slices_z": slices,
    }


def save_summary(c: Dict[str, Any], path: Union[str, "os.PathLike[str]"], labels: Sequence[str] = ("a", "b")) -> None:
    """summary() as JSON, written completely or not at all."""
    from arcik.workspace import _atomic_write

    text = json.dumps(summary(c, labels), indent=2) + "\n"
    _atomic_write(path, lambda f: f.write(text))


def plot_difference(c: Dict[str, Any], path: Union[str, "os.PathLike[str]"],
                    planes: Optional[Sequence[Optional[float]]] = None, labels: Sequence[str] = ("a", "b")) -> None:
    """x-z, y-z and x-y slices through planes (x, y, z; default the grid's middle), each cell
    coloured by class: reachable by a only, b only, both, or neither."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from arcik.workspace import _atomic_figure

    m = c["a"]
    k = classes(c).astype(float)
    centre = [float(a[len(a) // 2]) for a in (m.x, m.y, m.z)]
    planes = centre if planes is None else [centre[i] if p is None else p for i, p in enumerate(planes)]
    idx = [int(np.argmin(np.abs(a - p))) for a, p in zip((m.x, m.y, m.z), planes)]
    axis = {"x": m.x, "y": m.y, "z": m.z}
    views = [("x", "z", k[:, idx[1], :], f"y = {m.y[idx[1]]:.0f} mm"),
             ("y", "z", k[idx[0], :, :], f"x = {m.x[idx[0]]:.0f} mm"),
             ("x", "y", k[:, :, idx[2]], f"z = {m.z[idx[2]]:.0f} mm")]
    cmap = ListedColormap(CLASS_COLOURS)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.8))
    fig.subplots_adjust(left=0.05, right=0.98, bottom=0.2, top=0.86, wspace=0.3)
    for ax, (h, v, d, title) in zip(axes, views):
        extent = [axis[h][0] - m.grid.step["xyz".index(h)] / 2, axis[h][-1] + m.grid.step["xyz".index(h)] / 2,
                  axis[v][0] - m.grid.step["xyz".index(v)] / 2, axis[v][-1] + m.grid.step["xyz".index(v)] / 2]
        ax.imshow(d.T, origin="lower", extent=extent, aspect="equal", cmap=cmap, vmin=-0.5, vmax=3.5,
                  interpolation="nearest")
        ax.set_xlabel(f"{h} (mm)")
        ax.set_ylabel(f"{v} (mm)")
        ax.set_title(title)
    s = summary(c, labels)
    names = [f"only {labels[0]}: {s['only_a_mm3'] / 1e6:.3g} L", f"only {labels[1]}: {s['only_b_mm3'] / 1e6:.3g} L",
             f"both: {s['both_mm3'] / 1e6:.3g} L"]
    fig.legend(handles=[Patch(facecolor=CLASS_COLOURS[i + 1], edgecolor="k", label=names[i]) for i in range(3)],
               loc="lower center", ncol=3, frameon=False)
    fig.suptitle(f"reachable: {labels[0]} against {labels[1]}, {m.grid.size} cells of "
                 f"{' x '.join(f'{v:g}' for v in m.grid.step)} mm" + (" (partial)" if s["partial"] else ""))
    _atomic_figure(fig, path)
    plt.close(fig)
