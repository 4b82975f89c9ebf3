"""The issues dock: what the consistency review finds in the open image, click to select it.

Issues of the file itself (relations another tool stripped, repeated relations) come first and
may carry a fix: the Fix button (or a double click) asks for it, as one undo step.
"""

from __future__ import annotations

from PyQt5.QtCore import Qt, pyqtSignal
from PyQt5.QtWidgets import QLabel, QListWidget, QListWidgetItem, QPushButton, QVBoxLayout, QWidget

from ...review import Issue


def kind_words(kind: str) -> str:
    """An issue's kind as the dock says it: "Inverse conflict", not "inverse_conflict" (the
    code ``check --json`` prints; a newcomer read it as an error of the program)."""
    words = kind.replace("_", " ").strip()
    return words[:1].upper() + words[1:]


class IssuesPanel(QWidget):
    issue_selected = pyqtSignal(list, list)  # relation ids, box ids
    fix_requested = pyqtSignal(str)  # the kind of a file issue whose fix was asked for

    def __init__(self) -> None:
        super().__init__()
        self.list = QListWidget()
        self.list.setWordWrap(True)
        self.summary = QLabel("No issues")
        self.fix_button = QPushButton("Fix")
        self.fix_button.setObjectName("fix_issue")
        self.fix_button.setToolTip("Fix the selected issue of the file (one undo step)")
        self.fix_button.hide()
        self.fix_button.clicked.connect(self._fix_clicked)
        layout = QVBoxLayout(self)
        layout.addWidget(self.summary)
        layout.addWidget(self.list, 1)
        layout.addWidget(self.fix_button)
        self.issues: list[Issue] = []
        self.review_issues: list[Issue] = []
        self.file_issues: list[Issue] = []  # of the file, each with a fix (see fix_requested)
        self.list.currentRowChanged.connect(self._selected)
        self.list.itemDoubleClicked.connect(lambda _item: self._fix_clicked())

    def set_file_issues(self, issues: list[Issue], fix_text: str = "") -> None:
        """Issues of the file itself, shown first; ``fix_text`` names what Fix does ("": none
        of them has a fix)."""
        self.file_issues = list(issues)
        self.set_issues(self.review_issues)
        self.fix_button.setText(fix_text)
        self.fix_button.setVisible(bool(self.file_issues) and bool(fix_text))

    def _fix_clicked(self) -> None:
        row = self.list.currentRow()
        if not 0 <= row < len(self.file_issues):
            row = 0 if self.file_issues else -1
        if row >= 0:
            self.fix_requested.emit(self.file_issues[row].kind)

    def set_issues(self, issues: list[Issue]) -> None:
        self.review_issues = list(issues)
        issues = self.file_issues + self.review_issues
        self.issues = list(issues)
        self.list.blockSignals(True)
        self.list.clear()
        for issue in self.issues:
            item = QListWidgetItem(f"⚠ {kind_words(issue.kind)}: {issue.message}")
            item.setData(Qt.ItemDataRole.UserRole, issue.kind)
            item.setToolTip(f"{issue.message}\n(kind '{issue.kind}', as check --json names it)")
            self.list.addItem(item)
        self.list.blockSignals(False)
        n = len(self.issues)
        self.summary.setText("No issues" if not n else
                             f"{n} issue{'s' if n > 1 else ''} (N: next image with issues)")

    def _selected(self, row: int) -> None:
        if 0 <= row < len(self.issues):
            issue = self.issues[row]
            self.issue_selected.emit(issue.relation_ids, issue.box_ids)
