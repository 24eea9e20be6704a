"""The import graph follows DESIGN.md's rules (issue 13). Every module's imports are read
with `ast`, including those inside functions (a lazy import is still a dependency).

- `grl.errors` imports nothing of grl but `grl.source`; `grl.reader` nothing but
  `grl.source`, `grl.errors` and itself.
- The compiler and the runtime import nothing of `grl.plans` or `grl.behaviors`, not
  even lazily: actions and plans reach them as state-machine elements
  (`grl/signals/machine.py`), and their forms as registered libraries.
- Nothing in `grl` imports the REPL (its prompt_toolkit application), but the command line
  that starts it, lazily: the session and its meta-commands are `grl.interactive`'s.
- Hosts (`grl.sim`, `grl.bridge`, `grl.observe`, `grl.interactive`, `grl.kernel`,
  `grl.testing`, the REPL, `grl.cli`) use only the public faces: `grl`, `grl.errors`,
  `grl.reader`, `grl.scheme`, `grl.sim`, `grl.bridge`, `grl.observe`, `grl.interactive`
  (the REPL's and the kernel's session), the small top-level modules made for hosts
  (`grl.progress`, `grl.bundled`, `grl.table`), and their own package. The command line is put
  together from each host's command-line module (`grl.X.cli`, `grl.X.options`,
  `grl.kernel.install`, and the back ends' `grl.backends.cli`): those may use one another.
- No import cycles between the packages of grl (lazy imports excepted: they are how a
  lower layer reaches an optional upper one at run time).
- Inside `grl.compiler`, no import circle between modules at module level (its stages are
  a line, docs/architecture.md "The compiler's stages"), and no module imports or reads
  another's private name (`from .x import _y`, `x._y`).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PUBLIC = {
    "grl",
    "grl.errors",
    "grl.reader",
    "grl.scheme",
    "grl.sim",
    "grl.bridge",
    "grl.observe",
    "grl.interactive",
    "grl.progress",
    "grl.bundled",
    "grl.table",
}
COMMAND_LINE = {
    "grl.cli",
    "grl.backends.cli",
    "grl.bridge.cli",
    "grl.observe.options",
    "grl.kernel.install",
    "grl.sim.cli",
    "grl.testing.cli",
}
HOSTS = (
    "grl.sim",
    "grl.bridge",
    "grl.observe",
    "grl.interactive",
    "grl.kernel",
    "grl.testing",
    "grl_repl",
    "grl.cli",
)


def module_name(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[0] == "repl":
        parts[0] = "grl_repl"
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def modules() -> dict[str, Path]:
    found = {}
    for top in ("grl", "repl"):
        for path in sorted((ROOT / top).rglob("*.py")):
            found[module_name(path)] = path
    return found


def imports(name: str, path: Path) -> list[tuple[str, bool]]:
    """(imported module, at module level) for each import of grl or the REPL."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    top_level = {id(n) for n in tree.body}
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            names = [target]
        else:
            continue
        for n in names:
            n = "grl_repl" + n[4:] if n == "repl" or n.startswith("repl.") else n
            if n.split(".")[0] in ("grl", "grl_repl"):
                out.append((n, id(node) in top_level))
    return out


GRAPH = {name: imports(name, path) for name, path in modules().items()}


def within(name: str, package: str) -> bool:
    return name == package or name.startswith(package + ".")


def test_errors_and_the_reader_stand_alone():
    wrong = []
    for name, deps in GRAPH.items():
        for dep, _ in deps:
            if within(name, "grl.errors") and dep not in ("grl.source",):
                wrong.append(f"{name} imports {dep}")
            if within(name, "grl.reader") and not (
                dep in ("grl.source", "grl.errors") or within(dep, "grl.reader")
            ):
                wrong.append(f"{name} imports {dep}")
    assert not wrong, "\n".join(wrong)


def test_the_compiler_and_runtime_know_no_plans_or_behaviors():
    wrong = [
        f"{name} imports {dep}"
        for name, deps in GRAPH.items()
        if within(name, "grl.compiler") or within(name, "grl.runtime")
        for dep, _ in deps
        if within(dep, "grl.plans") or within(dep, "grl.behaviors")
    ]
    assert not wrong, "\n".join(wrong)


def test_nothing_in_grl_imports_the_repl_but_the_command_line_that_starts_it():
    wrong = [
        f"{name} imports {dep}" + (" at module level" if top else "")
        for name, deps in GRAPH.items()
        if within(name, "grl")
        for dep, top in deps
        if within(dep, "grl_repl") and (top or name != "grl.cli")
    ]
    assert not wrong, "\n".join(wrong)


@pytest.mark.parametrize("host", HOSTS)
def test_hosts_use_only_the_public_faces(host):
    wrong = [
        f"{name} imports {dep}"
        for name, deps in GRAPH.items()
        if within(name, host)
        for dep, _ in deps
        if dep not in PUBLIC
        and not within(dep, host)
        and not (within(dep, "grl_repl") and name == "grl.cli")
        and not (name in COMMAND_LINE and dep in COMMAND_LINE)
    ]
    assert not wrong, "\n".join(wrong)


def test_no_import_cycles_between_packages():
    def package(name: str) -> str:
        parts = name.split(".")
        return ".".join(parts[:2]) if parts[0] == "grl" and len(parts) > 1 else parts[0]

    edges: dict[str, set[str]] = {}
    for name, deps in GRAPH.items():
        for dep, top in deps:
            a, b = package(name), package(dep)
            if top and a != b and b != "grl":
                edges.setdefault(a, set()).add(b)
    cycles = []

    def visit(node: str, path: list[str]) -> None:
        for nxt in sorted(edges.get(node, ())):
            if nxt in path:
                cycles.append(" -> ".join(path[path.index(nxt) :] + [nxt]))
            elif len(path) < 12:
                visit(nxt, path + [nxt])

    for start in sorted(edges):
        visit(start, [start])
    assert not cycles, "\n".join(sorted(set(cycles)))


def compiler_imports(path: Path) -> set[str]:
    """The compiler's modules a compiler module imports at module level (`from . import
    x` counts as importing x)."""
    out = set()
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if node.module is None:
                out.update(f"grl.compiler.{a.name}" for a in node.names)
            else:
                out.add(f"grl.compiler.{node.module}")
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
            if isinstance(node, ast.ImportFrom):
                names = [node.module or ""] + [f"{node.module}.{a.name}" for a in node.names]
            out.update(n for n in names if within(n, "grl.compiler") and n in GRAPH)
    return out


def test_no_import_circle_inside_the_compiler():
    edges = {
        name: compiler_imports(path) - {name}
        for name, path in modules().items()
        if within(name, "grl.compiler")
    }
    circles = []

    def visit(node: str, path: list[str]) -> None:
        for nxt in sorted(edges.get(node, ())):
            if nxt in path:
                circles.append(" -> ".join(path[path.index(nxt) :] + [nxt]))
            else:
                visit(nxt, path + [nxt])

    for start in sorted(edges):
        visit(start, [start])
    assert not circles, "\n".join(sorted(set(circles)))


def private_names(path: Path) -> list[str]:
    """The private names a module takes from the compiler's other modules: imported by
    name, or read as an attribute of an imported module."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    modules: set[str] = set()
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            for a in node.names:
                if node.module is None:
                    modules.add(a.asname or a.name)
                elif a.name.startswith("_"):
                    out.append(f"from .{node.module} import {a.name}")
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
            if node.value.id in modules and node.attr.startswith("_"):
                out.append(f"{node.value.id}.{node.attr}")
    return out


def test_no_private_name_crosses_a_compiler_module():
    wrong = [
        f"{name}: {x}"
        for name, path in modules().items()
        if within(name, "grl.compiler")
        for x in private_names(path)
    ]
    assert not wrong, "\n".join(wrong)
