"""The main window: wires the document, canvas, docks and actions; owns opening and saving.

The window holds no annotation data of its own: the document has the model, the dataset knows the
files, the file list model knows the statuses. What lives here is the flow between them.
"""

from __future__ import annotations

import os

from PyQt5.QtCore import Qt, pyqtSignal
from PyQt5.QtGui import QCloseEvent, QColor, QPixmap
from PyQt5.QtWidgets import QDockWidget, QFileDialog, QLabel, QMainWindow, QMessageBox, QUndoView

from ..atomic import sweep_folders
from ..calibration_clicks import CalibrationClicks
from ..camera_session import CameraSession
from ..carried_boxes import CarriedBoxes
from ..dataset import Dataset, FileInfo, Status
from ..errors import AnnotationFileError
from ..model import ImageAnnotation, LabelSet
from ..pose_session import PoseSession
from ..predictions_rank import FrameRanking
from ..review import flag_message, review
from ..view_state import BoxVisibility, ReviewOptions, Suggestions
from .actions import build_actions, enter
from .canvas.camera_overlay import CameraOverlay
from .canvas.canvas_flow import CanvasFlow
from .canvas.carry import CarryForward
from .canvas.scene import AnnotationScene
from .canvas.view import CanvasView
from .document import UNKNOWN, AnnotationDocument
from .editing import EditController
from .export_dialog import ask_and_export, export_to
from .image_loader import ImageLoader, header_size, view_target
from .panels.calibration import CalibrationPanel
from .panels.files_panel import FilesPanel
from .panels.issues_panel import IssuesPanel
from .panels.matrix_dock import MatrixDock
from .panels.objects_panel import ObjectsPanel
from .panels.pose_panel import PosePanel
from .panels.predictions_dock import PredictionsPanel
from .panels.relations_panel import RelationsPanel
from .panels.stats_dialog import StatsInputs, open_stats
from .reporting import CallbackReporter
from .save_flow import SaveFlow
from .session import Session
from .settings import Preferences
from .shared_folder import install as install_shared_folder
from .window_layout import (
    FittingStatusBar,
    apply_default_geometry,
    arrange_docks,
    scrolled,
    style_toolbar,
    whole_tab_titles,
)

APP_TITLE = "LabelImg-Rel"
POSE_FILE_FILTER = ("Pose files and ROS bags (*.csv *.txt *.tum *.bag *.db3 *.mcap "
                    "metadata.yaml);;All files (*)")
DRAW_HINT = "Drag a box on the image (Esc cancels)"


class MainWindow(QMainWindow):
    image_shown = pyqtSignal(str)  # the pixels of the current image are on screen

    def __init__(self, labels: LabelSet, prefs: Preferences | None = None) -> None:
        super().__init__()
        self.loader = ImageLoader(self)
        self.labels = labels
        self.prefs = prefs or Preferences()
        self.dataset: Dataset | None = None
        self.doc = AnnotationDocument(self)
        self.suggestions = Suggestions()
        self.visibility = BoxVisibility()
        self.review_options = ReviewOptions(geometry=self.prefs.flag("geometry_check", False))
        # The models the components share (Qt-free): poses, camera, carried boxes, clicks.
        self.poses = PoseSession()
        self.camera_session = CameraSession(self.poses)
        self.carried = CarriedBoxes()
        self.calibration_clicks = CalibrationClicks(self.poses)
        self.report = CallbackReporter(self.show_message, self.report_error)
        self.scene = AnnotationScene(self.doc, labels.classes, self.suggestions, self.visibility)
        self.view = CanvasView(self.scene)
        self.setCentralWidget(self.view)
        self.editor = EditController(self.doc, self.scene, labels, self, self.suggestions)
        self.editor.effector = lambda: self.camera_session.effector_for(self.current)  # G
        self.relations_panel = RelationsPanel(self.doc, labels.predicates)
        self.objects_panel = ObjectsPanel(self.doc, self.visibility)
        self.frame_ranking = FrameRanking()  # by disagreement with loaded predictions
        self.files_panel = FilesPanel(labels, self.frame_ranking)
        self.undo_view = QUndoView(self.doc.undo_group)
        self.pose_panel = PosePanel(self.poses)
        self.issues_panel = IssuesPanel()
        predicates_dock = self._dock("Predicates", self.relations_panel)
        files_dock = self._dock("Files", self.files_panel)
        objects_dock = self._dock("Objects", self.objects_panel)
        self.issues_dock = self._dock("Issues", self.issues_panel)
        self.pose_dock = self._dock("Robot Pose", scrolled(self.pose_panel))
        self.history_dock = self._dock("History", self.undo_view)
        # One right-hand column: the canvas keeps most of a laptop screen's width.
        arrange_docks(self, predicates_dock, [files_dock, objects_dock, self.issues_dock,
                                              self.pose_dock], [self.history_dock])
        self.matrix = MatrixDock(self.doc, self.editor, labels, self.scene, self.report, self)
        self.matrix_panel, self.matrix_dock = self.matrix.panel, self.matrix.dock
        self.tabifyDockWidget(predicates_dock, self.matrix_dock)
        predicates_dock.raise_()
        self.matrix.relations_selected.connect(self._panel_selection_changed)
        # Enter and Esc mean in the matrix what they mean on the canvas.
        self.matrix.enter_pressed.connect(self.view.enter_pressed)
        self.matrix.escape_pressed.connect(self.view.escape_pressed)
        self.saver = SaveFlow(self)
        self.session = Session(self)
        self.setStatusBar(FittingStatusBar(self))
        self.zoom_label = QLabel()
        self.statusBar().addPermanentWidget(self.session.label)
        self.statusBar().addPermanentWidget(self.zoom_label)
        self.statusBar().elastic = self.session.label  # paths give way to messages
        self.carry = CarryForward(self.carried, self.doc, self.editor, self.scene, self.view,
                                  self.camera_session, labels, self.prefs, self.report, self)
        self.predictions = PredictionsPanel(
            self.doc, self.editor, self.scene, self.view, labels, self.suggestions,
            self.frame_ranking, lambda: self.dataset, self.report, self.open_image, self)
        self.acts = build_actions(  # not "actions": QWidget.actions() is Qt's
            self, self, self.carried, self.carry, self.matrix.focus,
            lambda: open_stats(self, self.stats_inputs), self.history_dock,
            [predicates_dock, files_dock, objects_dock, self.issues_dock, self.pose_dock,
             self.history_dock, self.matrix_dock, self.predictions.dock],
            self.frame_ranking, self.predictions)
        style_toolbar(self.acts)
        self.editor.inverse_completion = self.acts.inverse.isChecked()
        install_shared_folder(self)  # .disk follows the folder, .repairs, .versions
        self.camera = CameraOverlay(self.camera_session, self.doc, self.scene, self.report, self)
        self.pose_panel.synced.connect(self.camera.update)
        self.camera_session.observe(self.session.show)  # the status bar names the camera file
        self.camera_session.observe(self._after_edit)  # the overlay and review use the camera
        self.calibration = CalibrationPanel(
            self.calibration_clicks, self.camera_session, self.doc, self.scene, self.view,
            self.report, self.open_image,
            lambda: self.dataset.save_dir if self.dataset is not None else None,
            self.pose_panel.use_offset, self)
        self.calibration_dock = self.calibration.dock
        self.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, self.calibration_dock)
        self.tabifyDockWidget(self.pose_dock, self.calibration_dock)
        self.calibration_dock.hide()
        self.acts.camera, self.acts.calibrate = self.camera.action, self.calibration.action
        for act in (self.acts.camera, self.acts.calibrate):
            self.acts.menu("file").insertAction(self.acts.save, act)
        self.predictions_dock = self.predictions.dock  # it scrolls: never past a 768 px screen
        self.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, self.predictions_dock)
        self.tabifyDockWidget(self.issues_dock, self.predictions_dock)
        self.predictions_dock.hide()  # until predictions are loaded
        self.acts.load_predictions = self.predictions.load_action
        self.acts.menu("file").insertAction(self.acts.save, self.predictions.load_action)
        self.stats_inputs = StatsInputs(  # what View → Dataset Statistics reads
            lambda: self.dataset, labels, lambda: (self.poses.track, self.poses.tolerance_ms),
            self.doc, self.maybe_save, self.report, lambda: self.predictions.ranking.evaluation)
        files_dock.raise_()  # the Files tab in front at start (tabifying Calibration raised Pose)
        whole_tab_titles(self)
        status_bar = self.statusBar()
        assert status_bar is not None
        self.flow = CanvasFlow(self.doc, self.scene, self.view, status_bar,
                               self.relations_panel, self.files_panel, self.objects_panel,
                               [self.issues_panel, self.pose_panel], self)
        self._connect()
        apply_default_geometry(self)
        geometry = self.prefs.geometry()
        if geometry is not None:
            self.restoreGeometry(geometry)
        state = self.prefs.window_state()
        if state is not None:
            self.restoreState(state)
        self._update_title()

    @property
    def current(self) -> str | None:
        """The open image's name: the document's, so window and document never disagree."""
        return self.doc.name or None

    # ---- construction ---------------------------------------------------------------------
    def _dock(self, title: str, widget) -> QDockWidget:  # noqa: ANN001 - placed by arrange_docks
        dock = QDockWidget(title, self)
        dock.setObjectName(title.lower() + "_dock")
        dock.setWidget(widget)
        return dock

    def _connect(self) -> None:
        self.doc.undo_group.cleanChanged.connect(lambda _clean: self._update_title())
        self.doc.edited.connect(lambda: self._after_edit(edited=True))
        self.doc.reset.connect(self._after_edit)
        self.doc.reset.connect(self.visibility.reset)  # a view choice per image, not saved
        self.doc.verified_changed.connect(lambda _v: self._update_overlay())
        self.doc.read_only_changed.connect(lambda _v: self._update_overlay())
        self.editor.message.connect(lambda text: self.statusBar().showMessage(text, 5000))
        self.editor.labels_changed.connect(
            lambda: self.relations_panel.set_predicates(self.labels.predicates))
        self.scene.box_drawn.connect(self._box_drawn)
        self.scene.relation_requested.connect(self.editor.create_relation)
        self.scene.box_double_clicked.connect(self.editor.relabel)
        self.scene.picks_changed.connect(self._update_pair)
        self.scene.selectionChanged.connect(self._scene_selection_changed)
        self.view.number_pressed.connect(self.editor.relate_picked_number)
        self.view.nudge.connect(self.editor.nudge_selected)
        self.view.escape_pressed.connect(self._escape)
        self.view.enter_pressed.connect(lambda: enter(self.predictions, self.carry, self.editor))
        self.predictions.select_requested.connect(self._issue_selected)
        self.predictions.labels_changed.connect(
            lambda: self.relations_panel.set_predicates(self.labels.predicates))
        self.scene.pending_clicked.connect(self.editor.accept_pending)
        self.issues_panel.issue_selected.connect(self._issue_selected)
        self.view.zoom_changed.connect(lambda z: self.zoom_label.setText(f"{z * 100:.0f}%"))
        rp = self.relations_panel
        rp.predicate_clicked.connect(self.editor.relate_picked)
        rp.create_clicked.connect(lambda: self.editor.relate_picked())
        rp.reverse_clicked.connect(lambda: self.editor.reverse(rp.selected_ids()))
        rp.delete_clicked.connect(lambda: self.editor.delete_relations(rp.selected_ids()))
        rp.model.predicate_edited.connect(self.editor.set_predicate)
        rp.relations_selected.connect(self._panel_selection_changed)
        self.objects_panel.box_clicked.connect(lambda bid: self.scene.select_only([bid]))
        self.files_panel.activated.connect(self.open_image)
        self.loader.ready.connect(self._image_loaded)  # a preview, then the full image
        self.loader.failed.connect(self._mark_undecodable)
        self.pose_panel.synced.connect(self._poses_synced)

    # ---- opening --------------------------------------------------------------------------
    def open_dir(self, image_dir: str, save_dir: str | None = None, poses: str | None = None,
                 pose_pick: dict[str, str] | None = None) -> bool:
        """Open a folder with ``save_dir`` (default: the one last used for THIS folder, else
        beside the images) and ``poses`` (default: this folder's last pose file, and for a bag
        its topic/frame; ``pose_pick`` names them)."""
        if not self.maybe_save():
            return False
        self.session.remember_image()  # the folder being left reopens on this image
        save_dir, note = self.session.save_dir_for(image_dir, save_dir)
        try:
            dataset = self.session.dataset_for(image_dir, save_dir)
        except AnnotationFileError as exc:
            self.report_error("Cannot open folder", str(exc))
            return False
        self.dataset = dataset
        sweep_folders(dataset.image_dir, dataset.save_dir)  # our stale temps, once a session
        self.doc.unload()  # the previous folder's image is not this folder's
        self.loader.clear()
        self.files_panel.model.set_dataset(dataset)
        note = self.session.opened(dataset, poses, pose_pick) or note
        self.pose_panel.set_images(dataset.images)
        self.camera.open_folder(dataset.save_dir, dataset.image_dir)
        first = self.session.first_image(dataset)
        if first is not None:
            self.open_image(first)
        if note or not dataset.images:
            self.statusBar().showMessage(note or f"No images in {image_dir}", 10000)
        return True

    def open_image(self, name: str, direction: int = 1) -> bool:
        """Show ``name``; an image that fails to decode is marked and the next one is tried."""
        if self.dataset is None or name == self.current or not self.maybe_save():
            return False
        tried = set()
        while name is not None and name not in tried:
            tried.add(name)
            if self._show(name, direction):
                return True
            name = self.files_panel.neighbour(name, direction)
        return False

    def _show(self, name: str, direction: int = 1) -> bool:
        """Open ``name`` at once from its header; the pixels follow from the loader. The decode
        is asked for first, so it runs while the annotation is read and the scene rebuilt; the
        canvas keeps its last frame until the pixels come (no boxes on a blank canvas)."""
        assert self.dataset is not None
        path = self.dataset.image_path(name)
        image = self.loader.cached(name)
        size = image.size() if image is not None else header_size(path)
        if not size.isValid():
            self._mark_undecodable(name, "unreadable image header")
            return False
        if image is None:  # its results are delivered (queued) only after this returns
            target = view_target(size, self.view.device_scale_for(size))
            self.loader.request(name, path, target=target, hold=True)
        self.view.switching((self.relations_panel, self.objects_panel, self.files_panel,
                             self.issues_panel, self.matrix_panel, self.pose_panel,
                             self.statusBar()), hold=image is None)
        read_only = None
        try:
            ann, source = self.repairs.load(name)  # fresh from disk
        except AnnotationFileError as exc:
            ann, source, read_only = None, exc.path, exc.reason
            self.report_error("Unreadable annotation file",
                              f"{exc}\n\nThe image opens unlabelled and read-only; the file is "
                              "left untouched. Use Edit → Allow Overwriting Unreadable File to "
                              "label it anew.")
        if ann is None:
            ann = ImageAnnotation(filename=name, width=size.width(), height=size.height(),
                                  folder=os.path.basename(os.path.abspath(self.dataset.image_dir)),
                                  path=os.path.abspath(path))
        n_predicates = len(self.labels.predicates)
        self.labels.absorb(ann)
        if len(self.labels.predicates) != n_predicates:
            self.relations_panel.set_predicates(self.labels.predicates)
        self.view.keep_until_painted(self.scene.pixmap_item.pixmap())
        self.scene.set_image_size(size.width(), size.height())
        restored = self.doc.load(ann, name, source, read_only,  # now the current image
                                 self.dataset.stamps.get(name, UNKNOWN))
        if image is not None:
            self._image_loaded(name, image)
        self.files_panel.show_current(name)
        self.view.refit()
        self._prefetch(name, direction)
        flagged = flag_message(ann)
        if flagged or restored:
            self.statusBar().showMessage(
                flagged or f"{name}: its undo history is back (Ctrl+Z)", 8000)
        return True

    def reload_current(self) -> None:
        """Show the open image's annotation as it is on disk now (local edits dropped)."""
        name = self.current
        if self.dataset is not None:
            self.dataset.refresh()  # the folder listing is cached; their file may be new
        if name is not None:
            self._show(name)

    def _prefetch(self, name: str, direction: int = 1) -> None:
        order = self.files_panel.prefetch_order(name, direction)
        self.loader.prefetch([(n, self.dataset.image_path(n)) for n in order])

    def _image_loaded(self, name: str, image, full: bool = True) -> None:  # noqa: ANN001 - QImage
        """A preview (full=False) or the full image; ``image_shown`` at the first pixels."""
        if name == self.current:
            first = self.scene.pixmap_item.pixmap().isNull()
            self.scene.set_pixmap(QPixmap.fromImage(image), full)
            if first:
                self.view.release_frame()
                self.view.after_paint(lambda: self.loader.frame_shown(name))
                self.image_shown.emit(name)

    def _mark_undecodable(self, name: str, reason: str) -> None:
        self.files_panel.model.set_info(
            name, FileInfo(Status.UNREADABLE, error=f"image does not decode: {reason}"))
        self.statusBar().showMessage(f"{name}: image does not decode ({reason})", 8000)

    def step(self, delta: int) -> None:
        """D/A; at either end of the list (or of what the filter shows) the status bar says so
        instead of nothing happening."""
        if self.current is None:
            return
        target = self.files_panel.neighbour(self.current, delta)
        if target is None:
            self.statusBar().showMessage(self.files_panel.no_neighbour_text(delta), 5000)
            return
        previous = (self.doc.ann, self.current)
        if self.open_image(target, delta) and delta == 1:
            self.carry.offer(*previous, self.dataset)

    def choose_dir(self) -> None:
        folder = QFileDialog.getExistingDirectory(self, "Open image folder",
                                                  self.prefs.text("last_dir"))
        if folder:
            self.open_dir(folder)  # its own save dir and poses, never the previous folder's

    def load_poses(self, path: str, pick: dict[str, str] | None = None) -> bool:
        """A pose file or bag (``pick``: its "topic"/"frame", asked for when needed)."""
        try:
            track = self.pose_panel.load_asking(path, self.dataset.images if self.dataset else [],
                                                pick)
        except AnnotationFileError as exc:
            self.pose_panel.load_failed(path, exc.reason)
            self.report_error("Cannot load robot poses", str(exc))
            self._update_overlay()
            return False
        if track is None:
            return False
        self.session.poses_loaded(path, self.pose_panel.picked)
        self.statusBar().showMessage(f"Loaded {len(track)} poses ({track.layout})", 5000)
        self.pose_dock.raise_()
        return True

    def choose_poses(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self, "Load robot poses", self.session.poses_path
                                              or (self.dataset.image_dir if self.dataset else ""),
                                              POSE_FILE_FILTER)
        if path:
            self.load_poses(path)

    def export_dialog(self) -> None:
        ask_and_export(self)

    def export_to(self, out_dir: str, opts) -> None:  # noqa: ANN001 - ExportOptions
        export_to(self, out_dir, opts)

    def _poses_synced(self) -> None:
        self.files_panel.model.set_unmatched(self.pose_panel.unmatched_names())
        self._after_edit()  # the review's pose_mismatch depends on the sync too

    def choose_save_dir(self) -> None:
        folder = QFileDialog.getExistingDirectory(
            self, "Save annotations to", self.dataset.save_dir if self.dataset else "")
        if folder and self.dataset is not None:
            self.open_dir(self.dataset.image_dir, folder)

    # ---- saving ---------------------------------------------------------------------------
    def save(self) -> bool:
        """Ctrl+S: a conflict asks whose version wins; other failures are shown (edits stay)."""
        return self.saver.save()

    def maybe_save(self, ask: bool = False) -> bool:
        """Before leaving the image: autosave, or ask when autosave is off. False = stay."""
        return self.saver.before_leaving(ask)

    def set_autosave(self, on: bool) -> None:
        self.prefs.autosave = on

    def closeEvent(self, event: QCloseEvent) -> None:  # noqa: N802
        if not self.maybe_save(ask=not self.acts.autosave.isChecked()):
            event.ignore()
            return
        self.session.remember_image()
        self.prefs.save_window(self.saveGeometry(), self.saveState())
        self.prefs.sync()
        # Children are torn down after the window; their last signals must not reach it.
        self.files_panel.model.stop_scan()
        self.predictions.ranking.stop()  # a ranking in its worker process
        self.disk.watch.stop()
        self.loader.shutdown()
        for obj in (self.doc, self.doc.undo_stack, self.scene, self.loader):
            obj.blockSignals(True)
        event.accept()

    # ---- reactions ------------------------------------------------------------------------
    def show_message(self, text: str, timeout: int = 0) -> None:
        """A status-bar message (what components are given to report with)."""
        bar = self.statusBar()
        if bar is not None:
            bar.showMessage(text, timeout)

    def report_error(self, title: str, text: str) -> QMessageBox:
        """Errors are dialogs, never crashes; non-blocking so work and tests carry on."""
        box = QMessageBox(QMessageBox.Warning, title, text, QMessageBox.Ok, self)
        box.setAttribute(Qt.WA_DeleteOnClose)
        box.open()
        self.last_error = text
        self.statusBar().showMessage(f"{title}: {text.splitlines()[0]}", 10000)
        return box

    def start_drawing(self) -> None:
        if self.doc.read_only or self.doc.ann is None:
            self.statusBar().showMessage("This image is read-only", 4000)
            return
        self.scene.drawing = True
        self.view.viewport().setCursor(Qt.CrossCursor)
        self.statusBar().showMessage(DRAW_HINT)

    def _box_drawn(self, rect: tuple) -> None:
        self.scene.drawing = False
        self.view.viewport().unsetCursor()
        self.flow.clear_hint(DRAW_HINT)
        self.editor.create_box(rect)

    def _escape(self) -> None:
        """Esc cancels the gesture in progress first (nothing is made), else clears picks."""
        was_drawing, self.scene.drawing = self.scene.drawing, False
        self.view.viewport().unsetCursor()
        if self.scene.cancel_gesture() or was_drawing:
            self.flow.clear_hint(DRAW_HINT)
            self.statusBar().showMessage("Cancelled", 2000)
            return
        had_pending = bool(self.suggestions) or self.carried.pending
        self.carried.drop()
        self.scene.clear_picks()
        self.suggestions.clear()
        if had_pending:
            self.statusBar().showMessage("Suggestions discarded", 3000)

    def set_geometry(self, on: bool) -> None:
        self.review_options.geometry = on
        self.prefs.set_flag("geometry_check", on)
        self._after_edit()

    def set_inverse(self, on: bool) -> None:
        self.editor.inverse_completion = on
        self.prefs.set_flag("inverse_completion", on)

    def next_with_issues(self) -> None:
        if self.current is None:
            return
        target = self.files_panel.next_with_issues(self.current)
        if target is None:
            self.statusBar().showMessage("No other image has issues", 4000)
            return
        row_of = self.files_panel.model.row_of
        wrapped = row_of(target) < row_of(self.current)
        if self.open_image(target) and wrapped:
            self.statusBar().showMessage(f"Wrapped from the last image to the first: {target} "
                                         "is the next with issues", 6000)

    def _issue_selected(self, relation_ids: list[int], box_ids: list[int]) -> None:
        self.scene.select_only(box_ids=[] if relation_ids else box_ids,
                               relation_ids=relation_ids)
        self.relations_panel.select_ids(relation_ids, emit=False)

    def relabel_selected(self) -> None:
        boxes = self.scene.selected_box_ids()
        if boxes:
            self.editor.relabel(boxes[0])

    def reverse_selected(self) -> None:
        self.editor.reverse(self.scene.selected_relation_ids()
                            or self.relations_panel.selected_ids())

    def allow_overwrite(self) -> None:
        if self.doc.read_only:
            self.doc.allow_overwrite()
            self.statusBar().showMessage("Editing allowed: saving will replace the unreadable "
                                         "file", 6000)

    def _after_edit(self, edited: bool = False) -> None:
        """Every view follows the document after an edit, an undo or a redo (``edited``) as
        after a load: the table, the issues, the Predicates header, the file list's counts."""
        self.relations_panel.refresh()
        if self.doc.ann is not None:
            issues = review(self.doc.ann, self.labels, geometry=self.review_options.geometry,
                            effector=self.camera_session.effector_for(self.current))
            self.issues_panel.set_issues(issues)
            self.matrix_panel.model.set_issues(issues)
            self.scene.mark_issues({rid for issue in issues for rid in issue.relation_ids})
            if edited or self.doc.is_dirty():  # an undo back to the saved state too
                self.flow.update_file_counts(issues)
        self._update_pair()
        self._update_overlay()
        self._update_title()

    def _update_title(self) -> None:
        name = self.current or "no image"
        self.setWindowTitle(f"{APP_TITLE} — {name}[*]")
        self.setWindowModified(self.doc.is_dirty())

    def _update_overlay(self) -> None:
        ann = self.doc.ann
        if ann is None:
            self.view.set_overlay([])
            return
        lines = [f"{self.current}  {ann.width}x{ann.height}"]
        colour = QColor(0, 0, 0, 170)
        robot_line = self.pose_panel.overlay_line(self.current)
        if robot_line:
            lines.append(robot_line)
        camera_line = self.camera.overlay_line()
        if camera_line:
            lines.append(camera_line)
        if ann.verified:
            lines.append("✔ verified")
            colour = QColor(20, 120, 40, 200)
        if self.doc.read_only:
            lines.append(f"read-only: {self.doc.read_only_reason}")
            colour = QColor(160, 30, 30, 210)
        self.view.set_overlay(lines, colour)

    def _update_pair(self) -> None:
        self.relations_panel.show_pair(self.doc.ann, self.scene.picks, self.scene.pair(),
                                       self.scene.selected_relation_ids())

    def _scene_selection_changed(self) -> None:
        boxes, rels = self.scene.selected_box_ids(), self.scene.selected_relation_ids()
        rp = self.relations_panel
        if boxes or not rels:  # a selected relation keeps the box filter it was picked from
            rp.set_focus_boxes(set(boxes))
        rp.follow_selection(set(boxes), bool(boxes or rels))
        rp.select_ids(rels, emit=False)
        self.objects_panel.select(boxes)
        self._update_pair()

    def _panel_selection_changed(self, relation_ids: list[int]) -> None:
        self.scene.select_only(relation_ids=relation_ids)
        ann = self.doc.ann
        if ann is not None and len(relation_ids) == 1 and relation_ids[0] in ann.relations:
            rel = ann.relations[relation_ids[0]]
            self.scene.set_picks([rel.subject_id, rel.object_id])
