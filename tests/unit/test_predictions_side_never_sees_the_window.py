"""The predictions side of the window (dock, ranking, Statistics view, Files list, predicted
canvas items) and its Qt-free models are components: none imports main_window, not even for
type hints, and none rewires an action (N's meaning stands in the actions table alone)."""

from __future__ import annotations

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[2] / "labelimg_rel"
MODULES = ["gui/panels/predictions_dock.py", "gui/panels/predictions_ranking.py",
           "gui/panels/stats_dialog.py", "gui/panels/files_panel.py",
           "gui/canvas/predicted_items.py", "predictions.py", "predictions_rank.py",
           "predictions_labels.py", "prediction_review.py", "sgg_eval.py", "cli/eval.py",
           "formats/predictions_files.py"]


def imported(path: Path) -> set[str]:
    """Every module named by an import anywhere in the file (TYPE_CHECKING blocks too)."""
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            out.add("." * node.level + (node.module or ""))
            out.update(f"{node.module or ''}.{a.name}" for a in node.names)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return out


def test_no_predictions_module_imports_the_window():
    for rel in MODULES:
        names = imported(PKG / rel)
        assert not [n for n in names if "main_window" in n or n.endswith("MainWindow")], rel


def test_no_predictions_module_rewires_an_action():
    for rel in MODULES:
        text = (PKG / rel).read_text(encoding="utf-8")
        assert ".disconnect()" not in text and "acts." not in text, rel
