"""The main window: a shell that builds the models and the components and places them.

The window holds no annotation data of its own: the document has the model, the session the
open folder, the file list model the statuses, ``selection`` and ``autosave`` (Qt-free models)
what is selected and whether leaving saves. The file-side components (opening, saving, session,
export, the shared folder's disk follow, repairs and versions) receive what they need through
their constructors; what is left here is placing them and the canvas-side reactions.
"""

from __future__ import annotations

from PyQt5.QtCore import Qt, pyqtSignal
from PyQt5.QtGui import QCloseEvent, QColor
from PyQt5.QtWidgets import (
    QDockWidget,
    QFileDialog,
    QLabel,
    QMainWindow,
    QMessageBox,
    QUndoView,
    QWidget,
)

from ..autosave import Autosave
from ..calibration_clicks import CalibrationClicks
from ..camera_session import CameraSession
from ..carried_boxes import CarriedBoxes
from ..dataset import Dataset
from ..export import ExportOptions, ExportSummary
from ..model import LabelSet
from ..pose_session import PoseSession
from ..predictions_rank import FrameRanking
from ..selection import Selection
from ..view_state import BoxVisibility, ReviewOptions, Suggestions
from .actions import build_actions, enter
from .canvas.camera_overlay import CameraOverlay
from .canvas.canvas_flow import CanvasFlow
from .canvas.carry import CarryForward
from .canvas.scene import AnnotationScene
from .canvas.view import CanvasView
from .document import AnnotationDocument
from .editing import EditController
from .export_dialog import ExportFlow
from .held_step import HeldStep, farthest
from .image_loader import ImageLoader
from .image_opening import ImageOpening
from .model_bindings import bind_autosave, bind_scene_selection
from .panels.calibration import CalibrationPanel
from .panels.files_panel import FilesPanel
from .panels.issues_panel import IssuesPanel
from .panels.matrix_dock import MatrixDock
from .panels.objects_panel import ObjectsPanel
from .panels.pose_panel import PosePanel
from .panels.predictions_dock import PredictionsPanel
from .panels.relations_panel import RelationsPanel
from .panels.stats_dialog import StatsInputs, open_stats
from .save_flow import SaveFlow
from .selection_views import SelectionViews
from .services import StatusReporter, ignore_result
from .session import Session
from .settings import Preferences
from .shared_folder import build_shared_folder
from .switch_review import SwitchReview
from .window_layout import (
    DockColumn,
    FittingStatusBar,
    apply_default_geometry,
    arrange_docks,
    scrolled,
    style_toolbar,
)
from .yolo_format import YoloFormat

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
        self.doc = AnnotationDocument(self)
        self.suggestions = Suggestions()
        self.visibility = BoxVisibility()
        self.selection = Selection()
        self.autosave = Autosave(self.prefs)  # the preference; the menu toggle shows it
        self.review_options = ReviewOptions(geometry=self.prefs.flag("geometry_check", False))
        self.reviews = SwitchReview(self.doc, labels)
        # The models the components share (Qt-free): poses, camera, carried boxes, clicks.
        self.poses = PoseSession()
        self.camera_session = CameraSession(self.poses)
        self.carried = CarriedBoxes()
        self.calibration_clicks = CalibrationClicks(self.poses)
        self.scene = AnnotationScene(self.doc, labels.classes, self.suggestions, self.visibility)
        bind_scene_selection(self.scene, self.selection)  # the canvas first, then the panels
        self.view = CanvasView(self.scene)
        self.setCentralWidget(self.view)
        self.editor = EditController(self.doc, self.scene, labels, self, self.suggestions)
        self.editor.effector = lambda: self.camera_session.effector_for(self.current)  # G
        self.relations_panel = RelationsPanel(self.doc, labels.predicates)
        self.objects_panel = ObjectsPanel(self.doc, self.visibility)
        self.frame_ranking = FrameRanking()  # by disagreement with loaded predictions
        self.files_panel = FilesPanel(labels, self.frame_ranking)
        self.undo_view = QUndoView(self.doc.undo_group)
        self.undo_view.setEmptyLabel("As opened")  # Qt's "<empty>" read like a broken list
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
        bar = FittingStatusBar(self)
        self.setStatusBar(bar)
        self.status = StatusReporter(self, bar)
        self.matrix = MatrixDock(self.doc, self.editor, labels, self.scene, self.status, self)
        self.matrix_panel, self.matrix_dock = self.matrix.panel, self.matrix.dock
        self.tabifyDockWidget(predicates_dock, self.matrix_dock)
        predicates_dock.raise_()
        self.matrix.relations_selected.connect(
            lambda ids: self.selection_views.relations_picked(ids))
        # Enter and Esc mean in the matrix what they mean on the canvas.
        self.matrix.enter_pressed.connect(self.view.enter_pressed)
        self.matrix.escape_pressed.connect(self.view.escape_pressed)
        files = self.files_panel.model
        self.session = Session(self.prefs, self.doc, files, self.pose_panel, self.status,
                               lambda: self.saver.save(leaving=True), self.reload_current,
                               self._poses_tried)
        self.saver = SaveFlow(self, self.doc, self.session, files, labels, self.status,
                              self.autosave, self.poses.position_for, self.reload_current)
        self.exporter = ExportFlow(self, self.session, labels, self.status, self.maybe_save,
                                   lambda: self.poses, lambda: self.camera_session.camera)
        self.zoom_label = QLabel()
        bar.addPermanentWidget(self.session.label)
        bar.addPermanentWidget(self.zoom_label)
        bar.elastic = self.session.label  # paths give way to messages
        self.carry = CarryForward(self.carried, self.doc, self.editor, self.scene, self.view,
                                  self.camera_session, labels, self.prefs, self.status, self)
        self.predictions = PredictionsPanel(
            self.doc, self.editor, self.scene, self.view, labels, self.suggestions,
            self.frame_ranking, lambda: self.dataset, self.status, self.open_image, self)
        self.acts = build_actions(  # not "actions": QWidget.actions() is Qt's
            self, self, self.carried, self.carry, self.matrix.focus,
            lambda: open_stats(self, self.stats_inputs), self.history_dock,
            [predicates_dock, files_dock, objects_dock, self.issues_dock, self.pose_dock,
             self.history_dock, self.matrix_dock, self.predictions.dock],
            self.frame_ranking, self.predictions)
        style_toolbar(self.acts)
        self.editor.inverse_completion = self.acts.inverse.isChecked()
        bind_autosave(self.acts.autosave, self.autosave)
        self.session.attach_format_toggle(self.acts.reference_format)
        self.yolo_format = YoloFormat(  # File → Save in YOLO Format
            self, self.session, self.doc, files, labels, self.status, self.acts.menu("file"),
            self.acts.reference_format, self.acts.menu("edit"))
        self.saver.explain_yolo = self.yolo_format.explain
        shared = build_shared_folder(self, self.doc, self.session, files, self.issues_panel,
                                     labels, self.status, self.reload_current,
                                     lambda: self.scene.drawing)
        self.disk, self.repairs, self.versions = shared.disk, shared.repairs, shared.versions
        self.disk.images_added.append(  # images copied in get their poses synced
            lambda: self.pose_panel.set_images(self.dataset.images if self.dataset else []))
        self._place_versions()
        self.opening = ImageOpening(
            self, self.doc, self.session, self.loader, self.scene, self.view, labels,
            self.files_panel, self.relations_panel, self.pose_panel, self.repairs, self.status,
            self.maybe_save, self._folder_opened,
            self._followers)
        self.opening.image_shown.connect(self.image_shown)
        self.held_step = HeldStep(self.view, lambda delta: self.step(delta, held=False), self)
        self.camera = CameraOverlay(self.camera_session, self.doc, self.scene, self.status, self)
        self.pose_panel.synced.connect(self.camera.update)
        # The status bar names the camera file.
        self.camera_session.observe(lambda: self.session.set_camera(self.camera_session.path))
        self.camera_session.observe(self._after_edit)  # the overlay and review use the camera
        self.calibration = CalibrationPanel(
            self.calibration_clicks, self.camera_session, self.doc, self.scene, self.view,
            self.status, self.open_image,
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
        self.export_coco = self.exporter.add_coco_action(self.acts.menu("file"), self.acts.export)
        self.stats_inputs = StatsInputs(  # what View → Dataset Statistics reads
            lambda: self.dataset, labels, lambda: (self.poses.track, self.poses.tolerance_ms),
            self.doc, self.maybe_save, self.status, lambda: self.predictions.ranking.evaluation)
        files_dock.raise_()  # the Files tab in front at start (tabifying Calibration raised Pose)
        self.dock_column = DockColumn(self, [predicates_dock, files_dock, objects_dock,
                                             self.issues_dock, self.pose_dock, self.history_dock,
                                             self.calibration_dock, self.predictions_dock,
                                             self.matrix_dock, self.versions.dock],
                                      [self.history_dock, self.calibration_dock,
                                       self.predictions_dock, self.versions.dock])
        self.flow = CanvasFlow(self.doc, self.scene, self.view, bar,
                               self.relations_panel, self.files_panel, self.objects_panel,
                               [self.issues_panel, self.pose_panel], self)
        self.selection_views = SelectionViews(self.selection, self.doc, self.scene,
                                              self.relations_panel, self.objects_panel,
                                              self.issues_panel)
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

    @property
    def dataset(self) -> Dataset | None:
        """The open image folder: the session's."""
        return self.session.dataset

    @property
    def last_error(self) -> str | None:
        return self.status.last_error

    @property
    def last_export(self) -> ExportSummary | None:
        return self.exporter.last_export

    # ---- construction ---------------------------------------------------------------------
    def _place_versions(self) -> None:
        """The Versions dock tabbed with Predicates and Matrix (below, a fifth tab scrolled
        at 1366x768 and hid "Versions"); Ctrl+H in the Edit menu."""
        versions = self.versions
        self.tabifyDockWidget(self.matrix_dock, versions.dock)
        versions.dock.hide()  # opened by Ctrl+H or the View menu
        predicates = self.findChild(QDockWidget, "predicates_dock")
        if predicates is not None:
            predicates.raise_()  # tabifying raised Versions, hiding it Matrix
        self.addAction(versions.action)
        self.acts.menu("edit").addAction(versions.action)
        self.acts.menu("view").addAction(versions.dock.toggleViewAction())

    def _folder_opened(self, dataset: Dataset) -> None:
        """A folder's camera file comes with it; another folder's clicks do not."""
        self.calibration_clicks.open_folder(dataset.image_dir)
        self.camera.open_folder(dataset.save_dir, dataset.image_dir)

    def _followers(self) -> tuple[QWidget, ...]:
        """What repaints with the next image: held back until its pixels show."""
        return (self.relations_panel, self.objects_panel, self.files_panel, self.issues_panel,
                self.matrix_panel, self.pose_panel, self.status.bar)

    def _poses_tried(self, loaded: bool) -> None:
        if loaded:
            self.pose_dock.raise_()
        else:
            self._update_overlay()  # it says why no poses are loaded

    def _dock(self, title: str, widget: QWidget) -> QDockWidget:
        dock = QDockWidget(title, self)
        dock.setObjectName(title.lower() + "_dock")
        dock.setWidget(widget)
        return dock

    def _connect(self) -> None:
        self.doc.undo_group.cleanChanged.connect(lambda _clean: self._update_title())
        self.doc.edited.connect(lambda: self._after_edit(edited=True))
        self.doc.reset.connect(lambda: self._after_edit(docks=False))  # the canvas's part
        self.doc.views_reset.connect(self._after_edit)  # and the docks', after its frame
        self.doc.reset.connect(self.visibility.reset)  # a view choice per image, not saved
        self.doc.verified_changed.connect(lambda _v: self._update_overlay())
        self.doc.verified_changed.connect(  # the file list's row and its verified count
            lambda _v: self.flow.update_file_counts(self.issues_panel.review_issues))
        self.doc.read_only_changed.connect(lambda _v: self._update_overlay())
        self.editor.message.connect(lambda text: self.status.message(text, 5000))
        self.editor.labels_changed.connect(
            lambda: self.relations_panel.set_predicates(self.labels.predicates))
        self.scene.box_drawn.connect(self._box_drawn)
        self.scene.relation_requested.connect(
            lambda s, o: ignore_result(self.editor.create_relation(s, o)))
        self.scene.box_double_clicked.connect(self.editor.relabel)
        self.view.number_pressed.connect(self.editor.relate_picked_number)
        self.view.nudge.connect(self.editor.nudge_selected)
        self.view.escape_pressed.connect(self._escape)
        self.view.enter_pressed.connect(lambda: enter(self.predictions, self.carry, self.editor))
        self.predictions.select_requested.connect(  # a disagreement row: what it names
            lambda rels, boxes: self.selection_views.relations_picked(rels) if rels
            else ignore_result(self.selection.set(boxes)))
        self.predictions.labels_changed.connect(
            lambda: self.relations_panel.set_predicates(self.labels.predicates))
        self.scene.pending_clicked.connect(self.editor.accept_pending)
        self.view.zoom_changed.connect(  # no image, no zoom figure (an empty canvas said 1582%)
            lambda z: self.zoom_label.setText(f"{z * 100:.0f}%" if self.doc.ann else ""))
        rp = self.relations_panel
        rp.predicate_clicked.connect(lambda p: ignore_result(self.editor.relate_picked(p)))
        rp.create_clicked.connect(lambda: ignore_result(self.editor.relate_picked()))
        rp.reverse_clicked.connect(lambda: self.editor.reverse(rp.selected_ids()))
        rp.delete_clicked.connect(lambda: self.editor.delete_relations(rp.selected_ids()))
        rp.model.predicate_edited.connect(
            lambda rid, p: ignore_result(self.editor.set_predicate(rid, p)))
        self.files_panel.activated.connect(lambda name: ignore_result(self.open_image(name)))
        self.pose_panel.synced.connect(self._poses_synced)

    # ---- opening --------------------------------------------------------------------------
    def open_dir(self, image_dir: str, save_dir: str | None = None, poses: str | None = None,
                 pose_pick: dict[str, str] | None = None) -> bool:
        return self.opening.open_dir(image_dir, save_dir, poses, pose_pick)

    def open_image(self, name: str, direction: int = 1) -> bool:
        return self.opening.open_image(name, direction)

    def reload_current(self) -> None:
        self.opening.reload_current()

    def step(self, delta: int, held: bool = True) -> None:
        """D/A; at either end of the list (or of what the filter shows) the status bar says so
        instead of nothing happening. A held key's repeats queued behind a switch make one
        switch (``held_step.py``)."""
        if self.current is None or (held and self.held_step.defer(delta)):
            return
        target, steps = farthest(self.files_panel.neighbour, self.current, delta)
        if target is None:
            self.status.message(self.files_panel.no_neighbour_text(delta), 5000)
            return
        delta = steps
        previous = (self.doc.ann, self.current)
        # Stepping is what an annotator repeats thousands of times: the docks follow once
        # the new frame is painted (a held key skips the frames nobody reads).
        self.doc.defer_views = self.view.after_paint
        try:
            opened = self.open_image(target, delta)
        finally:
            self.doc.defer_views = None
        if opened and delta == 1:
            self.carry.offer(*previous, self.dataset)

    def choose_dir(self) -> None:
        folder = QFileDialog.getExistingDirectory(self, "Open image folder",
                                                  self.prefs.text("last_dir"))
        if folder:
            self.open_dir(folder)  # its own save dir and poses, never the previous folder's

    def load_poses(self, path: str, pick: dict[str, str] | None = None) -> bool:
        return self.session.load_poses(path, pick)

    def choose_poses(self) -> None:
        folder = self.dataset.image_dir if self.dataset is not None else ""  # len 0: still open
        path, _ = QFileDialog.getOpenFileName(self, "Load robot poses",
                                              self.session.poses_path or folder, POSE_FILE_FILTER)
        if path:
            self.load_poses(path)

    def export_dialog(self) -> None:
        self.exporter.ask_and_export()

    def export_to(self, out_dir: str, opts: ExportOptions) -> None:
        self.exporter.export_to(out_dir, opts)

    def _poses_synced(self) -> None:
        self.files_panel.model.set_unmatched(self.pose_panel.unmatched_names())
        self._after_edit()  # the review's pose_mismatch depends on the sync too

    def choose_save_dir(self) -> None:
        folder = QFileDialog.getExistingDirectory(
            self, "Save annotations to",
            self.dataset.save_dir if self.dataset is not None else "")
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
        self.autosave.set(on)

    def closeEvent(self, event: QCloseEvent | None) -> None:  # noqa: N802
        assert event is not None
        if not self.maybe_save(ask=not self.autosave.on):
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
    def report_error(self, title: str, text: str) -> QMessageBox:
        """Errors are dialogs, never crashes; non-blocking so work and tests carry on."""
        return self.status.error(title, text)

    def start_drawing(self) -> None:
        if self.doc.read_only or self.doc.ann is None:
            self.status.message("This image is read-only", 4000)
            return
        self.scene.drawing = True
        self.view.viewport().setCursor(Qt.CursorShape.CrossCursor)
        self.status.message(DRAW_HINT)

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
            self.status.message("Cancelled", 2000)
            return
        # Carried boxes were called suggestions when Esc dropped them.
        dropped = "Carried boxes discarded" if self.carried.pending else \
            "Suggestions discarded" if self.suggestions else None
        self.carried.drop()
        self.scene.clear_picks()
        self.suggestions.clear()
        if dropped:
            self.status.message(dropped, 3000)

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
            self.status.message("No other image has issues", 4000)
            return
        row_of = self.files_panel.model.row_of
        wrapped = row_of(target) < row_of(self.current)
        if self.open_image(target) and wrapped:
            self.status.message(f"Wrapped from the last image to the first: {target} "
                                "is the next with issues", 6000)

    def relabel_selected(self) -> None:
        boxes = self.selection.boxes
        if boxes:
            self.editor.relabel(boxes[0])

    def reverse_selected(self) -> None:
        ids = self.selection.relations or self.relations_panel.selected_ids()
        if not ids and self.doc.ann is not None:  # it did nothing and said nothing
            self.status.message("Select an arrow (or a table row) to reverse first", 5000)
            return
        self.editor.reverse(ids)

    def allow_overwrite(self) -> None:
        if self.doc.read_only:
            self.doc.allow_overwrite()
            self.status.message("Editing allowed: saving will replace the unreadable file",
                                6000)

    def _after_edit(self, edited: bool = False, docks: bool = True) -> None:
        """Every view follows the document after an edit, an undo or a redo (``edited``) as
        after a load: the table, the issues, the Predicates header, the file list's counts.
        ``docks=False``: only what the canvas shows (a new image's docks follow its frame)."""
        if docks:
            self.relations_panel.refresh()
        if self.doc.ann is not None:
            issues = self.reviews.issues(  # at a switch: once, for the canvas and the docks
                self.doc.ann, self.review_options.geometry,
                self.camera_session.effector_for(self.current), keep=not docks)
            self.scene.mark_issues({rid for issue in issues for rid in issue.relation_ids})
            if docks:
                self.issues_panel.set_issues(issues)
                self.matrix_panel.model.set_issues(issues)
                if edited or self.doc.is_dirty():  # an undo back to the saved state too
                    self.flow.update_file_counts(issues)
        if docks:
            self.selection_views.update_pair()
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
            self.zoom_label.clear()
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
