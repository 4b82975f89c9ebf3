"""The canvas view: zoom, fit, pan, keyboard nudging, and the corner overlay."""

from __future__ import annotations

from PyQt5.QtCore import QPointF, QRectF, QSize, Qt, pyqtSignal
from PyQt5.QtGui import QColor, QFont, QKeyEvent, QMouseEvent, QPainter, QWheelEvent
from PyQt5.QtWidgets import QGraphicsView

from .scene import AnnotationScene

ZOOM_STEP = 1.25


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
        self.setFocusPolicy(Qt.StrongFocus)
        self.setBackgroundBrush(QColor(60, 60, 64))
        self.overlay_lines: list[str] = []
        self.overlay_colour = QColor(0, 0, 0, 170)
        self._pan_from: QPointF | None = None
        self.fit_mode: str | None = "window"  # kept on resize until the user zooms by hand
        self._font = QFont()
        self._font.setPixelSize(13)

    # ---- zoom -----------------------------------------------------------------------------
    def zoom(self) -> float:
        return self.transform().m11()

    def _zoomed(self) -> None:
        self.scene().set_view_scale(self.zoom())
        self.zoom_changed.emit(self.zoom())

    def zoom_by(self, factor: float) -> None:
        self.fit_mode = None
        new = min(max(self.zoom() * factor, 0.02), 40.0)
        self.scale(new / self.zoom(), new / self.zoom())
        self._zoomed()

    def fit_window(self) -> None:
        rect = self.scene().sceneRect()
        if not rect.isEmpty():
            self.fitInView(rect, Qt.KeepAspectRatio)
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

    def wheelEvent(self, event: QWheelEvent) -> None:  # noqa: N802
        if event.modifiers() & Qt.ControlModifier:
            steps = event.angleDelta().y() / 120.0
            self.zoom_by(ZOOM_STEP ** steps)
            event.accept()
            return
        super().wheelEvent(event)

    # ---- pan with the middle button -------------------------------------------------------
    def mousePressEvent(self, event: QMouseEvent) -> None:  # noqa: N802
        if event.button() == Qt.MiddleButton:
            self._pan_from = QPointF(event.pos())
            self.viewport().setCursor(Qt.ClosedHandCursor)
            event.accept()
            return
        super().mousePressEvent(event)

    def mouseMoveEvent(self, event: QMouseEvent) -> None:  # noqa: N802
        if self._pan_from is not None:
            delta = QPointF(event.pos()) - self._pan_from
            self._pan_from = QPointF(event.pos())
            h, v = self.horizontalScrollBar(), self.verticalScrollBar()
            h.setValue(h.value() - int(round(delta.x())))
            v.setValue(v.value() - int(round(delta.y())))
            return
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:  # noqa: N802
        if self._pan_from is not None and event.button() == Qt.MiddleButton:
            self._pan_from = None
            self.viewport().unsetCursor()
            return
        super().mouseReleaseEvent(event)

    # ---- keys -----------------------------------------------------------------------------
    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802
        key, mods = event.key(), event.modifiers()
        arrows = {Qt.Key_Left: (-1, 0), Qt.Key_Right: (1, 0), Qt.Key_Up: (0, -1),
                  Qt.Key_Down: (0, 1)}
        if key in arrows and not (mods & Qt.ControlModifier):
            step = 10 if mods & Qt.ShiftModifier else 1
            dx, dy = arrows[key]
            self.nudge.emit(dx * step, dy * step)
            return
        if Qt.Key_1 <= key <= Qt.Key_9 and not mods & (Qt.ControlModifier | Qt.AltModifier):
            self.number_pressed.emit(key - Qt.Key_0)
            return
        if key == Qt.Key_Escape:
            self.escape_pressed.emit()
            return
        if key in (Qt.Key_Return, Qt.Key_Enter):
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
        self.overlay_lines = lines
        if colour is not None:
            self.overlay_colour = colour
        self.viewport().update()

    def drawForeground(self, painter: QPainter, rect: QRectF) -> None:  # noqa: N802
        if not self.overlay_lines:
            return
        painter.save()
        painter.resetTransform()
        painter.setFont(self._font)
        fm = painter.fontMetrics()
        w = max(fm.horizontalAdvance(t) for t in self.overlay_lines) + 16
        h = fm.height() * len(self.overlay_lines) + 10
        box = QRectF(8, 8, w, h)
        painter.setPen(Qt.NoPen)
        painter.setBrush(self.overlay_colour)
        painter.drawRoundedRect(box, 4, 4)
        painter.setPen(Qt.white)
        for i, text in enumerate(self.overlay_lines):
            painter.drawText(QPointF(16, 8 + 5 + fm.ascent() + i * fm.height()), text)
        painter.restore()
