"""File → Save in YOLO Format: a folder saved as LabelImg's YOLO files (``<stem>.txt`` +
``classes.txt``), for teams that train a detector on them.

YOLO holds boxes and labels only. A save never drops the rest silently: the core keeps the
image's whole annotation in the folder's history as ``<stem>.xml`` (``yolo_folder.save_yolo``),
the status bar names what was kept there on every such save, and the first time in a folder a
box that does not take the keys from the canvas explains where it is and how to get it back.
When such a frame opens again later (a new session: within one, the image's undo stack still
holds its relations), the status bar says which kept version has them.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from PyQt5.QtCore import QObject, Qt
from PyQt5.QtWidgets import QAction, QMessageBox

from ..history import versions
from ..yolo_folder import kept_as

if TYPE_CHECKING:
    from .main_window import MainWindow

YOLO = "yolo"


class YoloFormat(QObject):
    """The menu toggle (beside the reference-format one) and the once-per-folder note."""

    def __init__(self, w: MainWindow) -> None:
        super().__init__(w)
        self.w = w
        self.told: set[str] = set()  # image folders whose YOLO losses were explained
        self.box: QMessageBox | None = None
        self.action = QAction("Save in &YOLO Format (boxes only)", w)
        self.action.setCheckable(True)
        self.action.setObjectName("yolo_format")
        self.action.setToolTip("Save this image folder as LabelImg's YOLO <stem>.txt + "
                               "classes.txt (remembered per folder); relations and flags are "
                               "kept in the folder's history only. Off: VOC")
        self.action.toggled.connect(self._toggled)
        w.doc.reset.connect(self._opened)
        menu = w.acts.menu("file")
        entries = menu.actions()
        after = entries.index(w.acts.reference_format) + 1
        menu.insertAction(entries[after] if after < len(entries) else None, self.action)
        self.sync()

    def _toggled(self, on: bool) -> None:
        self.w.session.set_save_format(YOLO if on else "voc")

    def sync(self) -> None:
        """The toggle shows the open folder's format (called whenever the session shows)."""
        dataset = self.w.dataset
        self.action.blockSignals(True)
        self.action.setChecked(dataset is not None and dataset.save_format == YOLO)
        self.action.setEnabled(dataset is not None)
        self.action.blockSignals(False)

    def _opened(self) -> None:
        """A YOLO frame opened without relations whose history holds some: say where."""
        doc, dataset = self.w.doc, self.w.dataset
        path = doc.source_path
        if dataset is None or dataset.save_format != YOLO or doc.ann is None \
                or doc.ann.relations or not path or not path.lower().endswith(".txt"):
            return
        xml = kept_as(path)
        kept = versions(xml)
        bar = self.w.statusBar()
        if kept and kept[0].relations and bar is not None:
            bar.showMessage(
                f"{os.path.basename(path)}: {kept[0].relations} relation(s) of this image are "
                f"kept in the history as {os.path.basename(xml)} (`labelimg-rel history {xml} "
                f"--restore {kept[0].index}` writes them back as VOC)", 15000)

    def explain(self, path: str, losses: list[str]) -> None:
        """After a YOLO save that kept something in the history: the Files list shows what the
        file holds; once per image folder, say what was kept, where, and how to have it back
        (the status bar says it on every save)."""
        dataset, name = self.w.dataset, self.w.current
        if dataset is None or dataset.save_format != YOLO or name is None:
            return
        # The Files list counts what the .txt holds, not the document's relations.
        self.w.files_panel.model.set_info(name, dataset.info(name, self.w.labels))
        folder = os.path.abspath(dataset.image_dir)
        if folder in self.told:
            return
        self.told.add(folder)
        if self.box is not None:
            self.box.close()
        box = self.box = QMessageBox(
            QMessageBox.Information, "Saved as YOLO: boxes only",
            f"{os.path.basename(path)} holds the boxes and labels; YOLO has no place for:",
            QMessageBox.Ok, self.w)
        held = [loss for loss in losses if not loss.startswith("kept in")]
        box.setInformativeText(
            "\n".join(f"• {loss}" for loss in held)
            + f"\n\nThey are kept in this folder's history as {os.path.basename(kept_as(path))}"
            f": `labelimg-rel history {kept_as(path)}` lists the versions and `--restore N` "
            "writes one back. This is said once per folder; the status bar names them on "
            "every save.\n\nSave this folder as VOC (File menu) to keep everything in the files.")
        box.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        # The next D press stays on the canvas.
        box.setAttribute(Qt.WidgetAttribute.WA_ShowWithoutActivating)
        box.setWindowModality(Qt.WindowModality.NonModal)
        box.finished.connect(lambda _r: setattr(self, "box", None))
        box.show()


def install_yolo_format(w: MainWindow) -> YoloFormat:
    return YoloFormat(w)
