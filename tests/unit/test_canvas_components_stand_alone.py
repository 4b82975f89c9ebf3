"""The canvas-side components (carry-forward, camera overlay, calibration, matrix dock, canvas
flow) and the key table receive what they need through their constructors: none imports the
main window, not even for type hints, and the models they share import no Qt."""

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[2] / "labelimg_rel"
COMPONENTS = ["gui/canvas/carry.py", "gui/canvas/carry_preview.py",
              "gui/canvas/camera_overlay.py", "gui/panels/calibration.py",
              "gui/panels/matrix_dock.py", "gui/canvas/canvas_flow.py", "gui/actions.py",
              "gui/reporting.py"]
MODELS = ["carried_boxes.py", "camera_session.py", "calibration_clicks.py"]


def imported(path: Path, source: str | None = None) -> set[str]:
    """Every module and name imported anywhere in ``path`` (TYPE_CHECKING blocks included),
    relative imports made absolute; ``source`` stands in for the file's text."""
    package = ["labelimg_rel", *path.relative_to(PKG).parent.parts]
    out: set[str] = set()
    text = source if source is not None else path.read_text(encoding="utf-8")
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.ImportFrom):
            base = package[:len(package) - (node.level - 1)] if node.level else []
            mod = ".".join(base + (node.module.split(".") if node.module else []))
            out.add(mod)
            out.update(f"{mod}.{alias.name}" for alias in node.names)
        elif isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
    return out


def test_no_canvas_component_imports_the_main_window():
    for name in COMPONENTS:
        found = {m for m in imported(PKG / name)
                 if m.startswith("labelimg_rel.gui.main_window") or m.endswith(".MainWindow")}
        assert not found, f"{name} imports {sorted(found)}"


def test_the_shared_models_import_no_qt():
    for name in MODELS:
        qt = {m for m in imported(PKG / name) if m.startswith("PyQt")}
        assert not qt, f"{name} imports {sorted(qt)}"


def test_the_check_sees_imports_under_type_checking():
    """The checker itself: an import hidden under TYPE_CHECKING is found."""
    hidden = ("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
              "    from ..main_window import MainWindow\n")
    assert "labelimg_rel.gui.main_window.MainWindow" in imported(
        PKG / "gui" / "canvas" / "carry.py", hidden)
