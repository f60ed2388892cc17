"""The interactive page of a workspace map (arcik.workspace_page, WorkspaceMap.save_html) in
headless Chromium, driven as tests/viewer/check_page.py drives the viewer's pages: it loads
without a JavaScript error, draws as many cells as the map has reachable ones, its slice planes
show exactly the cells of the plane (or below it), the colour selector offers what the map has, and
a scene's obstacles are drawn. Also: the decimation rule for large maps, and no page without
three.js. Skipped without Chromium."""
import importlib.util
import json
import os
import re
import shutil

import numpy as np
import pytest

import arcik
from arcik import workspace as ws
from arcik import workspace_page as wp
from conftest import SOURCE_DIR

SMALL = dict(population=8, iterations=10, seed=3, progress=False)
WIDTH, HEIGHT = 1100, 700


def _check_page_module():
    spec = importlib.util.spec_from_file_location("check_page", SOURCE_DIR / "tests" / "viewer" / "check_page.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def browser():
    chromium = shutil.which("chromium") or "/usr/bin/chromium"
    if not os.access(chromium, os.X_OK):
        pytest.skip("chromium is not installed (Debian package chromium)")
    b = _check_page_module().Browser(chromium, WIDTH, HEIGHT)
    yield b
    b.close()


@pytest.fixture(scope="module")
def free_map():
    return ws.reachability("dcm_s_cdcr", counts=(7, 6, 8), **SMALL)


@pytest.fixture(scope="module")
def scene_map():
    return ws.dexterity(str(SOURCE_DIR / "scenes" / "paper_confined.yaml"), counts=4, directions=6,
                        angle_tolerance_rad=0.2, **SMALL)


def load(browser, path, fragment=""):
    r = browser.load("file://" + os.path.abspath(path) + fragment)
    assert r.get("data-errors") == "0", r.get("errors_text")
    assert r.get("data-ready") == "1"
    return r


def test_the_page_draws_every_reachable_cell_and_its_slices(browser, free_map, tmp_path):
    page = tmp_path / "map.html"
    free_map.save_html(page)
    r = load(browser, page)
    reach = free_map.reachable
    n = int(reach.sum())
    assert n > 20
    assert r["data-cells"] == str(free_map.grid.size) and r["data-reachable"] == str(n)
    assert r["data-points"] == str(n) and r["data-visible"] == str(n) and r["data-stride"] == "1"
    assert r["data-obstacles"] == "0" and r["data-colour"] == "error_mm"
    # One plane: exactly the reachable cells of that y layer; a cut: those at or below a z layer.
    for k in range(reach.shape[1]):
        shown = browser.evaluate(f"window.arcikMap.setSlice('y', 'eq', {k})")
        assert shown == int(reach[:, k, :].sum()), k
    browser.evaluate("window.arcikMap.setSlice('y', 'all', 0)")
    for k in (0, 3, 7):
        assert browser.evaluate(f"window.arcikMap.setSlice('z', 'le', {k})") == int(reach[:, :, :k + 1].sum())
    # The page's own controls do the same, and the report follows.
    browser.evaluate("(function(){var s=document.getElementById('mode-x');s.value='ge';s.dispatchEvent(new Event('change'));"
                     "var p=document.getElementById('plane-x');p.value=4;p.dispatchEvent(new Event('input'));})()")
    r = browser.report()
    assert r["data-visible"] == str(int(reach[4:, :, :8].sum())) and r["data-slices"] == "x=ge:4,y=all:0,z=le:7"
    assert r["data-errors"] == "0"
    shot = tmp_path / "map.png"
    browser.evaluate("window.arcikMap.setSlice('x', 'all', 0); window.arcikMap.setSlice('z', 'all', 0)")
    browser.screenshot(str(shot))
    import matplotlib.image as mpimg
    img = mpimg.imread(shot)[:, : WIDTH - 330, :3]
    assert np.count_nonzero(np.abs(img - 1.0).max(axis=2) > 0.08) / img[:, :, 0].size > 0.01


def test_a_scene_map_with_dexterity(browser, scene_map, tmp_path):
    page = tmp_path / "scene.html"
    wp.save_html(scene_map, page, title="a <scene> map")
    r = load(browser, page, "#colour=fraction")
    scene = arcik.load_scene(str(SOURCE_DIR / "scenes" / "paper_confined.yaml"))
    assert r["data-obstacles"] == str(len(scene.obstacles)) and len(scene.obstacles) > 0
    assert r["data-points"] == str(int(scene_map.reachable.sum())) and r["data-colour"] == "fraction"
    options = browser.evaluate("Array.from(document.getElementById('colour-by').options).map(function(o){return o.value;})")
    assert options == ["error_mm", "clearance_mm", "fraction"]
    assert browser.evaluate("window.arcikMap.setColour('clearance_mm')") == "clearance_mm"
    assert browser.evaluate("document.title") == "a <scene> map"
    free = int(scene_map.collision_free.sum())
    browser.evaluate("(function(){var e=document.getElementById('t-free-only');e.checked=true;e.dispatchEvent(new Event('change'));})()")
    assert browser.report()["data-visible"] == str(free)


def test_large_maps_are_drawn_on_a_coarser_lattice(browser, free_map, tmp_path):
    reach = free_map.reachable
    cap = int(reach.sum()) // 3
    s = wp.display_stride(reach, cap)
    assert s >= 2 and int(reach[::s, ::s, ::s].sum()) <= cap < int(reach[::s - 1, ::s - 1, ::s - 1].sum())
    block = wp.page_data(free_map, arcik.dcm_s_cdcr(), max_points=cap)
    assert block["stride"] == s and block["shown"] == int(reach[::s, ::s, ::s].sum()) == len(block["cells"])
    i, k, l = np.unravel_index(block["cells"], reach.shape)
    assert np.all(i % s == 0) and np.all(k % s == 0) and np.all(l % s == 0) and reach.reshape(-1)[block["cells"]].all()
    page = tmp_path / "coarse.html"
    free_map.save_html(page, max_points=cap)
    r = load(browser, page)
    assert r["data-stride"] == str(s) and r["data-points"] == str(block["shown"])
    notes = browser.evaluate("document.getElementById('notes').textContent")
    nth = {2: "2nd", 3: "3rd"}.get(s, f"{s}th")
    assert f"every {nth} cell along each axis" in notes and f"at most {cap} points" in notes
    with pytest.raises(ValueError, match="max_points"):
        wp.display_stride(reach, 0)


def test_the_data_block_holds_the_values_of_the_drawn_cells(scene_map):
    scene = arcik.load_scene(str(SOURCE_DIR / "scenes" / "paper_confined.yaml"))
    block = wp.page_data(scene_map, scene.robot)
    cells = np.array(block["cells"])
    assert np.allclose(block["values"]["error_mm"], scene_map.error_mm.reshape(-1)[cells], atol=1e-4)
    assert np.allclose(block["values"]["clearance_mm"], scene_map.clearance_mm.reshape(-1)[cells], atol=1e-3)
    f = scene_map.fraction.reshape(-1)[cells]
    assert [v is None for v in block["values"]["fraction"]] == list(np.isnan(f))
    json.dumps(block, allow_nan=False)  # what the page embeds is strict JSON


def test_no_page_without_three_js(free_map, tmp_path, monkeypatch):
    monkeypatch.setenv("ARCIK_THREE_DIR", str(tmp_path / "none"))
    assert arcik.three_js_dir() == str(tmp_path / "none")
    with pytest.raises(arcik.Error, match="libjs-three"):
        free_map.save_html(tmp_path / "m.html")
    assert not (tmp_path / "m.html").exists()


def test_a_map_of_an_unnamed_robot_needs_its_source(tmp_path):
    robot = ws.with_bending_bounds(arcik.dcm_s_cdcr(), -1.0, 1.0, name="narrow")
    m = ws.reachability(robot, counts=3, **SMALL)
    with pytest.raises(ws.GridError, match="pass source="):
        m.save_html(tmp_path / "m.html")
    m.save_html(tmp_path / "m.html", source=robot)
    text = (tmp_path / "m.html").read_text()
    assert re.search(r"<title>arcik: narrow reachability map", text)
    with pytest.raises(OSError, match="not a regular file"):
        m.save_html(tmp_path, source=robot)
