"""The package structure (docs/architecture.md "Layers"), held by parsing every import.

- a module imports only from its own layer or a lower one;
- estimation and detection import neither ``sim`` nor ``scenario`` (the truth cannot leak in);
- the modules' import graph has no cycle;
- an import of the project's own code inside a function is marked ``# deferred: <reason>``
  and defers one of the measured start-up costs (numba, rclpy, matplotlib, dask, filterpy, the
  other verbs' modules: verb start-up).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "rail_adhesion"

# Lowest first. A module may import from its own layer and from the layers before it.
LAYERS = ("config", "physics", "scenario", "sim", "estimation", "detection", "io", "pipeline",
          "ros", "reporting", "network", "evaluation", "cli")
FORBIDDEN = {"estimation": {"sim", "scenario"}, "detection": {"sim", "scenario"}}
DEFERRED_REASONS = ("numba", "rclpy", "matplotlib", "dask", "filterpy", "verb start-up")


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def resolve(name: str) -> str | None:
    """The project module that an imported dotted name lives in (None: not the project's)."""
    while name:
        if name in MODULES:
            return name
        name = name.rpartition(".")[0]
    return None


def layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "root"


def imports(path: Path):
    """(target module, line, inside a function, source line) of every project import."""
    text = path.read_text()
    lines = text.splitlines()
    found = []

    def visit(node, in_function: bool):
        for child in ast.iter_child_nodes(node):
            inner = in_function or isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef)
            if isinstance(child, ast.Import):
                names = [a.name for a in child.names]
            elif isinstance(child, ast.ImportFrom):
                assert child.level == 0, f"{path}:{child.lineno}: relative import"
                names = [f"{child.module}.{a.name}" for a in child.names]
            else:
                visit(child, inner)
                continue
            for target in {resolve(n) for n in names} - {None}:
                found.append((target, child.lineno, in_function, lines[child.lineno - 1]))

    visit(ast.parse(text), False)
    return found


ALL_IMPORTS = {m: imports(p) for m, p in MODULES.items()}


def test_every_module_belongs_to_a_layer():
    stray = [m for m in MODULES if layer(m) not in (*LAYERS, "root")]
    assert not stray, f"modules outside the layer packages: {stray}"
    assert set(LAYERS) <= {layer(m) for m in MODULES}


def violations(module: str, found) -> list[str]:
    """What in ``found`` (the module's imports) breaks the layer rules."""
    rank = {name: i for i, name in enumerate(LAYERS)}
    own, bad = layer(module), []
    if own == "root":
        return bad
    for target, line, _, _ in found:
        other = layer(target)
        if other == "root":
            bad.append(f"{module}:{line} imports the package root")
        elif rank[other] > rank[own]:
            bad.append(f"{module}:{line} ({own}) imports {target} ({other}), a higher layer")
        elif other in FORBIDDEN.get(own, ()):
            bad.append(f"{module}:{line}: {own} must not import {other}")
    return bad


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_point_down(module):
    assert not violations(module, ALL_IMPORTS[module])


def test_the_checker_catches_an_upward_and_a_forbidden_import(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("from rail_adhesion.estimation.model import SENSOR_BLOCKS\n"
                   "def f():\n    from rail_adhesion.sim import dynamics\n")
    assert len(violations("rail_adhesion.physics.bad", imports(bad))) == 2
    assert len(violations("rail_adhesion.detection.bad", imports(bad))) == 1  # sim
    assert violations("rail_adhesion.pipeline.bad", imports(bad)) == []


def test_no_import_cycle():
    # module-level imports only: what runs when a module is imported; a package's __init__
    # runs before any of its modules
    graph = {m: {t for t, _, inner, _ in ALL_IMPORTS[m] if not inner and t != m} for m in MODULES}
    for m in MODULES:
        parent = m.rpartition(".")[0]
        if parent in MODULES and parent != m:
            graph[m].add(parent)
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(m):
        state[m] = 1
        path.append(m)
        for t in sorted(graph[m]):
            if state.get(t) == 1:
                cycle = [*path[path.index(t):], t]
                if not (t.count(".") < m.count(".") and m.startswith(t + ".")):
                    raise AssertionError("import cycle: " + " -> ".join(cycle))
            elif t not in state:
                visit(t)
        path.pop()
        state[m] = 2

    for m in sorted(MODULES):
        if m not in state:
            visit(m)


def test_function_level_imports_are_deferred_with_a_reason():
    unmarked = []
    for module, found in ALL_IMPORTS.items():
        for target, line, inner, source in found:
            if not inner:
                continue
            reason = source.partition("# deferred:")[2]
            if not any(word in reason for word in DEFERRED_REASONS):
                unmarked.append(f"{module}:{line} imports {target}")
    assert not unmarked, "function-level imports without a start-up reason:\n" + "\n".join(
        unmarked)


MAX_FUNCTION_LINES = 80
MAX_CLASS_LINES = 500


def long_definitions(path: Path, label: str | None = None) -> list[str]:
    """Functions over 80 lines and classes over 500 in ``path``. A compiled kernel (numba
    ``njit``) may be longer when a ``# long kernel: <reason>`` comment stands just above it."""
    label = label or path.name
    text = path.read_text()
    lines = text.splitlines()
    found = []
    for node in ast.walk(ast.parse(text)):
        if not isinstance(node, ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            continue
        length = node.end_lineno - node.lineno + 1
        if isinstance(node, ast.ClassDef) and length > MAX_CLASS_LINES:
            found.append(f"{label}:{node.lineno} class {node.name}: {length} lines")
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef) and length > MAX_FUNCTION_LINES:
            first = min([d.lineno for d in node.decorator_list] + [node.lineno])
            compiled = any("jit" in ast.unparse(d) for d in node.decorator_list)
            reason = "# long kernel:" in lines[first - 2] if first >= 2 else False
            if not (compiled and reason):
                found.append(f"{label}:{node.lineno} {node.name}: {length} lines")
    return found


def test_functions_and_classes_a_reader_can_hold():
    found = [f for m, p in MODULES.items() for f in long_definitions(p, m)]
    assert not found, "too long:\n" + "\n".join(found)


def test_the_length_check_catches_a_long_function(tmp_path):
    body = "".join(f"    x{i} = {i}\n" for i in range(85))
    src = tmp_path / "long.py"
    src.write_text(f"def f():\n{body}\n\n# long kernel: a reason\n@njit\ndef g():\n{body}\n")
    assert long_definitions(src) == ["long.py:1 f: 86 lines"]
