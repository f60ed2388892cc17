#!/usr/bin/env python3
"""Checks arcik's include graph against its layers (docs/architecture.md).

Layers, lowest first: model -> kinematics -> collision -> cost -> ik -> planning -> io.
A file of lib/ in layer L may include "arcik/<M>/..." only for M at or below L (the top-level
headers arcik/errors.hpp, arcik/limits.hpp and arcik/seed.hpp are below every layer). Besides:
  - the IK core (model, kinematics, cost, ik) needs only Eigen: no file of cost/ or ik/
    includes collision/, except the two files of arcik's collision component
    (cost/collision_penalty.*, ik/collision_aware.*);
  - no installed header (lib/include) includes <ompl/...> outside planning/, nor <fcl/...>
    or yaml-cpp (<yaml-cpp/...>) anywhere: FCL and yaml-cpp are private to the library.
  - lib/include holds no analysis/ folder (the experiment loops belong to the programs).
  - no installed header exposes internals: no `detail::` or `namespace detail`, no ARCIK_INLINE,
    no GCC vector type (`__attribute__((vector_size`), and no include of an internal header
    (a quoted include not under "arcik/", such as "ik/kernels/...", or any header of lib/src).
Prints every violation as "file:line: message" and exits 1 when there is one.

Usage: check_layers.py [SOURCE_DIR]   (default: the repository containing this script)
       check_layers.py --self-test       (each rule caught on a small made-up tree)
"""
import os
import re
import sys

LAYERS = ["model", "kinematics", "collision", "cost", "ik", "planning", "io"]
RANK = {name: i for i, name in enumerate(LAYERS)}
# Headers directly under arcik/: below every layer.
BASE = {"errors.hpp", "limits.hpp", "seed.hpp"}
# The files of cost/ and ik/ that belong to the collision component (they need FCL's layer).
COLLISION_COMPONENT = {("cost", "collision_penalty"), ("ik", "collision_aware")}

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
# What only the library's own files may say (internals of lib/src), with the reason.
INTERNAL_WORDS = [
    (re.compile(r"\bdetail\s*::|\bnamespace\s+(\w+\s*::\s*)*detail\b"), "detail:: internals"),
    (re.compile(r"\bARCIK_INLINE\b"), "ARCIK_INLINE"),
    (re.compile(r"__attribute__\s*\(\s*\(\s*vector_size"), "a GCC vector type"),
]


def layer_of(rel):
    """(layer, stem) of a path below lib/include/arcik or lib/src, or (None, None)."""
    parts = rel.split("/")
    if len(parts) < 2:
        return None, None
    stem = os.path.splitext(parts[-1])[0]
    return parts[0], stem


def check_internals(path, src_root, errors):
    """Violations of the installed-header rule: no internal names, no internal includes."""
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            where = f"{path}:{number}"
            for pattern, what in INTERNAL_WORDS:
                if pattern.search(line):
                    errors.append(f"{where}: installed header exposes {what} (internals live under lib/src)")
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(2)
            if m.group(1) == '"' and not target.startswith("arcik/"):
                errors.append(f"{where}: installed header includes the internal header \"{target}\" (only \"arcik/...\")")
            elif m.group(1) == "<" and os.path.isfile(os.path.join(src_root, target)):
                errors.append(f"{where}: installed header includes the internal header <{target}> of lib/src")


def check_file(path, rel, installed, errors):
    layer, stem = layer_of(rel)
    if layer not in RANK:
        if rel.split("/")[0] not in BASE:
            errors.append(f"{path}:1: file outside the layers {', '.join(LAYERS)}")
        return
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(2)
            where = f"{path}:{number}"
            if target.startswith("arcik/"):
                sub = target[len("arcik/"):].split("/")
                if len(sub) == 1:
                    if sub[0] not in BASE:
                        errors.append(f"{where}: unknown top-level header {target}")
                    continue
                dep = sub[0]
                if dep not in RANK:
                    errors.append(f"{where}: {target} is in no layer (layers: {', '.join(LAYERS)})")
                elif RANK[dep] > RANK[layer]:
                    errors.append(f"{where}: {layer}/ may not include {target} ({dep} is above {layer})")
                elif dep == "collision" and layer in ("cost", "ik") and (layer, stem) not in COLLISION_COMPONENT:
                    errors.append(f"{where}: {layer}/{stem} is IK core (Eigen only) and may not include {target}; "
                                  "only cost/collision_penalty and ik/collision_aware belong to the collision component")
            elif installed and m.group(1) == "<":
                if target.startswith("ompl/") and layer != "planning":
                    errors.append(f"{where}: installed header of {layer}/ includes <{target}> (OMPL only in planning/)")
                if target.startswith("fcl/"):
                    errors.append(f"{where}: installed header includes <{target}> (FCL is private to the library)")
                if target.startswith("yaml-cpp/") or target == "yaml-cpp":
                    errors.append(f"{where}: installed header includes <{target}> (yaml-cpp is private to the library)")


def collect(root):
    """Violations and the number of files checked under root/lib."""
    include_root = os.path.join(root, "lib", "include", "arcik")
    src_root = os.path.join(root, "lib", "src")
    errors = []
    count = 0
    for base, installed in ((include_root, True), (src_root, False)):
        for directory, _, files in sorted(os.walk(base)):
            for name in sorted(files):
                if not name.endswith((".hpp", ".cpp", ".h")):
                    continue
                path = os.path.join(directory, name)
                rel = os.path.relpath(path, base).replace(os.sep, "/")
                if installed and rel.startswith("analysis/"):
                    errors.append(f"{path}:1: analysis/ belongs to the programs (apps/analysis), not the installed library")
                    continue
                if installed:
                    check_internals(path, src_root, errors)
                check_file(path, rel, installed, errors)
                count += 1
    return errors, count


def self_test():
    import tempfile
    cases = {  # file below lib/ -> its text; each must give exactly one violation naming the word
        "include/arcik/collision/a.hpp": ('#include "arcik/ik/problem.hpp"\n', "above"),
        "include/arcik/ik/b.hpp": ('#include "arcik/collision/collision_world.hpp"\n', "IK core"),
        "src/cost/c.cpp": ('#include "arcik/collision/obstacle.hpp"\n', "IK core"),
        "include/arcik/io/d.hpp": ("#include <ompl/base/State.h>\n", "OMPL"),
        "include/arcik/planning/e.hpp": ("#include <fcl/fcl.h>\n", "FCL"),
        "include/arcik/model/f.hpp": ("#include <yaml-cpp/yaml.h>\n", "yaml-cpp"),
        "include/arcik/analysis/g.hpp": ("\n", "programs"),
        "src/model/h.cpp": ('#include "arcik/apps/x.hpp"\n', "no layer"),
        "include/arcik/ik/i.hpp": ("namespace arcik {\nvoid f(detail::Search& s);\n}\n", "detail::"),
        "include/arcik/ik/j.hpp": ("namespace arcik::detail { struct X; }\n", "detail::"),
        "include/arcik/kinematics/k.hpp": ("ARCIK_INLINE double f(double x) { return x; }\n", "ARCIK_INLINE"),
        "include/arcik/ik/l.hpp": ("typedef double V4 __attribute__ ((vector_size(32)));\n", "vector type"),
        "include/arcik/ik/m.hpp": ('#include "ik/kernels/fast_math.hpp"\n', "internal header"),
        "include/arcik/io/n.hpp": ("#include <io/scene_internal.hpp>\n", "internal header"),
    }
    allowed = {
        "include/arcik/cost/collision_penalty.hpp": '#include "arcik/collision/collision_world.hpp"\n',
        "src/ik/collision_aware.cpp": '#include "arcik/collision/collision_world.hpp"\n',
        "include/arcik/planning/p.hpp": '#include <ompl/base/State.h>\n#include "arcik/ik/solver.hpp"\n',
        "src/io/scene.cpp": '#include <yaml-cpp/yaml.h>\n#include "arcik/planning/plan_result.hpp"\n',
        "src/collision/w.cpp": "#include <fcl/fcl.h>\n",
        "src/io/scene_internal.hpp": "namespace arcik::detail { struct X; }\n",
        "src/ik/kernels/k.hpp": "#define ARCIK_INLINE inline\ntypedef double V4 __attribute__((vector_size(32)));\n",
        "src/ik/solvers/s.cpp": '#include "ik/kernels/k.hpp"\nvoid g() { arcik::detail::f(); }\n',
    }
    failures = 0
    for rel, (text, word) in cases.items():
        with tempfile.TemporaryDirectory() as root:
            for r, t in list(allowed.items()) + [(rel, text)]:
                path = os.path.join(root, "lib", r)
                os.makedirs(os.path.dirname(path), exist_ok=True)
                with open(path, "w", encoding="utf-8") as f:
                    f.write(t)
            errors, _ = collect(root)
            if len(errors) != 1 or word not in errors[0]:
                print(f"self-test: {rel}: expected one violation about '{word}', got {errors}")
                failures += 1
    print(f"check_layers self-test: {len(cases) - failures} of {len(cases)} violations caught, allowed files accepted")
    return 1 if failures else 0


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--self-test":
        return self_test()
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    include_root = os.path.join(root, "lib", "include", "arcik")
    src_root = os.path.join(root, "lib", "src")
    if not os.path.isdir(include_root) or not os.path.isdir(src_root):
        print(f"check_layers: {root} has no lib/include/arcik and lib/src", file=sys.stderr)
        return 2
    errors, count = collect(root)
    for e in errors:
        print(e)
    if errors:
        print(f"check_layers: {len(errors)} violation(s) in {count} files", file=sys.stderr)
        return 1
    print(f"check_layers: {count} files follow the layers {' -> '.join(LAYERS)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
