"""docs/python.md's and docs/workspace.md's code blocks run, in order, in one namespace (so the
tutorials cannot rot), and docs/examples/paper_experiment1.py gives paper_experiments' records bit
for bit."""
import csv
import os
import re
import runpy
import subprocess
import sys

import numpy as np

from conftest import SOURCE_DIR, program


def run_code_blocks(page, substitute=lambda block: block):
    """Runs the ```python blocks of docs/<page>, in order, in one namespace; returns their count."""
    text = (SOURCE_DIR / "docs" / page).read_text()
    blocks = re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)
    namespace = {"__name__": "tutorial"}
    for i, block in enumerate(blocks):
        try:
            exec(compile(substitute(block), f"docs/{page} block {i + 1}", "exec"), namespace)
        except Exception as e:  # name the block
            raise AssertionError(f"docs/{page} block {i + 1} failed: {e!r}\n{block}") from e
    return len(blocks)


def test_tutorial_code_blocks_run(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("ARCIK_SCENES", str(SOURCE_DIR / "scenes"))
    assert run_code_blocks("python.md") >= 5
    assert (tmp_path / "solution.png").stat().st_size > 1000


def test_workspace_code_blocks_run(tmp_path, monkeypatch):
    """docs/workspace.md's blocks, with every spacing=S as spacing=6*S (the page says so)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "scenes").symlink_to(SOURCE_DIR / "scenes")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    coarser = lambda block: re.sub(r"\bspacing=(\d+(?:\.\d+)?)", r"spacing=6 * \1", block)  # noqa: E731
    assert run_code_blocks("workspace.md", coarser) >= 2
    for name in ("map.npz", "map.json", "slices.png", "cloud.png", "map.html", "difference.png"):
        assert (tmp_path / name).stat().st_size > 500, name


def test_paper_experiment1_matches_paper_experiments(tmp_path):
    out = tmp_path / "pe"
    subprocess.run([program("paper_experiments"), "--experiment", "1", "--runs", "3", "--out-dir", str(out),
                    "--no-figures", "--quiet", "--no-warm-up"], check=True, cwd=tmp_path)
    rows = list(csv.DictReader(open(out / "exp1_runs.csv")))
    example = runpy.run_path(str(SOURCE_DIR / "docs" / "examples" / "paper_experiment1.py"))
    for name in {r["solver"] for r in rows}:
        mine = example["solve_runs"](name, runs=3, base=1)
        theirs = [r for r in rows if r["solver"] == name]
        for r, row in zip(mine, theirs):
            assert r.q.tolist() == [float(row[f"theta{k}"]) for k in range(1, 5)], name
            assert r.error_mm == float(row["error_mm"]) and r.evaluations == int(row["evaluations"])
    table = subprocess.run([sys.executable, str(SOURCE_DIR / "docs" / "examples" / "paper_experiment1.py"), "3"],
                           capture_output=True, text=True, check=True, env=os.environ).stdout
    assert "pso_lm" in table and "3/3" in table
