"""The package's import graph has no cycle, imports under TYPE_CHECKING included (a type-hint
import is still a dependency a reader must follow); no gui component imports the main window
(it receives what it needs); and nothing outside gui/ imports Qt: the core stays Qt-free."""

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[2] / "labelimg_rel"


def module_name(path: Path) -> str:
    parts = path.relative_to(PKG.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(path: Path, type_hints: bool = True) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    here = module_name(path).split(".")
    package = here if path.name == "__init__.py" else here[:-1]
    out: set[str] = set()

    def visit(node: ast.AST) -> None:
        for child in ast.iter_child_nodes(node):
            if (not type_hints and isinstance(child, ast.If)
                    and "TYPE_CHECKING" in ast.unparse(child.test)):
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
    return {name: {m for m in imports(path) if m in files and m != name}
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
        qt = {m for m in imports(path, type_hints=False) if m.startswith("PyQt5")}
        assert not qt, f"{path.relative_to(PKG)} imports {sorted(qt)}"


# The entry point builds the window; every other gui module is a part the window places.
BUILDS_THE_WINDOW = {"labelimg_rel.gui.app"}


def test_no_gui_module_imports_the_main_window():
    g = graph()
    reaching = sorted(name for name, deps in g.items()
                      if "labelimg_rel.gui.main_window" in deps and name not in BUILDS_THE_WINDOW)
    assert not reaching, f"these import MainWindow instead of receiving what they need: {reaching}"
