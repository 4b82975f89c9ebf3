"""Picking within a ROS bag, in the window's own words: which pose topic follows the robot, and
for tf transforms which frame to follow and in which frame to give its position, with the tree
of frames shown. (The command line says the same with --topic, --frame and --relative-to; the
window never asks the user to type those.)"""

from __future__ import annotations

import os

from PyQt5.QtCore import Qt
from PyQt5.QtGui import QFont
from PyQt5.QtWidgets import (
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QFormLayout,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from ...errors import AnnotationFileError, ChoiceNeeded

TOPIC_TITLE, FRAME_TITLE = "Choose the pose topic", "Choose the frame to follow"


def _topic_lines(path: str) -> dict[str, str]:
    """topic -> "PoseStamped, 300 messages" (empty where the bag's listing cannot be read)."""
    from ...formats.rosbag import list_topics

    try:
        return {i.topic: f"{i.msgtype.rsplit('/', 1)[-1]}, {i.count} messages"
                for i in list_topics(path)}
    except AnnotationFileError:
        return {}


class BagPickDialog(QDialog):
    """One choice the bag needs: a topic (a list), or a tf frame (the tree) with the
    reference frame its position is given in (the tree's root unless another is picked)."""

    def __init__(self, parent: QWidget | None, path: str, need: ChoiceNeeded) -> None:
        super().__init__(parent)
        self.option = need.option
        name = os.path.basename(os.path.normpath(path))
        layout = QVBoxLayout(self)
        self.topics: QListWidget | None = None
        self.tree: QTreeWidget | None = None
        self.reference: QComboBox | None = None
        if need.option == "topic":
            self.setWindowTitle(TOPIC_TITLE)
            intro = (f"{name} has several topics that carry a position. Which one follows the "
                     "robot's end effector?")
            self.topics = QListWidget()
            lines = _topic_lines(path)
            for topic in need.choices:
                item = QListWidgetItem(f"{topic}   ({lines[topic]})" if topic in lines else topic)
                item.setData(Qt.ItemDataRole.UserRole, topic)
                self.topics.addItem(item)
            self.topics.setCurrentRow(0)
            self.topics.itemDoubleClicked.connect(lambda _item: self.accept())
            layout.addWidget(_wrapped(intro))
            layout.addWidget(self.topics)
        else:
            self.setWindowTitle(FRAME_TITLE)
            intro = (f"The transforms in {name} move several frames. Pick the frame that moves "
                     "with the end effector (bold: frames the transforms move), and the frame "
                     "its position is given in.")
            layout.addWidget(_wrapped(intro))
            self.tree = self._frame_tree(need)
            form = QFormLayout()
            self.reference = QComboBox()
            roots = sorted({p for p in need.tree.values() if p not in need.tree})
            self.reference.addItem(f"the tree's root ({', '.join(roots) or '?'})", None)
            for frame in sorted(set(need.tree) | set(need.tree.values())):
                self.reference.addItem(frame, frame)
            form.addRow("Position given in", self.reference)
            layout.addWidget(self.tree)
            layout.addLayout(form)
        buttons = QDialogButtonBox(QDialogButtonBox.Ok | QDialogButtonBox.Cancel)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        layout.addWidget(buttons)
        self.resize(460, 360)
        first: QWidget | None = self.topics if self.topics is not None else self.tree
        assert first is not None  # one of the two was built above
        first.setFocus()

    def _frame_tree(self, need: ChoiceNeeded) -> QTreeWidget:
        tree = QTreeWidget()
        tree.setHeaderLabels(["Frame"])
        items: dict[str, QTreeWidgetItem] = {}
        movable = set(need.choices)
        bold = QFont(tree.font())
        bold.setBold(True)

        def item_of(frame: str) -> QTreeWidgetItem:
            if frame not in items:
                parent = need.tree.get(frame)
                item = QTreeWidgetItem([frame])
                item.setData(0, Qt.ItemDataRole.UserRole, frame)
                if frame in movable:
                    item.setFont(0, bold)
                else:  # only frames the transforms move can be followed
                    item.setFlags(Qt.ItemFlag.ItemIsEnabled)
                items[frame] = item  # before the parent: a loop stops here
                if parent is not None and parent != frame:
                    item_of(parent).addChild(item)
                else:
                    tree.addTopLevelItem(item)
            return items[frame]

        for frame in sorted(set(need.tree) | set(need.tree.values()) | movable):
            item_of(frame)
        tree.expandAll()
        if need.choices:
            tree.setCurrentItem(items[need.choices[0]])
        return tree

    def picked(self) -> dict[str, str]:
        """{"topic": …} or {"frame": …[, "reference": …]}; empty when nothing is chosen."""
        if self.topics is not None:
            item = self.topics.currentItem()
            return {"topic": item.data(Qt.ItemDataRole.UserRole)} if item is not None else {}
        assert self.tree is not None and self.reference is not None
        node = self.tree.currentItem()
        if node is None or not node.flags() & Qt.ItemFlag.ItemIsSelectable:
            return {}
        out = {"frame": node.data(0, Qt.ItemDataRole.UserRole)}
        if self.reference.currentData() is not None:
            out["reference"] = self.reference.currentData()
        return out


def _wrapped(text: str) -> QLabel:
    label = QLabel(text)
    label.setWordWrap(True)
    return label


def ask_bag_pick(parent: QWidget | None, path: str, need: ChoiceNeeded) -> dict[str, str] | None:
    """The user's pick for ``need`` (None: cancelled or nothing picked)."""
    dialog = BagPickDialog(parent, path, need)
    accepted = dialog.exec_() == QDialog.Accepted
    picked = dialog.picked() if accepted else {}
    dialog.deleteLater()
    return picked or None
