"""IK from Python: goals of every type, solvers by name and parameters, solve, solve_batch, terms,
stop tokens, and objects shared between Python threads."""
import threading

import numpy as np
import pytest

import arcik


def test_make_solver_with_parameters():
    s = arcik.make_solver("abc", limit=50)
    assert s.name == "abc" and s.params["limit"] == 50
    assert "limit=50" in repr(s)
    assert arcik.make_solver("bat").name == "ba"  # an alias
    info = arcik.solver_info("abc")
    assert any(p["name"] == "limit" for p in info["params"])
    assert set(arcik.solver_names()) >= {"abc", "aco", "ba", "ga", "pso", "lm", "pso_lm"}


def test_parameter_errors_name_the_field():
    with pytest.raises(arcik.ParameterError) as e:
        arcik.make_solver("abc", limit=-1)
    assert e.value.field == "limit" and "must be" in e.value.message
    assert isinstance(e.value, ValueError)
    with pytest.raises(arcik.ParameterError) as e:
        arcik.make_solver("abc", limt=5)
    assert e.value.field == "limt" and "limit" in str(e.value)  # did you mean
    with pytest.raises(arcik.ParameterError) as e:
        arcik.make_solver("nope")
    with pytest.raises(TypeError, match="limit"):
        arcik.make_solver("abc", limit=[1])
    p = arcik.IkProblem(arcik.dcm_s_cdcr(), [0, 0, 300])
    with pytest.raises(arcik.ParameterError) as e:
        arcik.make_solver("pso").solve(p, population=0)
    assert "population" in e.value.field


def test_nested_parameters():
    s = arcik.make_solver("pso_lm", pso__inertia=0.5)
    assert s.params["pso.inertia"] == 0.5


def test_solve_result_attributes(robot, reachable):
    p = arcik.IkProblem(robot, reachable)
    r = arcik.make_solver("pso_lm").solve(p, seed=3, population=20, iterations=80, tolerance_mm=0.01)
    assert r.status == "converged" and r.converged
    assert r.q.shape == (4,) and r.tip.shape == (3,)
    assert r.error_mm <= 0.01
    np.testing.assert_allclose(arcik.tip_position(robot, r.q), r.tip, atol=1e-12)
    assert r.evaluations > 0 and r.time_ms > 0 and r.iterations > 0
    assert r.history.ndim == 1
    assert "converged" in repr(r) and "error_mm" in repr(r)
    assert "pso_lm" in r.report()


def test_same_seed_same_bits(robot, reachable):
    p = arcik.IkProblem(robot, reachable)
    for name in arcik.solver_names():
        s = arcik.make_solver(name)
        a, b = s.solve(p, seed=11), s.solve(p, seed=11)
        assert np.array_equal(a.q, b.q) and a.evaluations == b.evaluations, name


def test_every_goal_type(robot):
    q = np.array([0.3, -0.2, 0.5, 0.1])
    pose = arcik.tip_pose(robot, q)
    s = arcik.make_solver("pso_lm")
    # Slices of the pose are views with strides: arrays must be C-contiguous, so copy them.
    position, z, rotation = (np.ascontiguousarray(a) for a in (pose[:3, 3], pose[:3, 2], pose[:3, :3]))
    with pytest.raises(ValueError, match="C-contiguous"):
        arcik.TipGoal.at_position(pose[:3, 3])
    goals = [arcik.TipGoal.at_position(position),
             arcik.TipGoal.with_direction(position, z),
             arcik.TipGoal.at_pose(position, rotation)]
    assert [g.type for g in goals] == ["position", "direction", "pose"]
    for g in goals:
        r = s.solve(arcik.IkProblem(robot, g), seed=1, iterations=200)
        assert r.goal_type == g.type
        assert r.error_mm < 1.0, (g, r)
    with pytest.raises(arcik.ParameterError):
        arcik.TipGoal.at_pose([0, 0, 300], np.diag([1.0, 1.0, 2.0]))


def test_closeness_term_and_evaluate(robot, reachable):
    seed_q = np.array([0.3, -0.2, 0.5, 0.1])
    p = arcik.IkProblem(robot, reachable).with_term(arcik.ClosenessTerm(seed_q, 1e-3))
    assert [t.name for t in p.terms] == ["closeness"]
    e = p.evaluate(seed_q)
    assert e["error_mm"] < 1e-9 and e["term_values"] == [0.0]
    r = arcik.make_solver("pso_lm").solve(p, seed=2)
    assert len(r.term_values) == 1
    f = p.objectives(np.vstack([seed_q, seed_q + 0.1]))
    assert f.shape == (2,) and f[0] == pytest.approx(p.objective(seed_q))


def test_solve_batch_is_per_target_solves(robot):
    rng = np.random.default_rng(5)
    targets = arcik.tip_positions(robot, rng.uniform(robot.lower_bounds, robot.upper_bounds, size=(24, 4)))
    s = arcik.make_solver("pso")
    p = arcik.IkProblem(robot, targets[0])
    b1 = arcik.solve_batch(s, p, targets, threads=1, seed=9)
    b3 = arcik.solve_batch(s, p, targets, threads=3, seed=9)
    assert len(b1) == 24 and b1.q.shape == (24, 4) and b1.tip.shape == (24, 3)
    assert np.array_equal(b1.q, b3.q) and np.array_equal(b1.evaluations, b3.evaluations)
    for i in (0, 7, 23):
        one = s.solve(p.with_target(targets[i]), seed=arcik.batch_seed(9, i))
        assert np.array_equal(one.q, b1.q[i]) and np.array_equal(b1[i].q, one.q)
    assert b1.error_mm.shape == (24,) and b1.converged.dtype == bool
    assert "24 solves" in repr(b1)
    goals = [arcik.TipGoal.at_position(t) for t in targets[:3]]
    bg = arcik.solve_batch(s, p, goals, seed=9)
    assert np.array_equal(bg.q, b1.q[:3])


def test_solve_batch_with_seeds_is_per_goal_solves(robot):
    rng = np.random.default_rng(8)
    targets = arcik.tip_positions(robot, rng.uniform(robot.lower_bounds, robot.upper_bounds, size=(12, 4)))
    s = arcik.make_solver("pso_lm")
    p = arcik.IkProblem(robot, targets[0])
    goals = [arcik.TipGoal.at_position(t) for t in targets]
    seeds = [arcik.derive_seed(4, 2, i) for i in range(12)]
    b1 = arcik.solve_batch(s, p, goals, seeds=seeds, threads=1, seed=9)
    b2 = arcik.solve_batch(s, p, goals, seeds=np.array(seeds, dtype=np.uint64), threads=2)
    assert np.array_equal(b1.q, b2.q)
    for i in (0, 5, 11):
        one = s.solve(p.with_goal(goals[i]), seed=seeds[i])
        assert np.array_equal(one.q, b1.q[i])
    plain = arcik.solve_batch(s, p, goals, seed=9, threads=2)
    same = arcik.solve_batch(s, p, goals, seeds=[arcik.batch_seed(9, i) for i in range(12)], threads=2)
    assert np.array_equal(plain.q, same.q)
    with pytest.raises(arcik.ParameterError, match="seeds: has 11 entries for 12 goals"):
        arcik.solve_batch(s, p, goals, seeds=seeds[:11])
    with pytest.raises(arcik.ParameterError, match="seeds: is only taken with targets given as a list of TipGoals"):
        arcik.solve_batch(s, p, targets, seeds=seeds)
    with pytest.raises(arcik.ParameterError, match="seeds: must be a sequence of integers"):
        arcik.solve_batch(s, p, goals, seeds=[-1] * 12)


def test_solve_batch_bad_targets(robot):
    s = arcik.make_solver("pso")
    p = arcik.IkProblem(robot, [0, 0, 300])
    with pytest.raises(ValueError, match=r"targets: expected shape \(N, 3\)"):
        arcik.solve_batch(s, p, np.zeros((5, 2)))
    t = np.zeros((5, 3))
    t[3, 1] = np.nan
    with pytest.raises(ValueError, match=r"targets\[3, 1\]: must be finite"):
        arcik.solve_batch(s, p, t)
    t = np.zeros((5, 3))
    t[4, 2] = -np.inf  # the last entry: past the vectorised part of the check
    with pytest.raises(ValueError, match=r"targets\[4, 2\]: must be finite \(got -inf\)"):
        arcik.solve_batch(s, p, t)
    with pytest.raises(ValueError, match="C-contiguous"):
        arcik.solve_batch(s, p, np.zeros((3, 5)).T)
    with pytest.raises(arcik.ParameterError):
        arcik.solve_batch(s, p, np.zeros((5, 3)), threads=-1)


def test_stop_token(robot, reachable):
    token = arcik.StopToken()
    token.request()
    r = arcik.make_solver("pso").solve(arcik.IkProblem(robot, reachable), iterations=100000, stop=token)
    assert r.status == "cancelled" and r.q.shape == (4,)
    assert token.requested and "True" in repr(token)


def test_threads_share_robot_problem_solver(robot):
    """Robots, problems and solvers are immutable: Python threads share them; every thread's
    results equal the serial ones."""
    rng = np.random.default_rng(8)
    targets = arcik.tip_positions(robot, rng.uniform(robot.lower_bounds, robot.upper_bounds, size=(16, 4)))
    s = arcik.make_solver("abc")
    p = arcik.IkProblem(robot, targets[0])
    expected = [s.solve(p.with_target(t), seed=i).q for i, t in enumerate(targets)]
    got = [None] * len(targets)
    fk = [None] * 4

    def work(k):
        for i in range(k, len(targets), 4):
            got[i] = s.solve(p.with_target(targets[i]), seed=i).q
        fk[k] = arcik.tip_positions(robot, rng_q)

    rng_q = rng.uniform(robot.lower_bounds, robot.upper_bounds, size=(2000, 4))
    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for e, g in zip(expected, got):
        assert np.array_equal(e, g)
    for f in fk:
        assert np.array_equal(f, fk[0])
