"""The canvas view: zoom, fit, pan, keyboard nudging, the corner overlay, and the frame hold.

Frame hold: on a switch to an image that is not decoded yet, the window builds the new boxes
and arrows at once, but painting them over a blank canvas would cost the GUI thread a full
frame while the decode it waits for needs the CPU, and would flash grey. ``switching`` keeps
the last frame on screen until ``release_frame`` (the first pixels arrived) or a deadline; the
docks it is given (``followers``) repaint after the canvas, so the first frame of the new image
is the canvas alone and a held key does not repaint every dock 30 times a second. Only pixels
wait: every model and widget state is current, so keys and clicks act on the new image.
``after_paint`` runs work that may wait (decodes nobody looks at yet) once a frame is shown.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from PyQt5.QtCore import QEvent, QPointF, QRect, QRectF, QSize, Qt, QTimer, pyqtSignal
from PyQt5.QtGui import (
    QColor,
    QFont,
    QFontMetrics,
    QKeyEvent,
    QMouseEvent,
    QPainter,
    QPaintEvent,
    QWheelEvent,
)
from PyQt5.QtWidgets import QGraphicsView, QWidget

from .scene import AnnotationScene

ZOOM_STEP = 1.25
# The longest the last frame is kept waiting for the new image's pixels: a preview takes
# 10-30 ms; an image without a cheap preview (a big PNG) shows its boxes on grey after this.
HOLD_MS = 60
# Docks repaint this long after the canvas when no other switch came (a held key repeats
# every 30-40 ms), and at least this often while switching goes on.
FOLLOW_MS, FOLLOW_MAX_MS = 40, 250


class CanvasView(QGraphicsView):
    number_pressed = pyqtSignal(int)  # 1-9 on the canvas
    nudge = pyqtSignal(int, int)  # dx, dy in image pixels
    escape_pressed = pyqtSignal()
    enter_pressed = pyqtSignal()
    zoom_changed = pyqtSignal(float)

    def __init__(self, scene: AnnotationScene) -> None:
        super().__init__(scene)
        self.setRenderHints(QPainter.Antialiasing | QPainter.SmoothPixmapTransform)
        self.setTransformationAnchor(QGraphicsView.AnchorUnderMouse)
        self.setViewportUpdateMode(QGraphicsView.SmartViewportUpdate)
        self.setDragMode(QGraphicsView.NoDrag)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setBackgroundBrush(QColor(60, 60, 64))
        self.overlay_lines: list[str] = []
        self.overlay_colour = QColor(0, 0, 0, 170)
        self._pan_from: QPointF | None = None
        self.fit_mode: str | None = "window"  # kept on resize until the user zooms by hand
        self._font = QFont()
        self._font.setPixelSize(13)
        self._held = False
        self._hold_timer = self._single_shot(self.release_frame)
        self._followers: list[QWidget] = []
        self._followers_quiet = self._single_shot(self._release_followers)
        self._followers_deadline = self._single_shot(self._release_followers)
        self._after_paint: list[Callable[[], None]] = []
        self._after_paint_deadline = self._single_shot(self._flush_after_paint)
        self._kept: list[object] = []
        self._unpainted = False  # a switch happened and its frame is not painted yet
        self.key_repeating = False  # the last key on the canvas was an auto-repeat (held)

    def scene(self) -> AnnotationScene:
        """The annotation scene given at construction (Qt's signature allows none)."""
        scene = super().scene()
        assert isinstance(scene, AnnotationScene)
        return scene

    def viewport(self) -> QWidget:
        """The viewport widget, which a QGraphicsView always has."""
        port = super().viewport()
        assert port is not None
        return port

    def _single_shot(self, slot: Callable[[], None]) -> QTimer:
        timer = QTimer(self)
        timer.setSingleShot(True)
        timer.timeout.connect(slot)
        return timer

    # ---- frame hold -----------------------------------------------------------------------
    def switching(self, followers: Iterable[QWidget] = (), hold: bool = True) -> None:
        """A new image is being shown. ``hold``: its pixels are still decoding, so keep the
        last frame until release_frame(), at most HOLD_MS from the first hold (a held key
        cannot freeze the canvas by holding again and again). ``followers`` (docks) repaint
        once the canvas has painted and no switch followed for FOLLOW_MS, at most
        FOLLOW_MAX_MS after this: while a key is held they skip the frames nobody reads."""
        if not self.isVisible():
            return  # nothing on screen to keep, and no paint would end the hold
        self._unpainted = True
        for widget in followers:
            if widget.updatesEnabled() and widget not in self._followers:
                widget.setUpdatesEnabled(False)
                self._followers.append(widget)
        if self._followers:
            self._followers_quiet.stop()
            if not self._followers_deadline.isActive():
                self._followers_deadline.start(FOLLOW_MAX_MS)
        if hold and not self._held:
            self._held = True
            self.viewport().setUpdatesEnabled(False)
            self._hold_timer.start(HOLD_MS)

    def release_frame(self) -> None:
        """Paint the canvas again (all of it, at the next event loop turn)."""
        if self._held:
            self._held = False
            self._hold_timer.stop()
            self.viewport().setUpdatesEnabled(True)

    def frame_held(self) -> bool:
        return self._held

    def frame_unpainted(self) -> bool:
        """A switch happened since the canvas last painted (held keys queue up behind it)."""
        return self._unpainted

    def event(self, event: QEvent | None) -> bool:
        """Notes whether the key about to trigger a shortcut (D, A) is an auto-repeat (held):
        Qt asks the focus widget with a ShortcutOverride first, which says so."""
        if event is not None and isinstance(event, QKeyEvent) and (
                event.type() == QEvent.Type.ShortcutOverride
                or event.type() == QEvent.Type.KeyRelease and not event.isAutoRepeat()):
            self.key_repeating = event.isAutoRepeat()  # a key let go repeats no more
        return super().event(event)

    def _release_followers(self) -> None:
        self._followers_quiet.stop()
        self._followers_deadline.stop()
        followers, self._followers = self._followers, []
        for widget in followers:
            widget.setUpdatesEnabled(True)

    def after_paint(self, callback: Callable[[], None]) -> None:
        """Call ``callback`` once the next frame of the canvas is painted and flushed (queued
        from the paint, so it runs after the window's backing store reached the screen); at
        once, queued, if the canvas is not on screen to paint, and after FOLLOW_MAX_MS at the
        latest (a minimized window is "visible" but never paints)."""
        if self.isVisible():
            self._after_paint.append(callback)
            if not self._after_paint_deadline.isActive():
                self._after_paint_deadline.start(FOLLOW_MAX_MS)
        else:
            QTimer.singleShot(0, callback)

    def keep_until_painted(self, obj: object) -> None:
        """Hold ``obj`` until the next frame is shown: freeing the last image's pixels (8 MB
        unmapped) is work the new image's first frame need not wait for."""
        if not self._kept:
            self.after_paint(self._kept.clear)
        self._kept.append(obj)

    def paintEvent(self, event: QPaintEvent | None) -> None:  # noqa: N802
        super().paintEvent(event)
        self._unpainted = False
        if self._followers and not self._held:
            self._followers_quiet.start(FOLLOW_MS)
        if self._after_paint:  # these were waiting for this frame, not for the next one
            callbacks, self._after_paint = self._after_paint, []
            self._after_paint_deadline.stop()
            QTimer.singleShot(0, lambda: self._run(callbacks))

    def _flush_after_paint(self) -> None:
        callbacks, self._after_paint = self._after_paint, []
        self._run(callbacks)

    @staticmethod
    def _run(callbacks: list[Callable[[], None]]) -> None:
        for callback in callbacks:
            callback()

    # ---- zoom -----------------------------------------------------------------------------
    def zoom(self) -> float:
        return self.transform().m11()

    def _zoomed(self) -> None:
        """Tell the scene the zoom, when it changed: a refit on each image switch (same size,
        same fit) would restyle every item and lay the plates out for nothing."""
        scene = self.scene()
        if scene.view_scale != self.zoom():
            scene.set_view_scale(self.zoom())
        self.zoom_changed.emit(self.zoom())

    def zoom_by(self, factor: float) -> None:
        self.fit_mode = None
        new = min(max(self.zoom() * factor, 0.02), 40.0)
        self.scale(new / self.zoom(), new / self.zoom())
        self._zoomed()

    def fit_window(self) -> None:
        rect = self.scene().sceneRect()
        if not rect.isEmpty():
            self.fitInView(rect, Qt.AspectRatioMode.KeepAspectRatio)
            self.fit_mode = "window"
            self._zoomed()

    def fit_width(self) -> None:
        rect = self.scene().sceneRect()
        if rect.width() > 0:
            target = (self.viewport().width() - 2) / rect.width()
            self.zoom_by(target / self.zoom())
            self.fit_mode = "width"
            self.centerOn(rect.center().x(), rect.top())

    def refit(self) -> None:
        """Re-apply the fit the user chose (a hand-set zoom is kept as it is)."""
        if self.fit_mode == "window":
            self.fit_window()
        elif self.fit_mode == "width":
            self.fit_width()

    def resizeEvent(self, event) -> None:  # noqa: N802, ANN001
        super().resizeEvent(event)
        self.refit()

    def wheelEvent(self, event: QWheelEvent | None) -> None:  # noqa: N802
        assert event is not None
        if event.modifiers() & Qt.KeyboardModifier.ControlModifier:
            steps = event.angleDelta().y() / 120.0
            self.zoom_by(ZOOM_STEP ** steps)
            event.accept()
            return
        super().wheelEvent(event)

    # ---- pan with the middle button -------------------------------------------------------
    def mousePressEvent(self, event: QMouseEvent | None) -> None:  # noqa: N802
        assert event is not None
        if event.button() == Qt.MouseButton.MiddleButton:
            self._pan_from = QPointF(event.pos())
            self.viewport().setCursor(Qt.CursorShape.ClosedHandCursor)
            event.accept()
            return
        super().mousePressEvent(event)

    def mouseMoveEvent(self, event: QMouseEvent | None) -> None:  # noqa: N802
        assert event is not None
        if self._pan_from is not None:
            delta = QPointF(event.pos()) - self._pan_from
            self._pan_from = QPointF(event.pos())
            h, v = self.horizontalScrollBar(), self.verticalScrollBar()
            assert h is not None and v is not None  # a scroll area always has both
            h.setValue(h.value() - int(round(delta.x())))
            v.setValue(v.value() - int(round(delta.y())))
            return
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event: QMouseEvent | None) -> None:  # noqa: N802
        assert event is not None
        if self._pan_from is not None and event.button() == Qt.MouseButton.MiddleButton:
            self._pan_from = None
            self.viewport().unsetCursor()
            return
        super().mouseReleaseEvent(event)

    # ---- keys -----------------------------------------------------------------------------
    def keyPressEvent(self, event: QKeyEvent | None) -> None:  # noqa: N802
        assert event is not None
        key, mods = event.key(), event.modifiers()
        arrows: dict[int, tuple[int, int]] = {
            Qt.Key.Key_Left: (-1, 0), Qt.Key.Key_Right: (1, 0), Qt.Key.Key_Up: (0, -1),
            Qt.Key.Key_Down: (0, 1)}
        if key in arrows and not (mods & Qt.KeyboardModifier.ControlModifier):
            step = 10 if mods & Qt.KeyboardModifier.ShiftModifier else 1
            dx, dy = arrows[key]
            self.nudge.emit(dx * step, dy * step)
            return
        chord = Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.AltModifier
        if Qt.Key.Key_1 <= key <= Qt.Key.Key_9 and not mods & chord:
            self.number_pressed.emit(key - Qt.Key.Key_0)
            return
        if key == Qt.Key.Key_Escape:
            self.escape_pressed.emit()
            return
        if key in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
            self.enter_pressed.emit()
            return
        super().keyPressEvent(event)

    # ---- overlay --------------------------------------------------------------------------
    def device_scale_for(self, size: QSize) -> float:
        """Device pixels per image pixel that an image of ``size`` is about to be shown at (the
        fit, else the zoom): how much of it a first decode needs."""
        port = self.viewport()
        if self.fit_mode == "window":
            zoom = min(port.width() / size.width(), port.height() / size.height())
        elif self.fit_mode == "width":
            zoom = (port.width() - 2) / size.width()
        else:
            zoom = self.zoom()
        return zoom * self.devicePixelRatioF()

    def set_overlay(self, lines: list[str], colour: QColor | None = None) -> None:
        """The corner info box; repainted only when it changed (it is set after every edit,
        and a repaint of the canvas for the same text would be a second frame)."""
        if lines == self.overlay_lines and (colour is None or colour == self.overlay_colour):
            return
        self.overlay_lines = lines
        if colour is not None:
            self.overlay_colour = colour
        self.viewport().update()

    def drawBackground(self, painter: QPainter | None, rect: QRectF) -> None:  # noqa: N802
        """The background around the image only: under an opaque image the fill would be
        painted over at once, and it is a third of a frame's pixels."""
        assert painter is not None
        item = self.scene().pixmap_item
        pixmap = item.pixmap()
        if pixmap.isNull() or pixmap.hasAlphaChannel() or not item.isVisible():
            super().drawBackground(painter, rect)
            return
        edge = 2 / max(self.zoom(), 1e-6)  # smoothed edge pixels blend with what is below
        inner = item.sceneBoundingRect().adjusted(edge, edge, -edge, -edge) & rect
        if inner.isEmpty():
            super().drawBackground(painter, rect)
            return
        brush = self.backgroundBrush()
        painter.save()
        painter.setRenderHint(QPainter.Antialiasing, False)  # strips tile without seams
        for strip in (QRectF(rect.left(), rect.top(), rect.width(), inner.top() - rect.top()),
                      QRectF(rect.left(), inner.bottom(), rect.width(),
                             rect.bottom() - inner.bottom()),
                      QRectF(rect.left(), inner.top(), inner.left() - rect.left(),
                             inner.height()),
                      QRectF(inner.right(), inner.top(), rect.right() - inner.right(),
                             inner.height())):
            if strip.width() > 0 and strip.height() > 0:
                painter.fillRect(strip, brush)
        painter.restore()

    def _overlay_rect(self) -> QRect:
        """Where the corner info box is painted, in viewport pixels (empty without one)."""
        if not getattr(self, "overlay_lines", None):  # scrolled while being built
            return QRect()
        fm = QFontMetrics(self._font)
        w = max(fm.horizontalAdvance(t) for t in self.overlay_lines) + 16
        return QRect(8, 8, w, fm.height() * len(self.overlay_lines) + 10)

    def scrollContentsBy(self, dx: int, dy: int) -> None:  # noqa: N802
        """A pan scrolls the painted pixels, the info box with them, and repaints only the
        strip that came into view: the box would stay behind as a ghost (and be missing from
        its corner) until the next full repaint. Repaint both places."""
        super().scrollContentsBy(dx, dy)
        box = self._overlay_rect()
        if not box.isEmpty():
            box.adjust(-2, -2, 2, 2)  # antialiased corners
            self.viewport().update(box)
            self.viewport().update(box.translated(dx, dy))

    def drawForeground(self, painter: QPainter | None, rect: QRectF) -> None:  # noqa: N802
        assert painter is not None
        if not self.overlay_lines:
            return
        box = QRectF(self._overlay_rect())
        painter.save()
        painter.resetTransform()
        painter.setFont(self._font)
        fm = painter.fontMetrics()
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(self.overlay_colour)
        painter.drawRoundedRect(box, 4, 4)
        painter.setPen(Qt.GlobalColor.white)
        for i, text in enumerate(self.overlay_lines):
            painter.drawText(QPointF(16, 8 + 5 + fm.ascent() + i * fm.height()), text)
        painter.restore()
