"""The house's layout: the backend is grouped by stage, and imports point down only.

Layers, top to bottom (a module may import its own layer and those below it, never above):

    api, cli                      the FastAPI app and the command line
    services, store, viewer,      running work within limits, saved models, the 3D view,
    accounts                      users, sessions, share links, classes
    analyses                      power view, parameter studies, classroom checks
    solving                       integrators and simulate()
    pipeline                      flatten -> graph -> causality -> equations -> compiler
    elements                      the element library and the module types
    model                         the model document, its schema and migrations
    core, settings                diagnostics, expressions, settings

Within a layer imports may cross packages, but no two modules may import each other, directly
or round a longer circle. The walk reads every import statement, including those inside
functions: a deferred import is still a dependency.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from bondstudio.settings import REPO_ROOT

PACKAGE = REPO_ROOT / "backend" / "bondstudio"

LAYERS: dict[str, int] = {
    "core": 0,
    "settings": 0,
    "model": 1,
    "elements": 2,
    "pipeline": 3,
    "solving": 4,
    "analyses": 5,
    "services": 6,
    "accounts": 6,
    "store": 6,
    "viewer": 6,
    "api": 7,
    "cli": 7,
}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def imports_of(name: str) -> set[str]:
    """The bondstudio modules that module ``name`` imports (``from x import y``: x.y if a module)."""
    tree = ast.parse(MODULES[name].read_text(), filename=str(MODULES[name]))
    package = name if MODULES[name].name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            for a in node.names:
                found.add(f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base)
    return {m for m in found if m in MODULES and m != name}


GRAPH = {name: imports_of(name) for name in MODULES}


def layer_of(name: str) -> tuple[str, int | None]:
    parts = name.split(".")
    top = parts[1] if len(parts) > 1 else ""
    return top, LAYERS.get(top)


def test_every_package_has_a_layer():
    unplaced = sorted(n for n in MODULES if n != "bondstudio" and layer_of(n)[1] is None)
    assert not unplaced, f"modules outside every layer (add a package to LAYERS or move them): {unplaced}"


def test_the_root_holds_only_the_public_api_and_settings():
    loose = sorted(p.name for p in PACKAGE.glob("*.py") if p.name not in {"__init__.py", "settings.py"})
    assert not loose, f"modules at the package root (group them by stage): {loose}"


@pytest.mark.parametrize("name", sorted(n for n in MODULES if n != "bondstudio"))
def test_imports_point_down(name):
    top, level = layer_of(name)
    upward = []
    for target in sorted(GRAPH[name]):
        if target == "bondstudio":
            upward.append(target)
            continue
        other, other_level = layer_of(target)
        if other_level is not None and level is not None and other_level > level:
            upward.append(f"{target} ({other}, layer {other_level})")
    assert not upward, f"{name} ({top}, layer {level}) imports upwards: {upward}"


def test_no_import_circles():
    state: dict[str, int] = {}
    stack: list[str] = []
    circles: list[list[str]] = []

    def visit(n: str) -> None:
        state[n] = 1
        stack.append(n)
        for m in sorted(GRAPH[n]):
            if m == "bondstudio" or (m.startswith(n + ".") and MODULES[n].name == "__init__.py"):
                continue  # a package's __init__ re-exporting its own modules is no circle
            if state.get(m) == 1:
                circles.append(stack[stack.index(m) :] + [m])
            elif m not in state:
                visit(m)
        stack.pop()
        state[n] = 2

    for n in sorted(GRAPH):
        if n not in state:
            visit(n)
    assert not circles, "import circles:\n" + "\n".join(" -> ".join(c) for c in circles)


def test_services_use_no_fastapi():
    users = sorted(
        n
        for n in MODULES
        if n.startswith("bondstudio.services")
        and any(
            isinstance(node, (ast.Import, ast.ImportFrom))
            and any(w in ast.unparse(node) for w in ("fastapi", "starlette"))
            for node in ast.walk(ast.parse(MODULES[n].read_text()))
        )
    )
    assert not users, f"services must not depend on FastAPI: {users}"
