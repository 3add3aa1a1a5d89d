"""The package's house rules, checked on its source: layers import one way only
(function-level imports included), no cycles, small files and functions, one
dispatch, typed errors instead of message text, no paths outside the package,
and docstrings on the public API."""

import ast
import importlib
import inspect

import pytest
from conftest import ROOT

import ctrt_sim
from ctrt_sim.sim.kinds import EventKind, StopReason

PKG = ROOT / "ctrt_sim"
# what a module may import: only modules of its own rank or lower
RANK = {
    "errors": 0,
    "_checks": 0,
    "_version": 0,
    "_progress": 0,
    "_streams": 0,
    "_pool": 1,  # it hands the workers the registered materials (model.catalog)
    "_resources": 0,
    "_report": 6,
    "model": 1,
    "sim": 2,
    "output": 3,
    "figures": 4,
    "sweep": 4,
    "design": 4,
    "bench": 5,
    "cli": 6,
}
COMPAT = {"ctrt_sim", "ctrt_sim.__main__"}  # the top level: it may import any layer
MAX_LINES, MAX_FUNCTION = 500, 60


def _modules():
    out = {}
    for f in sorted(PKG.rglob("*.py")):
        rel = f.relative_to(ROOT).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = f
    return out


MODULES = _modules()


def _imports(name, path):
    """Every ctrt_sim module ``name`` imports, anywhere in the file."""
    pkg = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")[: len(pkg.split(".")) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            subs = {f"{mod}.{a.name}" for a in node.names if f"{mod}.{a.name}" in MODULES}
            found |= subs
            if len(subs) < len(node.names):  # names from the module itself
                found.add(mod)
    return {m for m in found if m in MODULES and m != name}


GRAPH = {n: _imports(n, p) for n, p in MODULES.items()}


def _rank(name):
    parts = name.split(".")
    return RANK[parts[1]] if len(parts) > 1 else 99


@pytest.mark.parametrize("name", sorted(set(MODULES) - COMPAT))
def test_imports_run_one_way(name):
    bad = [m for m in GRAPH[name] if m in COMPAT or _rank(m) > _rank(name)]
    assert not bad, f"{name} imports a higher layer: {bad}"


def test_no_import_cycle():
    index, low, stack, on, cycles = {}, {}, [], set(), []

    def visit(v):  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in GRAPH[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    for v in sorted(GRAPH):
        if v not in index:
            visit(v)
    assert not cycles


def test_the_rank_table_knows_every_subpackage():
    layered = {n.split(".")[1] for n in set(MODULES) - COMPAT if n.count(".")}
    assert layered <= set(RANK), layered - set(RANK)


@pytest.mark.parametrize("name", sorted(MODULES))
def test_files_and_functions_are_small(name):
    src = MODULES[name].read_text()
    assert src.count("\n") <= MAX_LINES, name
    for node in ast.walk(ast.parse(src)):
        if isinstance(node, ast.FunctionDef):
            body = node.body
            doc = isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
            start = body[1].lineno if doc and len(body) > 1 else body[0].lineno
            assert node.end_lineno - start + 1 <= MAX_FUNCTION, f"{name}.{node.name}"


def _source():
    return {n: p.read_text() for n, p in MODULES.items()}


def test_no_control_flow_on_message_text():
    for name, src in _source().items():
        for node in ast.walk(ast.parse(src)):
            if isinstance(node, ast.Compare) and any(isinstance(o, ast.In) for o in node.ops):
                for side in [node.left, *node.comparators]:
                    is_str_call = (
                        isinstance(side, ast.Call)
                        and isinstance(side.func, ast.Name)
                        and side.func.id == "str"
                    )
                    assert not is_str_call, f"{name}:{node.lineno} tests an error's text"


STOP_TEXT = {s.value for s in StopReason}
# stop-reason values that only a stop reason uses ("ejection" is also an event kind and
# a summary key, "error" a sweep status): such a literal outside kinds.py is a copy
ONLY_STOP_TEXT = STOP_TEXT - {k.value for k in EventKind} - {"error"}
# files that still write the text (not branching on it): the stepper sets stop_reason
# from plain strings until it writes the members; slip.py's "end" outcome note
STILL_WRITE_TEXT = {"ctrt_sim.sim.stepper", "ctrt_sim.sim.slip"}


def _mentions_stop_reason(node) -> bool:
    for n in ast.walk(node):
        if isinstance(n, ast.Name) and "stop_reason" in n.id:
            return True
        if isinstance(n, ast.Attribute) and n.attr == "stop_reason":
            return True
        if isinstance(n, ast.Constant) and n.value == "stop_reason":
            return True
    return False


def _has_str(node) -> bool:
    return any(isinstance(n, ast.Constant) and isinstance(n.value, str) for n in ast.walk(node))


def _stop_text_branches(tree) -> list[int]:
    """Lines that compare a stop reason with text, or test text against a stop reason's."""
    bad = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Compare):
            sides = [node.left, *node.comparators]
            if any(
                _mentions_stop_reason(a) and any(_has_str(b) for b in sides if b is not a)
                for a in sides
            ):
                bad.append(node.lineno)
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            if node.func.attr in ("startswith", "endswith", "find", "index", "count"):
                args = [a.value for a in node.args if isinstance(a, ast.Constant)]
                prefix = any(
                    isinstance(a, str) and len(a) >= 4 and any(t.startswith(a) for t in STOP_TEXT)
                    for a in args
                )
                if _mentions_stop_reason(node.func.value) or prefix:
                    bad.append(node.lineno)
    return bad


def _stop_text_literals(tree) -> list[int]:
    """Lines with a string literal equal to a value only a stop reason has."""
    docs = {
        id(n.body[0].value)
        for n in ast.walk(tree)
        if isinstance(n, (ast.Module, ast.ClassDef, ast.FunctionDef)) and ast.get_docstring(n)
    }
    return [
        n.lineno
        for n in ast.walk(tree)
        if isinstance(n, ast.Constant) and n.value in ONLY_STOP_TEXT and id(n) not in docs
    ]


def test_no_control_flow_on_stop_reason_text():
    """A run's end is read from its StopReason member, never from the words."""
    bad = []
    for name, src in _source().items():
        if name == "ctrt_sim.sim.kinds":
            continue
        tree = ast.parse(src)
        bad += [f"{name}:{n} branches on stop-reason text" for n in _stop_text_branches(tree)]
        if name not in STILL_WRITE_TEXT:
            bad += [f"{name}:{n} spells a stop reason" for n in _stop_text_literals(tree)]
    assert not bad, bad


def test_the_stop_reason_check_sees_what_it_forbids():
    """The check above fails on each way of branching on the text (so it can fail)."""
    forbidden = [
        "if res.stop_reason.startswith('end of push'):\n    pass",
        "ok = res.stop_reason == 'end of push'",
        "ok = d['stop_reason'] in ('ejection', 'error')",
        "ok = 'creeping' in stop_reason",
        "ok = text.startswith('end of')",
    ]
    for src in forbidden:
        assert _stop_text_branches(ast.parse(src)), src
    assert _stop_text_literals(ast.parse("STOPS = {'not realizable': 'limit'}"))
    allowed = [
        "ok = StopReason(res.stop_reason) == StopReason.END_OF_PUSH",
        "ok = StopReason(res.stop_reason).push_ended",
        "ok = row['status'] == 'error'",
    ]
    for src in allowed:
        assert not _stop_text_branches(ast.parse(src)), src


def test_one_dispatch_for_hookean_vs_general():
    """No code asks which material it has: the material names its solver."""
    for name, src in _source().items():
        for node in ast.walk(ast.parse(src)):
            if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "isinstance":
                assert "Hookean" not in ast.unparse(node), f"{name}:{node.lineno}"
            if isinstance(node, ast.Compare):
                text = ast.unparse(node)
                assert ".name ==" not in text and "'hookean'" not in text, f"{name}:{node.lineno}"


def test_the_package_never_builds_paths_outside_itself():
    for name, src in _source().items():
        assert "__file__" not in src and "parents[" not in src, name


def test_shipped_scenes_are_package_data():
    from ctrt_sim._resources import scenario_path, shipped_files

    names = {p.name for p in shipped_files()}
    assert names == {p.name for p in (ROOT / "scenarios").glob("*.toml")}
    assert (
        scenario_path("classic_quarter").read_bytes()
        == (ROOT / "scenarios" / "classic_quarter.toml").read_bytes()
    )
    with pytest.raises(FileNotFoundError):
        scenario_path("no_such_scene")


def _public_callables():
    for name in sorted(MODULES):
        if any(p.startswith("_") for p in name.split(".")[1:]) or name in COMPAT:
            continue
        mod = importlib.import_module(name)
        for attr, obj in vars(mod).items():
            if attr.startswith("_") or getattr(obj, "__module__", None) != name:
                continue
            if inspect.isfunction(obj) or inspect.isclass(obj):
                yield f"{name}.{attr}", obj


def test_every_public_function_and_class_has_a_docstring():
    missing = [n for n, obj in _public_callables() if not (obj.__doc__ or "").strip()]
    assert not missing


def test_public_functions_with_arguments_document_them():
    """numpydoc: a public function of two or more arguments has a Parameters section."""
    missing = [
        n
        for n, obj in _public_callables()
        if inspect.isfunction(obj)
        and len([p for p in inspect.signature(obj).parameters if p != "self"]) >= 2
        and "Parameters\n" not in (obj.__doc__ or "")
    ]
    assert not missing


@pytest.mark.parametrize("name", [n for n in ctrt_sim.__all__ if n[0].islower() and n[0] != "_"])
def test_the_public_api_has_numpydoc_sections(name):
    doc = getattr(ctrt_sim, name).__doc__ or ""
    assert "Returns\n    -------" in doc or "Returns\n        -------" in doc, name
    sig = inspect.signature(getattr(ctrt_sim, name))
    if sig.parameters:
        assert "Parameters\n" in doc or "As for" in doc, name
