"""The type stubs (arcik/_arcik.pyi) name exactly what the module has: every public function and
class, and every public member of each class; and every public name has a docstring. The pure-Python
modules: arcik/workspace.pyi has workspace.py's public names with the same parameters, fully
annotated; the others (workspace_cli, workspace_page, workspace_compare) are annotated inline."""
import ast
import importlib
import inspect
import pathlib

import pytest

import arcik
from arcik import _arcik

STUB = pathlib.Path(arcik.__file__).resolve().parent / "_arcik.pyi"
EXCEPTIONS = {"Error", "ParameterError", "ModelError", "SceneError", "OutputPathError"}


def stub_names():
    tree = ast.parse(STUB.read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            top.add(node.name)
            inherited = set().union(*(members.get(b.id, set()) for b in node.bases if isinstance(b, ast.Name)))
            members[node.name] = inherited | {n.name for n in node.body if isinstance(n, ast.FunctionDef)} | \
                {n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
        elif isinstance(node, ast.FunctionDef):
            top.add(node.name)
    return top, members


def public(names):
    return {n for n in names if not n.startswith("_")}


def test_stub_covers_the_module():
    top, members = stub_names()
    module = {n for n in public(dir(_arcik)) if not inspect.ismodule(getattr(_arcik, n))}
    assert module - top == set(), "in the module, not in the stub"
    assert top - module == set(), "in the stub, not in the module"
    for name, names in members.items():
        if name in EXCEPTIONS:
            continue
        cls = getattr(_arcik, name)
        own = public(dir(cls)) - public(dir(object))
        assert own - names == set(), f"{name}: members missing from the stub"
        assert names - own - {"__init__", "__len__", "__getitem__"} == set(), f"{name}: stub members not in the module"


def test_everything_has_a_docstring():
    for name in public(dir(_arcik)):
        obj = getattr(_arcik, name)
        if inspect.isclass(obj) or callable(obj):
            assert (obj.__doc__ or "").strip(), name
    assert arcik.make_solver.__doc__ and "limit=50" in arcik.make_solver.__doc__
    assert "ParameterError" in arcik.make_solver.__doc__


def signature_of(node):
    """(name, kind, has a default, annotated) of every parameter of a stub's function node."""
    a = node.args
    plain = a.posonlyargs + a.args
    defaults = [False] * (len(plain) - len(a.defaults)) + [True] * len(a.defaults)
    out = [(p.arg, "positional", d, p.annotation is not None) for p, d in zip(plain, defaults)]
    if a.vararg:
        out.append((a.vararg.arg, "var_positional", False, a.vararg.annotation is not None))
    out += [(p.arg, "keyword_only", d is not None, p.annotation is not None) for p, d in zip(a.kwonlyargs, a.kw_defaults)]
    if a.kwarg:
        out.append((a.kwarg.arg, "var_keyword", False, a.kwarg.annotation is not None))
    return out


def runtime_signature(obj):
    kinds = {inspect.Parameter.POSITIONAL_ONLY: "positional", inspect.Parameter.POSITIONAL_OR_KEYWORD: "positional",
             inspect.Parameter.VAR_POSITIONAL: "var_positional", inspect.Parameter.KEYWORD_ONLY: "keyword_only",
             inspect.Parameter.VAR_KEYWORD: "var_keyword"}
    return [(p.name, kinds[p.kind], p.default is not inspect.Parameter.empty)
            for p in inspect.signature(obj).parameters.values()]


def own_public_names(module):
    """The public names a pure-Python module defines (not the modules, classes or functions it imports)."""
    def own(v):
        return not (inspect.isclass(v) or inspect.isfunction(v)) or v.__module__ == module.__name__
    return {n for n, v in vars(module).items() if not n.startswith("_") and not inspect.ismodule(v) and own(v)
            and n not in {"Any", "Dict", "List", "Optional", "Sequence", "Tuple", "Union"}}


def test_workspace_stub_matches_the_module():
    ws = importlib.import_module("arcik.workspace")
    tree = ast.parse((STUB.parent / "workspace.pyi").read_text())
    aliases = {n.targets[0].id for n in tree.body if isinstance(n, ast.Assign)}  # the stub's own type aliases
    names = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))} | \
        {n.target.id for n in tree.body if isinstance(n, ast.AnnAssign)}
    assert own_public_names(ws) - names == set(), "in arcik.workspace, not in workspace.pyi"
    assert names - own_public_names(ws) == set(), "in workspace.pyi, not in arcik.workspace"
    assert aliases.isdisjoint(own_public_names(ws))
    checked = 0
    for node in tree.body:
        owner, functions = ws, [node] if isinstance(node, ast.FunctionDef) else []
        if isinstance(node, ast.ClassDef):
            owner = getattr(ws, node.name)
            functions = [f for f in node.body if isinstance(f, ast.FunctionDef)]
            stub_members = {f.name for f in functions} | {a.target.id for a in node.body if isinstance(a, ast.AnnAssign)}
            real = {n for n in vars(owner) if not n.startswith("_")}
            assert real - stub_members == set(), f"{node.name}: members missing from workspace.pyi"
        for f in functions:
            obj = inspect.getattr_static(owner, f.name)
            where = f"{getattr(owner, '__name__', '')}.{f.name}"
            if isinstance(obj, property):
                assert any(isinstance(d, ast.Name) and d.id == "property" for d in f.decorator_list), where
                obj = obj.fget
            stub = signature_of(f)
            assert [s[:3] for s in stub] == runtime_signature(obj), f"{where}: parameters differ from the module"
            assert all(s[3] for s in stub if s[0] != "self"), f"{where}: a parameter without annotation"
            assert f.returns is not None, f"{where}: no return annotation"
            checked += 1
    assert checked >= 30


@pytest.mark.parametrize("name", ["workspace_cli", "workspace_page", "workspace_compare"])
def test_pure_python_modules_are_annotated(name):
    module = importlib.import_module(f"arcik.{name}")
    functions = [v for n, v in vars(module).items() if inspect.isfunction(v) and v.__module__ == module.__name__]
    assert len(functions) >= 3
    for f in functions:
        sig = inspect.signature(f)
        missing = [p.name for p in sig.parameters.values() if p.annotation is inspect.Parameter.empty]
        assert not missing, f"{name}.{f.__name__}: parameters without annotation: {missing}"
        assert sig.return_annotation is not inspect.Signature.empty, f"{name}.{f.__name__}: no return annotation"
