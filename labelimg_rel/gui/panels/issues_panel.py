"""The issues dock: what the consistency review finds in the open image, click to select it."""

from __future__ import annotations

from PyQt5.QtCore import Qt, pyqtSignal
from PyQt5.QtWidgets import QLabel, QListWidget, QListWidgetItem, QVBoxLayout, QWidget

from ...review import Issue


class IssuesPanel(QWidget):
    issue_selected = pyqtSignal(list, list)  # relation ids, box ids

    def __init__(self) -> None:
        super().__init__()
        self.list = QListWidget()
        self.list.setWordWrap(True)
        self.summary = QLabel("No issues")
        layout = QVBoxLayout(self)
        layout.addWidget(self.summary)
        layout.addWidget(self.list, 1)
        self.issues: list[Issue] = []
        self.list.currentRowChanged.connect(self._selected)

    def set_issues(self, issues: list[Issue]) -> None:
        self.issues = list(issues)
        self.list.blockSignals(True)
        self.list.clear()
        for issue in self.issues:
            item = QListWidgetItem(f"⚠ {issue.kind}: {issue.message}")
            item.setData(Qt.UserRole, issue.kind)
            self.list.addItem(item)
        self.list.blockSignals(False)
        n = len(self.issues)
        self.summary.setText("No issues" if not n else
                             f"{n} issue{'s' if n > 1 else ''} (N: next image with issues)")

    def _selected(self, row: int) -> None:
        if 0 <= row < len(self.issues):
            issue = self.issues[row]
            self.issue_selected.emit(issue.relation_ids, issue.box_ids)
