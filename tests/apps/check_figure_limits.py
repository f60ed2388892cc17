#!/usr/bin/python3
"""ctest driver for the plotting scripts (docs/plan_scene.md, "Figure"; docs/errors.md E38-E40).

  check_figure_limits.py large PLAN_SCENE SOURCE_DIR WORK_DIR
      E38: a 10,000-obstacle scene (through plan_scene) and a 2M-triangle mesh: each figure
      within 500 MB peak RSS and 60 s, a valid PNG whose caption gives the right counts; the
      fast JSON reader agrees with json on a real plan_scene result.
  check_figure_limits.py interrupt SOURCE_DIR WORK_DIR
      E39: SIGINT and SIGTERM at start-up and in the middle of writing the PNG: exit 130 / 143,
      one line and no traceback on stderr, no temporary left, the previous file unchanged.
      E40: a PNG that cannot be written (the target a directory, its parent a file): exit 1,
      one line, no temporary left, nothing replaced; a killed run's temporary removed later.

Run with /usr/bin/python3 (Debian's numpy and matplotlib). Exit 0 when every check passes.
"""

import json
import math
import os
import random
import re
import shutil
import signal
import struct
import subprocess
import sys
import time
import zlib

import numpy as np

RSS_LIMIT_MB = 500
TIME_LIMIT_S = 60  # generous on a shared machine; the real figure is printed
PYTHON = "/usr/bin/python3"
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAILED: ") + what, flush=True)
    if not ok:
        failures.append(what)


def default_signals():
    # A background job inherits SIGINT ignored, and the scripts keep an ignored signal ignored.
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, signal.SIG_DFL)


def run_measured(cmd):
    """(exit status, stderr, wall s, peak RSS MB) of one child, measured by wait4."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, preexec_fn=default_signals)
    err = p.stderr.read().decode(errors="replace")
    _, status, usage = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    return p.returncode, err, time.monotonic() - t0, usage.ru_maxrss / 1024.0


def png_chunks(path):
    """The PNG's chunks [(type, data)], each CRC checked; raises ValueError if it is not one."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("no PNG signature")
    chunks, i = [], 8
    while i < len(data):
        n, kind = struct.unpack(">I4s", data[i:i + 8])
        body = data[i + 8:i + 8 + n]
        if len(body) != n or struct.unpack(">I", data[i + 8 + n:i + 12 + n])[0] != zlib.crc32(kind + body):
            raise ValueError(f"chunk {kind!r} truncated or corrupt")
        chunks.append((kind, body))
        i += 12 + n
    if not chunks or chunks[0][0] != b"IHDR" or chunks[-1][0] != b"IEND":
        raise ValueError("no IHDR or IEND")
    return chunks


def check_png(path, what):
    """A valid PNG with drawn pixels; returns its Description text ('' if none)."""
    try:
        chunks = png_chunks(path)
        import matplotlib.image

        img = matplotlib.image.imread(path)
    except (OSError, ValueError) as exc:
        check(False, f"{what}: {path} is a valid PNG ({exc})")
        return ""
    w, h = struct.unpack(">II", chunks[0][1][:8])
    check(w > 300 and h > 300 and img.shape[0] == h and float(img[..., :3].std()) > 0.01,
          f"{what}: {path} is a {w} x {h} image with something drawn")
    for kind, body in chunks:
        if kind == b"tEXt" and body.startswith(b"Description\0"):
            return body[len(b"Description\0"):].decode("latin-1")
    return ""


def count(text):
    return int(text.replace(",", ""))


# ---------------------------------------------------------------------------------------------
# E38: large scenes

def cluttered_yaml(path, n, seed=5):
    """n obstacles, spheres, boxes, cylinders and capsules in turn, around the robot's reach and
    off its straight start pose."""
    rng = random.Random(seed)
    u = lambda a, b: a + (b - a) * rng.random()
    lines = []
    for i in range(n):
        kind = ("sphere", "box", "cylinder", "capsule")[i % 4]
        while True:
            c = [round(u(-400, 400), 1), round(u(-400, 400), 1), round(u(0, 600), 1)]
            if math.hypot(c[0], c[1]) > 60:
                break
        rpy = [round(u(-3, 3), 2) for _ in range(3)]
        if kind == "sphere":
            body = f"center: {c}, radius: {u(3, 10):.1f}"
        elif kind == "box":
            body = f"center: {c}, size: [{u(4, 15):.1f}, {u(4, 15):.1f}, {u(4, 15):.1f}], rpy: {rpy}"
        else:
            body = f"center: {c}, radius: {u(2, 6):.1f}, length: {u(8, 25):.1f}, rpy: {rpy}"
        lines.append(f"  - {{type: {kind}, name: {kind}{i}, {body}}}")
    with open(path, "w") as f:
        f.write("robot: {preset: dcm_s_cdcr, radius: 4}\nobstacles:\n" + "\n".join(lines) +
                "\ngoal: {position: [0, 0, 350], tolerance: 0.5}\n"
                "solver: {name: pso_lm, population: 20, iterations: 20, seed: 1}\n")


def sphere_mesh(triangles):
    """A UV sphere of about `triangles` triangles (radius 80 mm around (200, 0, 200))."""
    nu = int(math.sqrt(triangles / 2))
    nv = triangles // (2 * nu)
    uu, vv = np.meshgrid(np.linspace(0, 2 * np.pi, nu, endpoint=False), np.linspace(0.05, np.pi - 0.05, nv + 1))
    verts = np.stack([80 * np.cos(uu) * np.sin(vv) + 200, 80 * np.sin(uu) * np.sin(vv),
                      80 * np.cos(vv) + 200], axis=-1).reshape(-1, 3).round(4)
    i = np.arange(nv)[:, None] * nu
    j = np.arange(nu)[None, :]
    a, b = i + j, i + (j + 1) % nu
    c, d = b + nu, a + nu
    tris = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return verts, tris


def write_rows(f, rows, fmt, indent):
    """Rows the way plan_scene's JSON (nlohmann dump(1)) lays out an array of 3-vectors."""
    inner = " " * (indent + 1)
    row = f"{' ' * indent}[\n{inner}{fmt},\n{inner}{fmt},\n{inner}{fmt}\n{' ' * indent}]"
    for i in range(0, len(rows), 100000):  # one % per block: formatting row by row is slow
        block = rows[i:i + 100000]
        f.write(",\n".join([row] * len(block)) % tuple(block.ravel().tolist()))
        f.write(",\n" if i + len(block) < len(rows) else "\n")


def mesh_result(template, out, verts, tris):
    """plan_scene's JSON of a scene with one mesh, the mesh replaced by (verts, tris)."""
    with open(template) as f:
        data = json.load(f)
    mesh = next(o for o in data["obstacles"] if o["type"] == "mesh")
    mesh["name"] = "big"
    mesh["vertices"], mesh["triangles"] = "@VERTICES@", "@TRIANGLES@"
    text = json.dumps(data, indent=1)
    with open(out, "w") as f:
        for piece in re.split(r'("@VERTICES@"|"@TRIANGLES@")', text):
            if piece in ('"@VERTICES@"', '"@TRIANGLES@"'):
                line = text[:text.index(piece)].rsplit("\n", 1)[1]
                indent = len(line) - len(line.lstrip(" "))
                f.write("[\n")
                if piece == '"@VERTICES@"':
                    write_rows(f, verts, "%.4f", indent + 1)
                else:
                    write_rows(f, tris, "%d", indent + 1)
                f.write(" " * indent + "]")
            else:
                f.write(piece)
    return len(data["obstacles"]) - 1


def large(plan_scene, source, work):
    script = os.path.join(source, "scripts", "plot_scene.py")

    # The fast reader on a real result (meshes, runs, start): the same as json.
    small_yaml = os.path.join(work, "shapes.yaml")
    shutil.copy(os.path.join(source, "scenes", "cluttered.yaml"), small_yaml)
    os.makedirs(os.path.join(work, "meshes"), exist_ok=True)
    shutil.copy(os.path.join(source, "scenes", "meshes", "cube20.stl"), os.path.join(work, "meshes"))
    small_json = os.path.join(work, "shapes.json")
    rc = subprocess.run([plan_scene, small_yaml, "--no-plan", "--runs", "2", "--no-figure", "--quiet",
                         "--out", small_json]).returncode
    check(rc == 0, f"plan_scene on cluttered.yaml exits 0 (got {rc})")
    sys.path.insert(0, os.path.join(source, "scripts"))
    import plot_scene

    fast = plot_scene._read_fast(small_json)
    with open(small_json) as f:
        plain = json.load(f)

    def same(a, b):
        if isinstance(a, np.ndarray):
            return np.array_equal(a, np.array(b, dtype=a.dtype).reshape(a.shape))
        if isinstance(a, dict):
            return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
        if isinstance(a, list):
            return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
        return a == b

    meshes = sum(1 for o in fast["obstacles"] if isinstance(o.get("triangles"), np.ndarray))
    check(meshes == 14 and isinstance(fast["runs"][0]["backbone"], np.ndarray) and same(fast, plain),
          f"the fast reader parses plan_scene's JSON as json does ({meshes} meshes as numpy arrays)")

    # Many runs: the reader keeps only the drawn ones (plan_scene writes one run per line), the
    # same runs as json would pick, and the counts of all of them.
    runs_yaml, runs_json = os.path.join(work, "tiny.yaml"), os.path.join(work, "runs20k.json")
    shutil.copy(os.path.join(source, "tests", "scenes", "outputs", "tiny.yaml"), runs_yaml)
    rc = subprocess.run([plan_scene, runs_yaml, "--runs", "20000", "--no-figure", "--quiet", "--out",
                         runs_json]).returncode
    check(rc in (0, 3), f"plan_scene writes 20,000 runs (exit {rc})")
    thin = plot_scene.load_result(runs_json)
    with open(runs_json) as f:
        plain = json.load(f)
    picked = np.linspace(0, len(plain["runs"]) - 1, plot_scene.RUNS_MAX).round().astype(int)
    free = sum(1 for r in plain["runs"] if r["collision_free"])
    check(len(thin["runs"]) == plot_scene.RUNS_MAX and thin["runs_in_file"] == 20000
          and thin["runs_collision_free"] == free
          and all(same(a, plain["runs"][i]) for a, i in zip(thin["runs"], picked)),
          f"20,000 runs: the reader keeps the {plot_scene.RUNS_MAX} drawn ones and counts all ({free} collision-free)")
    png = os.path.join(work, "runs20k.png")
    rc, err, wall, rss = run_measured([PYTHON, script, runs_json, png])
    print(f"20,000 runs ({os.path.getsize(runs_json) / 1e6:.0f} MB of JSON): wall {wall:.2f} s, peak RSS {rss:.0f} MB",
          flush=True)
    check(rc == 0 and not err and rss < 200, f"20,000 runs: exit 0 silently, peak RSS {rss:.0f} MB < 200 MB")
    caption = check_png(png, "20,000 runs")
    check("showing 200 of 20,000 runs" in caption, f"20,000 runs: the caption says so ({caption!r})")
    os.unlink(runs_json)

    # 10,000 obstacles through plan_scene.
    yaml_path, result = os.path.join(work, "obstacles10k.yaml"), os.path.join(work, "obstacles10k.json")
    cluttered_yaml(yaml_path, 10000)
    rc = subprocess.run([plan_scene, yaml_path, "--no-plan", "--no-figure", "--quiet", "--out", result]).returncode
    check(rc in (0, 3), f"plan_scene on 10,000 obstacles writes its result (exit {rc})")
    png = os.path.join(work, "obstacles10k.png")
    rc, err, wall, rss = run_measured([PYTHON, script, result, png])
    print(f"10,000 obstacles: wall {wall:.2f} s, peak RSS {rss:.0f} MB", flush=True)
    check(rc == 0 and not err, f"plot_scene on 10,000 obstacles exits 0 silently (exit {rc}, stderr {err!r})")
    check(rss < RSS_LIMIT_MB, f"10,000 obstacles: peak RSS {rss:.0f} MB < {RSS_LIMIT_MB} MB")
    check(wall < TIME_LIMIT_S, f"10,000 obstacles: {wall:.1f} s < {TIME_LIMIT_S} s")
    caption = check_png(png, "10,000 obstacles")
    m = re.search(r"showing ([\d,]+) of ([\d,]+) obstacles as surfaces .*?, ([\d,]+) as markers", caption)
    check(m is not None and count(m.group(2)) == 10000 and count(m.group(1)) > 50
          and count(m.group(1)) + count(m.group(3)) == 10000,
          f"10,000 obstacles: the caption counts every obstacle once ({caption!r})")

    # A 2M-triangle mesh, in plan_scene's layout (plan_scene itself takes a minute to write it).
    verts, tris = sphere_mesh(2_000_000)
    result = os.path.join(work, "mesh2m.json")
    others = mesh_result(small_json, result, verts, tris)
    n_tris = len(tris)
    del verts, tris
    png = os.path.join(work, "mesh2m.png")
    rc, err, wall, rss = run_measured([PYTHON, script, result, png])
    print(f"{n_tris:,}-triangle mesh (+ {others} other obstacles, {os.path.getsize(result) / 1e6:.0f} MB of JSON): "
          f"wall {wall:.2f} s, peak RSS {rss:.0f} MB", flush=True)
    check(rc == 0 and not err, f"plot_scene on a {n_tris:,}-triangle mesh exits 0 silently (exit {rc}, stderr {err!r})")
    check(rss < RSS_LIMIT_MB, f"{n_tris:,} triangles: peak RSS {rss:.0f} MB < {RSS_LIMIT_MB} MB")
    check(wall < TIME_LIMIT_S, f"{n_tris:,} triangles: {wall:.1f} s < {TIME_LIMIT_S} s")
    caption = check_png(png, f"{n_tris:,} triangles")
    m = re.search(r"mesh 'big': ([\d,]+) triangles drawn as ([\d,]+) \(vertex clustering\)", caption)
    check(m is not None and count(m.group(1)) == n_tris and 1000 <= count(m.group(2)) <= plot_scene.MESH_TRIANGLES_MAX,
          f"{n_tris:,} triangles: the caption gives the mesh's triangles and the fewer drawn ({caption!r})")
    os.unlink(result)


# ---------------------------------------------------------------------------------------------
# E39/E40: interruption

def handlers_installed(pid):
    """True once the script caught SIGTERM (figure_output.install ran): Linux's SigCgt mask."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("SigCgt:"):
                    return bool(int(line.split()[1], 16) & (1 << (signal.SIGTERM - 1)))
    except OSError:
        pass
    return False


def interrupt_one(name, cmd, out, sig, when):
    directory = os.path.dirname(out)
    previous = b"the previous figure, to be kept"
    with open(out, "wb") as f:
        f.write(previous)
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, preexec_fn=default_signals)
    deadline = time.monotonic() + 60
    caught = False
    while p.poll() is None and time.monotonic() < deadline:
        if when == "start" and handlers_installed(p.pid):
            caught = True
            break
        if when == "save" and any(".tmp." in f for f in os.listdir(directory)):
            caught = True
            break
        time.sleep(0.002)
    what = f"{name}, {signal.Signals(sig).name} at {'start-up' if when == 'start' else 'the PNG write'}"
    if not caught:
        p.kill()
        p.communicate()
        check(False, f"{what}: the moment to interrupt was seen (the script ended first with {p.returncode})")
        return
    p.send_signal(sig)
    err = p.communicate()[1].decode(errors="replace")
    left = [f for f in os.listdir(directory) if ".tmp." in f]
    with open(out, "rb") as f:
        kept = f.read() == previous
    check(p.returncode == 128 + sig, f"{what}: exit {128 + sig} (got {p.returncode})")
    check("Traceback" not in err and err.count("\n") <= 1 and f"interrupted ({signal.Signals(sig).name})" in err,
          f"{what}: one line on stderr, no traceback ({err!r})")
    check(not left, f"{what}: no temporary left ({left})")
    check(kept, f"{what}: the file at the target unchanged")


def interrupt(source, work):
    scripts = os.path.join(source, "scripts")
    # plot_scene on a scene big enough that writing the PNG takes a while: 1,000 obstacles.
    rng = random.Random(3)
    obstacles = []
    for i in range(1000):
        c = [rng.uniform(-300, 300), rng.uniform(-300, 300), rng.uniform(0, 500)]
        obstacles.append({"name": f"s{i}", "type": "sphere", "center": c, "radius": rng.uniform(3, 10)} if i % 2 else
                         {"name": f"b{i}", "type": "box", "center": c, "size": [8, 6, 4],
                          "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]})
    scene = os.path.join(work, "scene.json")
    with open(scene, "w") as f:
        json.dump({"scene": "interrupt.yaml", "obstacles": obstacles, "goal": {"position": [0, 0, 300]}}, f)
    out = os.path.join(work, "scene", "figure.png")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    for sig in (signal.SIGINT, signal.SIGTERM):
        for when in ("start", "save"):
            interrupt_one("plot_scene", [PYTHON, os.path.join(scripts, "plot_scene.py"), scene, out], out, sig, when)

    # plot_experiments and plot_bench, at start-up (their figures are written too fast to catch).
    exp = os.path.join(work, "experiments")
    os.makedirs(exp, exist_ok=True)
    with open(os.path.join(exp, "exp1_runs.csv"), "w") as f:
        f.write("solver,run,time_ms,error_mm\n" + "".join(f"pso,{i},{1 + i % 5},{0.01 * (1 + i % 3)}\n" for i in range(20)))
    bench = os.path.join(work, "bench.json")
    with open(bench, "w") as f:
        json.dump({"fk": [{"name": "chain", "ns_per_tip": 100.0}], "fk_batched_ns": 10.0,
                   "solvers": [{"name": "PSO", "paper": True, "median_time_ns": 1e6, "evaluations": 1600,
                                "overhead": 1.2}]}, f)
    bench_out = os.path.join(work, "bench", "bench.png")
    os.makedirs(os.path.dirname(bench_out), exist_ok=True)
    for sig in (signal.SIGINT, signal.SIGTERM):
        interrupt_one("plot_experiments", [PYTHON, os.path.join(scripts, "plot_experiments.py"), exp,
                                           "--experiments", "1", "--quiet"],
                      os.path.join(exp, "fig2_time_boxplot.png"), sig, "start")
        interrupt_one("plot_bench", [PYTHON, os.path.join(scripts, "plot_bench.py"), bench, bench_out, "--quiet"],
                      bench_out, sig, "start")

    # E40: a figure that cannot be written: exit 1, one line, no temporary, nothing replaced.
    not_a_dir = os.path.join(work, "plain_file")
    with open(not_a_dir, "w") as f:
        f.write("a file, not a directory")
    a_dir = os.path.join(work, "scene", "a_directory.png")
    os.makedirs(a_dir, exist_ok=True)
    for target in (a_dir, os.path.join(not_a_dir, "figure.png")):
        r = subprocess.run([PYTHON, os.path.join(scripts, "plot_scene.py"), scene, target],
                           stderr=subprocess.PIPE, preexec_fn=default_signals)
        err = r.stderr.decode(errors="replace")
        left = [f for d in (os.path.join(work, "scene"), work) for f in os.listdir(d) if ".tmp." in f]
        check(r.returncode == 1 and err.startswith("plot_scene: error: cannot write") and "Errno" not in err and err.count("\n") == 1
              and "Traceback" not in err, f"plot_scene to {target}: exit 1, one line ({r.returncode}, {err!r})")
        check(not left and os.path.isdir(a_dir) and open(not_a_dir).read() == "a file, not a directory",
              f"plot_scene to {target}: no temporary left ({left}), nothing replaced")
    r = subprocess.run([PYTHON, os.path.join(scripts, "plot_bench.py"), bench, a_dir, "--quiet"],
                       stderr=subprocess.PIPE, preexec_fn=default_signals)
    err = r.stderr.decode(errors="replace")
    check(r.returncode == 1 and err.count("\n") == 1 and "Traceback" not in err
          and not [f for f in os.listdir(os.path.join(work, "scene")) if ".tmp." in f],
          f"plot_bench to a directory: exit 1, one line, no temporary ({r.returncode}, {err!r})")

    # A temporary left by a killed run (SIGKILL cannot be handled) goes with the next write.
    dead = subprocess.Popen(["true"])
    dead.wait()
    stale = os.path.join(work, "bench", f".bench.png.tmp.{dead.pid}.x1y2z3")
    with open(stale, "w") as f:
        f.write("left by a killed run")

    # Not interrupted, the same scripts write their figures (the inputs above are good ones).
    for name, cmd, png in (("plot_experiments", [PYTHON, os.path.join(scripts, "plot_experiments.py"), exp,
                                                  "--experiments", "1", "--quiet"],
                            os.path.join(exp, "fig2_time_boxplot.png")),
                           ("plot_bench", [PYTHON, os.path.join(scripts, "plot_bench.py"), bench, bench_out, "--quiet"],
                            bench_out)):
        rc = subprocess.run(cmd, stderr=subprocess.PIPE, preexec_fn=default_signals).returncode
        check(rc == 0, f"{name} uninterrupted exits 0 (got {rc})")
        try:
            png_chunks(png)
            check(True, f"{name} uninterrupted writes a valid PNG")
        except (OSError, ValueError) as exc:
            check(False, f"{name} uninterrupted writes a valid PNG ({exc})")
    check(not os.path.exists(stale), "a dead process's temporary of the same figure is removed")


def main():
    if len(sys.argv) == 5 and sys.argv[1] == "large":
        work = sys.argv[4]
        shutil.rmtree(work, ignore_errors=True)
        os.makedirs(work)
        large(sys.argv[2], sys.argv[3], work)
    elif len(sys.argv) == 4 and sys.argv[1] == "interrupt":
        work = sys.argv[3]
        shutil.rmtree(work, ignore_errors=True)
        os.makedirs(work)
        interrupt(sys.argv[2], work)
    else:
        sys.exit(__doc__)
    if failures:
        print(f"{len(failures)} check(s) failed", flush=True)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
