"""No import cycle among the modules of python/sds: parsed with ``ast``, the imports that run when a
module is loaded (its top level, including inside top-level ``if``/``try``) form a graph without
cycles. Imports inside functions run later, once every module is loaded, and are left out. The
Rust core's layers are checked by crates/sds/tests/layers.rs.
"""

from __future__ import annotations

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "python" / "sds"


def _modules() -> dict[str, Path]:
    return {p.stem: p for p in sorted(PKG.glob("*.py"))}


def _extensions() -> set[str]:
    """The compiled modules of the package (``_core``), known by their stubs: leaves of the graph."""
    return {p.stem for p in PKG.glob("*.pyi")}


def _load_time_imports(tree: ast.Module, names: set[str]) -> set[str]:
    """The modules of the package (by file stem, ``__init__`` for the package itself) that the
    module's top level imports."""
    out: set[str] = set()

    def visit(stmts):
        for node in stmts:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                continue
            if isinstance(node, ast.ClassDef):
                visit(node.body)  # a class body runs at load time
                continue
            if isinstance(node, ast.Import):
                for alias in node.names:
                    parts = alias.name.split(".")
                    if parts[0] == "sds":
                        out.add(parts[1] if len(parts) > 1 and parts[1] in names else "__init__")
            elif isinstance(node, ast.ImportFrom):
                absolute = node.level == 0 and (node.module or "").split(".")[0] == "sds"
                if node.level == 1 or absolute:
                    mod = (node.module or "").split(".")
                    mod = mod[1:] if absolute else mod
                    if mod and mod[0]:
                        out.add(mod[0] if mod[0] in names else "__init__")
                    else:  # from . import x, y: submodules, or names of the package
                        for alias in node.names:
                            out.add(alias.name if alias.name in names else "__init__")
            for field in ("body", "orelse", "finalbody", "handlers"):
                inner = getattr(node, field, None)
                if isinstance(inner, list):
                    visit([n for n in inner if isinstance(n, ast.AST)])
            if isinstance(node, ast.ExceptHandler):
                visit(node.body)

    visit(tree.body)
    return out


def _graph() -> dict[str, set[str]]:
    mods = _modules()
    names = set(mods) | _extensions()
    return {
        name: _load_time_imports(ast.parse(path.read_text(encoding="utf-8")), names) - {name}
        for name, path in mods.items()
    }


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Every cycle found by a depth-first search (each as the path that closes it)."""
    found, state = [], {}

    def dfs(node, path):
        state[node] = "open"
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                found.append(path[path.index(nxt):] + [nxt])
            elif nxt not in state:
                dfs(nxt, path + [nxt])
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            dfs(node, [node])
    return found


def test_the_parser_sees_load_time_imports_only():
    src = (
        "from . import _core, cli\nimport sds.raster\nfrom .analysis import x\n"
        "from sds import __version__\ntry:\n    from . import figures\nexcept ImportError:\n    pass\n"
        "def f():\n    from . import report\nclass C:\n    from . import vector\n"
    )
    names = {"_core", "cli", "raster", "analysis", "figures", "report", "vector"}
    got = _load_time_imports(ast.parse(src), names)
    assert got == {"_core", "cli", "raster", "analysis", "__init__", "figures", "vector"}
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c", "a"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycle_among_the_package_modules():
    graph = _graph()
    assert {"cli", "_cli_common", "cli_analysis", "cli_paper", "cli_reproject"} <= set(graph)
    assert _cycles(graph) == [], "import cycles: " + "; ".join(" -> ".join(c) for c in _cycles(graph))


def test_the_sub_commands_import_the_shared_helpers_not_cli():
    graph = _graph()
    for name in ("cli_analysis", "cli_paper", "cli_reproject"):
        assert "_cli_common" in graph[name] and "cli" not in graph[name], (name, graph[name])
