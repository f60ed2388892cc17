"""Obstacles of every shape (meshes from STL and from numpy), the world, the checker and
collision-aware solving."""
import numpy as np
import pytest

import arcik
from conftest import SOURCE_DIR


def cube(half):
    v = np.array([[x, y, z] for x in (-half, half) for y in (-half, half) for z in (-half, half)], dtype=float)
    f = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    return v, f


def test_every_shape():
    v, f = cube(10.0)
    pose = np.eye(4)
    pose[:3, 3] = [0, 80, 100]
    obstacles = [
        arcik.Obstacle.sphere([30, 0, 180], 20, name="ball"),
        arcik.Obstacle.box(pose, [40, 20, 60]),
        arcik.Obstacle.cylinder([-80, 0, 150], 10, 120),
        arcik.Obstacle.capsule([60, -60, 250], 10, 120),
        arcik.Obstacle.mesh([-60, -60, 300], v, f),
        arcik.Obstacle.from_stl(str(SOURCE_DIR / "scenes" / "meshes" / "cube20.stl"), [0, -100, 100]),
    ]
    assert [o.type for o in obstacles] == ["sphere", "box", "cylinder", "capsule", "mesh", "mesh"]
    assert "ball" in repr(obstacles[0])
    assert obstacles[4].vertices.shape == (8, 3) and obstacles[4].faces.shape == (12, 3)
    world = arcik.CollisionWorld(obstacles)
    assert len(world) == 6
    verts, faces = arcik.read_stl(str(SOURCE_DIR / "scenes" / "meshes" / "cube20.stl"))
    assert verts.shape[1] == 3 and faces.shape[1] == 3


def test_bad_obstacles():
    with pytest.raises(arcik.ParameterError):
        arcik.Obstacle.sphere([0, 0, 0], -1.0)
    v, f = cube(10.0)
    with pytest.raises(ValueError, match="vertex index"):
        arcik.Obstacle.mesh(None, v, f + 8)
    with pytest.raises(ValueError, match="rotation"):
        arcik.Obstacle.box(np.diag([2.0, 1.0, 1.0, 1.0]), [1, 1, 1])


def test_checker_clearance_and_closest_points(robot):
    world = arcik.CollisionWorld([arcik.Obstacle.sphere([0, 0, 400], 20)])
    # Without self pairs: a straight robot's non-adjacent capsules are one capsule (11.25 mm) apart.
    c = arcik.CollisionChecker(robot, world, arcik.CollisionOptions(capsules_per_section=8, self_collision=False))
    straight = robot.straight_configuration()
    assert not c.in_collision(straight)
    assert c.clearance(straight) == pytest.approx(20.0, abs=1e-6)  # tip at z = 360, sphere from 380
    pair = c.closest_pair(straight)
    assert pair.obstacle == 0 and not pair.self_pair
    np.testing.assert_allclose(pair.on_robot, [0, 0, 360], atol=1e-6)
    np.testing.assert_allclose(pair.on_other, [0, 0, 380], atol=1e-6)
    assert "obstacle 0" in repr(pair)
    many = c.clearances(np.vstack([straight, straight]))
    assert many.shape == (2,) and many[0] == c.clearance(straight)
    inside = arcik.CollisionChecker(robot, arcik.CollisionWorld([arcik.Obstacle.sphere([0, 0, 200], 30)]))
    assert inside.in_collision(straight) and inside.clearance(straight) < 0
    # 20 mm of clearance: within a margin above it, not at or below it.
    clearance = c.clearance(straight)
    assert c.within_margin(straight, 25.0) and not c.within_margin(straight, 19.0)
    assert not c.within_margin(straight, clearance) and c.within_margin(straight, np.nextafter(clearance, np.inf))
    assert inside.within_margin(straight, 0.0)
    with pytest.raises(ValueError, match="margin"):
        c.within_margin(straight, float("inf"))
    assert c.num_capsules == 32


def test_collision_aware_solve(robot):
    scene = arcik.load_scene(str(SOURCE_DIR / "scenes" / "paper_confined.yaml"))
    r = scene.robot
    checker = arcik.CollisionChecker(r, arcik.CollisionWorld(scene.obstacles), scene.collision)
    p = arcik.IkProblem(r, scene.goal)
    s = arcik.make_solver("pso_lm")
    res = arcik.solve_collision_aware(s, p, checker, seed=1)
    assert res.status in ("success", "not_converged", "collides")
    assert res.q.shape == (r.num_variables,)
    assert res.collision_free == (res.clearance_mm > 0)
    again = arcik.solve_collision_aware(s, p, checker, seed=1)
    assert np.array_equal(res.q, again.q)
    plain = arcik.solve_collision_aware(s, p, checker, penalize=False, seed=1)
    assert plain.ik.q.shape == res.ik.q.shape
    penalised = p.with_term(arcik.CollisionPenalty(checker))
    assert [t.name for t in penalised.terms] == ["collision"]


def test_checker_shared_between_python_threads(robot):
    """A checker's queries are reentrant: Python threads share one; results equal the serial ones."""
    import threading

    world = arcik.CollisionWorld([arcik.Obstacle.sphere([40, 0, 250], 25), arcik.Obstacle.box([-50, 0, 150], [20, 20, 20])])
    checker = arcik.CollisionChecker(robot, world)
    q = np.random.default_rng(6).uniform(robot.lower_bounds, robot.upper_bounds, size=(400, 4))
    expected = checker.clearances(q)
    got = [None] * 4

    def work(k):
        got[k] = np.array([checker.clearance(x) for x in q]), checker.clearances(q)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for one, many in got:
        assert np.array_equal(one, expected) and np.array_equal(many, expected)
