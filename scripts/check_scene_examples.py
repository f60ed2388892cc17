#!/usr/bin/env python3
"""Checks the examples of docs/scene_format.md against plan_scene.

- Every ```yaml block loads: a fragment without `robot` or `goal` gets the preset robot and a
  goal, and the file is run by plan_scene (IK only, no figure); exit 0 or 3 (solved or not) is
  a scene that loads, exit 2 is a scene error, and fails the check.
- Every error line `name.yaml:line:col: message` of the page whose file is in tests/scenes/broken
  is what plan_scene prints for that file (text after a trailing "..." is not compared).

Usage: check_scene_examples.py PLAN_SCENE SOURCE_DIR WORK_DIR
"""
import os
import re
import subprocess
import sys


def blocks(text):
    return re.findall(r"```(\w*)\n(.*?)```", text, re.S)


def run(plan_scene, scene, work, name, cwd=None):
    out = os.path.join(work, name + ".json")
    return subprocess.run([plan_scene, scene, "--no-figure", "--no-plan", "--quiet", "--out", out],
                          capture_output=True, text=True, timeout=300, cwd=cwd)


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    plan_scene, root, work = (os.path.abspath(a) for a in sys.argv[1:])
    os.makedirs(work, exist_ok=True)
    meshes = os.path.join(work, "meshes")
    if not os.path.exists(meshes):
        os.symlink(os.path.join(root, "scenes", "meshes"), meshes)
    with open(os.path.join(root, "docs", "scene_format.md"), encoding="utf-8") as f:
        text = f.read()
    broken = os.path.join(root, "tests", "scenes", "broken")
    failures, yaml_blocks, messages = 0, 0, 0
    for i, (lang, body) in enumerate(blocks(text)):
        if lang == "yaml":
            yaml_blocks += 1
            scene = body
            if not re.search(r"^robot:", scene, re.M):
                scene = "robot: {preset: dcm_s_cdcr}\n" + scene
            if not re.search(r"^goal:", scene, re.M):
                scene += "goal: {position: [40, 100, 180]}\n"
            path = os.path.join(work, f"example_{i}.yaml")
            with open(path, "w", encoding="utf-8") as f:
                f.write(scene)
            r = run(plan_scene, path, work, f"example_{i}")
            if r.returncode not in (0, 3):
                failures += 1
                print(f"docs/scene_format.md, yaml block {i + 1}: plan_scene exit {r.returncode}: {r.stderr.strip()}")
            continue
        for line in body.splitlines():
            m = re.match(r"^([\w.-]+\.yaml):(\d+:\d+: .*|\d+:\d+: .*|.*)$", line)
            if not m or not os.path.exists(os.path.join(broken, m.group(1))):
                continue
            messages += 1
            expected = m.group(1) + ":" + line[len(m.group(1)) + 1:]
            if expected.endswith("..."):
                expected = expected[:-3].rstrip(" ;")
            # Run from the source directory, as the page's messages quote relative paths.
            r = run(plan_scene, os.path.join("tests", "scenes", "broken", m.group(1)), work, m.group(1), cwd=root)
            if r.returncode != 2 or expected not in r.stderr:
                failures += 1
                print(f"docs/scene_format.md: '{line}'\n  plan_scene (exit {r.returncode}) says: {r.stderr.strip()}")
    if failures:
        print(f"check_scene_examples: {failures} example(s) disagree with plan_scene")
        return 1
    print(f"check_scene_examples: {yaml_blocks} yaml blocks load, {messages} error messages as printed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
