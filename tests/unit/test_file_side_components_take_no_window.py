"""The file-side components of the window (save flow, session, export, versions, repairs,
disk follow, shared folder, dialogs, layout) receive what they need through their constructors:
none imports the main window module, not even for type hints under TYPE_CHECKING, none takes
the window as a parameter and none keeps a ``self.w``/``self.window`` handle to reach into.
app.py is not listed: it is what builds the window."""

import ast
from pathlib import Path

import pytest

GUI = Path(__file__).resolve().parents[2] / "labelimg_rel" / "gui"
COMPONENTS = ["save_flow", "session", "export_dialog", "versions", "file_repairs",
              "disk_follow", "shared_folder", "dialogs", "window_layout", "services",
              "model_bindings", "image_opening", "selection_views"]


def imported_modules(path: Path) -> set[str]:
    """Every module an import statement names, TYPE_CHECKING blocks included (relative
    imports resolved within labelimg_rel.gui)."""
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            base = ["labelimg_rel", "gui"][:max(0, 3 - node.level)] if node.level else []
            mod = ".".join(base + (node.module.split(".") if node.module else []))
            out.add(mod)
            out.update(f"{mod}.{alias.name}" for alias in node.names)
        elif isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
    return out


def test_the_checker_sees_an_import_of_the_window_under_type_checking(tmp_path):
    sample = tmp_path / "sample.py"
    sample.write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                      "    from .main_window import MainWindow\n", encoding="utf-8")
    assert "labelimg_rel.gui.main_window" in imported_modules(sample)


@pytest.mark.parametrize("name", COMPONENTS)
def test_no_file_side_component_imports_the_main_window(name):
    modules = imported_modules(GUI / f"{name}.py")
    assert not {m for m in modules if "main_window" in m}, name


@pytest.mark.parametrize("name", COMPONENTS)
def test_no_file_side_component_keeps_a_window_handle(name):
    tree = ast.parse((GUI / f"{name}.py").read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.arg) and node.annotation is not None:
            assert "MainWindow" not in ast.unparse(node.annotation).replace("QMainWindow", ""), \
                f"{name}: parameter {node.arg}"
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
            assert not (node.value.id == "self" and node.attr in ("w", "window")), name
