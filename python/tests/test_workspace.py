"""Workspace and dexterity maps (arcik.workspace): grids and their errors, seeds that make a map
independent of its chunking and threads, a map against single solves, scenes, summaries, files
and figures. The Dask runs are in test_workspace_dask.py."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import arcik
from arcik import workspace as ws
from conftest import SOURCE_DIR

SMALL = dict(population=8, iterations=10, progress=False, seed=7)


def test_import_arcik_imports_no_dask():
    code = "import sys, arcik; assert 'dask' not in sys.modules and 'matplotlib' not in sys.modules; " \
           "arcik.workspace; assert 'dask' not in sys.modules; print('ok')"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=os.environ, timeout=60)
    assert out.stdout.strip() == "ok", out.stderr


def test_grid_defaults_to_the_reach_box_around_the_base(robot):
    g = ws.make_grid(robot, spacing=90)
    assert g.shape == (8, 8, 8) and g.step == (90.0, 90.0, 90.0)
    assert g.x[0] == pytest.approx(-315) and g.x[-1] == pytest.approx(315)
    assert g.cell_volume == 90.0 ** 3
    moved = arcik.Robot(robot.sections, base=[100, -50, 20])
    gm = ws.make_grid(moved, spacing=90)
    assert np.allclose(gm.x, g.x + 100) and np.allclose(gm.y, g.y - 50) and np.allclose(gm.z, g.z + 20)
    c = ws.make_grid(robot, counts=(2, 3, 4), bounds=[[0, 0, 0], [10, 30, 40]])
    assert c.shape == (2, 3, 4) and c.step == (5.0, 10.0, 10.0)
    assert np.allclose(c.x, [2.5, 7.5]) and np.allclose(c.z, [5, 15, 25, 35])
    # flat index j = (i * ny + k) * nz + l
    p = c.points()
    assert np.allclose(p[(1 * 3 + 2) * 4 + 3], [c.x[1], c.y[2], c.z[3]])


@pytest.mark.parametrize("kwargs, message", [
    (dict(spacing=0), "spacing must be positive"),
    (dict(spacing=-5), "spacing must be positive"),
    (dict(spacing=float("nan")), "finite"),
    (dict(spacing=0.001), "exceeds the cap"),
    (dict(counts=0), "positive integers"),
    (dict(counts=2.5), "positive integers"),
    (dict(spacing=10, bounds=[[0, 0, 10], [10, 10, 0]]), "inverted or empty on z"),
    (dict(spacing=10, bounds=[[0, 0], [1, 1]]), "bounds must be"),
    (dict(), "exactly one of"),
    (dict(spacing=1, counts=2), "exactly one of"),
])
def test_bad_grids_fail_before_any_work(robot, kwargs, message):
    with pytest.raises(ws.GridError, match=message):
        ws.make_grid(robot, **kwargs)
    with pytest.raises(ws.GridError, match=message):
        ws.reachability(robot, **kwargs, **SMALL)


def test_bad_options_and_sources():
    with pytest.raises(ws.GridError, match="neither a preset"):
        ws.reachability("no_such_robot", spacing=50)
    with pytest.raises(ws.GridError, match="tolerance_mm"):
        ws.reachability("dcm_s_cdcr", spacing=50, tolerance_mm=0)
    with pytest.raises(ws.GridError, match="chunk_size"):
        ws.reachability("dcm_s_cdcr", counts=2, chunk_size=0, progress=False)
    with pytest.raises(arcik.ParameterError):
        ws.reachability("dcm_s_cdcr", counts=2, solver="nope")
    with pytest.raises(ws.GridError, match="directions"):
        ws.dexterity("dcm_s_cdcr", counts=2, directions=0)
    text = (SOURCE_DIR / "scenes" / "example_minimal.yaml").read_text()
    with pytest.raises(ws.GridError, match="has no file"):  # workers could not load it
        ws.reachability(arcik.parse_scene(text, "minimal.yaml"), counts=2)


def test_directions():
    d = ws.directions(26)
    assert d.shape == (26, 3) and np.allclose(np.linalg.norm(d, axis=1), 1)
    assert len({tuple(np.round(v, 6)) for v in d}) == 26
    f = ws.directions(100)
    assert f.shape == (100, 3) and np.allclose(np.linalg.norm(f, axis=1), 1)
    assert np.allclose(f.mean(axis=0), 0, atol=0.02)  # evenly spread


def test_map_is_independent_of_chunks_and_threads(robot):
    kw = dict(counts=(6, 5, 7), **SMALL)  # 210 cells: blocks of 64, a partial last block
    one = ws.reachability(robot, chunk_size=10 ** 6, threads=2, **kw)
    for chunk, threads in ((1, 1), (64, 2), (130, 1)):
        other = ws.reachability(robot, chunk_size=chunk, threads=threads, **kw)
        assert other.equals(one), (chunk, threads)
    assert not ws.reachability(robot, chunk_size=64, **dict(kw, seed=8)).equals(one)
    assert one.reachable.shape == (6, 5, 7) and one.q.shape == (6, 5, 7, robot.num_variables)
    assert one.reachable.any() and not one.reachable.all()
    assert np.array_equal(one.reachable, one.error_mm <= 1.0)


def test_a_cell_equals_its_single_solve(robot):
    solver = arcik.make_solver("pso_lm")
    for skip in (False, True):
        m = ws.reachability(robot, counts=(5, 5, 6), skip_out_of_reach=skip, **SMALL)
        points = m.grid.points()
        solved = m.solved.reshape(-1)
        assert solved.all() != skip  # the corners of the reach box are out of reach
        checked = 0
        for j in (0, 10, 63, 64, 70, 100, 149):
            if not solved[j]:
                continue
            block = j // ws.BLOCK
            rank = int(np.count_nonzero(solved[block * ws.BLOCK:j]))  # the m-th solved cell of its block
            assert skip or rank == j % ws.BLOCK
            seed = arcik.batch_seed(arcik.derive_seed(7, ws.STREAM_REACH, block), rank)
            r = solver.solve(arcik.IkProblem(robot, points[j]), seed=seed, population=8, iterations=10,
                             tolerance_mm=1.0, stop_at_tolerance=True)
            assert r.error_mm == m.error_mm.reshape(-1)[j]
            assert np.array_equal(r.q, m.q.reshape(-1, robot.num_variables)[j])
            checked += 1
        assert checked >= 4


def extensible_robot():
    return arcik.Robot([arcik.Section(length=90), arcik.Section(length=60, length_free=True, length_min=40,
                                                                length_max=130), arcik.Section(length=70)],
                       base=[20, -10, 5])


@pytest.mark.parametrize("make", [arcik.dcm_s_cdcr, extensible_robot])
def test_no_configuration_reaches_beyond_the_lower_bound(make):
    robot = make()
    assert robot.total_length == sum(s.length_max if s.length_free else s.length for s in robot.sections)
    rng = np.random.default_rng(3)
    q = rng.uniform(robot.lower_bounds, robot.upper_bounds, size=(200_000, robot.num_variables))
    straight = np.clip(np.zeros(robot.num_variables), robot.lower_bounds, robot.upper_bounds)
    q = np.vstack([q, robot.lower_bounds, robot.upper_bounds, straight])  # and the corners of the bounds
    tips = arcik.tip_positions(robot, q)
    bound = ws.reach_lower_bound(robot, tips)
    assert np.all(bound <= 1e-9)  # every tip within the total length of the base
    assert bound.max() > -0.05 * robot.total_length  # and the bound is nearly tight
    # solves to far targets never beat it
    targets = np.asarray(robot.base)[:3, 3] + rng.normal(size=(64, 3)) * robot.total_length
    r = arcik.solve_batch(arcik.make_solver("pso_lm"), arcik.IkProblem(robot, targets[0]), targets, seed=2,
                          population=10, iterations=20)
    assert np.all(r.error_mm >= ws.reach_lower_bound(robot, targets) - 1e-9)


@pytest.mark.parametrize("make", [arcik.dcm_s_cdcr, extensible_robot])
def test_skipped_cells_agree_with_solving_them(make):
    robot = make()
    kw = dict(counts=(7, 6, 7), **SMALL)
    skip = ws.reachability(robot, **kw)
    full = ws.reachability(robot, skip_out_of_reach=False, **kw)
    assert full.solved.all() and skip.meta["skip_out_of_reach"] and not full.meta["skip_out_of_reach"]
    out = ~skip.solved
    bound = ws.reach_lower_bound(robot, skip.grid.points()).reshape(skip.grid.shape)
    assert 0 < np.count_nonzero(out) < out.size
    assert np.all(bound[out] > 1.0) and np.all(bound[~out] <= 1.0 + ws.SKIP_MARGIN_MM)
    # a skipped cell: unreachable, its error the bound (no more than any solve's error there), q NaN
    assert not skip.reachable[out].any() and not full.reachable[out].any()
    assert np.array_equal(skip.error_mm[out], bound[out])
    assert np.all(full.error_mm[out] >= skip.error_mm[out] - 1e-9)
    assert np.all(np.isnan(skip.q[out])) and not np.isnan(skip.q[~out]).any()
    # the solved cells reach as much (their seeds differ: blocks hold fewer solved cells)
    assert abs(int(np.count_nonzero(skip.reachable)) - int(np.count_nonzero(full.reachable))) <= \
        0.1 * np.count_nonzero(full.reachable)
    assert skip.summary()["solved_cells"] == int(np.count_nonzero(~out))
    for chunk, threads in ((1, 1), (130, 2)):
        assert ws.reachability(robot, chunk_size=chunk, threads=threads, **kw).equals(skip)


def test_reachable_cells_are_reached_and_far_cells_are_not(robot):
    m = ws.reachability(robot, spacing=90, **SMALL)
    tips = arcik.tip_positions(robot, m.q[m.reachable])
    assert np.all(np.linalg.norm(tips - m.grid.points()[m.reachable.reshape(-1)], axis=1) <= 1.0 + 1e-9)
    far = np.linalg.norm(m.grid.points(), axis=1) > robot.total_length
    assert not m.reachable.reshape(-1)[far].any()
    assert m.reachable_volume_mm3() == np.count_nonzero(m.reachable) * 90.0 ** 3


def test_dexterity_fraction(robot):
    d = ws.dexterity(robot, counts=(4, 4, 5), directions=6, angle_tolerance_rad=0.2, **SMALL)
    reach = ws.reachability(robot, counts=(4, 4, 5), **SMALL)
    assert np.array_equal(d.reachable, reach.reachable) and np.array_equal(d.error_mm, reach.error_mm)
    assert np.all(np.isnan(d.fraction[~d.reachable]))
    f = d.fraction[d.reachable]
    assert np.all((f >= 0) & (f <= 1)) and np.all(np.isclose(f * 6, np.round(f * 6)))
    # every cell by hand: its six direction solves, a batch of the cell alone (the map solves all
    # its cells' directions in one batch, with these seeds)
    solver = arcik.make_solver("pso_lm")
    for j in np.flatnonzero(d.reachable.reshape(-1)):
        target = d.grid.points()[j]
        goals = [arcik.TipGoal.with_direction(target, v) for v in ws.directions(6)]
        r = arcik.solve_batch(solver, arcik.IkProblem(robot, target), goals,
                              seed=arcik.derive_seed(7, ws.STREAM_DEX, int(j)), population=8, iterations=10,
                              tolerance_mm=1.0, angle_tolerance_rad=0.2, max_evaluations=ws.DIRECTION_MAX_EVALUATIONS,
                              stop_at_tolerance=True)
        ok = (r.error_mm <= 1.0) & (r.angle_error_rad <= 0.2)
        assert d.fraction.reshape(-1)[j] == np.count_nonzero(ok) / 6
    assert ws.dexterity(robot, counts=(4, 4, 5), directions=6, angle_tolerance_rad=0.2, chunk_size=1, threads=1,
                        **SMALL).equals(d)
    s = d.summary(threshold=0.0)
    assert s["dexterous_volume_mm3"] == d.reachable_volume_mm3()


def test_dexterity_reuses_a_reachability_map_and_has_its_own_budget(robot):
    kw = dict(counts=(4, 4, 5), directions=6, angle_tolerance_rad=0.2, **SMALL)
    d = ws.dexterity(robot, **kw)
    reach = ws.reachability(robot, counts=(4, 4, 5), **SMALL)
    again = ws.dexterity(robot, reach=reach, **kw)
    assert again.equals(d) and again.meta["reused_reach"] and not d.meta["reused_reach"]
    with pytest.raises(ws.GridError, match="reach: a complete reachability map"):
        ws.dexterity(robot, reach=ws.reachability(robot, counts=(4, 4, 5), **dict(SMALL, seed=8)), **kw)
    with pytest.raises(ws.GridError, match="reach: a complete"):
        ws.dexterity(robot, reach=reach, **dict(kw, counts=(4, 4, 4)))
    # the direction budget: a cap of 30 evaluations (the cell by hand), or the reach budget
    cheap = ws.dexterity(robot, direction_max_evaluations=30, reach=reach, **kw)
    assert cheap.meta["direction_max_evaluations"] == 30 and d.meta["direction_max_evaluations"] == 2000
    # a capped direction solve is the uncapped one cut short: the capped map never reaches more
    wide = dict(counts=(4, 4, 5), directions=26, angle_tolerance_rad=0.5, population=16, iterations=30,
                progress=False, seed=7)
    base = ws.reachability(robot, counts=(4, 4, 5), population=16, iterations=30, progress=False, seed=7)
    full = ws.dexterity(robot, direction_max_evaluations=0, reach=base, **wide)
    capped = ws.dexterity(robot, direction_max_evaluations=150, reach=base, **wide)
    usable = np.isfinite(full.fraction)
    assert np.array_equal(usable, np.isfinite(capped.fraction)) and usable.any()
    assert np.all(capped.fraction[usable] <= full.fraction[usable])
    assert 0 < capped.fraction[usable].sum() < full.fraction[usable].sum()
    j = int(np.flatnonzero(d.reachable.reshape(-1))[0])
    target = d.grid.points()[j]
    r = arcik.solve_batch(arcik.make_solver("pso_lm"), arcik.IkProblem(robot, target),
                          [arcik.TipGoal.with_direction(target, v) for v in ws.directions(6)],
                          seed=arcik.derive_seed(7, ws.STREAM_DEX, j), population=8, iterations=10, tolerance_mm=1.0,
                          angle_tolerance_rad=0.2, max_evaluations=30, stop_at_tolerance=True)
    assert np.all(r.evaluations <= 30 + 20)  # the cap (a polish may finish its step)
    ok = (r.error_mm <= 1.0) & (r.angle_error_rad <= 0.2)
    assert cheap.fraction.reshape(-1)[j] == np.count_nonzero(ok) / 6
    with pytest.raises(ws.GridError, match="direction_iterations"):
        ws.dexterity(robot, direction_iterations=0, **kw)


def test_scene_map_has_collision_arrays():
    scene = str(SOURCE_DIR / "scenes" / "paper_confined.yaml")
    m = ws.reachability(scene, counts=(4, 4, 4), **SMALL)
    assert m.in_scene and m.clearance_mm.shape == (4, 4, 4)
    loaded = arcik.load_scene(scene)
    checker = arcik.CollisionChecker(loaded.robot, arcik.CollisionWorld(loaded.obstacles), loaded.collision)
    solved = m.solved.reshape(-1)
    assert 0 < np.count_nonzero(solved) < solved.size
    flat_q = m.q.reshape(-1, loaded.robot.num_variables)
    assert np.array_equal(checker.clearances(flat_q[solved]), m.clearance_mm.reshape(-1)[solved])
    assert np.all(np.isnan(m.clearance_mm.reshape(-1)[~solved]))
    assert np.array_equal(m.collision_free, m.reachable & (m.clearance_mm > 0))
    assert ws.reachability(arcik.load_scene(scene), counts=(4, 4, 4), chunk_size=1, **SMALL).equals(m)


def test_compare_two_designs_on_one_grid(robot):
    narrow = ws.with_bending_bounds(robot, -np.pi / 2, np.pi / 2, name="narrow")
    assert [s.theta_max for s in narrow.sections] == [np.pi / 2] * robot.num_sections
    c = ws.compare(robot, narrow, spacing=90, **SMALL)
    assert c["a"].grid.shape == c["b"].grid.shape
    assert c["a_volume_mm3"] == c["only_a_mm3"] + c["both_mm3"]
    assert c["b_volume_mm3"] == c["only_b_mm3"] + c["both_mm3"]
    assert c["a"].meta["name"] == robot.name and c["b"].meta["name"] == "narrow"


def test_files_and_figures(robot, tmp_path):
    d = ws.dexterity(robot, counts=(4, 4, 5), directions=6, **SMALL)
    d.save_npz(tmp_path / "m.npz")
    d.save_summary(tmp_path / "m.json")
    back = ws.load_map(tmp_path / "m.npz")
    assert back.equals(d) and back.meta["seed"] == 7
    s = json.loads((tmp_path / "m.json").read_text())
    assert s["cells"] == 80 and s["reachable_cells"] == int(np.count_nonzero(d.reachable)) and not s["partial"]
    assert len(s["slices_z"]) == 5 and sum(r["reachable_cells"] for r in s["slices_z"]) == s["reachable_cells"]
    d.plot_slices(tmp_path / "s.png")
    d.plot_cloud(tmp_path / "c.png")
    for name in ("s.png", "c.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.png", "m.json", "m.npz", "s.png"]  # no temporaries
    umask = os.umask(0)
    os.umask(umask)
    assert (tmp_path / "m.npz").stat().st_mode & 0o777 == 0o666 & ~umask
    (tmp_path / "dir.npz").mkdir()
    with pytest.raises(OSError, match="not a regular file"):
        d.save_npz(tmp_path / "dir.npz")
    with pytest.raises(OSError, match="not a regular file"):
        d.save_summary("/dev/null")


def test_a_scene_map_within_the_free_space_map():
    scene = str(SOURCE_DIR / "scenes" / "paper_confined.yaml")
    robot = arcik.load_scene(scene).robot
    kw = dict(counts=(5, 4, 5), **SMALL)
    free = ws.reachability(robot, **kw)
    m = ws.reachability(scene, within=free, **kw)
    inside = free.reachable
    assert 0 < np.count_nonzero(inside) < inside.size
    assert np.array_equal(m.solved, inside)  # in reach wherever free space reached
    bound = ws.reach_lower_bound(robot, m.grid.points()).reshape(m.grid.shape)
    far = bound > 1.0
    assert np.array_equal(m.error_mm[far], bound[far])  # out of reach: the bound, as without within
    assert np.all(np.isnan(m.error_mm[~inside & ~far])) and np.all(np.isnan(m.q[~inside]))
    assert np.any(~inside & ~far)
    assert not m.collision_free[~inside].any() and np.all(np.isnan(m.clearance_mm[~inside]))
    assert m.meta["within"] is not None and ws.reachability(scene, **kw).meta["within"] is None
    assert ws.reachability(scene, within=free, chunk_size=1, threads=1, **kw).equals(m)
    # a dexterity map of it reuses it
    dkw = dict(kw, directions=4, angle_tolerance_rad=0.3)
    d = ws.dexterity(scene, reach=m, **dkw)
    assert np.array_equal(d.collision_free, m.collision_free) and d.meta["within"] == m.meta["within"]
    assert np.all(np.isnan(d.fraction[~m.collision_free]))
    with pytest.raises(ws.GridError, match="within: a complete map on the same grid"):
        ws.reachability(scene, within=ws.reachability(robot, **dict(kw, counts=(5, 4, 4))), **kw)
