"""Opening a folder and showing one of its images: the session's dataset, the image's pixels
from the loader (a header first, a preview, then the full image) and its annotation read fresh
from disk (through the file repairs, which note what the file lost or repeats).

An image that does not decode is marked in the file list and the next one is tried; an
annotation file that cannot be read opens the image unlabelled and read-only, the file left
untouched. What to do on leaving an image or opening a folder comes in as callables, so this
component needs no window.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence

from PyQt5.QtCore import QObject, pyqtSignal
from PyQt5.QtGui import QImage, QPixmap
from PyQt5.QtWidgets import QWidget

from ..atomic import sweep_folders
from ..dataset import Dataset, FileInfo, Status
from ..errors import AnnotationFileError
from ..images import IMAGE_EXTENSIONS
from ..model import ImageAnnotation, LabelSet
from ..review import flag_message
from .canvas.scene import AnnotationScene
from .canvas.view import CanvasView
from .document import UNKNOWN, AnnotationDocument
from .file_repairs import FileRepairs
from .image_loader import ImageLoader, header_size, view_target
from .panels.files_panel import FilesPanel
from .panels.pose_panel import PosePanel
from .panels.relations_panel import RelationsPanel
from .reporting import Reporter
from .session import Session


def no_images_text(image_dir: str) -> str:
    """What an opened folder without images says: which folder, what counts, what to do."""
    kinds = ", ".join(sorted(ext.lstrip(".") for ext in IMAGE_EXTENSIONS))
    return (f"No images ({kinds}) in {os.path.abspath(image_dir)}: Ctrl+U opens another "
            "folder")

class ImageOpening(QObject):
    """``leave_image()``: save or ask about the open image's edits (False: stay).
    ``folder_opened(dataset)``: what else follows a new folder (its camera file).
    ``followers()``: the widgets that repaint with the new image (held back until it shows)."""

    image_shown = pyqtSignal(str)  # the pixels of the current image are on screen

    def __init__(self, parent: QObject, doc: AnnotationDocument, session: Session,
                 loader: ImageLoader, scene: AnnotationScene, view: CanvasView,
                 labels: LabelSet, files: FilesPanel, relations: RelationsPanel,
                 poses: PosePanel, repairs: FileRepairs, status: Reporter,
                 leave_image: Callable[[], bool], folder_opened: Callable[[Dataset], None],
                 followers: Callable[[], Sequence[QWidget]]) -> None:
        super().__init__(parent)
        self.doc, self.session, self.loader = doc, session, loader
        self.scene, self.view, self.labels = scene, view, labels
        self.files, self.relations, self.poses = files, relations, poses
        self.repairs, self.status = repairs, status
        self.leave_image, self.folder_opened, self.followers = \
            leave_image, folder_opened, followers
        loader.ready.connect(self._image_loaded)  # a preview, then the full image
        loader.failed.connect(self.mark_undecodable)

    @property
    def current(self) -> str | None:
        return self.doc.name or None

    def open_dir(self, image_dir: str, save_dir: str | None = None, poses: str | None = None,
                 pose_pick: dict[str, str] | None = None) -> bool:
        """Open a folder with ``save_dir`` (default: the one last used for THIS folder, else
        beside the images) and ``poses`` (default: this folder's last pose file, and for a bag
        its topic/frame; ``pose_pick`` names them)."""
        if not self.leave_image():
            return False
        session = self.session
        session.remember_image()  # the folder being left reopens on this image
        save_dir, note = session.save_dir_for(image_dir, save_dir)
        try:
            dataset = session.dataset_for(image_dir, save_dir)
        except AnnotationFileError as exc:
            self.status.error("Cannot open folder", str(exc))
            return False
        session.dataset = dataset
        sweep_folders(dataset.image_dir, dataset.save_dir)  # our stale temps, once a session
        self.doc.unload()  # the previous folder's image is not this folder's
        self.loader.clear()
        self.files.model.set_dataset(dataset)
        note = session.opened(dataset, poses, pose_pick) or note
        self.poses.set_images(dataset.images)
        self.folder_opened(dataset)
        first = session.first_image(dataset)
        if first is not None:
            self.open_image(first)
        if note or not dataset.images:
            self.status.message(note or no_images_text(image_dir), 10000)
        return True

    def open_image(self, name: str | None, direction: int = 1) -> bool:
        """Show ``name``; an image that fails to decode is marked and the next one is tried."""
        if self.session.dataset is None or name == self.current or not self.leave_image():
            return False
        tried = set()
        while name is not None and name not in tried:
            tried.add(name)
            if self.show(name, direction):
                return True
            name = self.files.neighbour(name, direction)
        return False

    def show(self, name: str, direction: int = 1) -> bool:
        """Open ``name`` at once from its header; the pixels follow from the loader. The decode
        is asked for first, so it runs while the annotation is read and the scene rebuilt; the
        canvas keeps its last frame until the pixels come (no boxes on a blank canvas)."""
        dataset = self.session.dataset
        assert dataset is not None
        path = dataset.image_path(name)
        image = self.loader.cached(name)
        size = image.size() if image is not None else header_size(path)
        if not size.isValid():
            self.mark_undecodable(name, "unreadable image header")
            return False
        if image is None:  # its results are delivered (queued) only after this returns
            target = view_target(size, self.view.device_scale_for(size))
            self.loader.request(name, path, target=target, hold=True,
                                held=self.view.key_repeating)
        else:
            self.loader.showing(name)  # earlier frames' decodes are for frames passed
        self.view.switching(self.followers(), hold=image is None)
        read_only = None
        try:
            ann, source = self.repairs.load(name)  # fresh from disk
        except AnnotationFileError as exc:
            ann, source, read_only = None, exc.path, exc.reason
            self.status.error("Unreadable annotation file",
                              f"{exc}\n\nThe image opens unlabelled and read-only; the file is "
                              "left untouched. Use Edit → Allow Overwriting Unreadable File to "
                              "label it anew.")
        if ann is None:
            ann = ImageAnnotation(filename=name, width=size.width(), height=size.height(),
                                  folder=os.path.basename(os.path.abspath(dataset.image_dir)),
                                  path=os.path.abspath(path))
        n_predicates = len(self.labels.predicates)
        self.labels.absorb(ann)
        if len(self.labels.predicates) != n_predicates:
            self.relations.set_predicates(self.labels.predicates)
        self.view.keep_until_painted(self.scene.pixmap_item.pixmap())
        self.scene.set_image_size(size.width(), size.height())
        restored = self.doc.load(ann, name, source, read_only,  # now the current image
                                 dataset.stamps.get(name, UNKNOWN))
        if image is not None:
            self._image_loaded(name, image, prescaled=self._prescaled(name))
        self.files.show_current(name)
        self.view.refit()
        self._prefetch(name, direction)
        flagged = flag_message(ann)
        if flagged or restored:
            self.status.message(flagged or f"{name}: its undo history is back (Ctrl+Z)", 8000)
        return True

    def reload_current(self) -> None:
        """Show the open image's annotation as it is on disk now (local edits dropped)."""
        name, dataset = self.current, self.session.dataset
        if dataset is not None:
            dataset.refresh()  # the folder listing is cached; their file may be new
        if name is not None:
            self.show(name)

    def _prefetch(self, name: str, direction: int = 1) -> None:
        dataset = self.session.dataset
        assert dataset is not None
        order = self.files.prefetch_order(name, direction)
        self.loader.prefetch([(n, dataset.image_path(n)) for n in order], self._zoom())
        # The next frames' annotations are parsed off the GUI thread once this frame is on
        # screen (read_annotation takes a parse only if the file's bytes are unchanged).
        def parse() -> None:
            for n in order:
                dataset.parse_ahead(n)

        def start() -> None:
            if not self.view.key_repeating:  # a held key passes these frames: no GIL for them
                self.loader.run_ahead(parse)

        self.view.after_paint(start)

    def _zoom(self) -> float | None:
        """The zoom prefetched frames are scaled to (None on a high-DPI screen, where a device
        pixel is not a scene pixel times the zoom and the full image is drawn as before)."""
        return self.view.zoom() if self.view.devicePixelRatioF() == 1.0 else None

    def _prescaled(self, name: str) -> tuple[QPixmap, float] | None:
        zoom = self._zoom()
        small = self.loader.scaled_for(name, zoom) if zoom is not None else None
        return (QPixmap.fromImage(small), zoom) if small is not None and zoom else None

    def _image_loaded(self, name: str, image: QImage, full: bool = True,
                      prescaled: tuple[QPixmap, float] | None = None) -> None:
        """A preview (full=False) or the full image (``prescaled``: also at the view's zoom);
        ``image_shown`` at the first pixels."""
        if name == self.current:
            first = self.scene.pixmap_item.pixmap().isNull()
            self.scene.set_pixmap(QPixmap.fromImage(image), full, prescaled)
            if first:
                self.view.release_frame()
                self.view.after_paint(lambda: self.loader.frame_shown(name))
                self.image_shown.emit(name)

    def mark_undecodable(self, name: str, reason: str) -> None:
        self.files.model.set_info(
            name, FileInfo(Status.UNREADABLE, error=f"image does not decode: {reason}"))
        self.status.message(f"{name}: image does not decode ({reason})", 8000)
