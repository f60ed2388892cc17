"""arcik_workspace (scripts/arcik_workspace, arcik.workspace_cli): a map and its files, the same
map as arcik.workspace and on --workers 2; the interactive page; comparing two designs; bad grids,
paths and comparisons exit 2 with one line and write nothing."""
import json
import os
import re
import signal
import time
import subprocess
import sys

import numpy as np
import pytest

from arcik import workspace as ws
from conftest import SOURCE_DIR

LAUNCHER = str(SOURCE_DIR / "scripts" / "arcik_workspace")
SMALL = ["--population", "8", "--iterations", "10", "--seed", "5", "--no-progress"]


def run(*args, timeout=90, env=None, cwd=None):
    return subprocess.run([sys.executable, LAUNCHER, *args], capture_output=True, text=True, env=env or os.environ,
                          timeout=timeout, cwd=cwd)


def test_a_map_and_its_files(tmp_path, robot):
    out = tmp_path / "map.npz"
    r = run("dcm_s_cdcr", "--counts", "5", "5", "6", "--out", str(out), "--figure", str(tmp_path / "s.png"),
            "--cloud", str(tmp_path / "c.png"), *SMALL)
    assert r.returncode == 0, r.stderr
    assert "150 cells (5x5x6)" in r.stdout and "reachable" in r.stdout
    m = ws.load_map(out)
    assert m.equals(ws.reachability(robot, counts=(5, 5, 6), population=8, iterations=10, seed=5, progress=False))
    s = json.loads((tmp_path / "map.json").read_text())
    assert s["cells"] == 150 and s["reachable_cells"] == int(m.reachable.sum())
    assert (tmp_path / "s.png").stat().st_size > 1000 and (tmp_path / "c.png").stat().st_size > 1000


def test_dexterity_in_a_scene_on_two_workers(tmp_path):
    scene = str(SOURCE_DIR / "scenes" / "paper_confined.yaml")
    args = [scene, "--counts", "4", "--dexterity", "6", "--angle-tolerance", "0.2", *SMALL]
    r = run(*args, "--workers", "2", "--chunk-size", "64", "--out", str(tmp_path / "d.npz"))
    assert r.returncode == 0, r.stderr
    assert "collision-free" in r.stdout and "dexterous" in r.stdout
    r1 = run(*args, "--threads", "1", "--out", str(tmp_path / "l.npz"))
    assert r1.returncode == 0, r1.stderr
    d, local = ws.load_map(tmp_path / "d.npz"), ws.load_map(tmp_path / "l.npz")
    assert d.equals(local) and d.in_scene and hasattr(d, "fraction")


@pytest.mark.parametrize("args, message", [
    (["--spacing", "0"], "spacing must be positive"),
    (["--spacing", "-3"], "spacing must be positive"),
    (["--spacing", "0.01"], "exceeds the cap"),
    (["--spacing", "10", "--bounds", "0", "0", "0", "10", "-10", "10"], "inverted or empty on y"),
    (["--spacing", "1", "2"], "one or three values"),
    (["--spacing", "50", "--workers", "0"], "--workers must be at least 1"),
    (["--spacing", "50", "--out", "/no/such/folder/m.npz"], "does not exist"),
    (["--spacing", "50", "--figure", "/dev/null"], "not a regular file"),
    (["--spacing", "50", "--seed", "-1"], "seed"),
    (["--spacing", "50", "--html", "."], "not a regular file"),
    (["--spacing", "50", "--max-points", "0"], "--max-points must be at least 1"),
    (["--spacing", "50", "--compare-bending", "1", "2", "3"], "takes B (for -B..B) or MIN MAX"),
    (["--spacing", "50", "--compare-bending", "2", "1"], "MIN < MAX"),
    (["--spacing", "50", "--compare-bending", "nan"], "finite"),
    (["--spacing", "50", "--bending", "1.5", "0"], "MIN < MAX"),
    (["paper_confined.yaml", "--spacing", "50", "--compare-bending", "1"], "is a scene"),
    (["--spacing", "50", "--compare", "dcm_s_cdcr"], "nothing to compare"),
    (["--spacing", "50", "--compare-bending", "1", "--dexterity", "6"], "drop --dexterity"),
    (["--spacing", "50", "--compare-bending", "1", "--html", "m.html"], "show one map"),
    (["--spacing", "50", "--compare", "no_such_robot"], "neither a preset"),
    (["--spacing", "0", "--compare-bending", "1"], "spacing must be positive"),
    (["--spacing", "50", "--dexterity", "6", "--direction-max-evaluations", "-1"], "at least 0"),
    (["--spacing", "50", "--direction-max-evaluations", "100"], "needs --dexterity"),
])
def test_bad_arguments_exit_2_with_one_line(tmp_path, args, message):
    out = tmp_path / "m.npz"
    extra = [] if "--out" in args else ["--out", str(out)]
    source = [] if args[0].endswith(".yaml") else ["dcm_s_cdcr"]
    args = [str(SOURCE_DIR / "scenes" / a) if a.endswith(".yaml") else a for a in args]
    r = run(*source, *args, *extra, "--no-progress", cwd=tmp_path)
    assert r.returncode == 2 and r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("arcik_workspace: error:") and message in lines[0], r.stderr
    assert list(tmp_path.iterdir()) == []


def test_unknown_preset(tmp_path):
    r = run("no_such_robot", "--spacing", "10", "--out", str(tmp_path / "m.npz"))
    assert r.returncode == 2 and "neither a preset" in r.stderr and list(tmp_path.iterdir()) == []


def test_ctrl_c_writes_the_complete_cells_marked_partial(tmp_path):
    out = tmp_path / "m.npz"
    proc = subprocess.Popen([sys.executable, LAUNCHER, "dcm_s_cdcr", "--counts", "40", "--chunk-size", "64",
                             "--threads", "1", "--no-progress", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=os.environ)
    time.sleep(2.5)  # 64000 cells: far from done
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "PARTIAL" in stdout
    m = ws.load_map(out)
    s = json.loads((tmp_path / "m.json").read_text())
    assert m.partial and s["partial"] and s["complete_cells"] == int(m.complete.sum()) < 64000
    assert s["complete_cells"] % 64 == 0
    assert not m.reachable[~m.complete].any() and np.all(np.isnan(m.error_mm[~m.complete]))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.json", "m.npz"]


def test_the_page(tmp_path):
    page = tmp_path / "map.html"
    r = run("dcm_s_cdcr", "--counts", "4", "--html", str(page), "--out", str(tmp_path / "m.npz"), *SMALL)
    assert r.returncode == 0, r.stderr
    text = page.read_text()
    data = json.loads(re.search(r'<script type="application/json" id="arcik-data">(.*?)</script>', text, re.S).group(1))
    m = ws.load_map(tmp_path / "m.npz")
    assert data["workspace"]["shown"] == int(m.reachable.sum()) == len(data["workspace"]["cells"])
    assert data["program"] == "arcik_workspace" and "THREE.REVISION" not in text[:200]


def test_no_three_js_no_work(tmp_path):
    env = dict(os.environ, ARCIK_THREE_DIR=str(tmp_path / "none"))
    r = run("dcm_s_cdcr", "--counts", "4", "--html", str(tmp_path / "m.html"), "--out", str(tmp_path / "m.npz"),
            *SMALL, env=env)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "libjs-three" in lines[0] and "three.min.js" in lines[0], r.stderr
    assert list(tmp_path.iterdir()) == []


def test_comparing_bending_bounds(tmp_path, robot):
    out = tmp_path / "cmp.npz"
    r = run("dcm_s_cdcr", "--counts", "5", "--compare-bending", "1.5708", "--out", str(out),
            "--figure", str(tmp_path / "diff.png"), *SMALL)
    assert r.returncode == 0, r.stderr
    line = r.stdout.strip()
    assert line.startswith("arcik_workspace: dcm_s_cdcr against dcm_s_cdcr bending -1.571..1.571, 125 cells (5x5x5)")
    narrow = ws.with_bending_bounds(robot, -1.5708, 1.5708)
    c = ws.compare(robot, narrow, counts=5, population=8, iterations=10, seed=5, progress=False)
    assert ws.load_map(tmp_path / "cmp_a.npz").equals(c["a"]) and ws.load_map(tmp_path / "cmp_b.npz").equals(c["b"])
    s = json.loads((tmp_path / "cmp.json").read_text())
    for k in ("a_volume_mm3", "b_volume_mm3", "only_a_mm3", "only_b_mm3", "both_mm3"):
        assert s[k] == c[k], k
    v = c["a"].cell_volume_mm3
    assert s["only_a_cells"] * v == s["only_a_mm3"] and s["both_cells"] + s["only_a_cells"] == s["a"]["reachable_cells"]
    assert sum(row["both_cells"] for row in s["slices_z"]) == s["both_cells"]
    assert s["only_a_cells"] > 0  # +-2pi/3 reaches cells that +-pi/2 cannot
    assert f"only a {c['only_a_mm3'] / 1e6:.3g} L, only b {c['only_b_mm3'] / 1e6:.3g} L, both {c['both_mm3'] / 1e6:.3g} L" in line
    assert (tmp_path / "diff.png").stat().st_size > 1000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cmp.json", "cmp_a.npz", "cmp_b.npz", "diff.png"]


def test_comparing_two_sources_with_both_bounds(tmp_path):
    r = run("dcm_s_cdcr", "--counts", "3", "--bending", "1.0", "--compare", "dcm_s_cdcr", "--compare-bending", "-0.5",
            "2.0", "--summary", str(tmp_path / "c.json"), *SMALL)
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "c.json").read_text())
    assert s["a"]["label"] == "dcm_s_cdcr bending -1..1" and s["b"]["label"] == "dcm_s_cdcr bending -0.5..2"
    assert s["cells"] == 27 and not s["partial"]


def test_a_variant_of_a_preset(tmp_path, robot):
    r = run("dcm_s_cdcr", "--counts", "4", "--bending", "1.2", "--out", str(tmp_path / "v.npz"),
            "--html", str(tmp_path / "v.html"), *SMALL)
    assert r.returncode == 0, r.stderr
    variant = ws.with_bending_bounds(robot, -1.2, 1.2, name="dcm_s_cdcr bending -1.2..1.2")
    m = ws.load_map(tmp_path / "v.npz")
    assert m.equals(ws.reachability(variant, counts=4, population=8, iterations=10, seed=5, progress=False))
    assert m.meta["name"] == "dcm_s_cdcr bending -1.2..1.2" and (tmp_path / "v.html").stat().st_size > 100000


def test_ctrl_c_stops_a_comparison(tmp_path):
    proc = subprocess.Popen([sys.executable, LAUNCHER, "dcm_s_cdcr", "--counts", "40", "--compare-bending", "1.5",
                             "--chunk-size", "64", "--threads", "1", "--no-progress", "--out", str(tmp_path / "c.npz")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=os.environ)
    time.sleep(2.5)  # 64000 cells: far from done with design a
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "interrupted while mapping dcm_s_cdcr (PARTIAL" in stdout and "nothing compared" in stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c_a.npz"]
    m = ws.load_map(tmp_path / "c_a.npz")
    assert m.partial and 0 < int(m.complete.sum()) < 64000


def test_maps_on_two_grids_are_not_compared(robot):
    from arcik import workspace_compare as wc

    a = ws.reachability(robot, counts=3, population=8, iterations=5, progress=False)
    b = ws.reachability(robot, counts=4, population=8, iterations=5, progress=False)
    with pytest.raises(ValueError, match="not on one grid"):
        wc.from_maps(a, b)
    c = wc.from_maps(a, a)
    assert c["only_a_mm3"] == c["only_b_mm3"] == 0 and c["both_mm3"] == a.reachable_volume_mm3()


def test_no_skip_and_the_direction_cap(tmp_path, robot):
    # --no-skip solves every cell, the cells beyond the reach included (none of them reachable);
    # --direction-max-evaluations is the API's direction_max_evaluations.
    r = run("dcm_s_cdcr", "--counts", "4", "--no-skip", "--out", str(tmp_path / "all.npz"), *SMALL)
    assert r.returncode == 0, r.stderr
    m = ws.load_map(tmp_path / "all.npz")
    assert m.solved.all() and m.equals(ws.reachability(robot, counts=4, population=8, iterations=10, seed=5,
                                                       progress=False, skip_out_of_reach=False))
    far = ws.reach_lower_bound(robot, m.grid.points()).reshape(m.grid.shape) > 1.0
    assert far.any() and not m.reachable[far].any()
    args = ["dcm_s_cdcr", "--counts", "4", "--dexterity", "6", "--angle-tolerance", "0.3", *SMALL]
    r = run(*args, "--direction-max-evaluations", "300", "--out", str(tmp_path / "capped.npz"))
    assert r.returncode == 0, r.stderr
    capped = ws.load_map(tmp_path / "capped.npz")
    assert capped.equals(ws.dexterity(robot, counts=4, directions=6, angle_tolerance_rad=0.3, population=8,
                                      iterations=10, seed=5, progress=False, direction_max_evaluations=300))
