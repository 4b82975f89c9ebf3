"""File → Save in YOLO Format: a folder saved as LabelImg's YOLO files (``<stem>.txt`` +
``classes.txt``), for teams that train a detector on them.

YOLO holds boxes and labels only. A save never drops the rest silently: the core keeps the
image's whole annotation in the folder's history as ``<stem>.xml`` (``yolo_folder.save_yolo``),
the status bar names what was kept there on every such save, and the first time in a folder a
box that does not take the keys from the canvas explains where it is and how to get it back.
Right after such a save the canvas shows what the ``.txt`` holds (an undo step at the saved
state: Ctrl+Z brings the relations back on screen), as it does when the frame opens again
later; the status bar then says which kept version has them, and Edit → Restore
Relations Kept by a YOLO Save puts them back onto the boxes still there (label + IoU, as for
relations another tool stripped) as one undo step: in a folder switched back to VOC, Ctrl+S
then writes them into the ``.xml``.
"""

from __future__ import annotations

import os

from PyQt5.QtCore import QObject, Qt
from PyQt5.QtWidgets import QAction, QMenu, QMessageBox, QWidget

from ..errors import AnnotationFileError
from ..history import parse_version, versions
from ..model import LabelSet
from ..relations_lost import RelationsLost, compare, restore_relations
from ..yolo_folder import kept_as
from .document import AnnotationDocument
from .panels.files_panel import FileListModel
from .reporting import Reporter
from .restore_commands import ReplaceAnnotation
from .session import Session

YOLO = "yolo"


class YoloFormat(QObject):
    """The menu toggle (beside the reference-format one) and the once-per-folder note."""

    def __init__(self, parent: QWidget, session: Session, doc: AnnotationDocument,
                 files: FileListModel, labels: LabelSet, status: Reporter,
                 file_menu: QMenu, after: QAction, edit_menu: QMenu) -> None:
        """The toggle goes into ``file_menu`` right after ``after`` (the reference-format
        toggle), the restore command at the end of ``edit_menu``."""
        super().__init__(parent)
        self.parent_widget = parent
        self.session, self.doc, self.files, self.labels = session, doc, files, labels
        self.status = status
        self.told: set[str] = set()  # image folders whose YOLO losses were explained
        self.box: QMessageBox | None = None
        self.action = QAction("Save in &YOLO Format (boxes only)", parent)
        self.action.setCheckable(True)
        self.action.setObjectName("yolo_format")
        self.action.setToolTip("Save this image folder as LabelImg's YOLO <stem>.txt + "
                               "classes.txt (remembered per folder); relations and flags are "
                               "kept in the folder's history only. Off: VOC")
        self.action.toggled.connect(self._toggled)
        self.kept: RelationsLost | None = None  # the open frame's relations a YOLO save kept
        self.restore = QAction("Restore Relations Kept by a &YOLO Save", parent)
        self.restore.setObjectName("restore_yolo_kept")
        self.restore.setEnabled(False)
        self.restore.triggered.connect(self._restore_clicked)
        edit_menu.addAction(self.restore)
        doc.reset.connect(self._opened)
        entries = file_menu.actions()
        at = entries.index(after) + 1
        file_menu.insertAction(entries[at] if at < len(entries) else None, self.action)
        session.attach_format_toggle(self.action, YOLO)

    def _toggled(self, on: bool) -> None:
        self.session.set_save_format(YOLO if on else "voc")

    def _opened(self) -> None:
        """A frame read from a ``.txt`` without relations, whose YOLO save kept some that
        join boxes still there: say so, and offer them back."""
        self.kept = None
        self.restore.setEnabled(False)
        doc, dataset = self.doc, self.session.dataset
        path = doc.source_path
        if dataset is None or doc.ann is None or doc.ann.relations or not doc.name \
                or not path or not path.lower().endswith(".txt"):
            return
        xml = kept_as(path)
        kept = versions(xml)
        if not kept or not kept[0].relations:
            return
        try:
            previous = parse_version(xml, kept[0].index, [dataset.image_dir], doc.name)
        except AnnotationFileError:
            return  # an unreadable kept version is no offer
        self.kept = compare(doc.ann, previous, kept[0])
        if self.kept is None:
            return
        self.restore.setEnabled(not doc.read_only)
        n = len(self.kept.restorable)
        if dataset.save_format == YOLO:
            self.status.message(
                f"{os.path.basename(path)}: {n} relation(s) of this image are kept in the "
                f"history as {os.path.basename(xml)} (`labelimg-rel history {xml} --restore "
                f"{kept[0].index}` writes them back as VOC; Edit menu: restore them here)",
                15000)
        else:
            self.status.message(
                f"{os.path.basename(path)}: {n} relation(s) its YOLO save kept in the history "
                "can come back (Edit → Restore Relations Kept by a YOLO Save; Ctrl+S then "
                f"writes them into {os.path.basename(dataset.save_path(doc.name))})", 15000)

    def _restore_clicked(self) -> None:
        self.restore_kept()

    def restore_kept(self) -> bool:
        """Put the kept relations back onto the open frame's boxes: one undo step."""
        doc, kept = self.doc, self.kept
        if kept is None or doc.ann is None or doc.read_only:
            return False
        n = len(kept.restorable)
        doc.push(ReplaceAnnotation(doc, restore_relations(doc.ann, kept),
                                   f"Restore {n} relations kept by a YOLO save"))
        self.status.message(f"Restored {n} relation(s) from version #{kept.version.index}: "
                            "Ctrl+S writes them, Ctrl+Z undoes", 10000)
        return True

    def show_what_the_file_holds(self, name: str) -> None:
        """After a YOLO save that kept the relations (and flags) in the history only: the
        canvas shows what the ``.txt`` holds, as reopening the frame would, so what is on
        screen is what is on disk. One undo step, at the saved state: Ctrl+Z (or Edit →
        Restore Relations Kept by a YOLO Save, offered at once) brings them back."""
        dataset, doc = self.session.dataset, self.doc
        if dataset is None or doc.ann is None or doc.read_only:
            return
        try:
            held, _path = dataset.load(name, remember=False)
        except AnnotationFileError:
            return  # the file just written cannot be read back: the model stays on screen
        if held is None:
            return
        doc.push(ReplaceAnnotation(doc, held, "Show what the YOLO file holds"))
        doc.mark_saved(dataset.stamps.get(name))

    def explain(self, path: str, losses: list[str]) -> None:
        """After a YOLO save that kept something in the history: the Files list shows what the
        file holds; once per image folder, say what was kept, where, and how to have it back
        (the status bar says it on every save)."""
        dataset, name = self.session.dataset, self.doc.name or None
        if dataset is None or dataset.save_format != YOLO or name is None:
            return
        # The Files list counts what the .txt holds, not the document's relations.
        self.files.set_info(name, dataset.info(name, self.labels))
        self.show_what_the_file_holds(name)
        folder = os.path.abspath(dataset.image_dir)
        if folder in self.told:
            return
        self.told.add(folder)
        if self.box is not None:
            self.box.close()
        box = self.box = QMessageBox(
            QMessageBox.Icon.Information, "Saved as YOLO: boxes only",
            f"{os.path.basename(path)} holds the boxes and labels; YOLO has no place for:",
            QMessageBox.StandardButton.Ok, self.parent_widget)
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
