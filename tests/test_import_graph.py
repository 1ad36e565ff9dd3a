"""The package's import graph: no circles, and the lower layers load no laws."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "diffdrive"


def _module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports_at_import_time(path: Path) -> set[str]:
    """Modules of the package imported at module level (not inside functions)."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    tree = ast.parse(path.read_text())
    out: set[str] = set()

    def visit(nodes):
        for node in nodes:
            if isinstance(node, ast.Import):
                out.update(a.name for a in node.names if a.name.startswith("diffdrive"))
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")
                    base = base[: len(base) - (node.level - 1)]
                    mod = ".".join(base + ([node.module] if node.module else []))
                else:
                    mod = node.module or ""
                if not mod.startswith("diffdrive"):
                    continue
                out.add(mod)
                for a in node.names:  # "from . import x" imports the submodule x
                    if (PACKAGE.parent / (mod.replace(".", "/") + "/" + a.name + ".py")).exists():
                        out.add(f"{mod}.{a.name}")
            elif isinstance(node, ast.If | ast.Try):
                # TYPE_CHECKING blocks do not run
                if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
                    continue
                visit(node.body)
                visit(getattr(node, "orelse", []))
                for h in getattr(node, "handlers", []):
                    visit(h.body)

    visit(tree.body)
    out.discard(name)
    return out


def _graph() -> dict[str, set[str]]:
    graph = {}
    for path in PACKAGE.rglob("*.py"):
        graph[_module_name(path)] = _imports_at_import_time(path)
    # importing a.b.c runs a/__init__ and a/b/__init__ first
    for name in list(graph):
        parents = name.split(".")
        for i in range(1, len(parents)):
            parent = ".".join(parents[:i])
            if parent in graph and parent != name:
                graph[name] = graph[name] | {parent}
    return {k: {m for m in v if m in graph} for k, v in graph.items()}


def test_graph_is_read():
    g = _graph()
    assert "diffdrive.params" in g["diffdrive.law"]
    assert "diffdrive.law" in g["diffdrive.registry"]


def test_no_import_circle():
    g = _graph()
    state: dict[str, int] = {}
    stack: list[str] = []

    def dfs(node):
        state[node] = 1
        stack.append(node)
        for nxt in sorted(g[node]):
            if nxt.startswith(node + ".") or node.startswith(nxt + "."):
                continue  # a package and its own submodules
            if state.get(nxt) == 1:
                cycle = [*stack[stack.index(nxt) :], nxt]
                pytest.fail("import circle: " + " -> ".join(cycle))
            if nxt not in state:
                dfs(nxt)
        stack.pop()
        state[node] = 2

    for node in sorted(g):
        if node not in state:
            dfs(node)


@pytest.mark.parametrize("module", ["diffdrive.sensors", "diffdrive.world", "diffdrive.kinematics"])
def test_lower_layers_load_no_law(module):
    code = (
        f"import sys, {module}; "
        "bad = [m for m in sys.modules if m.startswith(('diffdrive.controllers', "
        "'diffdrive.behaviours', 'diffdrive.embedded', 'diffdrive.registry'))]; "
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
