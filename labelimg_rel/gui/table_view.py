"""A QTableView whose parts are typed as always there.

Qt creates a table's headers, scroll bars and viewport with the table, and its selection model
with its model, yet PyQt5's signatures allow None for each; these accessors check that once,
so callers (and mypy) need not at every use.
"""

from __future__ import annotations

from PyQt5.QtCore import QItemSelectionModel
from PyQt5.QtWidgets import QHeaderView, QScrollBar, QTableView, QWidget


class TableView(QTableView):
    def horizontalHeader(self) -> QHeaderView:  # noqa: N802 - Qt's name
        header = super().horizontalHeader()
        assert header is not None
        return header

    def verticalHeader(self) -> QHeaderView:  # noqa: N802
        header = super().verticalHeader()
        assert header is not None
        return header

    def horizontalScrollBar(self) -> QScrollBar:  # noqa: N802
        bar = super().horizontalScrollBar()
        assert bar is not None
        return bar

    def verticalScrollBar(self) -> QScrollBar:  # noqa: N802
        bar = super().verticalScrollBar()
        assert bar is not None
        return bar

    def viewport(self) -> QWidget:
        port = super().viewport()
        assert port is not None
        return port

    def selectionModel(self) -> QItemSelectionModel:  # noqa: N802
        """The selection model (call after setModel)."""
        model = super().selectionModel()
        assert model is not None
        return model
