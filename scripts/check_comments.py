#!/usr/bin/env python3
"""Checks the code comments of arcik (docs/architecture.md, STYLE.md "Comments").

Two rules, over the comments of lib/, apps/, scripts/ and tests/support/:
  - no issue numbers ("issue 5", "(issue 12)"): history belongs in commit messages;
  - every file a comment names exists in the repository: a path that starts at a top-level
    folder (lib/, apps/, docs/, scripts/, scenes/, tests/, cmake/, fuzz/) exists as written;
    "arcik/<area>/<file>" exists under lib/include; "<area>/<file>" with area a library layer
    exists under lib/include/arcik or lib/src; another path or a bare name of a source file
    (foo.hpp, bar.py) or of an upper-case document (NOTES.md) exists somewhere in the
    repository. Names of outputs (results.json, tables.md) and paths with wildcards or
    placeholders (*, <, {) are not pointers and are skipped.
Comments are // and /* */ in C++ (string literals skipped) and # in Python, shell and CMake.
Prints every violation as "file:line: message" and exits 1 when there is one.

Usage: check_comments.py [SOURCE_DIR]   (default: the repository containing this script)
       check_comments.py --self-test      (each rule caught on a small made-up tree)
"""
import os
import re
import sys

SCOPE = ["lib", "apps", "scripts", os.path.join("tests", "support")]
CPP = {".hpp", ".cpp", ".h", ".cc", ".hh"}
HASH = {".py", ".sh", ".cmake"}
TOP = ["lib", "apps", "docs", "scripts", "scenes", "tests", "cmake", "fuzz"]
LAYERS = ["model", "kinematics", "collision", "cost", "ik", "planning", "io"]
# Extensions a bare file name must have to be taken as a pointer to a file.
NAMED = "hpp|cpp|h|py|sh|md|cmake|yaml|json|txt"

ISSUE = re.compile(r"\bissues?\s*#?\s*\d+", re.IGNORECASE)
PATH = re.compile(r"(?<![\w./<{*-])((?:[\w.-]+/)*[\w.-]+\.(?:" + NAMED + r"))(?![\w/*])")


def cpp_comments(text):
    """(line, comment text) of every // and /* */ comment of C++ source, strings skipped."""
    out = []
    i, n, line = 0, len(text), 1
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            i += 1
        elif text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append((line, text[i + 2:j]))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j
            for k, part in enumerate(text[i + 2:j].split("\n")):
                out.append((line + k, part))
            line += text.count("\n", i, j)
            i = j + 2
        elif c == 'R' and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                i += 1
                continue
            end = text.find(")" + m.group(1) + '"', i)
            end = n if end < 0 else end
            line += text.count("\n", i, end)
            i = end + len(m.group(1)) + 2
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator 1'000
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            i = j + 1
        else:
            i += 1
    return out


def hash_comments(text):
    """(line, comment text) of every # comment (not inside a quoted string on its line)."""
    out = []
    for number, raw in enumerate(text.split("\n"), 1):
        quote = None
        for k, c in enumerate(raw):
            if quote:
                if c == quote:
                    quote = None
            elif c in "\"'":
                quote = c
            elif c == "#":
                if k == 0 and raw.startswith("#!"):
                    break
                if k > 0 and raw[k - 1] == "$":  # shell $#
                    continue
                out.append((number, raw[k + 1:]))
                break
    return out


def repository_files(root):
    names, paths = set(), set()
    for top, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if not d.startswith(".") and not d.startswith("build")]
        for f in files:
            rel = os.path.relpath(os.path.join(top, f), root).replace(os.sep, "/")
            names.add(f)
            paths.add(rel)
            parts = rel.split("/")
            for k in range(1, len(parts)):  # folders
                paths.add("/".join(parts[:k]))
    return names, paths


SOURCE = {".hpp", ".cpp", ".h", ".cc", ".hh", ".py", ".sh", ".cmake"}


def is_pointer(token):
    """Whether a bare name or a path outside the known folders points at a repository file."""
    stem, ext = os.path.splitext(os.path.basename(token))
    return ext in SOURCE or (ext == ".md" and stem.isupper()) or stem == "CMakeLists"


def path_exists(token, names, paths):
    token = token.rstrip(".")
    if "/" not in token:
        return token in names or not is_pointer(token)
    first = token.split("/")[0]
    if first in (".", ".."):
        return True  # relative to something the comment says; not checked
    if first in TOP or token in paths:
        return token in paths
    if first == "arcik":
        return "lib/include/" + token in paths
    if first in LAYERS:
        return ("lib/include/arcik/" + token in paths or "lib/src/" + token in paths
                or any(p.endswith("/" + token) for p in paths))
    # Another folder (analysis/, kernels/, support/, ...): somewhere in the repository.
    if not is_pointer(token):
        return True
    return any(p == token or p.endswith("/" + token) for p in paths)


def check_text(rel, text, names, paths, errors):
    ext = os.path.splitext(rel)[1]
    base = os.path.basename(rel)
    if ext in CPP:
        comments = cpp_comments(text)
    elif ext in HASH or base == "CMakeLists.txt":
        comments = hash_comments(text)
    else:
        return
    for number, comment in comments:
        where = f"{rel}:{number}"
        m = ISSUE.search(comment)
        if m:
            errors.append(f"{where}: issue number in a comment ('{m.group(0)}'): say why, not when")
        for m in PATH.finditer(comment):
            token = m.group(1)
            if any(ch in token for ch in "*<>{}$"):
                continue
            if re.match(r":\d", comment[m.end():]):
                continue  # "file:line:" of an example message, not a pointer
            if not path_exists(token, names, paths):
                errors.append(f"{where}: comment names '{token}', which is not in the repository")


def check(root):
    names, paths = repository_files(root)
    errors = []
    for scope in SCOPE:
        for top, dirs, files in os.walk(os.path.join(root, scope)):
            dirs[:] = sorted(d for d in dirs if not d.startswith("."))
            for f in sorted(files):
                path = os.path.join(top, f)
                rel = os.path.relpath(path, root).replace(os.sep, "/")
                if rel == "scripts/check_comments.py":
                    continue  # its docstring and self-test name made-up files on purpose
                try:
                    with open(path, encoding="utf-8") as fh:
                        text = fh.read()
                except (UnicodeDecodeError, OSError):
                    continue
                check_text(rel, text, names, paths, errors)
    return errors


def self_test():
    import tempfile
    cases = [
        # (file, content, number of violations expected)
        ("lib/src/a.cpp", "int x;  // fast (issue 5)\n", 1),
        ("lib/src/a.cpp", "/* see Issue 12 for the history */\n", 1),
        ("lib/src/a.cpp", "// the reissue of 3 seeds; a tissue\n", 0),
        ("lib/src/a.cpp", "// see docs/missing.md\n", 1),
        ("lib/src/a.cpp", "// see docs/present.md and lib/src/a.cpp\n", 0),
        ("lib/src/a.cpp", "// the helper of ik/gone.hpp\n", 1),
        ("lib/src/a.cpp", "// the helper of ik/problem.hpp and arcik/ik/problem.hpp\n", 0),
        ("lib/src/a.cpp", "// the notes in NOTES.md\n", 1),
        ("lib/src/a.cpp", "// lib/*/analysis and <area>/<file>.hpp are patterns\n", 0),
        ("lib/src/a.cpp", 'const char* s = "// issue 5 docs/missing.md";\n', 0),
        ("lib/src/a.cpp", 'auto s = R"(// issue 5)";  // fine\n', 0),
        ("scripts/a.py", "x = '#issue 5'  # docs/present.md\n", 0),
        ("scripts/a.py", "# issue 7: docs/missing.md\n", 2),
        ("apps/CMakeLists.txt", "# builds apps/gone.cpp\n", 1),
        ("apps/a.cpp", "// e.g. scenes/x.yaml:7:5: obstacles[1].radius: must be > 0\n", 0),
        ("apps/a.cpp", "// writes results.json, tables.md and out/x.json\n", 0),
        ("apps/a.cpp", "// the loops of analysis/gone.hpp and kernels/gone.hpp\n", 2),
    ]
    failures = 0
    for rel, content, expected in cases:
        with tempfile.TemporaryDirectory() as root:
            for f in ["docs/present.md", "lib/include/arcik/ik/problem.hpp", rel]:
                os.makedirs(os.path.dirname(os.path.join(root, f)), exist_ok=True)
                with open(os.path.join(root, f), "a", encoding="utf-8"):
                    pass
            with open(os.path.join(root, rel), "w", encoding="utf-8") as fh:
                fh.write(content)
            got = check(root)
            if len(got) != expected:
                failures += 1
                print(f"self-test: {rel} {content.strip()!r}: expected {expected} violations, got {got}")
    if failures:
        return 1
    print(f"check_comments self-test: {len(cases)} cases pass")
    return 0


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--self-test":
        return self_test()
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    errors = check(root)
    for e in errors:
        print(e)
    if errors:
        print(f"check_comments: {len(errors)} violation(s)")
        return 1
    print("check_comments: no issue numbers, every file named in a comment exists")
    return 0


if __name__ == "__main__":
    sys.exit(main())
