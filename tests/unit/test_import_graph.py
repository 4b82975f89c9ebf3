"""The package's import graph has no cycle (imports under TYPE_CHECKING are for type hints
only and do not count), and nothing outside gui/ imports Qt: the core stays Qt-free."""

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[2] / "labelimg_rel"


def module_name(path: Path) -> str:
    parts = path.relative_to(PKG.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def runtime_imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    here = module_name(path).split(".")
    package = here if path.name == "__init__.py" else here[:-1]
    out: set[str] = set()

    def visit(node: ast.AST) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and "TYPE_CHECKING" in ast.unparse(child.test):
                continue
            if isinstance(child, ast.ImportFrom):
                base = package[:len(package) - (child.level - 1)] if child.level else []
                mod = ".".join(base + (child.module.split(".") if child.module else []))
                out.add(mod)
                for alias in child.names:
                    out.add(f"{mod}.{alias.name}")
            elif isinstance(child, ast.Import):
                out.update(alias.name for alias in child.names)
            visit(child)

    visit(tree)
    return out


def graph() -> dict[str, set[str]]:
    files = {module_name(p): p for p in PKG.rglob("*.py")}
    return {name: {m for m in runtime_imports(path) if m in files and m != name}
            for name, path in files.items()}


def test_no_import_cycle():
    g = graph()
    state: dict[str, int] = {}
    cycle: list[str] = []

    def dfs(node: str, stack: list[str]) -> bool:
        state[node] = 1
        for nxt in sorted(g[node]):
            if nxt.startswith(node + "."):
                continue  # a package importing its own submodule is no cycle
            if state.get(nxt) == 1:
                cycle.extend(stack[stack.index(nxt):] + [nxt])
                return True
            if state.get(nxt) is None and dfs(nxt, stack + [nxt]):
                return True
        state[node] = 2
        return False

    for start in sorted(g):
        if state.get(start) is None and dfs(start, [start]):
            break
    assert not cycle, " -> ".join(cycle)


def test_the_core_imports_no_qt():
    for path in PKG.rglob("*.py"):
        if "gui" in path.relative_to(PKG).parts:
            continue
        qt = {m for m in runtime_imports(path) if m.startswith("PyQt5")}
        assert not qt, f"{path.relative_to(PKG)} imports {sorted(qt)}"
